"""The five diagram types of the paper with matplotlib (an optional dependency:
``pip install matplotlib``): bifurcation diagram, Poincaré map, phase plane, time history
and amplitude spectrum; and for stability, the branch diagram of a continuation and the
Floquet multipliers against the unit circle. Each function draws on ``ax`` (a new figure
when ``None``) and returns the Axes, so a notebook shows a Poincaré map in one line::

    wr.plot.poincare(wr.simulate(wr.Model(omega=1.13)))

Axis labels use the paper's notation, as the CLI's figures do.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Union

import numpy as np

__all__ = ["bifurcation", "poincare", "phase_plane", "time_history", "spectrum", "branch",
           "multipliers", "label"]

_LABELS = {
    "v1": "ẋ₁ (wheelset velocity)",
    "x1": "x₁ (wheelset displacement)",
    "v2": "ẋ₂ (bogie velocity)",
    "x2": "x₂ (bogie displacement)",
    "phase": "phase ωt + τ (mod 2π)",
    "t": "t (dimensionless time)",
    "omega": "ω",
    "mu_k22": "μₖ₂₂",
    "mu_k21": "μₖ₂₁",
    "mu_k3": "μₖ₃",
    "mu_c2": "μ_c2",
    "mu_c3": "μ_c3",
    "mu_m": "μₘ",
    "zeta": "ζ",
    "tau": "τ",
    "max_modulus": "largest |μ| (Floquet multiplier)",
}


def label(name: str) -> str:
    """The axis label of a coordinate or parameter name, in the paper's notation.

    >>> label("v1")
    'ẋ₁ (wheelset velocity)'
    >>> label("b")
    'b'
    """
    return _LABELS.get(name, name)


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError(
            "wheelrail.plot needs matplotlib, an optional dependency: pip install matplotlib"
        ) from None
    _, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    return ax


def _title(sim: Any) -> str:
    m = sim.model
    return f"ω = {m.omega:g}, μk22 = {m.mu_k22:g}, ζ = {m.zeta:g}"


def poincare(sim: Any, x: str = "phase", y: str = "v1", ax: Any = None,
             zoom: Optional[Sequence[float]] = None, **scatter: Any) -> Any:
    """The Poincaré map of a :class:`~wheelrail.Simulation`: its section points (the impact
    map by default: phase against impact velocity), as dots. ``zoom=(x0, x1, y0, y1)``
    limits the axes to a partial enlargement. Returns the Axes.

    >>> import wheelrail as wr
    >>> ax = wr.plot.poincare(wr.simulate(transient=20, record=5))
    >>> ax.get_ylabel()
    'ẋ₁ (wheelset velocity)'
    """
    ax = _axes(ax)
    table = sim.section
    style = dict(s=4, color="k", linewidths=0)
    style.update(scatter)
    ax.scatter(table[x], table[y], **style)
    ax.set_xlabel(label(x))
    ax.set_ylabel(label(y))
    ax.set_title(f"Poincaré map, {_title(sim)}")
    if zoom is not None:
        x0, x1, y0, y1 = zoom
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    return ax


def phase_plane(sim: Any, x: str = "x1", y: str = "v1", ax: Any = None, **line: Any) -> Any:
    """The phase plane of a :class:`~wheelrail.Simulation`'s time series over the recorded
    window (x1 against v1 by default; ``x="x2", y="v2"`` for the bogie). Returns the Axes.

    >>> import wheelrail as wr
    >>> ax = wr.plot.phase_plane(wr.simulate(transient=20, record=5), x="x2", y="v2")
    >>> ax.get_ylabel()
    'ẋ₂ (bogie velocity)'
    """
    ax = _axes(ax)
    ts = sim.timeseries
    style = dict(lw=0.6, color="k")
    style.update(line)
    ax.plot(ts[x], ts[y], **style)
    if x == "x1" and "b" in sim.model.params:
        ax.axvline(sim.model.b, color="0.6", lw=0.8, ls="--", label="x₁ = b (rail)")
        ax.legend(loc="best", fontsize="small")
    ax.set_xlabel(label(x))
    ax.set_ylabel(label(y))
    ax.set_title(f"Phase plane, {_title(sim)}")
    return ax


def time_history(sim: Any, y: str = "x1", ax: Any = None, periods: Optional[float] = None,
                 **line: Any) -> Any:
    """The time history of one coordinate of a :class:`~wheelrail.Simulation` (x1 by
    default), over the recorded window or its first ``periods`` forcing periods. Returns the
    Axes.

    >>> import wheelrail as wr
    >>> ax = wr.plot.time_history(wr.simulate(transient=20, record=5), periods=2)
    >>> ax.get_xlabel()
    't (dimensionless time)'
    """
    ax = _axes(ax)
    ts = sim.timeseries
    t, v = ts["t"], ts[y]
    if periods is not None:
        keep = t <= t[0] + periods * sim.period if len(t) else t
        t, v = t[keep], v[keep]
    style = dict(lw=0.8, color="k")
    style.update(line)
    ax.plot(t, v, **style)
    ax.set_xlabel(label("t"))
    ax.set_ylabel(label(y))
    ax.set_title(f"Time history, {_title(sim)}")
    return ax


def spectrum(sim: Any, y: str = "x1", ax: Any = None, peaks: int = 6,
             omega_max: Optional[float] = None, **line: Any) -> Any:
    """The amplitude spectrum of one coordinate of a :class:`~wheelrail.Simulation` (x1 by
    default; Hann window, one-sided amplitude) up to ``omega_max`` (default 6ω, the low
    harmonics the paper's frequency-domain diagrams show), with the ``peaks`` strongest
    peaks of x1 marked. Returns the Axes.

    >>> import wheelrail as wr
    >>> ax = wr.plot.spectrum(wr.simulate(transient=20, record=20))
    >>> ax.get_xlabel()
    'angular frequency (rad per unit t)'
    """
    ax = _axes(ax)
    if sim.spectrum is None:
        raise ValueError("this run has no spectrum (fewer than 8 time samples)")
    sp = sim.spectrum
    w = sp["omega"]
    top = omega_max if omega_max is not None else min(6.0 * sim.model.omega, float(w[-1]))
    style = dict(lw=0.8, color="k")
    style.update(line)
    ax.plot(w, sp[y], **style)
    if y == "x1" and peaks > 0 and len(sim.peaks):
        pk = sim.peaks.array[:peaks]
        inside = pk[:, 0] <= top
        ax.plot(pk[inside, 0], pk[inside, 1], "o", mfc="none", color="tab:red", ms=5)
        for wk, ak in pk[inside]:
            ax.annotate(f"{wk:.4f}", (wk, ak), textcoords="offset points", xytext=(3, 3),
                        fontsize="x-small")
    ax.set_xlim(0.0, top)
    ax.set_xlabel("angular frequency (rad per unit t)")
    ax.set_ylabel(f"amplitude of {label(y).split(' ')[0]}")
    ax.set_title(f"Amplitude spectrum, {_title(sim)}")
    return ax


def bifurcation(sweeps: Union[Any, Sequence[Any]], y: Optional[str] = None, ax: Any = None,
                labels: Optional[Sequence[str]] = None, **scatter: Any) -> Any:
    """The bifurcation diagram of one :class:`~wheelrail.Sweep` (or several, overlaid, e.g.
    both continuation directions): every recorded section point's ``y`` (default the
    sweep's ordinate) against the parameter value. Returns the Axes.

    >>> import wheelrail as wr
    >>> ax = wr.plot.bifurcation(wr.sweep("omega", 1.15, 1.14, 2, transient=50, record=5))
    >>> ax.get_ylabel()
    'ẋ₁ (wheelset velocity)'
    """
    ax = _axes(ax)
    items = list(sweeps) if isinstance(sweeps, (list, tuple)) else [sweeps]
    colors = ["k", "tab:red", "tab:blue", "tab:green"]
    for i, s in enumerate(items):
        col = y or s.ordinate
        style = dict(s=2.0, color=colors[i % len(colors)], linewidths=0)
        style.update(scatter)
        name = labels[i] if labels is not None else None
        ax.scatter(s.points["value"], s.points[col], label=name, **style)
    first = items[0]
    ax.set_xlabel(label(first.param))
    ax.set_ylabel(label(y or first.ordinate))
    ax.set_title(f"Bifurcation diagram over {label(first.param)}")
    if labels is not None:
        ax.legend(loc="best", markerscale=6, fontsize="small")
    return ax


_BIFURCATION_STYLE = {
    "neimark-sacker": ("o", "tab:red", "Neimark-Sacker"),
    "period-doubling": ("s", "tab:blue", "period doubling"),
    "fold": ("^", "tab:green", "fold"),
    "branch-point": ("D", "tab:purple", "branch point"),
    "grazing": ("X", "tab:orange", "grazing"),
}
_BRANCH_COLORS = ["k", "tab:blue", "tab:green", "tab:purple", "tab:brown"]
_STATE_INDEX = {"x1": 0, "v1": 1, "x2": 2, "v2": 3}


def _branches(obj: Any) -> list:
    if hasattr(obj, "branches"):
        return list(obj.branches)
    if isinstance(obj, (list, tuple)):
        return list(obj)
    return [obj]


def _ordinate(y: str, state: Any, moduli: Any, names: tuple = tuple(_STATE_INDEX)) -> Any:
    if y == "max_modulus":
        return moduli
    if y not in names:
        raise ValueError(f"unknown ordinate `{y}`; known: {', '.join(names)}, max_modulus")
    return state[..., names.index(y)]


def _branch_nodes(b: Any, y: str, section: str) -> tuple:
    """The points of a branch in order, as (values, ordinates (k, m), stability), with
    each located bifurcation inserted between its neighbours as a junction (stability
    ``None``), so that the line style changes exactly there. ``m`` is 1 on the
    stroboscopic section and the number of impacts per period on the impact section (NaN
    where a point has fewer)."""

    # The state names of the branch (a user System's, or the model's x1, v1, x2, v2).
    names = tuple(getattr(b, "names", tuple(_STATE_INDEX)))
    if section == "strobe":
        ys = np.asarray(_ordinate(y, b.states, b.points["mu1_abs"], names),
                        dtype=float)[:, None]
    elif section == "impact":
        if y not in names:
            raise ValueError(f"unknown ordinate `{y}` on the impact section; known: "
                             f"{', '.join(names)}")
        imp = b.impact_points
        idx = imp["point"].astype(int)
        width = max(1, int(np.bincount(idx, minlength=len(b)).max()) if len(idx) else 1)
        ys = np.full((len(b), width), np.nan)
        count = np.zeros(len(b), dtype=int)
        for i, v in zip(idx, imp[y]):
            ys[i, count[i]] = v
            count[i] += 1
    else:
        raise ValueError(f"unknown section `{section}`; known: strobe, impact")
    cuts: dict = {}
    for bf in b.bifurcations:
        cuts.setdefault(bf.between[0], []).append(bf)
    xs, rows, stable, marks = [], [], [], []
    for i in range(len(b)):
        xs.append(float(b.values[i]))
        rows.append(ys[i])
        stable.append(bool(b.stable[i]))
        for bf in cuts.get(i, []) if i + 1 < len(b) else []:
            if section == "strobe":
                yb = np.array([float(_ordinate(y, bf.state, bf.floquet.moduli[0], names))])
            else:
                at = bf.impact_states()[y]
                yb = np.full(ys.shape[1], np.nan)
                yb[: min(len(at), len(yb))] = at[: len(yb)]
            xs.append(bf.value)
            rows.append(yb)
            stable.append(None)
            marks.append((bf, yb))
    return np.array(xs), np.array(rows), stable, marks


def _segments(nodes: list) -> list:
    """Runs of equal stability (stable, [(x, y), …]); a junction (stability None) ends one
    run and starts the next; a change of stability without a junction switches halfway."""
    segments, current, state = [], [], None
    for node in nodes:
        st = node[2]
        if st is None:
            current.append(node)
            segments.append((state, current))
            current, state = [node], None
        elif state is None or st == state:
            current.append(node)
            state = st
        else:
            segments.append((state, current + [node]))
            current, state = [current[-1], node], st
    if current:
        segments.append((state, current))
    return [(st, seg) for st, seg in segments if len(seg) >= 2]


def branch(continued: Any, y: str = "x1", ax: Any = None, section: str = "strobe",
           legend: bool = True, **line: Any) -> Any:
    """The branch diagram of a :class:`~wheelrail.Continuation` (every branch), a
    :class:`~wheelrail.Branch` or a list of them, against the parameter: stable orbits
    solid, unstable dashed, the located bifurcation points marked by type (the line changes
    style at them). ``y`` is a state coordinate (``x1``, ``v1``, ``x2``, ``v2``) of each
    orbit on the ``section``: ``strobe`` (the stroboscopic section the orbits are computed
    on) or ``impact`` (the impact map of the paper's diagrams: one line per impact in a
    period, to draw over a sweep's bifurcation diagram); on the stroboscopic section also
    ``max_modulus``, the largest |μ|. Returns the Axes.

    >>> import wheelrail as wr
    >>> c = wr.continuation(wr.Model(), "omega", 1.15, 1.08, transient=300, method="dp5")
    >>> ax = wr.plot.branch(c)
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('ω', 'x₁ (wheelset displacement)')
    """
    ax = _axes(ax)
    items = _branches(continued)
    seen = set()
    for k, b in enumerate(items):
        color = _BRANCH_COLORS[k % len(_BRANCH_COLORS)]
        xs, rows, stable, marks = _branch_nodes(b, y, section)
        for col in range(rows.shape[1]):
            nodes = [(x, r[col], st) for x, r, st in zip(xs, rows, stable)]
            for st, seg in _segments(nodes):
                style = dict(color=color, lw=1.2, ls="-" if st else "--")
                style.update(line)
                key = (k, bool(st))
                name = None
                if key not in seen:
                    seen.add(key)
                    kind = "stable" if st else "unstable"
                    name = f"{b.name}, {kind}" if len(items) > 1 else kind
                ax.plot([n[0] for n in seg], [n[1] for n in seg], label=name, **style)
        for bf, yb in marks:
            marker, mcolor, what = _BIFURCATION_STYLE[bf.kind]
            ax.plot([bf.value] * len(yb), yb, marker=marker, color=mcolor, ms=7, ls="none",
                    mfc="none", mew=1.5, label=None if bf.kind in seen else what, zorder=5)
            seen.add(bf.kind)
        for bf in b.bifurcations:
            if all(bf is not m[0] for m in marks):  # at a branch end: no junction
                marker, mcolor, what = _BIFURCATION_STYLE[bf.kind]
                yb = (_ordinate(y, bf.state, bf.floquet.moduli[0],
                                tuple(getattr(b, "names", tuple(_STATE_INDEX))))
                      if section == "strobe" else bf.impact_states()[y])
                ax.plot([bf.value] * len(np.atleast_1d(yb)), np.atleast_1d(yb), marker=marker,
                        color=mcolor, ms=7, ls="none", mfc="none", mew=1.5,
                        label=None if bf.kind in seen else what, zorder=5)
                seen.add(bf.kind)
    if y == "max_modulus":
        ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    first = items[0]
    ax.set_xlabel(label(first.param))
    ax.set_ylabel(label(y))
    where = {"strobe": " (stroboscopic section)", "impact": " (impact section)"}[section]
    ax.set_title(f"Continuation in {label(first.param)}"
                 + ("" if y == "max_modulus" else where))
    if legend:
        ax.legend(loc="best", fontsize="small")
    return ax


def multipliers(obj: Any, ax: Any = None, cmap: str = "viridis", **scatter: Any) -> Any:
    """The Floquet multipliers in the complex plane with the unit circle: of an
    :class:`~wheelrail.Orbit`, a :class:`~wheelrail.Floquet` or a
    :class:`~wheelrail.Bifurcation` (as points), or of every point of a
    :class:`~wheelrail.Branch` or :class:`~wheelrail.Continuation` (coloured by the
    parameter, the critical multipliers of the located bifurcations marked). A multiplier
    outside the circle is an unstable direction. Returns the Axes.

    >>> import wheelrail as wr
    >>> o = wr.orbit(wr.Model(omega=1.15), transient=300, record=20, method="dp5")
    >>> ax = wr.plot.multipliers(o)
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('Re μ', 'Im μ')
    """

    ax = _axes(ax)
    theta = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(theta), np.sin(theta), color="0.5", lw=0.8, label="unit circle")
    ax.axhline(0.0, color="0.85", lw=0.6, zorder=0)
    ax.axvline(0.0, color="0.85", lw=0.6, zorder=0)
    title = "Floquet multipliers"
    if hasattr(obj, "branches") or (hasattr(obj, "bifurcations") and hasattr(obj, "points")):
        items = _branches(obj)
        values = np.concatenate([b.values for b in items])
        mus = np.concatenate([b.multipliers for b in items])
        style = dict(s=10, linewidths=0)
        style.update(scatter)
        sc = ax.scatter(mus.real.ravel(), mus.imag.ravel(), c=np.repeat(values, mus.shape[1]),
                        cmap=cmap, **style)
        ax.figure.colorbar(sc, ax=ax, label=label(items[0].param))
        seen = set()
        for b in items:
            for bf in b.bifurcations:
                marker, color, what = _BIFURCATION_STYLE[bf.kind]
                # The critical multipliers: those nearest the unit circle.
                m = bf.floquet.multipliers
                dist = np.abs(bf.floquet.moduli - 1.0)
                m = m[dist <= dist.min() + 1e-6]
                ax.plot(m.real, m.imag, marker=marker, color=color, ls="none", mfc="none",
                        mew=1.5, ms=7, label=None if bf.kind in seen else what, zorder=5)
                seen.add(bf.kind)
        title += f" along the branch in {label(items[0].param)}"
    else:
        floquet = getattr(obj, "floquet", obj)
        m = floquet.multipliers
        style = dict(s=30, color="k", zorder=4)
        style.update(scatter)
        ax.scatter(m.real, m.imag, label="μ", **style)
        model = getattr(obj, "model", None)
        if model is not None:
            title += f", ω = {model.omega:g}"
        if hasattr(obj, "q"):
            title += f", q = {obj.q}"
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("Re μ")
    ax.set_ylabel("Im μ")
    ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return ax
