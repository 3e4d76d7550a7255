"""A user :class:`~wheelrail.System` through the core's generic sweep, two-parameter map and
basins (``analysis::param_sweep``, ``analysis::param_map``): each point is a transient, a
record of stroboscopic points, q = p/n, the label of the one rule, and where asked the
convergence gate and λ1. The points run on the engine's threads with the GIL released (a
numba ``cfunc`` system in parallel at native speed; a Python callable takes the GIL for
each evaluation)."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _wheelrail as _native
from ._simulate import RUN_DEFAULTS as _D
from ._simulate import Motion
from ._sweep import Sweep, SweepPair
from ._system import System
from ._table import Table

__all__ = ["sweep", "map", "basins", "SystemSweep", "SystemMap", "SystemBasins",
           "SYSTEM_SUMMARY_COLUMNS"]

#: Columns of the ``summary`` of a user system's sweep (one row per value; for a map or a
#: basin grid, one per cell, with the cell index in place of the value). NaN marks an
#: entry not computed or a failed point.
SYSTEM_SUMMARY_COLUMNS = ("value", "impacts_per_period", "p", "n", "mismatch",
                          "transient_used", "lambda1")


def _values(name: str, values: Sequence[float]) -> List[float]:
    v = [float(x) for x in np.asarray(values, dtype=np.float64).ravel()]
    if not v:
        raise ValueError(f"invalid value [] for `{name}`: must hold at least one value")
    return v


def _int(name: str, value: Any, least: int, optional: bool = False) -> Optional[int]:
    if optional and value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
        raise ValueError(f"invalid value {value!r} for `{name}`: must be an integer >= {least}")
    return int(value)


def _options(transient: Any, record: Any, phase: Optional[float], gate: bool, gate_cap: Any,
             lyapunov: Any, threads: Any, method: str, rtol: float, atol: float,
             max_steps: Any, periodicity_tol: float, n_max: Any) -> Dict[str, Any]:
    if lyapunov is True:
        lyapunov_periods: Optional[int] = int(record)
    elif lyapunov is False or lyapunov is None:
        lyapunov_periods = None
    else:
        lyapunov_periods = _int("lyapunov", lyapunov, 2)
    return {
        "transient": _int("transient", transient, 0),
        "record": _int("record", record, 2),
        "phase": None if phase is None else float(phase),
        "periodicity_tol": float(periodicity_tol),
        "n_max": _int("n_max", n_max, 1),
        "lyapunov": lyapunov_periods,
        "gate_cap": _int("gate_cap", gate_cap, 1) if gate else None,
        "threads": _int("threads", threads, 1, optional=True),
        "method": str(method),
        "rtol": float(rtol),
        "atol": float(atol),
        "max_steps": _int("max_steps", max_steps, 1),
        "interior_samples": 0,
    }


def _param(system: System, name: str, what: str) -> int:
    if name not in system.param_names:
        raise ValueError(f"unknown parameter `{name}` for `{what}`; known: "
                         f"{', '.join(system.param_names) or '(none)'}")
    return system.param_names.index(name)


def _y0(system: System, y0: Sequence[float]) -> List[float]:
    y = [float(v) for v in np.asarray(y0, dtype=np.float64).ravel()]
    if len(y) != system.dim:
        raise ValueError(f"y0 has {len(y)} components; the system has dim = {system.dim}")
    return y


class _Cells:
    """The per-point columns that sweeps, maps and basins share."""

    def _cells(self, raw: Dict[str, Any]) -> None:
        self.summary = Table(raw["summary"], SYSTEM_SUMMARY_COLUMNS)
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
        self.lambda1: np.ndarray = self.summary["lambda1"]
        self.jacobian: str = raw["jacobian"]
        self.elapsed_s: float = raw["elapsed_s"]


class SystemSweep(_Cells, Sweep):
    """A sweep of a user system (:meth:`System.sweep`): a :class:`~wheelrail.Sweep` whose
    state columns are the system's ``names``.

    - ``param``, ``values`` (in run order: increasing for ``direction="up"``, decreasing for
      ``"down"``, as given for independent points), ``direction``;
    - ``points``: :class:`Table` ``value, t, phase, <names…>``, one row per recorded
      stroboscopic point, and ``point_index``;
    - ``summary``: :class:`Table` of :data:`SYSTEM_SUMMARY_COLUMNS`;
    - ``label``, ``q``, ``motion`` (the one rule's label, with λ1 where computed),
      ``errors``, ``start`` and ``final_state`` (``(points, dim)``), ``lambda1``;
    - with ``gate=True``: ``gated_label``, ``convergence``, ``modulus_max``,
      ``gate_extensions``, as :func:`wheelrail.sweep` gives them;
    - ``jacobian`` (which ∂f/∂y the gate's shooting used), ``elapsed_s``;
    - ``plot(y=name)``: the bifurcation diagram of a state column (default the first).

    >>> import math, wheelrail as wr
    >>> osc = wr.System(2, lambda t, y, m, p: (y[1], p[0] * math.cos(p[1] * t) - 0.5 * y[1] - y[0]),
    ...                 params={"a": 0.1, "omega": 1.0}, forcing="omega", names=("x", "v"))
    >>> s = osc.sweep("a", [0.3, 0.1, 0.2], (0.0, 0.0), mode="follow", transient=60, record=8)
    >>> s.values.tolist(), s.summary.columns[:4], s.final_state.shape
    ([0.1, 0.2, 0.3], ('value', 'impacts_per_period', 'p', 'n'), (3, 2))
    """

    def __init__(self, raw: Dict[str, Any], system: System, param: str, direction: str,
                 options: Dict[str, Any]) -> None:
        self.param = param
        self.direction = direction
        self.ordinate = system.names[0]
        self.model = system
        self.options = options
        self.names = system.names
        self.values: np.ndarray = raw["values"]
        self.points = Table(raw["points"], ("value", "t", "phase") + tuple(system.names))
        self.point_index: np.ndarray = raw["point_index"].astype(np.int64)
        self.start: np.ndarray = raw["start"]
        self.threads = options["threads"]
        self._cells(raw)

    def to_dataframe(self, table: str = "summary") -> Any:
        """``summary`` (with ``label``, ``q``, the start state and the errors) or ``points``
        as a pandas DataFrame (needs pandas)."""
        if table == "points":
            return self.points.to_dataframe()
        if table != "summary":
            raise ValueError(f"unknown table `{table}`; known: summary, points")
        df = self.summary.to_dataframe()
        df["label"] = self.label
        df["q"] = self.q
        for i, name in enumerate(self.names):
            df[f"start_{name}"] = self.start[:, i]
        df["error"] = self.errors
        return df


class SystemMap(_Cells):
    """A two-parameter map of a user system (:meth:`System.map`): every cell an
    independent sweep point, in row-major order (``y`` outer).

    - ``x_param``, ``y_param``, ``x``, ``y`` (the values);
    - ``q`` and ``label`` as ``(len(y), len(x))`` string grids (:meth:`grid`), and per cell
      (flat, in order) ``motion``, ``summary``, ``final_state`` (``(cells, dim)``),
      ``errors``, the gate's columns with ``gate=True``;
    - :meth:`fractions`: the share of the cells of each q.

    >>> import math, wheelrail as wr
    >>> osc = wr.System(2, lambda t, y, m, p: (y[1], p[0] * math.cos(p[1] * t) - 0.5 * y[1] - y[0]),
    ...                 params={"a": 0.1, "omega": 1.0}, forcing="omega")
    >>> m = osc.map(("a", [0.1, 0.2, 0.3]), ("omega", [1.0, 2.0]), (0.0, 0.0), transient=60, record=8)
    >>> m.grid("q").shape, m.final_state.shape
    ((2, 3), (6, 2))
    """

    def __init__(self, raw: Dict[str, Any], system: System, x_param: str, y_param: str,
                 options: Dict[str, Any]) -> None:
        self.x_param, self.y_param = x_param, y_param
        self.x: np.ndarray = raw["x"]
        self.y: np.ndarray = raw["y"]
        self.names = system.names
        self.options = options
        self._cells(raw)

    def grid(self, column: str = "q") -> np.ndarray:
        """A per-cell column (``q``, ``label``) as a ``(len(y), len(x))`` array."""
        values = getattr(self, column)
        return np.asarray(values).reshape(len(self.y), len(self.x))

    def fractions(self) -> Dict[str, float]:
        """The share of the cells of each q (``"failed"`` included)."""
        qs, counts = np.unique(self.q, return_counts=True)
        return {str(q): float(c) / len(self.q) for q, c in zip(qs, counts)}

    def __repr__(self) -> str:
        return (f"<SystemMap {self.x_param} × {self.y_param}, {len(self.x)} × {len(self.y)}"
                f" cells: {self.fractions()}>")


class SystemBasins(_Cells):
    """The basins of attraction of a user system (:meth:`System.basins`): a grid over two
    state components, every cell labelled by the attractor its run reaches, by the
    library's matching rule (``analysis::attractors``).

    - ``x_component``, ``y_component`` (names), ``x``, ``y`` (values), ``start``
      (``(cells, dim)``);
    - ``attractor``: the attractor's id per cell (1, 2, …; 0 where none is reached) and
      ``basin_label`` (``attractor``, ``not-settled``, ``unclassified`` or ``failed``);
      :meth:`grid` reshapes either to ``(len(y), len(x))``;
    - ``attractors``: a dict per attractor (``id``, ``kind`` such as ``"1/1"``,
      ``representative``, ``start``, ``cycle``, ``basin_points``, ``fraction``);
    - ``not_settled``, ``unclassified``, ``failed``: the counts of cells reaching none;
    - and per cell the sweep point's columns (``q``, ``motion``, ``summary``, …).

    >>> import wheelrail as wr
    >>> well = wr.System(2, lambda t, y, m, p: (y[1], -0.2 * y[1] + y[0] - y[0] ** 3),
    ...                  params={"omega": 1.0}, forcing="omega", names=("x", "v"))
    >>> b = well.basins(("x", [-0.5, 0.5, 1.5]), ("v", [0.0]), (0.0, 0.0), transient=60, record=8)
    >>> [a["kind"] for a in b.attractors], b.grid().tolist()
    (['0/1', '0/1'], [[1, 2, 2]])
    """

    def __init__(self, raw: Dict[str, Any], system: System, x: str, y: str,
                 options: Dict[str, Any]) -> None:
        self.x_component, self.y_component = x, y
        self.x: np.ndarray = raw["x"]
        self.y: np.ndarray = raw["y"]
        self.start: np.ndarray = raw["start"]
        self.attractor: np.ndarray = raw["attractor"].astype(np.int64)
        self.basin_label: np.ndarray = np.array(raw["basin_label"], dtype=str)
        self.attractors: List[Dict[str, Any]] = list(raw["attractors"])
        self.not_settled: int = raw["not_settled"]
        self.unclassified: int = raw["unclassified"]
        self.failed: int = raw["failed"]
        self.names = system.names
        self.options = options
        self._cells(raw)

    def grid(self, column: str = "attractor") -> np.ndarray:
        """A per-cell column (``attractor``, ``basin_label``, ``q``) as a
        ``(len(y), len(x))`` array."""
        return np.asarray(getattr(self, column)).reshape(len(self.y), len(self.x))

    def fractions(self) -> Dict[int, float]:
        """The share of the grid in each attractor's basin, by id."""
        return {int(a["id"]): float(a["fraction"]) for a in self.attractors}

    def __repr__(self) -> str:
        kinds = ", ".join(f"{a['id']}: {a['kind']} ({a['fraction']:.3g})"
                          for a in self.attractors)
        return f"<SystemBasins {self.x_component} × {self.y_component}: {kinds}>"


_RUN = dict(transient=_D["transient"], record=_D["record"], phase=None, gate=False,
            gate_cap=3000, lyapunov=False, threads=None, method=_D["method"],
            rtol=_D["rtol"], atol=_D["atol"], max_steps=_D["max_steps"],
            periodicity_tol=_D["periodicity_tol"], n_max=_D["n_max"])


def _run_options(given: Dict[str, Any]) -> Dict[str, Any]:
    unknown = sorted(set(given) - set(_RUN))
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(unknown)}; known: {', '.join(_RUN)}")
    merged = dict(_RUN, **given)
    return _options(**merged)


def sweep(system: System, param: str, values: Sequence[float], y0: Sequence[float], *,
          mode: str = "independent", direction: str = "up", **options: Any) -> Any:
    """Sweeps the parameter named ``param`` of ``system`` over ``values`` from ``y0``
    (``analysis::param_sweep``): each point a ``transient`` (default 500) and a ``record``
    (default 100) of forcing periods, its stroboscopic points at phase ``phase`` (default
    τ), q = p/n (``periodicity_tol``, ``n_max``) and the label of the one rule.

    - ``mode="independent"``: every point from ``y0``, in parallel on ``threads`` engine
      threads (all cores by default; the result does not depend on it);
    - ``mode="follow"``: a continuation, each point from the final state of the one before,
      in increasing (``direction="up"``) or decreasing (``"down"``) values; ``"both"``
      runs the two and returns a :class:`~wheelrail.SweepPair` (with ``hysteresis()``).

    ``gate=True`` puts every point through the convergence gate (cap ``gate_cap``);
    ``lyapunov=True`` (or a number of periods) computes λ1 from each point's end, which
    the label then uses. A point whose integration fails keeps its error (``errors``, label
    ``failed``). Also ``method``, ``rtol``, ``atol``, ``max_steps``. Returns a
    :class:`SystemSweep`.

    >>> import math, wheelrail as wr
    >>> osc = wr.System(2, lambda t, y, m, p: (y[1], p[0] * math.cos(p[1] * t) - 0.5 * y[1] - y[0]),
    ...                 params={"a": 0.1, "omega": 1.0}, forcing="omega")
    >>> s = osc.sweep("a", [0.1, 0.2], (0.0, 0.0), transient=60, record=8)
    >>> s.q.tolist(), s.points.columns
    (['0/1', '0/1'], ('value', 't', 'phase', 'y0', 'y1'))
    """
    k = _param(system, param, "param")
    vals = _values("values", values)
    opts = _run_options(options)
    if mode == "independent":
        runs = [("independent", vals)]
    elif mode == "follow":
        if direction not in ("up", "down", "both"):
            raise ValueError(f"invalid value `{direction}` for `direction`: must be up, down "
                             "or both")
        up, down = sorted(vals), sorted(vals, reverse=True)
        runs = {"up": [("up", up)], "down": [("down", down)],
                "both": [("up", up), ("down", down)]}[direction]
    else:
        raise ValueError(f"invalid value `{mode}` for `mode`: must be independent or follow")
    y = _y0(system, y0)
    out = [SystemSweep(_native.user_sweep_raw(system._native, k, v, y, d, opts), system,
                       param, d, dict(opts, mode=mode, y0=tuple(y)))
           for d, v in runs]
    return SweepPair(out[0], out[1]) if len(out) == 2 else out[0]


def map(system: System, x: Tuple[str, Sequence[float]], y: Tuple[str, Sequence[float]],
        y0: Sequence[float], **options: Any) -> SystemMap:
    """A two-parameter map of ``system`` (``analysis::param_map::param_map``): ``x`` and
    ``y`` are ``(parameter name, values)``; every cell is an independent point of
    :func:`sweep` from ``y0`` with the same options. Returns a :class:`SystemMap`.

    >>> import math, wheelrail as wr
    >>> osc = wr.System(2, lambda t, y, m, p: (y[1], p[0] * math.cos(p[1] * t) - 0.5 * y[1] - y[0]),
    ...                 params={"a": 0.1, "omega": 1.0}, forcing="omega")
    >>> m = osc.map(("a", [0.1, 0.2]), ("omega", [1.0, 2.0]), (0.0, 0.0), transient=60, record=8)
    >>> m.grid("q").shape, m.fractions()
    ((2, 2), {'0/1': 1.0})
    """
    (xn, xv), (yn, yv) = x, y
    opts = _run_options(options)
    raw = _native.user_map_raw(system._native, _param(system, xn, "x"), _values("x", xv),
                               _param(system, yn, "y"), _values("y", yv), _y0(system, y0), opts)
    return SystemMap(raw, system, xn, yn, opts)


def basins(system: System, x: Tuple[str, Sequence[float]], y: Tuple[str, Sequence[float]],
           y0: Sequence[float], *, match_tol: float = 1e-3, **options: Any) -> SystemBasins:
    """The basins of attraction of ``system`` (``analysis::param_map::basins``): ``x`` and
    ``y`` are ``(state name, values)``, the other components as in ``y0``; every cell is a
    point of :func:`sweep` (at phase ``phase``, default τ) labelled by the attractor it
    reaches (periodic cycles matched within ``match_tol`` relative, aperiodic attractors by
    overlapping boxes). Returns a :class:`SystemBasins`.

    >>> import wheelrail as wr
    >>> well = wr.System(2, lambda t, y, m, p: (y[1], -0.2 * y[1] + y[0] - y[0] ** 3),
    ...                  params={"omega": 1.0}, forcing="omega", names=("x", "v"))
    >>> b = well.basins(("x", [-0.5, 0.5]), ("v", [0.0]), (0.0, 0.0), transient=60, record=8)
    >>> b.grid().tolist(), b.fractions()
    ([[1, 2]], {1: 0.5, 2: 0.5})
    """
    (xn, xv), (yn, yv) = x, y
    for name in (xn, yn):
        if name not in system.names:
            raise ValueError(f"unknown state component `{name}`; known: "
                             f"{', '.join(system.names)}")
    opts = _run_options(options)
    raw = _native.user_basins_raw(system._native, system.names.index(xn), _values("x", xv),
                                  system.names.index(yn), _values("y", yv), _y0(system, y0),
                                  float(match_tol), opts)
    return SystemBasins(raw, system, xn, yn, opts)
