"""Argument checks of the public API: every refusal names the argument and its value.

The compiled commands check their inputs too, but in the CLI's words (``--cycles``); these
checks run first so that a Python caller reads the name it typed (``cycles=-1``), and a wrong
type never reaches C++.
"""
import math
import numbers
import os


def number(name, value, *, positive=False, integer=False, minimum=None):
    """The value as a float (or int), or TypeError/ValueError naming ``name=value``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        kind = "an integer" if integer else "a number"
        raise TypeError(f"{name}={value!r}: expected {kind}, got {type(value).__name__}")
    if integer and not float(value).is_integer():
        raise TypeError(f"{name}={value!r}: expected an integer")
    if not math.isfinite(float(value)):
        raise ValueError(f"{name}={value!r}: must be finite")
    if positive and not value > 0:
        raise ValueError(f"{name}={value!r}: must be > 0")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name}={value!r}: must be >= {minimum}")
    return int(value) if integer else float(value)


def text(value):
    """A number as the command line reads it back to the same double."""
    return repr(int(value)) if isinstance(value, int) else repr(float(value))


def choice(name, value, choices):
    if not isinstance(value, str):
        raise TypeError(f"{name}={value!r}: expected one of {', '.join(choices)}")
    if value not in choices:
        raise ValueError(f"{name}={value!r}: expected one of {', '.join(choices)}")
    return value


def path(name, value):
    """An existing file's path as a str (FileNotFoundError naming it otherwise)."""
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name}={value!r}: expected a file path, got {type(value).__name__}")
    p = os.fspath(value)
    if not os.path.isfile(p):
        raise FileNotFoundError(f"{name}={p!r}: no such file")
    return p


def at_options(at, state_names):
    """The ``--at NAME=VALUE`` arguments of a dict {coordinate: value}."""
    if at is None:
        return []
    if not isinstance(at, dict):
        raise TypeError(f"at={at!r}: expected a dict {{coordinate name: value}}")
    args = []
    for key, value in at.items():
        if not isinstance(key, str) or key not in state_names:
            raise ValueError(
                f"at={{{key!r}: ...}}: unknown coordinate {key!r} "
                f"(the state is: {', '.join(state_names)})")
        args += ["--at", f"{key}={text(number(f'at[{key!r}]', value))}"]
    return args


def names(name, value, allowed, what):
    """A list of names, each one of ``allowed``."""
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, (list, tuple)):
        raise TypeError(f"{name}={value!r}: expected a list of {what} names")
    for v in value:
        if v not in allowed:
            raise ValueError(f"{name}: unknown {what} {v!r} (the model's: {', '.join(allowed)})")
    return list(value)


def unknowns_options(unknowns, state_names):
    """The ``--unknowns`` argument of a list of trim unknowns: "U", "tau_0" or positions."""
    if unknowns is None:
        return []
    if isinstance(unknowns, str) or not all(isinstance(u, str) for u in unknowns):
        raise TypeError(f"unknowns={unknowns!r}: expected a list of names (U, tau_0, positions)")
    names = list(unknowns)
    for u in names:
        if u not in ("U", "tau_0") and u not in state_names:
            raise ValueError(f"unknowns={names!r}: {u!r} is neither U, tau_0 nor a coordinate "
                             f"of the state ({', '.join(state_names)})")
    return ["--unknowns", ",".join(names)] if names else []
