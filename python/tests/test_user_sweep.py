"""A user System through the core's generic sweep, map and basins (issue 16, item 3): the
Rust tests of crates/wheelrail-core/tests/core/param_sweep.rs through Python callables and
numba cfuncs, each against its closed form or published value."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelrail as wr


def oscillator_rhs(t, y, mode, p):
    c, k, a, w, d, r = p
    return (y[1], a * math.cos(w * t) - c * y[1] - k * y[0])


def oscillator_impact(k, direction, mode, t, y, p):
    # The rigid stop x = d with restitution r: v → −r v.
    return (mode, (y[0], -p[5] * y[1])) if direction == "rising" else None


def oscillator(rhs=oscillator_rhs, **values):
    """x'' + c x' + k x = a cos ωt with a rigid stop at x = d, restitution r."""
    p = dict(c=0.1, k=1.0, a=0.5, omega=0.5, d=1.0, r=0.8)
    p.update(values)
    return wr.System(2, rhs, surfaces=[wr.Plane([1.0, 0.0], p["d"])],
                     on_crossing=oscillator_impact, params=p, names=("x", "v"),
                     forcing="omega", impact_surface=(0, "rising"))


def compiled_oscillator_rhs():
    numba = pytest.importorskip("numba")

    @numba.cfunc(wr.RHS_SIGNATURE)
    def rhs(t, y, dy, mode, p):
        dy[0] = y[1]
        dy[1] = p[2] * math.cos(p[3] * t) - p[0] * y[1] - p[1] * y[0]

    return rhs


def grazing_sweep(system):
    # The non-impacting orbit grazes the stop at A_gr = d sqrt((k − ω²)² + (cω)²) =
    # 0.751665 at ω = 0.5, k = 1, c = 0.1, d = 1 (known-values.md). Followed up in A from
    # its exact state at 0.81 A_gr (the free transient of each step, at frequency 2ω, is in
    # antiphase with the forced peak and never reaches the stop below A_gr).
    c, k, w = 0.1, 1.0, 0.5
    a_gr = math.sqrt((k - w * w) ** 2 + (c * w) ** 2)
    assert a_gr == pytest.approx(0.751665, abs=1e-6)
    values = [a_gr * (0.81 + 0.04 * i) for i in range(10)]
    phi = math.atan2(c * w, k - w * w)
    x0 = values[0] / a_gr
    start = (x0 * math.cos(phi), x0 * w * math.sin(phi))
    s = system.sweep("a", values, start, mode="follow", transient=150, record=20)
    return s, np.array(values), a_gr


def check_grazing(s, values, a_gr):
    below = values < a_gr
    assert (s.q[below] == "0/1").all(), s.q
    assert (s.summary["impacts_per_period"][below] == 0).all()
    assert (s.summary["impacts_per_period"][~below] > 0).all(), s.summary["impacts_per_period"]
    assert not (s.q[~below] == "0/1").any()
    last = int(np.flatnonzero(s.q == "0/1").max())
    assert values[last] < a_gr < values[last + 1]
    assert s.points.columns == ("value", "t", "phase", "x", "v")
    assert s.direction == "up" and (np.diff(s.values) > 0).all()


def test_impact_oscillator_sweep_changes_label_at_the_grazing_amplitude():
    check_grazing(*grazing_sweep(oscillator()))


def test_impact_oscillator_sweep_from_a_numba_cfunc_is_the_python_one():
    compiled = oscillator(compiled_oscillator_rhs())
    assert compiled.compiled
    s, values, a_gr = grazing_sweep(compiled)
    check_grazing(s, values, a_gr)
    p, _, _ = grazing_sweep(oscillator())
    assert (s.q == p.q).all()
    assert np.abs(s.final_state - p.final_state).max() < 1e-9


def ball_surface(t, y, p):
    return y[0] - p[0] * math.sin(t)  # the table at Γ sin t


def ball_reset(k, direction, mode, t, y, p):
    gamma, e = p[0], p[1]
    if direction != "falling":
        return None
    w = gamma * math.cos(t)
    return (mode, (gamma * math.sin(t), w - e * (y[1] - w)))


def test_bouncing_ball_sweep_doubles_its_period_within_one_spacing_of_gamma_pd():
    # Γ_PD = sqrt((π(1−e)/(1+e))² + (2(1+e²)/(1+e)²)²) = 1.526824 at e = 0.5 (Holmes 1982,
    # J. Sound Vib. 84; known-values.md).
    e = 0.5
    g1 = math.pi * (1 - e) / (1 + e)
    gpd = math.sqrt(g1 ** 2 + (2 * (1 + e * e) / (1 + e) ** 2) ** 2)
    assert gpd == pytest.approx(1.526824, abs=1e-6)
    values = [f * gpd for f in (0.90, 0.94, 0.98, 1.02, 1.04)]
    gamma = values[0]
    ball = wr.System(2, lambda t, y, m, p: (y[1], -1.0), surfaces=[ball_surface],
                     on_crossing=ball_reset, params={"gamma": gamma, "e": e, "omega": 1.0},
                     forcing="omega", impact_surface=(0, "falling"))
    # Take-off at the impact phase φ (Γ cos φ = π(1−e)/(1+e)) with velocity π, run to
    # t = 2π: the period-1 orbit's state at phase 0.
    phi = math.acos(g1 / gamma)
    tr = ball.integrate((gamma * math.sin(phi), math.pi), 2 * math.pi, t0=phi)
    s = ball.sweep("gamma", values, tr.final_state, mode="follow", transient=2000, record=16)
    assert s.q.tolist() == ["1/1", "1/1", "1/1", "2/2", "2/2"]


def duffing(t, y, mode, p):
    d, b, g, w = p
    return (y[1], g * math.cos(w * t) - d * y[1] - y[0] - b * y[0] ** 3)


def test_follow_up_and_down_differ_across_the_duffing_hysteresis():
    # x'' + 0.1x' + x + 0.3x³ = 0.5 cos ωt: by harmonic balance its folds lie at ω ≈ 1.33
    # and 1.71, with amplitudes 0.41 (small) and 2.48 (large) at ω = 1.5.
    system = wr.System(2, duffing, params={"delta": 0.1, "beta": 0.3, "gamma": 0.5,
                                           "omega": 1.0}, forcing="omega")
    values = [1.0 + 0.1 * i for i in range(11)]
    both = system.sweep("omega", values, (0.0, 0.0), mode="follow", direction="both",
                        transient=200, record=10)
    up, down = both.up, both.down.final_state[::-1]
    amp = lambda y, w: np.hypot(y[:, 0], y[:, 1] / w)  # noqa: E731
    w = np.array(values)
    a_up, a_down = amp(up.final_state, w), amp(down, w)
    band = (w >= 1.35) & (w <= 1.65)
    outside = (w < 1.25) | (w > 1.75)
    assert (a_up[band] > 1.5).all() and (a_down[band] < 0.8).all(), (a_up, a_down)
    assert np.abs(a_up[outside] - a_down[outside]).max() < 1e-6
    assert [row[3] for row in both.hysteresis()] == [False] * 11  # every label is 0/1


def test_the_gate_confirms_the_linear_orbit_with_its_closed_form_multiplier():
    # Away from the stop the multipliers are exp(λ± T), |μ| = exp(−cT/2).
    s = oscillator().sweep("a", [0.2, 0.4], (0.0, 0.0), transient=200, record=40, gate=True,
                           gate_cap=400, threads=2)
    assert s.gated_label == ["0/1", "0/1"]
    assert np.allclose(s.modulus_max, math.exp(-0.1 * (4 * math.pi) / 2), atol=1e-6)
    assert all(c == "confirmed" for c in s.convergence), s.convergence


def test_a_map_labels_the_cells_below_grazing_as_non_impacting():
    # Below A_gr(ω) (0.751665 at ω = 0.5, 1.258968 at ω = 1.5) every cell is 0/1.
    m = oscillator().map(("a", [0.2, 0.3, 0.4]), ("omega", [0.5, 1.5]), (0.0, 0.0),
                         transient=200, record=10)
    assert m.grid("q").shape == (2, 3)
    assert m.fractions() == {"0/1": 1.0}
    # The cell (a = 0.4, ω = 1.5) is the sweep's point there.
    s = oscillator(omega=1.5).sweep("a", [0.4], (0.0, 0.0), transient=200, record=10)
    assert np.array_equal(m.final_state[5], s.final_state[0])


def test_double_well_basins_are_two_equal_halves():
    # The unforced double well x'' + 0.2x' − x + x³ = 0: the map (x, v) → (−x, −v) exchanges
    # the basins of (±1, 0), so a grid symmetric under it splits exactly in half.
    well = wr.System(2, lambda t, y, m, p: (y[1], -0.2 * y[1] + y[0] - y[0] ** 3),
                     params={"omega": 1.0}, forcing="omega", names=("x", "v"))
    xs = [-1.3, -0.7, -0.2, 0.2, 0.7, 1.3]
    b = well.basins(("x", xs), ("v", [0.9 * x for x in xs]), (0.0, 0.0), transient=60,
                    record=8)
    assert b.fractions() == {1: 0.5, 2: 0.5}
    ids = b.attractor
    assert (ids > 0).all() and (ids != ids[::-1]).all()
    assert sorted(round(abs(float(a["cycle"][0][0])), 6) for a in b.attractors) == [1.0, 1.0]
    assert b.grid().shape == (6, 6) and b.not_settled == b.failed == 0


def test_bad_inputs_are_refused_with_the_value_and_the_rule():
    osc = oscillator()
    with pytest.raises(ValueError, match="unknown parameter `b`"):
        osc.sweep("b", [0.1], (0.0, 0.0))
    with pytest.raises(ValueError, match="`values`"):
        osc.sweep("a", [], (0.0, 0.0))
    with pytest.raises(ValueError, match=r"values\[1\]"):
        osc.sweep("a", [0.1, float("nan")], (0.0, 0.0))
    with pytest.raises(ValueError, match="invalid value -1 for `omega`"):
        osc.sweep("omega", [1.0, -1.0], (0.0, 0.0))
    with pytest.raises(ValueError, match="`mode`"):
        osc.sweep("a", [0.1], (0.0, 0.0), mode="sideways")
    with pytest.raises(ValueError, match="y0 has 3 components"):
        osc.sweep("a", [0.1], (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="`record`"):
        osc.sweep("a", [0.1], (0.0, 0.0), record=1)
    with pytest.raises(ValueError, match="must differ"):
        osc.map(("a", [0.1]), ("a", [0.2]), (0.0, 0.0))
    with pytest.raises(ValueError, match="unknown state component `z`"):
        osc.basins(("x", [0.1]), ("z", [0.2]), (0.0, 0.0))
    with pytest.raises(ValueError, match="periodically forced"):
        wr.System(1, lambda t, y, m, p: (-y[0],), params={"k": 1.0}).sweep("k", [1.0], (0.0,))
    with pytest.raises(TypeError, match="unknown option"):
        osc.sweep("a", [0.1], (0.0, 0.0), transients=3)


def test_an_exception_in_a_callback_is_raised_by_the_sweep():
    def rhs(t, y, mode, p):
        raise ZeroDivisionError("inside rhs")

    system = wr.System(1, rhs, params={"omega": 1.0}, forcing="omega")
    with pytest.raises(ZeroDivisionError, match="inside rhs"):
        system.sweep("omega", [1.0, 2.0], (0.0,), transient=2, record=2)


def test_bouncing_ball_period_doubling_curve_lies_on_the_closed_form():
    # Located in Γ at e = 0.5 and continued in (Γ, e): every point of the curve satisfies
    # Γ = Γ_PD(e) = sqrt((π(1−e)/(1+e))² + (2(1+e²)/(1+e)²)²) (Holmes 1982).
    def gamma_pd(e):
        return math.sqrt((math.pi * (1 - e) / (1 + e)) ** 2 + (2 * (1 + e * e) / (1 + e) ** 2) ** 2)

    e = 0.5
    g1 = math.pi * (1 - e) / (1 + e)
    gamma = 1.3 * g1
    ball = wr.System(2, lambda t, y, m, p: (y[1], -1.0), surfaces=[ball_surface],
                     on_crossing=ball_reset, params={"gamma": gamma, "e": e, "omega": 1.0},
                     forcing="omega", impact_surface=(0, "falling"))
    phi = math.acos(g1 / gamma)
    start = (gamma * math.sin(phi) + math.pi - 0.5, math.pi - 1.0)
    c = ball.continuation("gamma", gamma, 2.0, start, phase=phi + 1.0, map_rtol=1e-12,
                          map_atol=1e-15)
    pd = [b for b in c.bifurcations if b.kind == "period-doubling"]
    assert len(pd) == 1
    curve = ball.two_param(pd[0], "e", (0.5, 0.6))
    assert curve.kind == "period-doubling" and curve.points.columns[:4] == ("gamma", "e", "y0", "y1")
    pts = curve.points
    assert len(pts) >= 3 and pts["e"].max() > 0.55, curve.end
    err = max(abs(g - gamma_pd(x)) for g, x in zip(pts["gamma"], pts["e"]))
    assert err < 1e-7, err
    assert curve.multipliers.shape == (len(pts), 2)
    # The critical multiplier is −1 along the curve.
    assert np.abs(curve.multipliers.real.min(axis=1) + 1.0).max() < 1e-6


def test_a_user_sweep_draws_its_bifurcation_diagram_by_state_name():
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    s = oscillator().sweep("a", [0.2, 0.4], (0.0, 0.0), transient=50, record=5)
    ax = s.plot(y="v")
    assert ax.get_xlabel() == "a" and ax.get_ylabel() == "v"
    assert len(ax.collections[0].get_offsets()) == len(s.points)


@pytest.mark.parametrize("dim", (4, 12))
def test_a_chain_sweep_ends_on_its_closed_form_orbit_at_each_size(dim):
    # The chain of test_user_sizes.py (numba cfuncs): below grazing (a < d/|H₁|) it is
    # linear, so each point of a gated sweep from the exact orbit ends on x(t) = Re(a H e^{iωt})
    # at phase 0, with q = 0/1 confirmed by shooting; a size computed at the wrong dimension
    # fails this.
    sizes = pytest.importorskip("test_user_sizes")
    n = dim // 2
    a_gr = sizes.GAP / abs(sizes.receptance(n)[0])
    values = [0.3 * a_gr, 0.5 * a_gr]
    system = sizes.chain(dim, values[0])
    s = system.sweep("a", values, sizes.linear_orbit(n, values[0]), mode="follow",
                     transient=150, record=12, gate=True, gate_cap=300)
    assert s.final_state.shape == (2, dim) and s.points.shape[1] == dim + 3
    for k, a in enumerate(values):
        assert np.abs(s.final_state[k] - sizes.linear_orbit(n, a)).max() < 1e-7
    assert s.q.tolist() == ["0/1", "0/1"] and s.gated_label == ["0/1", "0/1"]


def test_ctrl_c_stops_a_long_user_sweep_cleanly():
    # 64 independent points of 100 000 periods each of a compiled system take minutes; an
    # interrupt after 0.5 s must stop the sweep once the points already running finish.
    import _thread
    import threading
    import time

    system = oscillator(rhs=compiled_oscillator_rhs())
    values = [0.3 + 0.001 * i for i in range(64)]
    timer = threading.Timer(0.5, _thread.interrupt_main)
    started = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        system.sweep("a", values, (0.0, 0.0), transient=100000, record=2, threads=2)
    elapsed = time.perf_counter() - started
    timer.cancel()
    assert elapsed < 20.0, elapsed
    # The interpreter and the package still work.
    assert system.sweep("a", [0.3, 0.4], (0.0, 0.0), transient=5, record=2).values.shape == (2,)
