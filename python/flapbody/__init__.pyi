# Type stub of the flapbody package (editors complete from it). Docstrings: the modules.
from os import PathLike
from typing import Any, Callable, Iterable, KeysView, Mapping, Optional, Sequence, Union

import numpy as np

__version__: str

_Path = Union[str, PathLike]
_Progress = Optional[Callable[[str], Any]]

class ModelError(ValueError):
    """An invalid model (the command's message: file, element, value)."""

class ShootingError(RuntimeError):
    """A periodic orbit whose shooting did not converge (with the last residual)."""

class Result:
    """One analysis' --json document; attributes read its keys as numpy arrays."""
    def __init__(self, document: dict) -> None: ...
    def to_dict(self) -> dict:
        """The document as `flapbody <command> --json` prints it."""
    def keys(self) -> KeysView[str]: ...
    def __getitem__(self, key: str) -> Any: ...
    def __contains__(self, key: str) -> bool: ...
    def __getattr__(self, key: str) -> Any: ...

class TrimResult(Result):
    """flapbody trim --json."""
    U_trim: float
    U_trim_eq19: float
    operating_point: np.ndarray
    state: list[str]
    residual: np.ndarray
    residual_error: np.ndarray
    epsilon: np.ndarray

class StabilityResult(Result):
    """flapbody stability --json."""
    A: np.ndarray
    A_error: np.ndarray
    eigenvalues: np.ndarray  # complex
    eigenvalue_errors: np.ndarray
    verdict: str
    @property
    def modes(self) -> list[dict]: ...

class OrbitResult(Result):
    """flapbody orbit --json."""
    U: float
    period: float
    x0: np.ndarray
    residual: np.ndarray
    scaled_residual: float

class FloquetResult(OrbitResult):
    """flapbody floquet --json."""
    monodromy: np.ndarray
    monodromy_error: np.ndarray
    multipliers: np.ndarray  # complex
    multiplier_errors: np.ndarray
    exponents: np.ndarray  # complex, ln(mu)/T
    integration_error: float
    verdict: str

class ConvergenceResult(Result):
    """flapbody convergence --json."""
    rows: list

class SimulationResult(Result):
    """flapbody simulate --json and the time histories."""
    state_names: list[str]
    wing_names: list[str]
    t: np.ndarray
    x: np.ndarray
    q: np.ndarray
    u: np.ndarray
    eta: np.ndarray
    tau: np.ndarray
    force: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    normal: np.ndarray
    center_of_pressure: np.ndarray
    flap_moment: np.ndarray
    com_height: np.ndarray
    reversal_times: np.ndarray

class Model:
    """A URDF model with the flapbody extension."""
    path: str
    def __init__(self, path: _Path) -> None: ...
    def info(self) -> dict:
        """flapbody info --json, with the detected structure."""
    @property
    def state_names(self) -> list[str]: ...
    @property
    def joint_names(self) -> list[str]: ...
    def simulate(self, cycles: float, U: Union[float, str, None] = ..., init: str = ...,
                 fix: Sequence[str] = ..., accuracy: float = ..., samples_per_cycle: int = ...,
                 progress: _Progress = ...) -> SimulationResult: ...
    def trim(self, method: str = ..., smoothing: Optional[str] = ..., n: Optional[float] = ...,
             at: Optional[Mapping[str, float]] = ..., unknowns: Optional[Sequence[str]] = ...,
             progress: _Progress = ...) -> TrimResult: ...
    def stability(self, order: int = ..., method: Optional[str] = ..., U: Optional[float] = ...,
                  at: Optional[Mapping[str, float]] = ..., smoothing: Optional[str] = ...,
                  n: Optional[float] = ..., operating_point: str = ...,
                  unknowns: Optional[Sequence[str]] = ...,
                  progress: _Progress = ...) -> StabilityResult: ...
    def orbit(self, U: Optional[float] = ..., at: Optional[Mapping[str, float]] = ...,
              accuracy: float = ..., steps: int = ..., threads: int = ...,
              progress: _Progress = ...) -> OrbitResult: ...
    def floquet(self, U: Optional[float] = ..., at: Optional[Mapping[str, float]] = ...,
                accuracy: float = ..., steps: int = ..., threads: int = ...,
                compare: str = ..., progress: _Progress = ...) -> FloquetResult: ...
    def convergence(self, omega_factors: Iterable[float] = ..., compare: str = ...,
                    at: Optional[Mapping[str, float]] = ..., accuracy: float = ...,
                    steps: int = ..., threads: int = ...,
                    progress: _Progress = ...) -> ConvergenceResult: ...

def generate(morphology: Union[dict, _Path], out: Optional[_Path] = ...) -> str:
    """A morphology (dict or JSON file) to URDF text, or written to `out`."""

def sweep(model: Union[Model, _Path], param: str, values: Sequence[float],
          analyses: Sequence[str] = ..., client: Any = ..., journal: Optional[_Path] = ...,
          resume: bool = ..., method: Optional[str] = ..., smoothing: Optional[str] = ...,
          n: Optional[float] = ..., U: Optional[float] = ...,
          at: Optional[Mapping[str, float]] = ..., progress: _Progress = ...) -> np.ndarray:
    """A flapbody sweep with each point a task (Dask client or in this process)."""

def read_journal(path: _Path) -> list[dict]:
    """A sweep journal's lines as dicts, sorted by index."""

def table(lines: Iterable[Union[str, dict]]) -> np.ndarray:
    """Journal lines as a numpy structured array sorted by index."""
