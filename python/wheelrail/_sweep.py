"""sweep(): bifurcation sweeps over one parameter, as `wheelrail sweep` computes them."""

from __future__ import annotations

from typing import Any, Dict, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import _wheelrail as _native
from ._model import PARAMETERS
from ._simulate import RUN_DEFAULTS as _D
from ._simulate import SECTION_COLUMNS, ModelLike, Motion, _model, check_options, run_spec
from ._table import Table

__all__ = ["sweep", "Sweep", "SweepPair", "POINT_COLUMNS", "SUMMARY_COLUMNS"]

#: Columns of :attr:`Sweep.points` (the CLI's sweep.csv).
POINT_COLUMNS = ("value",) + SECTION_COLUMNS
#: Columns of :attr:`Sweep.summary` (the numeric columns of the CLI's summary.csv, and the
#: contact fraction); NaN marks an empty or failed entry. ``transient_used`` is the number
#: of transient periods run (fewer than ``transient`` where ``settle`` ended it early).
SUMMARY_COLUMNS = (
    "value",
    "impacts_per_period",
    "p",
    "n",
    "mismatch",
    "ordinate_min",
    "ordinate_max",
    "contact_fraction",
    "transient_used",
)
_STATE = ("x1", "v1", "x2", "v2")


class Sweep:
    """One direction of a sweep: the result of :func:`sweep`.

    - ``param``, ``values`` (``(points,)`` float64, in run order), ``direction``
      (``independent``, ``up`` or ``down``), ``ordinate``;
    - ``points``: :class:`Table` ``value, t, phase, x1, v1, x2, v2``, one row per recorded
      section point, and ``point_index`` (the index in ``values`` of each row); the first
      column is always ``value`` here, where ``sweep.csv`` names it after the parameter;
    - ``summary``: :class:`Table` of :data:`SUMMARY_COLUMNS`, one row per value;
    - ``label`` (``periodic``, ``aperiodic`` or ``failed``), ``q`` (``"p/n"``,
      ``"aperiodic"`` or ``"failed"``): string arrays, one per value; ``motion``: a
      :class:`Motion` per value (``None`` where the integration failed); ``errors``: the
      error message per value (``None`` where it ran);
    - ``start`` and ``final_state``: ``(points, 4)`` float64 (x1, v1, x2, v2);
    - with ``gate=True``, the convergence gate's verdict per value, as ``wheelrail sweep
      --gate`` writes it in summary.csv: ``gated_label`` (the label that stands: ``"p/n"``,
      ``"chaotic"``, ``"2-torus"``, ``"aperiodic"`` or ``"not settled"``), ``convergence``
      (``confirmed``, ``converging``, ``approaching``, …), ``modulus_max`` (|μ|max of the
      orbit shot, NaN without one) and ``gate_extensions`` (doublings of the transient);
      ``None`` / NaN where the gate did not run;
    - ``threads``, ``elapsed_s``.

    >>> import wheelrail as wr
    >>> s = wr.sweep("omega", 1.15, 1.14, 2, transient=50, record=5)
    >>> s.summary.columns[:4], s.label.tolist()
    (('value', 'impacts_per_period', 'p', 'n'), ['aperiodic', 'aperiodic'])
    """

    def __init__(self, raw: Dict[str, Any], direction: str, ordinate: str, model: Any,
                 options: Dict[str, Any]) -> None:
        self.param: str = raw["param"]
        self.direction = direction
        self.ordinate = ordinate
        self.model = model
        self.options = options
        self.values: np.ndarray = raw["values"]
        self.points = Table(raw["points"], POINT_COLUMNS)
        self.point_index: np.ndarray = raw["point_index"].astype(np.int64)
        self.summary = Table(raw["summary"], SUMMARY_COLUMNS)
        self.start: np.ndarray = raw["start"]
        self.final_state: np.ndarray = raw["final_state"]
        self.accepted_steps: np.ndarray = raw["accepted_steps"]
        self.label: np.ndarray = np.array(raw["label"], dtype=str)
        self.q: np.ndarray = np.array(raw["q"], dtype=str)
        self.errors: List[Optional[str]] = list(raw["error"])
        self.motion: List[Optional[Motion]] = [
            None if m is None else Motion(**m) for m in raw["motion"]
        ]
        self.gated_label: List[Optional[str]] = list(raw["gated_label"])
        self.convergence: List[Optional[str]] = list(raw["convergence"])
        self.modulus_max: np.ndarray = raw["modulus_max"]
        self.gate_extensions: np.ndarray = raw["gate_extensions"]
        self.threads: int = raw["threads"]
        self.elapsed_s: float = raw["elapsed_s"]

    def __len__(self) -> int:
        return len(self.values)

    def regimes(self) -> List[Tuple[float, float, str]]:
        """Ranges of consecutive values with the same q, as ``(first, last, q)``.

        >>> import wheelrail as wr
        >>> s = wr.sweep("omega", 1.15, 1.14, 3, transient=600, record=10)
        >>> s.regimes()            # the 2/2 orbit from rest near 1.15, the 1/1 below
        [(1.15, 1.145, '2/2'), (1.14, 1.14, '1/1')]
        """
        out: List[Tuple[float, float, str]] = []
        for v, q in zip(self.values.tolist(), self.q.tolist()):
            if out and out[-1][2] == q:
                out[-1] = (out[-1][0], v, q)
            else:
                out.append((v, v, q))
        return out

    def to_dataframe(self, table: str = "summary") -> Any:
        """``summary`` (with the ``label``, ``q``, start and error columns) or ``points`` as
        a pandas DataFrame (needs pandas).

        >>> import wheelrail as wr
        >>> df = wr.sweep("omega", 1.15, 1.14, 2, transient=50, record=5).to_dataframe()
        >>> list(df.columns[:5])
        ['value', 'impacts_per_period', 'p', 'n', 'mismatch']
        """
        if table == "points":
            return self.points.to_dataframe()
        if table != "summary":
            raise ValueError(f"unknown table `{table}`; known: summary, points")
        df = self.summary.to_dataframe()
        df["label"] = self.label
        df["q"] = self.q
        for i, name in enumerate(_STATE):
            df[f"start_{name}"] = self.start[:, i]
        df["error"] = self.errors
        return df

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """The bifurcation diagram (see :func:`wheelrail.plot.bifurcation`); returns the Axes.

        >>> import wheelrail as wr
        >>> ax = wr.sweep("omega", 1.15, 1.14, 2, transient=50, record=5).plot()
        >>> ax.get_xlabel()
        'ω'
        """
        from . import plot

        return plot.bifurcation(self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        regimes = "; ".join(f"{a:g}…{b:g} {q}" for a, b, q in self.regimes()[:6])
        more = " …" if len(self.regimes()) > 6 else ""
        return (
            f"<Sweep {self.param} ({self.direction}), {len(self)} points, "
            f"{len(self.points)} section points: {regimes}{more}>"
        )


class SweepPair(NamedTuple):
    """Both continuation directions (``follow="both"``): ``up`` and ``down``, each a
    :class:`Sweep`.

    >>> import wheelrail as wr
    >>> both = wr.sweep("omega", 1.14, 1.15, 2, follow="both", transient=50, record=5)
    >>> both.up.values, both.down.values
    (array([1.14, 1.15]), array([1.15, 1.14]))
    """

    up: Sweep
    down: Sweep

    def hysteresis(self) -> Any:
        """Where the two directions differ, as the CLI's hysteresis.csv: a list of
        ``(value, q_up, q_down, differ)`` in increasing value.

        >>> import wheelrail as wr
        >>> both = wr.sweep("omega", 1.14, 1.15, 2, follow="both", transient=100, record=5)
        >>> [row[3] for row in both.hysteresis()]
        [False, False]
        """
        down_q = self.down.q[::-1]
        return [
            (float(v), str(qu), str(qd), bool(qu != qd))
            for v, qu, qd in zip(self.up.values, self.up.q, down_q)
        ]

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Both directions on one bifurcation diagram; returns the Axes."""
        from . import plot

        return plot.bifurcation([self.up, self.down], ax=ax, labels=("sweep up", "sweep down"),
                                **kwargs)


def sweep(
    param: str,
    start: float,
    stop: float,
    points: int,
    model: ModelLike = None,
    *,
    follow: Optional[str] = None,
    blocks: Optional[int] = None,
    threads: Optional[int] = None,
    ordinate: str = "v1",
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
    settle: bool = _D["settle"],
    settle_min: int = _D["settle_min"],
    settle_window: int = _D["settle_window"],
    gate: bool = False,
    gate_cap: int = 3000,
) -> Any:
    """Sweeps ``param`` over ``points`` evenly spaced values from ``start`` to ``stop``
    (both included), exactly as ``wheelrail sweep --param P --from A --to B --points N``
    does with the same options; every :func:`simulate` run option applies to each point
    (``settle=True`` ends each point's transient early once it has settled, as
    ``--settle`` does), with the library's defaults.

    - ``follow=None``: independent runs, each from ``initial`` at t = 0, in parallel;
    - ``follow="up"`` / ``"down"``: continuation in increasing / decreasing values (whatever
      the order of ``start`` and ``stop``), each point from the final state of the one
      before; the values are cut into ``blocks`` contiguous blocks run in parallel
      (``blocks=1`` is a pure continuation; the result depends on ``blocks``, never on
      ``threads``);
    - ``follow="both"``: both directions, returned as a :class:`SweepPair`.

    ``gate=True`` puts every point through the convergence gate, as ``wheelrail sweep
    --gate --gate-cap N`` does (docs/stability.md, "The convergence gate"): shooting from its
    end, the spread of its record's halves and, for a stationary aperiodic record, λ1 and λ2;
    a point that is not settled has its transient doubled up to ``gate_cap`` periods. The
    label that stands is then ``gated_label``, not ``q``.

    Points run on ``threads`` engine threads (all cores by default) with the GIL released.
    Ctrl-C stops the sweep cleanly: no new point starts, the running ones finish, and
    ``KeyboardInterrupt`` is raised. ``ordinate`` (``v1``, ``x1``, ``x2``, ``v2``,
    ``phase`` or ``t``) is the coordinate whose range the summary reports and the diagram
    shows.

    >>> import wheelrail as wr
    >>> s = wr.sweep("omega", 1.15, 1.13, 3, transient=200, record=10)
    >>> s.values
    array([1.15, 1.14, 1.13])
    >>> s.points.columns, s.summary.shape
    (('value', 't', 'phase', 'x1', 'v1', 'x2', 'v2'), (3, 9))
    >>> wr.sweep("omega", 1.1, 1.2, 0)
    Traceback (most recent call last):
    ValueError: invalid value 0 for `points`: must be >= 1
    """
    m = _model(model)
    if param not in PARAMETERS:
        _native.check_param(param, 0.0)
    if ordinate not in SECTION_COLUMNS:
        raise ValueError(
            f"unknown ordinate `{ordinate}`; known: v1, x1, x2, v2, phase, t"
        )
    for name, value in (("points", points), ("blocks", 8 if blocks is None else blocks)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"invalid value {value!r} for `{name}`: must be an integer")
    check_options(section=section, strobe_phase=strobe_phase, plane_normal=plane_normal,
                  plane_offset=plane_offset, plane_direction=plane_direction,
                  contact=m.contact, swept=param, points=max(int(points), 0),
                  blocks=None if blocks is None else max(int(blocks), 0))
    if blocks is None:
        blocks = 8
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, (int, np.integer))):
        raise ValueError(f"invalid value {threads!r} for `threads`: must be an integer")
    if gate and (isinstance(gate_cap, bool) or not isinstance(gate_cap, (int, np.integer))
                 or gate_cap < 1):
        raise ValueError(f"invalid value {gate_cap!r} for `gate_cap`: must be an integer >= 1")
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
        dt=None,
        settle=settle,
        settle_min=settle_min,
        settle_window=settle_window,
    )
    spec = run_spec(m, **options)
    start, stop = float(start), float(stop)
    lo, hi = min(start, stop), max(start, stop)
    plans = {
        None: [("independent", start, stop, False)],
        "up": [("up", lo, hi, True)],
        "down": [("down", hi, lo, True)],
        "both": [("up", lo, hi, True), ("down", hi, lo, True)],
    }
    if follow not in plans:
        raise ValueError(f"unknown follow `{follow}`; known: up, down, both (or None)")
    column = SECTION_COLUMNS.index(ordinate)
    options.update(follow=follow, blocks=blocks, threads=threads, ordinate=ordinate,
                   gate=gate, gate_cap=gate_cap)
    results = [
        Sweep(
            _native.sweep_raw(spec, param, a, b, int(points), cont, int(blocks),
                              None if threads is None else int(threads), column,
                              int(gate_cap) if gate else None),
            direction, ordinate, m, options,
        )
        for direction, a, b, cont in plans[follow]
    ]
    return SweepPair(*results) if follow == "both" else results[0]
