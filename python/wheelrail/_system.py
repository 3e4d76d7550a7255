"""System: your own piecewise-smooth system, integrated by wheelrail's event-locating engine."""

from __future__ import annotations

import ctypes
import inspect
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _wheelrail as _native
from ._simulate import RUN_DEFAULTS as _D
from ._table import Table

__all__ = ["System", "Plane", "Trajectory", "RHS_SIGNATURE", "SURFACE_SIGNATURE",
           "JACOBIAN_SIGNATURE", "SYSTEM_DIMS"]

#: The C signature of a compiled vector field, as numba spells it.
RHS_SIGNATURE = "void(float64, CPointer(float64), CPointer(float64), int64, CPointer(float64))"
#: The C signature of a compiled Jacobian ∂f/∂y, ``void jac(double t, const double *y,
#: double *jac, int64_t mode, const double *params)`` writing dim × dim values row-major
#: (``jac[i*dim + j] = ∂f_i/∂y_j``): the vector field's signature.
JACOBIAN_SIGNATURE = RHS_SIGNATURE
#: The state sizes that :meth:`System.orbit`, :meth:`System.continuation` and
#: :meth:`System.lyapunov_spectrum` accept (one compiled instance each).
SYSTEM_DIMS: Tuple[int, ...] = tuple(_native.SYSTEM_DIMS)
#: The C signature of a compiled surface function, as numba spells it.
SURFACE_SIGNATURE = "float64(float64, CPointer(float64), CPointer(float64))"


class Plane:
    """A switching surface ``normal · y = offset`` (g = normal · y − offset), evaluated
    natively: no callback, exact rate. Most impact oscillators need only planes
    (``Plane([1, 0], d)`` is the stop x = d).

    >>> Plane([1.0, 0.0], 1.0)
    Plane(normal=(1.0, 0.0), offset=1.0)
    """

    __slots__ = ("normal", "offset")

    def __init__(self, normal: Sequence[float], offset: float = 0.0) -> None:
        self.normal = tuple(float(v) for v in normal)
        self.offset = float(offset)

    def __repr__(self) -> str:
        return f"Plane(normal={self.normal}, offset={self.offset})"


def _address(fn: Any, signature: str, what: str) -> Optional[int]:
    """The C address of a compiled function, or ``None`` for a Python callable."""
    sig = getattr(fn, "_sig", None)
    addr = getattr(fn, "address", None)
    if addr is not None and sig is not None:  # a numba cfunc
        from numba.core import sigutils

        args, ret = sigutils.normalize_signature(signature)
        if tuple(sig.args) != tuple(args) or sig.return_type != ret:
            raise TypeError(
                f"{what}: the numba cfunc has signature {sig}; wheelrail needs {signature}"
            )
        return int(addr)
    if isinstance(fn, ctypes._CFuncPtr):  # type: ignore[attr-defined]
        return int(ctypes.cast(fn, ctypes.c_void_p).value or 0)
    if isinstance(fn, (int, np.integer)) and not isinstance(fn, bool):
        return int(fn)
    if callable(fn):
        return None
    raise TypeError(
        f"{what}: expected a Python callable, a numba cfunc, a ctypes function or a C "
        f"address (int), got {type(fn).__name__}"
    )


class Trajectory:
    """The result of :meth:`System.integrate`.

    - ``samples``: :class:`Table` ``t, <names…>`` every ``dt`` from ``record_from``;
    - ``crossings``: :class:`Table` with one row per located crossing of a surface:
      ``t, surface, direction`` (+1 rising, −1 falling), ``mode_before, mode_after,
      action`` (0 recorded, 1 switched, 2 reset), then the state before (``<name>``) and
      after (``<name>_after``) the crossing;
    - ``strobe``: :class:`Table` ``t, <names…>`` once per forcing period at phase
      ``strobe_phase`` (only with ``forcing``);
    - ``final_time``, ``final_state``, ``final_mode``, ``stats`` (work counters).

    >>> import wheelrail as wr
    >>> tr = wr.System(1, lambda t, y, mode, p: (1.0,)).integrate((0.0,), 2.0, dt=0.5)
    >>> tr.samples["y0"].round(12).tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0]
    """

    def __init__(self, raw: Dict[str, Any], names: Tuple[str, ...]) -> None:
        self.names = names
        self.samples = Table(raw["samples"], ("t",) + names)
        self.strobe = Table(raw["strobe"], ("t",) + names)
        cols = ("t", "surface", "direction", "mode_before", "mode_after", "action")
        cols += names + tuple(f"{n}_after" for n in names)
        self.crossings = Table(raw["crossings"], cols)
        self.final_time: float = raw["final_time"]
        self.final_state: np.ndarray = raw["final_state"]
        self.final_mode: int = raw["final_mode"]
        self.stats: Dict[str, int] = dict(raw["stats"])

    def __repr__(self) -> str:
        return (
            f"<Trajectory to t = {self.final_time:g}: {len(self.crossings)} crossings, "
            f"{len(self.samples)} samples, {self.stats['accepted_steps']} steps>"
        )


Callback = Union[Callable[..., Any], int, Any]


def _with_params(on_crossing: Callable[..., Any]) -> Callable[..., Any]:
    """The crossing handler as the native layer calls it, ``(k, direction, mode, t, y,
    params)``: a handler of five arguments is wrapped to drop ``params``."""
    try:
        ps = inspect.signature(on_crossing).parameters.values()
    except (TypeError, ValueError):  # a builtin without a signature: the documented five
        return lambda k, d, m, t, y, p: on_crossing(k, d, m, t, y)
    positional = [p for p in ps if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if len(positional) >= 6 or any(p.kind == p.VAR_POSITIONAL for p in ps):
        return on_crossing
    return lambda k, d, m, t, y, p: on_crossing(k, d, m, t, y)


class System:
    """A piecewise-smooth system of your own — a vector field per mode, switching surfaces
    and what happens at a crossing — integrated by the same engine as the wheel-rail model
    (adaptive DOP853 by default, or Vern6, Tsit5, DP5, RK4, or ``method="rodas4"``, the
    L-stable Rosenbrock method for stiff systems, which uses ``jacobian``; every crossing
    located on the dense output, resets applied exactly).

    - ``dim``: the state size, one of :data:`SYSTEM_DIMS` (each a compiled instance).
    - ``rhs``: the vector field of each mode. Either a Python callable
      ``rhs(t, y, mode, params) -> sequence of dim floats`` (``y`` and ``params`` are
      tuples; convenient, but each call costs a Python call: see BENCHMARKS.md), or a
      compiled C function ``void rhs(double t, const double *y, double *dy, int64_t mode,
      const double *params)``: a numba ``cfunc`` with :data:`RHS_SIGNATURE`, a ctypes
      function pointer, or a raw address. Compiled functions run with the GIL released,
      at native speed.
    - ``surfaces``: the switching surfaces g_k(t, y) = 0, each a :class:`Plane` (native),
      a Python callable ``g(t, y, params) -> float``, or a compiled
      ``double g(double t, const double *y, const double *params)``
      (:data:`SURFACE_SIGNATURE`).
    - ``on_crossing``: called at each located crossing as
      ``on_crossing(k, direction, mode, t, y)`` (or ``on_crossing(k, direction, mode, t,
      y, params)`` when it takes six arguments: a reset that depends on a parameter, as
      a continuation in it needs) with ``direction`` ``"rising"`` (g goes
      from − to +) or ``"falling"``; it returns ``None`` to only record it, a mode (int)
      to switch the vector field, or ``(mode, new_state)`` to reset the state (a rigid
      impact). Without it every crossing is only recorded.
    - ``initial_mode``: an int (default 0) or ``initial_mode(t, y) -> int``.
    - ``params``: numbers passed to every callback (as the tuple ``params``, in order),
      so one compiled function serves many parameter values; a dict ``{name: value}``
      names them (a sequence gets the names ``p0, p1, …``).
    - ``names``: names of the state components (default ``y0, y1, …``).
    - ``forcing``: the name of the parameter that is the forcing frequency ω, and
      ``phase`` (optional) the one that is the forcing phase τ at t = 0: the forcing
      ω t + τ of a periodically forced system, which :meth:`orbit` and
      :meth:`continuation` (stroboscopic sections) need.
    - ``jacobian``: ∂f/∂y of each mode for the analyses' tangent dynamics and for
      ``method="rodas4"`` (whose order needs the exact Jacobian): a Python
      callable ``jacobian(t, y, mode, params)`` returning dim rows of dim floats, or a
      compiled function with :data:`JACOBIAN_SIGNATURE`. Without it the analyses use the
      core's central differences (step ε^(1/3)·max(|y_j|, 1)); every result says which
      (``.jacobian``).
    - ``impact_surface``: ``(k, "rising" | "falling")``, the crossings that count as
      impacts (the p of q = p/n of an orbit).

    An exception raised in a callback stops the integration and is raised by
    :meth:`integrate`. A compiled function with a wrong signature or address cannot be
    checked (except a numba cfunc's signature) and may crash the interpreter.

    The linear impact oscillator x'' + c x' + k x = A cos ωt with a rigid stop at x = 1
    and restitution r (a benchmark of the field; its period-1 orbit grazes the stop at
    A = d·sqrt((k − ω²)² + (cω)²)):

    >>> import math, wheelrail as wr
    >>> def rhs(t, y, mode, p):
    ...     c, k, a, w, r = p
    ...     return (y[1], a * math.cos(w * t) - c * y[1] - k * y[0])
    >>> def impact(k, direction, mode, t, y):
    ...     return (mode, (1.0, -0.8 * y[1])) if direction == "rising" else None
    >>> osc = wr.System(2, rhs, surfaces=[wr.Plane([1, 0], 1.0)], on_crossing=impact,
    ...                 params=(0.1, 1.0, 1.5, 1.2, 0.8), names=("x", "v"))
    >>> tr = osc.integrate((0.0, 0.0), 100.0, dt=0.1)
    >>> tr.samples.columns
    ('t', 'x', 'v')
    >>> bool((tr.samples["x"] <= 1.0 + 1e-9).all()), len(tr.crossings) > 0
    (True, True)
    """

    def __init__(
        self,
        dim: int,
        rhs: Callback,
        *,
        surfaces: Sequence[Any] = (),
        on_crossing: Optional[Callable[..., Any]] = None,
        initial_mode: Union[int, Callable[..., int]] = 0,
        params: Union[Sequence[float], Mapping[str, float]] = (),
        names: Optional[Sequence[str]] = None,
        forcing: Optional[str] = None,
        phase: Optional[str] = None,
        jacobian: Optional[Callback] = None,
        impact_surface: Optional[Tuple[int, str]] = None,
    ) -> None:
        if isinstance(dim, bool) or not isinstance(dim, (int, np.integer)):
            raise ValueError(f"invalid value {dim!r} for `dim`: must be an integer")
        self.dim = int(dim)
        if isinstance(params, Mapping):
            self.param_names: Tuple[str, ...] = tuple(str(k) for k in params)
            self.params = tuple(float(v) for v in params.values())
        else:
            self.params = tuple(float(v) for v in params)
            self.param_names = tuple(f"p{i}" for i in range(len(self.params)))
        self.forcing = forcing
        self.phase = phase
        self._args = dict(rhs=rhs, surfaces=tuple(surfaces), on_crossing=on_crossing,
                          initial_mode=initial_mode, names=names, forcing=forcing,
                          phase=phase, jacobian=jacobian, impact_surface=impact_surface)
        self.names = tuple(names) if names is not None else tuple(f"y{i}" for i in range(self.dim))
        if len(self.names) != self.dim:
            raise ValueError(f"`names` has {len(self.names)} entries; dim = {self.dim}")
        addr = _address(rhs, RHS_SIGNATURE, "rhs")
        native_surfaces = []
        for k, s in enumerate(surfaces):
            if isinstance(s, Plane):
                native_surfaces.append(("plane", list(s.normal), s.offset))
                continue
            a = _address(s, SURFACE_SIGNATURE, f"surface {k}")
            native_surfaces.append(("python", s) if a is None else ("c", a))
        if on_crossing is not None and not callable(on_crossing):
            raise TypeError("on_crossing must be callable (k, direction, mode, t, y)")
        handler = None if on_crossing is None else _with_params(on_crossing)
        jac = None
        if jacobian is not None:
            a = _address(jacobian, JACOBIAN_SIGNATURE, "jacobian")
            jac = jacobian if a is None else a
        # Keep the Python objects alive: the native system may hold raw addresses into them.
        self._keep = (rhs, tuple(surfaces), on_crossing, jacobian)
        self._native = _native.NativeSystem(
            self.dim, rhs if addr is None else addr, native_surfaces, handler,
            initial_mode, list(self.params), list(self.param_names),
            self._param_index(forcing, "forcing"), self._param_index(phase, "phase"), jac,
            None if impact_surface is None else (int(impact_surface[0]),
                                                 str(impact_surface[1])),
        )

    def _param_index(self, name: Optional[str], what: str) -> Optional[int]:
        if name is None:
            return None
        if name not in self.param_names:
            raise ValueError(f"unknown parameter `{name}` for `{what}`; known: "
                             f"{', '.join(self.param_names) or '(none)'}")
        return self.param_names.index(name)

    @property
    def param_values(self) -> Dict[str, float]:
        """The parameters by name.

        >>> import wheelrail as wr
        >>> wr.System(1, lambda t, y, m, p: (-p[0] * y[0],), params={"k": 2.0}).param_values
        {'k': 2.0}
        """
        return dict(zip(self.param_names, self.params))

    @property
    def omega(self) -> Optional[float]:
        """The forcing frequency ω (the value of the ``forcing`` parameter), or ``None``."""
        return None if self.forcing is None else self.param_values[self.forcing]

    @property
    def jacobian(self) -> str:
        """Which ∂f/∂y the analyses use: ``"user"`` or the central-difference rule.

        >>> import wheelrail as wr
        >>> wr.System(1, lambda t, y, m, p: (-y[0],)).jacobian
        'central differences, step ε^(1/3)·max(|x|,1)'
        """
        return str(self._native.jacobian)

    def replace(self, **values: float) -> "System":
        """A copy with the named parameters set (each checked: finite, ω > 0).

        >>> import wheelrail as wr
        >>> s = wr.System(1, lambda t, y, m, p: (-p[0] * y[0],), params={"k": 2.0})
        >>> s.replace(k=3.0).param_values
        {'k': 3.0}
        >>> s.replace(c=1.0)
        Traceback (most recent call last):
        ValueError: unknown parameter `c`; known: k
        """
        for k in values:
            if k not in self.param_names:
                raise ValueError(f"unknown parameter `{k}`; known: {', '.join(self.param_names)}")
        params = {n: float(values.get(n, v)) for n, v in self.param_values.items()}
        return System(self.dim, params=params, **self._args)

    @property
    def compiled(self) -> bool:
        """Whether no Python code runs per step (compiled rhs, compiled or plane surfaces).

        >>> import wheelrail as wr
        >>> wr.System(1, lambda t, y, m, p: (-y[0],)).compiled
        False
        """
        return bool(self._native.compiled)

    def integrate(
        self,
        y0: Sequence[float],
        t_end: float,
        *,
        t0: float = 0.0,
        method: str = _D["method"],
        rtol: float = _D["rtol"],
        atol: float = _D["atol"],
        max_steps: int = _D["max_steps"],
        interior_samples: int = _D["interior_samples"],
        dt: Optional[float] = None,
        record_from: Optional[float] = None,
        forcing: Optional[Tuple[float, float]] = None,
        strobe_phase: Optional[float] = None,
    ) -> Trajectory:
        """Integrates from ``y0`` at ``t0`` to ``t_end`` and returns a :class:`Trajectory`:
        samples every ``dt`` (none when ``None``) and every crossing from ``record_from``
        (default ``t0``) on, and, with ``forcing=(omega, tau)``, the stroboscopic points at
        phase ``strobe_phase`` (default τ) of the forcing ωt + τ. The GIL is released (and
        taken only for Python callbacks).

        >>> import wheelrail as wr
        >>> decay = wr.System(1, lambda t, y, mode, p: (-y[0],))
        >>> round(float(decay.integrate((1.0,), 1.0).final_state[0]), 8)   # e^-1
        0.36787944
        >>> decay.integrate((1.0, 2.0), 1.0)
        Traceback (most recent call last):
        ValueError: y0 has 2 components; the system has dim = 1
        """
        options = {
            "method": method,
            "rtol": float(rtol),
            "atol": float(atol),
            "max_steps": int(max_steps),
            "interior_samples": int(interior_samples),
        }
        raw = self._native.integrate(
            [float(v) for v in y0], float(t0), float(t_end), options,
            None if dt is None else float(dt),
            None if record_from is None else float(record_from),
            None if forcing is None else (float(forcing[0]), float(forcing[1])),
            None if strobe_phase is None else float(strobe_phase),
        )
        return Trajectory(raw, self.names)

    def orbit(self, y0: Sequence[float], **options: Any) -> Any:
        """A periodic orbit by shooting (``stability::find_orbit``, as :func:`wheelrail.orbit`
        for the model): Newton's method on Pⁿ(x) − x = 0 for the stroboscopic map at forcing
        phase ``phase`` (default τ) from ``y0``, after ``transient`` forcing periods; an
        :class:`Orbit` with the state, residual history, monodromy matrix, Floquet
        multipliers, the Liouville check and ``jacobian`` (which ∂f/∂y was used). See
        :func:`wheelrail._user.orbit` for the options.

        The impact oscillator's non-impacting orbit is linear: its multipliers are
        exp(λ± T), λ± = −c/2 ± i·sqrt(k − c²/4):

        >>> import cmath, math, wheelrail as wr
        >>> osc = wr.System(2, lambda t, y, m, p: (y[1], p[2] * math.cos(p[3] * t) - p[0] * y[1] - p[1] * y[0]),
        ...                 params={"c": 0.3, "k": 2.0, "a": 0.2, "omega": 0.9}, forcing="omega")
        >>> o = osc.orbit((0.1, -0.2))
        >>> mu = cmath.exp((-0.15 + 1j * math.sqrt(2.0 - 0.0225)) * 2 * math.pi / 0.9)
        >>> bool(abs(o.multipliers[0] - mu.conjugate()) < 1e-7 or abs(o.multipliers[0] - mu) < 1e-7)
        True
        """
        from ._user import orbit

        return orbit(self, y0, **options)

    def continuation(self, param: str, start: float, end: float, y0: Sequence[float],
                     **options: Any) -> Any:
        """Pseudo-arclength continuation of the orbit through ``y0`` in ``param`` from
        ``start`` toward ``end`` (``stability::continue_orbit``, as
        :func:`wheelrail.continuation` for the model): folds, period doublings,
        Neimark-Sacker points and grazings located with their uncertainty; a
        :class:`Continuation`. See :func:`wheelrail._user.continuation` for the options."""
        from ._user import continuation

        return continuation(self, param, start, end, y0, **options)

    def two_param(self, bifurcation: Any, second: str, second_range: Tuple[float, float],
                  **options: Any) -> Any:
        """Continues a fold, period doubling or Neimark-Sacker point located by
        :meth:`continuation` in the parameter ``second`` (``stability::continue_bifurcation``,
        as :func:`wheelrail.continue_bifurcation` for the model); a :class:`Curve`. See
        :func:`wheelrail._user.two_param`."""
        from ._user import two_param

        return two_param(self, bifurcation, second, second_range, **options)

    def lyapunov_spectrum(self, y0: Sequence[float], **options: Any) -> Any:
        """The full Lyapunov spectrum by tangent dynamics from ``y0``
        (``analysis::lyapunov_spectrum``, as :func:`wheelrail.lyapunov_spectrum` for the
        model), with the Liouville check; a :class:`LyapunovSpectrum`. See
        :func:`wheelrail._user.lyapunov_spectrum` for the options."""
        from ._user import lyapunov_spectrum

        return lyapunov_spectrum(self, y0, **options)

    def sweep(self, param: str, values: Sequence[float], y0: Sequence[float],
              **options: Any) -> Any:
        """A parameter sweep, independent or followed up / down (``analysis::param_sweep``,
        as :func:`wheelrail.sweep` for the model); a :class:`SystemSweep` (or a
        :class:`SweepPair` for ``mode="follow", direction="both"``). See
        :func:`wheelrail._user_sweep.sweep` for the options."""
        from ._user_sweep import sweep

        return sweep(self, param, values, y0, **options)

    def map(self, x: Tuple[str, Sequence[float]], y: Tuple[str, Sequence[float]],
            y0: Sequence[float], **options: Any) -> Any:
        """A two-parameter map, each cell labelled as a sweep point
        (``analysis::param_map``); a :class:`SystemMap`. See
        :func:`wheelrail._user_sweep.map`."""
        from ._user_sweep import map as param_map

        return param_map(self, x, y, y0, **options)

    def basins(self, x: Tuple[str, Sequence[float]], y: Tuple[str, Sequence[float]],
               y0: Sequence[float], **options: Any) -> Any:
        """Basins of attraction over two state components, each cell labelled by the
        attractor it reaches (``analysis::param_map::basins``); a :class:`SystemBasins`.
        See :func:`wheelrail._user_sweep.basins`."""
        from ._user_sweep import basins

        return basins(self, x, y, y0, **options)

    def __repr__(self) -> str:
        kind = "compiled" if self.compiled else "Python callbacks"
        return f"<System dim={self.dim}, {self._native.surface_count} surfaces, {kind}>"


def _reference_impact_oscillator(c: float, k: float, amplitude: float, omega: float,
                                 stop: float, restitution: float, y0: Sequence[float],
                                 t_end: float, *, t0: float = 0.0, method: str = _D["method"],
                                 rtol: float = _D["rtol"], atol: float = _D["atol"],
                                 dt: Optional[float] = None) -> Trajectory:
    """The library's built-in impact oscillator, integrated like a :class:`System`: the
    native baseline that the user-system benchmark and tests compare with.

    >>> tr = _reference_impact_oscillator(0.1, 1.0, 1.5, 1.2, 1.0, 0.8, (0.0, 0.0), 50.0)
    >>> tr.stats["resets"] > 0
    True
    """
    options = {"method": method, "rtol": float(rtol), "atol": float(atol),
               "max_steps": 100_000_000, "interior_samples": 0}
    raw = _native.reference_impact_oscillator(
        c, k, amplitude, omega, stop, restitution, [float(v) for v in y0], float(t0),
        float(t_end), options, dt, None, None, None,
    )
    return Trajectory(raw, ("x", "v"))
