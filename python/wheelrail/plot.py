"""The five diagram types of the paper with matplotlib (an optional dependency:
``pip install matplotlib``): bifurcation diagram, Poincaré map, phase plane, time history
and amplitude spectrum. Each function draws on ``ax`` (a new figure when ``None``) and
returns the Axes, so a notebook shows a Poincaré map in one line::

    wr.plot.poincare(wr.simulate(wr.Model(omega=1.13)))

Axis labels use the paper's notation, as the CLI's figures do.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Union

__all__ = ["bifurcation", "poincare", "phase_plane", "time_history", "spectrum", "label"]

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
