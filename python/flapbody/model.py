"""flapbody.Model: one URDF model and the analyses of the command line, from Python.

Each method runs the same code as the subcommand of the same name (in this process, with the
GIL released) and returns its ``--json`` document as a result object (results.py):

    m = flapbody.Model("urdf/hawkmoth.urdf")
    sim = m.simulate(cycles=2)              # sim.t, sim.q, sim.force: numpy arrays
    st = m.stability(order=1, method="series")
    fl = m.floquet(compare="series")        # fl.multipliers: complex array
"""
from . import _args
from . import _flapbody
from .results import (ConvergenceResult, FloquetResult, OrbitResult, SimulationResult,
                      StabilityResult, TrimResult)

_METHODS = ("exact", "series")
_SMOOTHINGS = ("one-sided", "smoothed")
_COMPARE = ("both", "series", "exact", "none")


def _run(args, progress=None):
    if progress is not None and not callable(progress):
        raise TypeError(f"progress={progress!r}: expected a callable taking one str, or None")
    return _flapbody.run_command(args, progress)


class Model:
    """A flapbody model: a URDF with the flapbody extension (docs/MODEL_FILE.md).

    ``Model(path)`` reads and builds the model once to check it (flapbody.ModelError with the
    command's message if it is invalid); every analysis reads the file again, as the command
    does, so results are those of ``flapbody <command> path``.
    """

    def __init__(self, path):
        self.path = _args.path("path", path)
        self._info = _run(["info", self.path, "--json"])[0]

    def info(self):
        """``flapbody info --json``: tree, state, masses, wings, the detected ``structure``
        (cyclic coordinates, symmetry, input) and the eq.-19 hover figures, as a dict."""
        return _run(["info", self.path, "--json"])[0]

    @property
    def state_names(self):
        """The state x = [q; u] by name (velocities end in ``_dot``)."""
        return list(self._info["state"])

    @property
    def joint_names(self):
        """The model's joints (for ``simulate(fix=...)``)."""
        return [j["name"] for j in self._info["joints"]]

    def _averaging_args(self, method, smoothing, n, at):
        args = []
        if method is not None:
            args += ["--method", _args.choice("method", method, _METHODS)]
        if smoothing is not None:
            args += ["--smoothing", _args.choice("smoothing", smoothing, _SMOOTHINGS)]
        if n is not None:
            args += ["--n", _args.text(_args.number("n", n, positive=True))]
        return args + _args.at_options(at, self.state_names)

    def _periodic_args(self, U, at, accuracy, steps, threads):
        args = []
        if U is not None:
            args += ["--U", _args.text(_args.number("U", U))]
        args += ["--accuracy", _args.text(_args.number("accuracy", accuracy, positive=True))]
        args += ["--steps", _args.text(_args.number("steps", steps, integer=True, minimum=8))]
        args += ["--threads", _args.text(_args.number("threads", threads, integer=True,
                                                      minimum=1))]
        return args + _args.at_options(at, self.state_names)

    def simulate(self, cycles, U=None, init="harmonic", fix=(), accuracy=1e-6,
                 samples_per_cycle=200, progress=None):
        """Simulates ``cycles`` wingbeats (``flapbody simulate``).

        U: input amplitude per actuated joint [N m], ``"eq19"`` (the trim law) or None (the
        model's amplitude, else eq19). init: ``"harmonic"`` or ``"rest"``. fix: joints held at
        q = 0. Returns a SimulationResult: the summary document and the time histories
        (t, x, q, u, eta, tau, force, lift, ...) as numpy arrays.
        """
        args = ["simulate", self.path, "--json",
                "--cycles", _args.text(_args.number("cycles", cycles, positive=True)),
                "--init", _args.choice("init", init, ("harmonic", "rest")),
                "--accuracy", _args.text(_args.number("accuracy", accuracy, positive=True)),
                "--samples-per-cycle",
                _args.text(_args.number("samples_per_cycle", samples_per_cycle, integer=True,
                                        minimum=1))]
        if U is not None:
            args += ["--U", "eq19" if U == "eq19" else _args.text(_args.number("U", U))]
        for joint in _args.names("fix", fix, self.joint_names, "joint"):
            args += ["--fix", joint]
        doc, arrays = _run(args, progress)
        return SimulationResult(doc, arrays)

    def trim(self, method="exact", smoothing=None, n=None, at=None, unknowns=None,
             progress=None):
        """First-order averaged trim (``flapbody trim``): U and the averaged equilibrium.

        unknowns: the trim's unknowns besides the mean velocities, e.g. ``["U", "tau_0",
        "flap_left", "flap_right"]`` (None: U, and the moment balance where one is needed).
        """
        args = ["trim", self.path, "--json"] + self._averaging_args(method, smoothing, n, at)
        args += _args.unknowns_options(unknowns, self.state_names)
        return TrimResult(_run(args, progress)[0])

    def stability(self, order=1, method=None, U=None, at=None, smoothing=None, n=None,
                  operating_point="paper", unknowns=None, progress=None):
        """Averaged stability (``flapbody stability``): A = D(Lambda_1 + ... + Lambda_order)
        at the averaged trim (or at the given U), eigenvalues with error bounds, modes.

        order: 1, 2 or 3. method: ``"exact"`` or ``"series"`` (None: exact at order 1, series
        at orders 2-3). operating_point: ``"paper"`` or ``"symmetric"``. unknowns: as trim's.
        """
        order = _args.number("order", order, integer=True)
        if order not in (1, 2, 3):
            raise ValueError(f"order={order!r}: the averaging order must be 1, 2 or 3")
        args = ["stability", self.path, "--json", "--order", str(order), "--operating-point",
                _args.choice("operating_point", operating_point, ("paper", "symmetric"))]
        if U is not None:
            args += ["--U", _args.text(_args.number("U", U))]
        args += self._averaging_args(method, smoothing, n, at)
        args += _args.unknowns_options(unknowns, self.state_names)
        return StabilityResult(_run(args, progress)[0])

    def orbit(self, U=None, at=None, accuracy=1e-10, steps=200, threads=2, progress=None):
        """The hover periodic orbit by shooting (``flapbody orbit``): U (trimmed unless given),
        the state at t = 0 and the periodicity residual."""
        args = ["orbit", self.path, "--json"] + self._periodic_args(U, at, accuracy, steps,
                                                                    threads)
        return OrbitResult(_run(args, progress)[0])

    def floquet(self, U=None, at=None, accuracy=1e-10, steps=200, threads=2, compare="both",
                progress=None):
        """Floquet analysis of the hover orbit (``flapbody floquet``): the monodromy matrix with
        a step study, multipliers and exponents with errors, the verdict, and the comparison
        with averaging (compare: ``"both"``, ``"series"``, ``"exact"`` or ``"none"``)."""
        args = ["floquet", self.path, "--json", "--compare",
                _args.choice("compare", compare, _COMPARE)]
        args += self._periodic_args(U, at, accuracy, steps, threads)
        return FloquetResult(_run(args, progress)[0])

    def convergence(self, omega_factors=(1, 3, 10, 30, 100), compare="both", at=None,
                    accuracy=1e-10, steps=200, threads=2, progress=None):
        """Frequency study (``flapbody convergence``): at each factor k the stroke frequency is
        multiplied by k, trim and orbit re-solved, averaged eigenvalues against Floquet."""
        if isinstance(omega_factors, (str, bytes)) or not hasattr(omega_factors, "__iter__"):
            raise TypeError(f"omega_factors={omega_factors!r}: expected a list of numbers")
        factors = [_args.number("omega_factors", k, positive=True) for k in omega_factors]
        if not factors:
            raise ValueError("omega_factors=[]: give at least one factor")
        args = ["convergence", self.path, "--json", "--omega-factors",
                ",".join(_args.text(k) for k in factors), "--compare",
                _args.choice("compare", compare, ("both", "series", "exact"))]
        args += self._periodic_args(None, at, accuracy, steps, threads)
        return ConvergenceResult(_run(args, progress)[0])

    def __repr__(self):
        return f"flapbody.Model({self.path!r})"
