"""Type stub of the native module ``wheelrail._wheelrail`` (crate crates/wheelrail-py).

Use the ``wheelrail`` package, whose pure-Python modules wrap these functions; they are
listed here so that editors and type checkers see the whole package.
"""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
MAX_DIM: int

class IntegrationFailed(RuntimeError):
    """An integration stopped before its end time (step budget, step-size underflow, a
    non-finite state, chattering or a grazing crossing). From ``simulate_raw`` it carries
    ``partial_raw``: the raw result up to the last accepted step (``None`` when nothing was
    integrated), which ``wheelrail.simulate`` wraps as ``partial``."""

    partial_raw: Optional[Dict[str, Any]]
    partial: Any

def parameters() -> List[Tuple[str, str]]: ...
def presets() -> List[Tuple[str, str]]: ...
def contact_laws() -> List[str]: ...
def preset(name: str) -> Dict[str, float]: ...
def check_param(name: str, value: float) -> None: ...
def physical_defaults() -> Dict[str, Any]: ...
def derive_physical(inputs: Dict[str, Any]) -> Dict[str, Any]: ...
def speed_mappings() -> List[Tuple[str, str]]: ...
def omega_from_speed(
    speed_kmh: float, mapping: str = "empirical", m1: float = 950.0, k1: float = 2.4e6
) -> float: ...
def speed_from_omega(
    omega: float, mapping: str = "empirical", m1: float = 950.0, k1: float = 2.4e6
) -> float: ...
def check_options(given: Dict[str, Any]) -> List[str]: ...
def run_defaults() -> Dict[str, Any]: ...
def method_names() -> List[str]: ...
def simulate_raw(
    spec: Dict[str, Any], lyapunov: bool = False, lyapunov_d0: float = 1e-6
) -> Dict[str, Any]: ...
def sweep_raw(
    base: Dict[str, Any],
    param: str,
    start: float,
    stop: float,
    points: int,
    follow: bool,
    blocks: int,
    threads: Optional[int],
    ordinate: int,
    gate_cap: Optional[int] = None,
) -> Dict[str, Any]: ...
def reproduce_raw(
    params: Dict[str, float],
    contact: str,
    method: str,
    rtol: float,
    atol: float,
    quick: bool,
    threads: Optional[int],
) -> Tuple[str, str, float, int]: ...
def reference_impact_oscillator(
    c: float,
    k: float,
    amplitude: float,
    omega: float,
    stop: float,
    restitution: float,
    y0: Sequence[float],
    t0: float,
    t_end: float,
    options: Dict[str, Any],
    dt: Optional[float],
    record_from: Optional[float],
    forcing: Optional[Tuple[float, float]],
    strobe_phase: Optional[float],
) -> Dict[str, Any]: ...

# wheelrail.distributed: units that are pure functions of (specification, index).
def sweep_plan(
    base: Dict[str, Any], param: str, start: float, stop: float, points: int, follow: bool,
    blocks: int, settle: Optional[Tuple[int, int]] = None,
) -> Tuple[str, int]: ...
def sweep_unit(spec: str, k: int) -> str: ...
def sweep_assemble(
    spec: str, units: List[str], ordinate: int, threads: int, elapsed: float
) -> Dict[str, Any]: ...
def map_plan(
    base: Dict[str, Any], x: str, y: str, follow: Optional[str], chunk: int,
    lyapunov: Optional[str], lyapunov_periods: int, lyapunov_d0: float,
    settle: Optional[Tuple[int, int]] = None,
) -> Tuple[str, int]: ...
def map_chunk(spec: str, k: int) -> str: ...
def map_assemble(
    spec: str, chunks: List[str], out: str, preset: Optional[str], execution: str
) -> str: ...
def basins_plan(
    base: Dict[str, Any], x: str, y: str, phase: Optional[float], chunk: int,
    lyapunov: Optional[str], lyapunov_periods: int, match_tol: float, refine: bool,
    settle: Optional[Tuple[int, int]] = None,
) -> Tuple[str, int]: ...
def basins_chunk(spec: str, k: int) -> str: ...
def basins_assemble(
    spec: str, chunks: List[str], out: str, preset: Optional[str], execution: str
) -> str: ...
def journal_spec(kind: str, spec: str) -> str: ...
def write_text_atomic(path: str, text: str) -> None: ...

class NativeSystem:
    def __init__(
        self,
        dim: int,
        rhs: Callable[..., Any] | int,
        surfaces: List[Tuple[Any, ...]],
        on_crossing: Optional[Callable[..., Any]],
        initial_mode: int | Callable[..., int],
        params: List[float],
        param_names: Optional[List[str]] = None,
        forcing: Optional[int] = None,
        phase: Optional[int] = None,
        jacobian: Optional[Callable[..., Any] | int] = None,
        impact_surface: Optional[Tuple[int, str]] = None,
    ) -> None: ...
    @property
    def dim(self) -> int: ...
    @property
    def jacobian(self) -> str: ...
    @property
    def surface_count(self) -> int: ...
    @property
    def compiled(self) -> bool: ...
    def integrate(
        self,
        y0: List[float],
        t0: float,
        t_end: float,
        options: Dict[str, Any],
        dt: Optional[float],
        record_from: Optional[float],
        forcing: Optional[Tuple[float, float]],
        strobe_phase: Optional[float],
    ) -> Dict[str, npt.NDArray[np.float64] | Any]: ...

# Stability (wheelrail::stability) and analyses: wrapped by wheelrail._stability and
# wheelrail._analysis.

class StabilityFailed(RuntimeError):
    """A stability computation found no answer: Newton's method did not converge, the
    section was not reached, or a linear system was singular."""

class BifurcationHandle:
    """A located bifurcation kept whole, to hand back to the library."""
    @property
    def kind(self) -> str: ...
    @property
    def value(self) -> float: ...

def stability_defaults() -> Dict[str, Any]: ...
def orbit_raw(
    spec: Dict[str, Any],
    stability: Dict[str, Any],
    start_state: Optional[Sequence[float]] = None,
    period: Optional[int] = None,
) -> Dict[str, Any]: ...
def stroboscopic_map_raw(
    params: Dict[str, float],
    contact: str,
    x: Sequence[float],
    phase: float,
    periods: int,
    param: Optional[str],
    stability: Dict[str, Any],
) -> Dict[str, Any]: ...
def impact_map_raw(
    params: Dict[str, float],
    contact: str,
    t: float,
    state: Sequence[float],
    mode: str,
    iterates: int,
    param: Optional[str],
    stability: Dict[str, Any],
) -> Dict[str, Any]: ...
def continuation_raw(
    spec: Dict[str, Any],
    stability: Dict[str, Any],
    start_state: Optional[Sequence[float]],
    period: Optional[int],
    param: str,
    start: float,
    end: float,
    continuation: Dict[str, Any],
    switch: bool,
    second: Optional[Tuple[str, float, float]],
) -> Dict[str, Any]: ...
def continue_bifurcation_raw(
    params: Dict[str, float],
    contact: str,
    bifurcation: BifurcationHandle,
    first: str,
    first_range: Tuple[float, float],
    second: str,
    second_range: Tuple[float, float],
    phase: float,
    periods: int,
    continuation: Dict[str, Any],
    stability: Dict[str, Any],
) -> Dict[str, Any]: ...
def analysis_defaults() -> Dict[str, Any]: ...
def lyapunov_spectrum_raw(
    spec: Dict[str, Any],
    start_state: Optional[Sequence[float]],
    periods: int,
    settle_periods: int,
    grazing_tol: float,
    error_control: str,
) -> Dict[str, Any]: ...
def zero_one_raw(
    series: npt.NDArray[np.float64], frequencies: int, seed: int
) -> Tuple[float, float, float, int]: ...

# A user system through the analyses (wrapped by wheelrail._user).
SYSTEM_DIMS: List[int]
def user_orbit_raw(
    system: NativeSystem,
    y0: List[float],
    phase: Optional[float],
    periods: int,
    transient: int,
    stability: Dict[str, Any],
) -> Dict[str, Any]: ...
def user_continuation_raw(
    system: NativeSystem,
    y0: List[float],
    phase: Optional[float],
    periods: int,
    transient: int,
    param: int,
    start: float,
    end: float,
    continuation: Dict[str, Any],
    stability: Dict[str, Any],
    switch: bool,
) -> Dict[str, Any]: ...
def user_lyapunov_spectrum_raw(
    system: NativeSystem,
    y0: List[float],
    t0: float,
    interval: Optional[float],
    intervals: int,
    settle_intervals: int,
    grazing_tol: float,
    error_control: str,
    options: Dict[str, Any],
) -> Dict[str, Any]: ...
# A user system through the generic sweep, map and basins (wrapped by wheelrail._user_sweep).
def user_sweep_raw(
    system: NativeSystem,
    param: int,
    values: List[float],
    y0: List[float],
    mode: str,
    options: Dict[str, Any],
) -> Dict[str, Any]: ...
def user_map_raw(
    system: NativeSystem,
    x: int,
    x_values: List[float],
    y: int,
    y_values: List[float],
    y0: List[float],
    options: Dict[str, Any],
) -> Dict[str, Any]: ...
def user_basins_raw(
    system: NativeSystem,
    x: int,
    x_values: List[float],
    y: int,
    y_values: List[float],
    y0: List[float],
    match_tol: float,
    options: Dict[str, Any],
) -> Dict[str, Any]: ...
def user_two_param_raw(
    system: NativeSystem,
    handle: str,
    first: int,
    first_range: Tuple[float, float],
    second: int,
    second_range: Tuple[float, float],
    phase: float,
    periods: int,
    continuation: Dict[str, Any],
    stability: Dict[str, Any],
) -> Dict[str, Any]: ...
