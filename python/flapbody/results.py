"""Result objects: one analysis' ``--json`` document, with its numbers as numpy arrays.

Every result keeps the document the command computed (``to_dict()`` equals ``json.loads`` of
``flapbody <command> ... --json``) and reads its numbers from it: a matrix or vector key gives
a float array, a list of ``[re, im]`` pairs (eigenvalues, multipliers, exponents) a complex
array. Error estimates sit beside their values, as in the JSON: ``A_error``,
``eigenvalue_errors``, ``multiplier_errors``, ``monodromy_error``, ``integration_error``.

    st = model.stability()
    st.eigenvalues          # complex array, +- st.eigenvalue_errors
    st.A, st.A_error        # (n, n) float arrays
    st["verdict"]           # any key of the document, as JSON has it
"""
import copy

import numpy as np

# Keys whose values are lists of [re, im] pairs.
COMPLEX_KEYS = frozenset({
    "eigenvalues", "eigenvalues_symmetric", "eigenvalues_antisymmetric", "multipliers",
    "exponents", "floquet_exponents"})


def _complex(value):
    a = np.asarray(value, dtype=float).reshape(-1, 2)
    return a[:, 0] + 1j * a[:, 1]


def _numeric(value):
    """A nested list of numbers as a float array, else the value unchanged."""
    if isinstance(value, list) and value:
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return value
        return a if a.dtype == float else value
    return value


class Result:
    """One analysis' document; attributes read its keys as numpy arrays where numeric."""

    def __init__(self, document):
        self._doc = document

    def to_dict(self):
        """The document as the command's ``--json`` prints it (a deep copy)."""
        return copy.deepcopy(self._doc)

    def keys(self):
        """The document's keys."""
        return self._doc.keys()

    def __getitem__(self, key):
        return self._doc[key]

    def __contains__(self, key):
        return key in self._doc

    def __getattr__(self, key):
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            value = self._doc[key]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no {key!r} (keys: {', '.join(self._doc)})") from None
        if key in COMPLEX_KEYS and isinstance(value, list):
            return _complex(value)
        return _numeric(value)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._doc))

    def __repr__(self):
        shown = {k: self._doc[k] for k in ("model", "method", "verdict", "U_trim", "U")
                 if k in self._doc}
        return f"{type(self).__name__}({shown})"


class TrimResult(Result):
    """``flapbody trim --json``: ``U_trim`` per actuated joint, the averaged equilibrium
    ``operating_point`` (values in the order of the names ``state``), the trim ``residual``
    (+ ``residual_error``), the flap excursion ``epsilon``."""


class StabilityResult(Result):
    """``flapbody stability --json``: ``A`` and ``A_error``, complex ``eigenvalues`` with
    ``eigenvalue_errors``, ``modes``, ``verdict``, symmetric coordinates where they exist."""

    @property
    def modes(self):
        """Per mode: eigenvalue (complex), error, label, eigenvector and participation."""
        out = []
        for m in self._doc.get("modes", []):
            m = dict(m)
            m["eigenvalue"] = complex(*m["eigenvalue"])
            m["eigenvector"] = _complex(m["eigenvector"]) if m["eigenvector"] else m["eigenvector"]
            out.append(m)
        return out


class OrbitResult(Result):
    """``flapbody orbit --json``: ``U``, ``period``, the state ``x0`` at t = 0, the periodicity
    ``residual`` and ``scaled_residual``."""


class FloquetResult(OrbitResult):
    """``flapbody floquet --json``: ``monodromy`` (+ ``monodromy_error``), complex
    ``multipliers`` with ``multiplier_errors``, ``exponents``, ``verdict``, and the averaged
    ``comparison``."""


class ConvergenceResult(Result):
    """``flapbody convergence --json``: one row per frequency factor (``rows``)."""


class SimulationResult(Result):
    """``flapbody simulate --json`` plus the time histories as numpy arrays:
    ``t`` (n,), ``x`` (n, states) in ``state_names`` order with ``q`` and ``u`` its position and
    velocity columns, ``eta`` (n, wings), ``tau`` (n,), ``force`` (n, wings, 3) in ground axes,
    ``lift``, ``drag``, ``normal``, ``center_of_pressure``, ``flap_moment`` (n, wings),
    ``com_height`` (n,), ``reversal_times``."""

    _ARRAYS = ("t", "x", "eta", "tau", "force", "lift", "drag", "normal", "center_of_pressure",
               "flap_moment", "com_height", "reversal_times")

    def __init__(self, document, arrays):
        super().__init__(document)
        self.state_names = list(arrays["state_names"])
        self.wing_names = list(arrays["wing_names"])
        for key in self._ARRAYS:
            setattr(self, key, arrays[key])
        nq = sum(1 for n in self.state_names if not n.endswith("_dot"))
        self.q = self.x[:, :nq]  # views: no copy
        self.u = self.x[:, nq:]
