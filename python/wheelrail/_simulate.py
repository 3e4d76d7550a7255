"""simulate(): one trajectory of the wheel-rail model, as `wheelrail simulate` computes it."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any, Dict, Optional, Sequence, Union

import numpy as np

from . import _wheelrail as _native
from ._model import Model
from ._table import Table

__all__ = [
    "simulate",
    "Simulation",
    "Motion",
    "LyapunovEstimate",
    "SECTION_COLUMNS",
    "TIMESERIES_COLUMNS",
    "SPECTRUM_COLUMNS",
]

#: Columns of impacts, section points, stroboscopic points and time series (the CSV files').
SECTION_COLUMNS = ("t", "phase", "x1", "v1", "x2", "v2")
#: Columns of :attr:`Simulation.timeseries`: the section columns and ``contact`` (1 in
#: contact with the rail, 0 free), as ``timeseries.csv``.
TIMESERIES_COLUMNS = SECTION_COLUMNS + ("contact",)
#: Columns of the amplitude spectra: angular frequency and one spectrum per coordinate.
SPECTRUM_COLUMNS = ("omega", "x1", "v1", "x2", "v2")
_PEAK_COLUMNS = ("omega", "amplitude")
_BASIS_COLUMNS = (
    "omega",
    "amplitude",
    "ratio",
    "rational_p",
    "rational_q",
    "rational_distance",
    "ratio_tol",
    "incommensurate",
)

ModelLike = Union[Model, str, None]

#: The library's defaults of a run (``wheelrail::run::RunSpec::default()``), which the
#: keyword defaults of :func:`simulate`, :func:`~wheelrail.sweep` and the stability
#: functions are, so that Python equals the CLI on the same inputs.
RUN_DEFAULTS: Dict[str, Any] = dict(_native.run_defaults())
#: The integration methods, in the library's order.
METHODS: tuple = tuple(_native.method_names())
_D = RUN_DEFAULTS


def check_options(**given: Any) -> None:
    """Judges a combination of options by the library's one rule
    (``wheelrail::options::check``, the CLI's): raises ``ValueError`` with its message, or
    emits its warnings. A key left out, or ``None``, is an option not given."""
    for message in _native.check_options(given):
        warnings.warn(message, stacklevel=3)


def _count_or_none(value: Any) -> Optional[int]:
    """``value`` if it is an int >= 0, else ``None`` (:func:`run_spec` names the rule)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        return None
    return int(value)


def _model(model: ModelLike) -> Model:
    if model is None:
        return Model()
    if isinstance(model, str):
        return Model(model)
    if isinstance(model, Model):
        return model
    raise TypeError(f"model must be a Model or a preset name, got {type(model).__name__}")


@dataclass(frozen=True)
class Motion:
    """The label of a motion by the library's one rule (``wheelrail::analysis::classify``):
    periodic with q = p/n when the stroboscopic points repeat; otherwise λ1 against its
    error bound ε decides — ``chaotic`` (λ1 > ε), ``quasi-periodic`` (|λ1| ≤ ε) or
    ``not settled`` (λ1 < −ε); ``unclassified`` when aperiodic and no λ1 was computed.

    >>> Motion("periodic", "1/1 periodic", 1, 1).is_periodic
    True
    >>> str(Motion("chaotic", "chaotic"))
    'chaotic'
    """

    kind: str
    name: str
    p: Optional[int] = None
    n: Optional[int] = None

    @property
    def is_periodic(self) -> bool:
        """Whether the motion is periodic."""
        return self.kind == "periodic"

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class LyapunovEstimate:
    """The largest Lyapunov exponent λ1 (two orbits, renormalised every forcing period,
    Benettin et al.) with its evidence: the halves, the standard error over 8 blocks, the
    drift between the halves and the bound ε = max(3σ, drift) the classification uses.

    >>> e = LyapunovEstimate(0.07, 0.069, 0.071, 500.0, 0.002, 0.002, 0.006)
    >>> e.exponent > e.bound
    True
    """

    exponent: float
    first_half: float
    second_half: float
    time: float
    standard_error: float
    drift: float
    bound: float


class Simulation:
    """The result of :func:`simulate`: the same numbers ``wheelrail simulate`` writes.

    Tables (:class:`Table`, 2-D float64 arrays with named columns):

    - ``impacts``: ``t, phase, x1, v1, x2, v2`` for every impact (x1 = b crossed with
      x1' > 0) in the recorded window, the state at the rail before any reset;
    - ``section``: the same columns for the chosen section (impact, strobe or plane);
    - ``strobe``: stroboscopic points (one per forcing period, used for q = p/n);
    - ``timeseries``: ``t, phase, x1, v1, x2, v2, contact`` sampled every ``dt`` over the
      recorded window (``contact`` is 1 in contact with the rail, 0 free);
    - ``spectrum``: ``omega, x1, v1, x2, v2`` one-sided amplitude spectra (Hann window; a
      sinusoid A sin(w t) gives a peak of height A at w), or ``None`` with < 8 samples;
    - ``peaks``: ``omega, amplitude`` of the x1 spectrum's peaks;
    - ``spectral_bases``: the base frequencies of x1.

    Scalars and summaries: ``q`` (``"p/n"`` or ``"aperiodic"``), ``p``, ``n``,
    ``periodicity`` (the test's numbers), ``motion`` (:class:`Motion`), ``lyapunov``
    (:class:`LyapunovEstimate` or ``None``), ``stats`` (work counters), ``final_state``,
    ``final_time``, ``contact_fraction``, ``period``, ``record_start``,
    ``transient_used`` (forcing periods of transient run: fewer than ``transient`` when
    ``settle`` ended it early), ``dt``,
    ``elapsed_s``, ``spectral_class`` (a heuristic), and ``model``.

    >>> import wheelrail as wr
    >>> sim = wr.simulate(transient=300, record=10)
    >>> sim.q, sim.stats["switches"] > 0, sim.timeseries["x1"].shape
    ('2/2', True, (641,))
    """

    def __init__(self, raw: Dict[str, Any], model: Model, options: Dict[str, Any]) -> None:
        self.model = model
        self.options = options
        self.impacts = Table(raw["impacts"], SECTION_COLUMNS)
        self.section = Table(raw["section"], SECTION_COLUMNS)
        self.strobe = Table(raw["strobe"], SECTION_COLUMNS)
        self.timeseries = Table(raw["timeseries"], TIMESERIES_COLUMNS)
        self.dt: float = raw["dt"]
        self.stats: Dict[str, int] = dict(raw["stats"])
        self.periodicity: Dict[str, Any] = dict(raw["periodicity"])
        self.q: str = self.periodicity["q"]
        self.p: int = self.periodicity["p"]
        self.n: int = self.periodicity["n"]
        self.motion = Motion(**raw["motion"])
        self.final_state: np.ndarray = raw["final_state"]
        self.final_time: float = raw["final_time"]
        self.final_mode: str = raw["final_mode"]
        self.contact_fraction: float = raw["contact_fraction"]
        self.record_start: float = raw["record_start"]
        self.transient_used: int = raw["transient_used"]
        self.period: float = raw["period"]
        self.elapsed_s: float = raw["elapsed_s"]
        spec = raw["spectrum"]
        self.spectrum: Optional[Table] = None
        self.peaks = Table(np.empty((0, 2)), _PEAK_COLUMNS)
        self.spectral_bases = Table(np.empty((0, len(_BASIS_COLUMNS))), _BASIS_COLUMNS)
        self.spectral_class: Optional[str] = None
        self.spectrum_info: Dict[str, Any] = {}
        if spec is not None:
            self.spectrum = Table(spec["table"], SPECTRUM_COLUMNS)
            self.peaks = Table(spec["peaks"], _PEAK_COLUMNS)
            self.spectral_bases = Table(spec["bases"], _BASIS_COLUMNS)
            self.spectral_class = spec["spectral_class"]
            self.spectrum_info = {
                k: spec[k]
                for k in ("window", "d_omega", "samples", "independent", "unexplained_fraction", "combination_tol")
            }
        lyap = raw["lyapunov"]
        self.lyapunov: Optional[LyapunovEstimate] = None
        if lyap is not None:
            ev = lyap["evidence"]
            self.lyapunov = LyapunovEstimate(
                exponent=lyap["exponent"],
                first_half=lyap["first_half"],
                second_half=lyap["second_half"],
                time=lyap["time"],
                standard_error=ev["standard_error"],
                drift=ev["drift"],
                bound=ev["bound"],
            )

    @property
    def impacts_per_period(self) -> float:
        """Impacts per forcing period over the recorded window."""
        return self.periodicity["impacts_per_period"]

    def to_dataframe(self, table: str = "timeseries") -> Any:
        """One of the tables (``impacts``, ``section``, ``strobe``, ``timeseries``,
        ``spectrum``, ``peaks``) as a pandas DataFrame (needs pandas).

        >>> import wheelrail as wr
        >>> sim = wr.simulate(transient=20, record=2)
        >>> list(sim.to_dataframe("impacts").columns)
        ['t', 'phase', 'x1', 'v1', 'x2', 'v2']
        """
        names = ("impacts", "section", "strobe", "timeseries", "spectrum", "peaks")
        if table not in names:
            raise ValueError(f"unknown table `{table}`; known: {', '.join(names)}")
        t = getattr(self, table)
        if t is None:
            raise ValueError(f"this run has no {table} (fewer than 8 time samples)")
        return t.to_dataframe()

    def plot(self, kind: str = "poincare", ax: Any = None, **kwargs: Any) -> Any:
        """Draws one diagram with matplotlib: ``poincare`` (default), ``phase``, ``time`` or
        ``spectrum``; keyword arguments go to the function of :mod:`wheelrail.plot` of that
        name. Returns the Axes.

        >>> import wheelrail as wr
        >>> ax = wr.simulate(transient=20, record=5).plot("phase", x="x2", y="v2")
        >>> ax.get_xlabel()
        'x₂ (bogie displacement)'
        """
        from . import plot

        funcs = {
            "poincare": plot.poincare,
            "phase": plot.phase_plane,
            "time": plot.time_history,
            "spectrum": plot.spectrum,
        }
        if kind not in funcs:
            raise ValueError(f"unknown diagram `{kind}`; known: {', '.join(funcs)}")
        return funcs[kind](self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        lam = "" if self.lyapunov is None else f", λ1 = {self.lyapunov.exponent:.5f}"
        return (
            f"<Simulation ω = {self.model.omega}, {self.model.contact}: q = {self.q}, "
            f"{self.motion.name}, {len(self.impacts)} impacts, "
            f"{len(self.section)} section points{lam}>"
        )


def run_spec(
    model: Model,
    *,
    transient: int,
    record: int,
    initial: Sequence[float],
    rtol: float,
    atol: float,
    method: str,
    max_steps: int,
    interior_samples: int,
    section: str,
    strobe_phase: Optional[float],
    plane_normal: Optional[Sequence[float]],
    plane_offset: Optional[float],
    plane_direction: Optional[str],
    periodicity_tol: float,
    n_max: int,
    dt: Optional[float],
    settle: bool = False,
    settle_min: int = _D["settle_min"],
    settle_window: int = _D["settle_window"],
) -> Dict[str, Any]:
    """The run specification the native layer checks and runs."""
    initial = tuple(float(v) for v in initial)
    if len(initial) != 4:
        raise ValueError(f"`initial` needs four numbers x1, v1, x2, v2, got {len(initial)}")
    normal = None
    if plane_normal is not None:
        normal = tuple(float(v) for v in plane_normal)
        if len(normal) != 4:
            raise ValueError(
                f"`plane_normal` needs four numbers (weights of x1, v1, x2, v2), got {len(normal)}"
            )
    for name, value in (("transient", transient), ("record", record), ("max_steps", max_steps),
                        ("interior_samples", interior_samples), ("n_max", n_max),
                        ("settle_min", settle_min), ("settle_window", settle_window)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            hint = (" (a float such as 1e8 is not one: write 10**8)"
                    if isinstance(value, float) else "")
            raise ValueError(f"invalid value {value!r} for `{name}`: must be an int{hint}")
        if value < 0:
            raise ValueError(f"invalid value {value!r} for `{name}`: must be >= 0")
    return {
        "params": model.params,
        "contact": model.contact,
        "transient": int(transient),
        "record": int(record),
        "initial": initial,
        "rtol": float(rtol),
        "atol": float(atol),
        "method": method,
        "max_steps": int(max_steps),
        "interior_samples": int(interior_samples),
        "section": section,
        "strobe_phase": None if strobe_phase is None else float(strobe_phase),
        "plane_normal": normal,
        "plane_offset": None if plane_offset is None else float(plane_offset),
        "plane_direction": plane_direction,
        "periodicity_tol": float(periodicity_tol),
        "n_max": int(n_max),
        "dt": None if dt is None else float(dt),
        "settle": bool(settle),
        "settle_min": int(settle_min),
        "settle_window": int(settle_window),
    }


def simulate(
    model: ModelLike = None,
    *,
    transient: int = _D["transient"],
    record: int = _D["record"],
    initial: Sequence[float] = tuple(_D["initial"]),
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    method: str = _D["method"],
    max_steps: int = _D["max_steps"],
    interior_samples: int = _D["interior_samples"],
    section: str = _D["section"],
    strobe_phase: Optional[float] = None,
    plane_normal: Optional[Sequence[float]] = None,
    plane_offset: Optional[float] = None,
    plane_direction: Optional[str] = None,
    periodicity_tol: float = _D["periodicity_tol"],
    n_max: int = _D["n_max"],
    dt: Optional[float] = None,
    settle: bool = _D["settle"],
    settle_min: int = _D["settle_min"],
    settle_window: int = _D["settle_window"],
    lyapunov: bool = False,
    lyapunov_d0: Optional[float] = None,
) -> Simulation:
    """Integrates one trajectory of ``model`` (a :class:`Model`, a preset name, or the
    ``paper`` preset when ``None``) and analyses it, exactly as ``wheelrail simulate`` does
    with the same options (the CLI's ``--transient``, ``--record``, ``--initial``,
    ``--rtol``, ``--atol``, ``--method``, ``--max-steps``, ``--interior-samples``,
    ``--section``, ``--strobe-phase``, ``--plane-normal``, ``--plane-offset``,
    ``--plane-direction``, ``--periodicity-tol``, ``--n-max``, ``--dt``, ``--settle``,
    ``--settle-min``, ``--settle-window``, ``--lyapunov`` and ``--lyapunov-d0``); every
    default is the library's, as the CLI's are:

    - ``transient`` forcing periods from ``initial`` (x1, v1, x2, v2) at t = 0, then
      ``record`` periods recorded;
    - with ``settle=True``, the transient ends early once the stroboscopic points repeat
      to the periodicity tolerance over ``settle_window`` periods, after at least
      ``settle_min`` (the library's ``SettleOptions``); ``transient_used`` says how many
      periods it took;
    - ``method`` ``dop853`` (the default) | ``vern6`` | ``tsit5`` | ``dp5`` | ``rk4`` with
      tolerances ``rtol``, ``atol``;
    - ``section`` ``impact`` (x1 = b, x1' > 0, the paper's map), ``strobe`` (phase
      ``strobe_phase``, default τ) or ``plane`` (``plane_normal · y = plane_offset``
      crossed ``rising`` | ``falling`` | ``both``);
    - q = p/n from the stroboscopic points (relative tolerance ``periodicity_tol``, periods
      up to ``n_max``);
    - time series every ``dt`` (default period/64) and their spectra;
    - with ``lyapunov=True``, λ1 over ``record`` periods from the final state.

    The GIL is released while it runs. Bad options raise ``ValueError`` with the library's
    message; a failed integration raises :class:`IntegrationFailed`, whose ``partial`` is
    the :class:`Simulation` of what the run integrated up to its last accepted step (the
    recorded window so far, ``final_time`` where it stopped; no λ1), or ``None`` when it
    failed before its first step (``wheelrail::run::simulate_partial``).

    >>> import wheelrail as wr
    >>> sim = wr.simulate(transient=300, record=20)   # paper preset, ω = 1.15, DOP853
    >>> sim.q, str(sim.motion)                        # the 2/2 orbit beside the paper's 1/1
    ('2/2', '2/2 periodic')
    >>> wr.simulate(transient=300, record=20, method="dp5").q   # DP5 from rest: the 1/1
    '1/1'
    >>> sim.impacts.columns
    ('t', 'phase', 'x1', 'v1', 'x2', 'v2')
    >>> sim.impacts.array.shape, sim.impacts.array.dtype
    ((20, 6), dtype('float64'))
    >>> wr.simulate(rtol=0.0)
    Traceback (most recent call last):
    ValueError: invalid value 0 for `rtol`: must lie in [1e-15, 1): below 1e-15 the error estimate is rounding noise
    """
    m = _model(model)
    check_options(section=section, strobe_phase=strobe_phase, plane_normal=plane_normal,
                  plane_offset=plane_offset, plane_direction=plane_direction,
                  contact=m.contact, record=_count_or_none(record), lyapunov=bool(lyapunov),
                  lyapunov_d0=lyapunov_d0)
    if lyapunov_d0 is None:
        lyapunov_d0 = 1e-6
    options = dict(
        transient=transient,
        record=record,
        initial=initial,
        rtol=rtol,
        atol=atol,
        method=method,
        max_steps=max_steps,
        interior_samples=interior_samples,
        section=section,
        strobe_phase=strobe_phase,
        plane_normal=plane_normal,
        plane_offset=plane_offset,
        plane_direction=plane_direction,
        periodicity_tol=periodicity_tol,
        n_max=n_max,
        dt=dt,
        settle=settle,
        settle_min=settle_min,
        settle_window=settle_window,
    )
    spec = run_spec(m, **options)
    try:
        raw = _native.simulate_raw(spec, bool(lyapunov), float(lyapunov_d0))
    except _native.IntegrationFailed as e:
        # What the run integrated before it failed (as scipy's solve_ivp returns the
        # partial solution with status -1): a Simulation up to the last accepted step.
        options.update(lyapunov=False, lyapunov_d0=lyapunov_d0)
        partial_raw = getattr(e, "partial_raw", None)
        e.partial = None if partial_raw is None else Simulation(partial_raw, m, options)
        raise
    options.update(lyapunov=lyapunov, lyapunov_d0=lyapunov_d0)
    return Simulation(raw, m, options)
