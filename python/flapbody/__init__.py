"""flapbody: flight dynamics of flapping wings (Hassan & Taha, Part II) on Simbody, from Python.

    import flapbody
    m = flapbody.Model("urdf/hawkmoth.urdf")
    m.info()["structure"]                      # the detected structure
    sim = m.simulate(cycles=2)                 # numpy time histories
    st = m.stability(order=1, method="series") # averaged eigenvalues with error bounds
    fl = m.floquet(compare="none")             # Floquet multipliers of the hover orbit
    urdf = flapbody.generate({...})            # a morphology to URDF text
    table = flapbody.sweep(m, "alpha_m", numpy.linspace(30, 60, 7), journal="a.jsonl")

Every analysis is the command line's own code, run in this process; ``result.to_dict()`` is
what ``flapbody <command> --json`` prints. Errors: flapbody.ModelError (a ValueError) for an
invalid model, flapbody.ShootingError (a RuntimeError) for an orbit that does not converge,
ValueError/TypeError naming the argument for bad arguments.
"""
from ._flapbody import ModelError, ShootingError
from .generate import generate
from .model import Model
from .results import (ConvergenceResult, FloquetResult, OrbitResult, Result, SimulationResult,
                      StabilityResult, TrimResult)
from .sweep import read_journal, sweep, table

ModelError.__module__ = ShootingError.__module__ = "flapbody"  # as users import and catch them
__version__ = "0.1.0"
__all__ = ["Model", "generate", "sweep", "read_journal", "table", "ModelError", "ShootingError", "Result",
           "SimulationResult", "TrimResult", "StabilityResult", "OrbitResult", "FloquetResult",
           "ConvergenceResult"]
