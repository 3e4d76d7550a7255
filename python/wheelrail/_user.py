"""A user :class:`~wheelrail.System` through the library's analyses: shooting with Floquet
multipliers, continuation with the located bifurcations and the Lyapunov spectrum, the
same library functions (``wheelrail::stability``, ``wheelrail::analysis``) and the same
result classes as for the built-in model."""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np

from . import _wheelrail as _native
from ._analysis import ANALYSIS_DEFAULTS as _A
from ._analysis import LyapunovSpectrum, _spectrum_from_raw
from ._simulate import RUN_DEFAULTS as _D
from ._stability import STABILITY_DEFAULTS as _S
from ._stability import (
    Bifurcation,
    Continuation,
    Curve,
    Orbit,
    _continuation_options,
    _count,
    _stability,
)
from ._table import Table
from ._system import System

__all__ = ["orbit", "continuation", "two_param", "lyapunov_spectrum"]


def _y0(system: System, y0: Sequence[float]) -> list:
    y = [float(v) for v in np.asarray(y0, dtype=np.float64).ravel()]
    if len(y) != system.dim:
        raise ValueError(f"y0 has {len(y)} components; the system has dim = {system.dim}")
    return y


def _periods(period: Any) -> int:
    n = _count("period", period)
    if n < 1:  # type: ignore[operator]
        raise ValueError(f"invalid value {n} for `period`: must be >= 1")
    return n  # type: ignore[return-value]


def _transient(transient: Any) -> int:
    n = _count("transient", transient)
    if n < 0:  # type: ignore[operator]
        raise ValueError(f"invalid value {n} for `transient`: must be >= 0")
    return n  # type: ignore[return-value]


def orbit(
    system: System,
    y0: Sequence[float],
    *,
    period: int = 1,
    phase: Optional[float] = None,
    transient: int = 0,
    map_method: str = _S["map_method"],
    map_rtol: float = _S["map_rtol"],
    map_atol: float = _S["map_atol"],
    newton_tol: float = _S["newton_tol"],
) -> Orbit:
    """A periodic orbit of ``system`` of ``period`` forcing periods by shooting on the
    stroboscopic section at forcing phase ``phase`` (default τ, the ``phase`` parameter or
    0), from ``y0`` after ``transient`` forcing periods (integrated with the map's
    options). The map and Newton options are those of :func:`wheelrail.orbit` (the
    library's stability defaults). Returns an :class:`~wheelrail.Orbit` (``start`` is
    ``"start-state"``; ``jacobian`` says which ∂f/∂y was used). A system without
    ``forcing`` or a bad option raises ``ValueError``; Newton's method without an answer
    :class:`~wheelrail.StabilityFailed`; an exception in a callback is raised as it was.

    >>> import math, wheelrail as wr
    >>> s = wr.System(1, lambda t, y, m, p: (-y[0] + math.cos(p[0] * t),),
    ...               params={"w": 1.0}, forcing="w")
    >>> o = s.orbit((0.0,))
    >>> round(float(o.state[0]), 10), round(float(o.multipliers[0].real), 10)   # 1/2, e^-2π
    (0.5, 0.0018674427)
    >>> wr.System(1, lambda t, y, m, p: (-y[0],)).orbit((0.0,))
    Traceback (most recent call last):
    ValueError: orbit needs a periodically forced system: name the parameter that is the forcing frequency ω (`forcing="name"` in wheelrail.System)
    """
    stab = _stability(map_method, map_rtol, map_atol, newton_tol)
    raw = _native.user_orbit_raw(system._native, _y0(system, y0),
                                 None if phase is None else float(phase), _periods(period),
                                 _transient(transient), stab)
    options = dict(stab, y0=tuple(y0), period=period, phase=phase, transient=transient)
    return Orbit(raw, system, options, system.names)


def continuation(
    system: System,
    param: str,
    start: float,
    end: float,
    y0: Sequence[float],
    *,
    period: int = 1,
    phase: Optional[float] = None,
    transient: int = 0,
    direction: str = "forward",
    step: float = _S["step"],
    step_min: float = _S["step_min"],
    step_max: float = _S["step_max"],
    max_points: int = _S["max_points"],
    switch: bool = False,
    map_method: str = _S["map_method"],
    map_rtol: float = _S["map_rtol"],
    map_atol: float = _S["map_atol"],
    newton_tol: float = _S["newton_tol"],
) -> Continuation:
    """Pseudo-arclength continuation in the parameter named ``param`` from ``start``
    toward ``end`` of the orbit :func:`orbit` finds from ``y0`` at ``param = start``
    (``stability::continue_orbit``), with its folds, branch points, period doublings,
    Neimark-Sacker points and grazings located, each with its ``uncertainty``; with
    ``switch=True`` also the branches of twice the period from every period doubling.
    The options are those of :func:`wheelrail.continuation`; no two-parameter curves
    (``curves`` is empty). Returns a :class:`~wheelrail.Continuation` whose branch
    columns use the system's state names.

    A located point's ``uncertainty`` comes from locating it again with the map's
    tolerances tightened (``stability::relocate``): it covers the integration error, not
    the error of central-difference derivatives, which does not shrink with the tolerance.
    Where the system leaves ∂f/∂y, a surface's gradient or a reset's Jacobian to central
    differences, the located value can be off by more than it says: the bouncing ball's
    Γ_PD below is 2.3e-10 from the closed form with a stated uncertainty of 1.1e-11 (its
    moving table is a Python surface and its reset a Python handler).

    The bouncing ball (a ball on a table moving as Γ sin t, restitution e) doubles its
    period at Γ_PD = sqrt(π²(1−e)²/(1+e)² + 4(1+e²)²/(1+e)⁴) (Holmes 1982); see the
    tests (python/tests/test_user_analysis.py).
    """
    if param not in system.param_names:
        raise ValueError(f"unknown parameter `{param}`; known: "
                         f"{', '.join(system.param_names) or '(none)'}")
    stab = _stability(map_method, map_rtol, map_atol, newton_tol)
    cont = _continuation_options(direction, step, step_min, step_max, max_points)
    raw = _native.user_continuation_raw(
        system._native, _y0(system, y0), None if phase is None else float(phase),
        _periods(period), _transient(transient), system.param_names.index(param),
        float(start), float(end), cont, stab, bool(switch))
    for b in raw["branches"]:
        b["param"] = param  # the native layer knows the parameter by its index
    if raw["warnings"]:
        import warnings

        for w in raw["warnings"]:
            warnings.warn(w, RuntimeWarning, stacklevel=2)
    options = dict(stab, **cont, switch=switch, y0=tuple(y0), period=period, phase=phase,
                   transient=transient)
    context = dict(range=(float(start), float(end)), continuation=cont, stability=stab,
                   phase=raw["start_orbit"]["phase"], periods=raw["start_orbit"]["periods"])
    return Continuation(raw, system, param, float(start), float(end), options, context,
                        system.names)


def two_param(
    system: System,
    bifurcation: Bifurcation,
    second: str,
    second_range: Tuple[float, float],
    *,
    first_range: Optional[Tuple[float, float]] = None,
    step: Optional[float] = None,
    step_min: Optional[float] = None,
    step_max: Optional[float] = None,
    max_points: Optional[int] = None,
) -> Curve:
    """Continues a fold, period-doubling or Neimark-Sacker point that
    :meth:`System.continuation` located in two parameters
    (``stability::continue_bifurcation``, as :func:`wheelrail.continue_bifurcation` for
    the model): the curve in the plane of its own parameter (over ``first_range``, by
    default the continuation's range) and ``second`` (over ``second_range``, from its value
    in ``system`` toward ``second_range[1]``) along which the bifurcation persists. The map
    and Newton options are the continuation's; the step options default to its own. A
    :class:`~wheelrail.Curve` whose state columns are the system's names.

    The bouncing ball's period doubling followed in (Γ, e) lies on Γ_PD(e) (Holmes 1982):
    see python/tests/test_user_sweep.py.
    """
    if not isinstance(bifurcation, Bifurcation) or not isinstance(bifurcation._handle, str):
        raise TypeError("bifurcation must be a Bifurcation located by System.continuation")
    if second not in system.param_names:
        raise ValueError(f"unknown parameter `{second}`; known: "
                         f"{', '.join(system.param_names) or '(none)'}")
    ctx = bifurcation._context
    first = bifurcation.param
    cont = dict(ctx["continuation"])
    for k, v in (("step", step), ("step_min", step_min), ("step_max", step_max),
                 ("max_points", max_points)):
        if v is not None:
            cont[k] = v
    cont = _continuation_options(cont["direction"], cont["step"], cont["step_min"],
                                 cont["step_max"], cont["max_points"])
    lo, hi = ctx["range"] if first_range is None else first_range
    a, b = second_range
    raw = _native.user_two_param_raw(
        system._native, bifurcation._handle, system.param_names.index(first),
        (float(lo), float(hi)), system.param_names.index(second), (float(a), float(b)),
        float(ctx["phase"]), int(ctx["periods"]), cont, ctx["stability"])
    cols = (first, second) + tuple(system.names) + ("impacts", "argument")
    return Curve(kind=raw["kind"], first=first, second=second,
                 points=Table(raw["table"], cols),
                 multipliers=raw["multipliers_re"] + 1j * raw["multipliers_im"],
                 end=dict(raw["end"]))


def lyapunov_spectrum(
    system: System,
    y0: Sequence[float],
    *,
    intervals: int = 1000,
    settle_intervals: int = _A["lyapunov_settle_periods"],
    interval: Optional[float] = None,
    t0: float = 0.0,
    grazing_tol: float = _A["grazing_tol"],
    error_control: str = _A["spectrum_error_control"],
    method: str = _D["method"],
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    max_steps: int = _D["max_steps"],
) -> LyapunovSpectrum:
    """The full Lyapunov spectrum of ``system`` from ``y0`` at ``t0`` by tangent dynamics
    (``analysis::lyapunov_spectrum``: saltation at every crossing, Gram-Schmidt every
    ``interval``, default one forcing period; a system without ``forcing`` needs
    ``interval``), averaged over ``intervals`` after ``settle_intervals``. The step control
    watches the tangent vectors too (``error_control="full"``, the default) unless
    ``error_control="state-only"``. Returns a :class:`~wheelrail.LyapunovSpectrum` (no
    ``motion``; ``jacobian`` says which ∂f/∂y was used); check ``liouville_error``: the
    exponents sum to the mean of tr ∂f/∂y plus the mean ln |det S| per unit time.

    >>> import wheelrail as wr
    >>> decay = wr.System(2, lambda t, y, m, p: (-y[0], -3.0 * y[1]))
    >>> s = decay.lyapunov_spectrum((1.0, 1.0), interval=1.0, intervals=20, settle_intervals=0)
    >>> s.exponents.round(6).tolist(), s.jacobian
    ([-1.0, -3.0], 'central differences, step ε^(1/3)·max(|x|,1)')
    """
    n = _count("intervals", intervals)
    k = _count("settle_intervals", settle_intervals)
    for name, v in (("intervals", n), ("settle_intervals", k)):
        if v < 0:  # type: ignore[operator]
            raise ValueError(f"invalid value {v} for `{name}`: must be >= 0")
    options = {"method": method, "rtol": float(rtol), "atol": float(atol),
               "max_steps": int(max_steps), "interior_samples": 0}
    raw = _native.user_lyapunov_spectrum_raw(
        system._native, _y0(system, y0), float(t0),
        None if interval is None else float(interval), n, k, float(grazing_tol),
        str(error_control), options)
    return _spectrum_from_raw(raw, jacobian=raw["jacobian"], interval=raw["interval"])
