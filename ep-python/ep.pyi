"""Type stubs of the `ep` extension module (maturin ships them with a `py.typed` marker).

Each function's full documentation is its docstring (`help(ep.simulate)`); these stubs give
editors and type checkers the signatures.
"""

from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

Direction = Literal["rising", "falling", "both"]
ArrayLike = Union[Sequence[float], npt.NDArray[np.float64]]
EventFunction = Callable[[float, npt.NDArray[np.float64]], float]

class NumericalError(RuntimeError):
    """A correctly specified run failed numerically (step budget, Newton, overflow)."""

class DeclarationError(ValueError):
    """A declaration the checker refused; `message`, `line`, `column`, `errors`."""

    message: str
    line: int
    column: int
    errors: List[Tuple[str, int, int]]

class Equations:
    """A system's derived equations: `latex`, `unicode`; renders in a notebook."""

    latex: str
    unicode: str
    def _repr_latex_(self) -> str: ...

class DeclaredSystem:
    """A system declared at run time by `ep.declare`; pickles by its text and parameters."""

    equations: Equations
    state_names: List[str]
    conserved_names: List[str]
    parameters: Dict[str, float]
    algebra: str
    dimension: int
    def rhs(self, x: ArrayLike) -> npt.NDArray[np.float64]: ...
    def jacobian(self, x: ArrayLike) -> npt.NDArray[np.float64]: ...
    def energy(self, x: ArrayLike) -> float: ...
    def conserved(self, x: ArrayLike) -> Dict[str, float]: ...
    def _repr_latex_(self) -> str: ...

System = Union[str, DeclaredSystem]

class Event:
    """A zero crossing `expr(t, x) = 0` to locate during a run."""

    name: str
    expr: Union[str, EventFunction]
    direction: Direction
    terminal: bool
    def __init__(
        self,
        name: str,
        expr: Union[str, EventFunction],
        direction: Direction = "both",
        terminal: bool = False,
    ) -> None: ...

class EventHit:
    """One located event: `name`, time `t`, state `x`."""

    name: str
    t: float
    x: npt.NDArray[np.float64]

class SimulationResult:
    """One run: `t`, `x`, `final_state`, `energy`, `conserved`, `stats`, `events`, `at(t)`."""

    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    final_state: npt.NDArray[np.float64]
    energy: Optional[npt.NDArray[np.float64]]
    conserved: Dict[str, npt.NDArray[np.float64]]
    stats: Dict[str, Any]
    state_names: List[str]
    method: str
    events: List[EventHit]
    @overload
    def at(self, t: float) -> npt.NDArray[np.float64]: ...
    @overload
    def at(self, t: ArrayLike) -> npt.NDArray[np.float64]: ...
    def plot(self, ax: Any = None) -> Any: ...

class Section:
    """A Poincaré section: `crossings` (orbit, t, state), `columns`, `axes`, `summary`."""

    crossings: npt.NDArray[np.float64]
    columns: List[str]
    axes: Tuple[str, str]
    summary: Dict[str, Any]
    def plot(self, ax: Any = None) -> Any: ...

class Ensemble:
    """Many runs: `final_states` (M x N), `stats`, `runs` (with `record_every`)."""

    final_states: npt.NDArray[np.float64]
    stats: List[Dict[str, Any]]
    runs: Optional[List[SimulationResult]]
    state_names: List[str]

def systems() -> List[Dict[str, Any]]: ...
def equations(name: str) -> Equations: ...
def declare(
    text: str, params: Optional[Mapping[str, float]] = None, *, state: Optional[ArrayLike] = None
) -> DeclaredSystem: ...
def simulate(
    system: System,
    params: Optional[Mapping[str, float]] = None,
    state: Optional[ArrayLike] = None,
    method: str = "gauss6",
    dt: Optional[float] = 0.01,
    t_end: float = 10.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    record_every: int = 1,
    events: Optional[Sequence[Event]] = None,
    control: None = None,
    progress: bool = False,
    *,
    max_steps: Optional[int] = None,
    dense_output: bool = False,
) -> SimulationResult: ...
def ensemble(
    system: System,
    states: Union[Sequence[Sequence[float]], npt.NDArray[np.float64]],
    params: Optional[Mapping[str, Union[float, ArrayLike]]] = None,
    method: Optional[str] = None,
    dt: Optional[float] = None,
    t_end: Optional[float] = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    threads: Optional[int] = None,
    record_every: Optional[int] = None,
    *,
    max_steps: Optional[int] = None,
    progress: bool = False,
) -> Ensemble: ...
def section(
    system: str,
    plane: Union[str, Tuple[str, float]],
    direction: Direction = "rising",
    count: int = 2000,
    axes: Optional[Tuple[str, str]] = None,
    params: Optional[Mapping[str, float]] = None,
    method: Optional[str] = None,
    seed: int = 0,
    *,
    orbits: int = 40,
    energy: Optional[float] = None,
    state: Optional[ArrayLike] = None,
    spread: float = 0.3,
    t_max: Optional[float] = None,
    dt: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    max_steps: Optional[int] = None,
) -> Section: ...
def sensitivity(
    system: str,
    params: Optional[Mapping[str, float]] = None,
    state: Optional[ArrayLike] = None,
    method: Optional[str] = None,
    dt: Optional[float] = None,
    t_end: Optional[float] = None,
    *,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    max_steps: Optional[int] = None,
) -> Dict[str, Any]: ...
def stability(
    system: str,
    equilibrium: Union[None, str, ArrayLike] = None,
    params: Optional[Mapping[str, float]] = None,
) -> Dict[str, Any]: ...
def g2(
    *,
    particle: str = "muon",
    mass_mev: Optional[float] = None,
    charge: Optional[float] = None,
    anomaly: Optional[float] = None,
    field: Optional[float] = None,
    gamma: Optional[float] = None,
    magic: bool = False,
    model: str = "bmt",
    periods: Optional[float] = None,
    ring: bool = False,
    n: Optional[float] = None,
    radius: Optional[float] = None,
    vertical_amplitude: Optional[float] = None,
    radial_amplitude: Optional[float] = None,
    momentum_offset: Optional[float] = None,
    turns: Optional[int] = None,
    beam: Optional[int] = None,
    sigma_delta: Optional[float] = None,
    sigma_y: Optional[float] = None,
    sigma_x: Optional[float] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]: ...

class StepMap:
    """One fixed step of a method as a map `x_next = phi(x, u, p)` with exact Jacobians."""

    def __call__(self, x: ArrayLike, u: Optional[ArrayLike] = None) -> np.ndarray: ...
    def jacobians(
        self, x: ArrayLike, u: Optional[ArrayLike] = None
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
    @property
    def param_names(self) -> List[str]: ...
    @property
    def state_names(self) -> List[str]: ...

def step_map(
    system: Union[str, DeclaredSystem],
    method: str = "gauss6",
    h: float = 0.01,
    params: Optional[Mapping[str, float]] = None,
) -> StepMap: ...
def casadi(
    system: Union[str, DeclaredSystem],
    options: Optional[Mapping[str, Any]] = None,
) -> Any: ...
