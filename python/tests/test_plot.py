"""The five diagrams draw what they say, with the paper's axis labels."""

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")

import wheelrail as wr  # noqa: E402


@pytest.fixture(scope="module")
def sim():
    return wr.simulate(wr.Model(omega=1.13), transient=100, record=30)


def test_poincare_map_shows_every_section_point(sim):
    ax = wr.plot.poincare(sim)
    offsets = ax.collections[0].get_offsets()
    assert np.array_equal(np.asarray(offsets), sim.section.array[:, [1, 3]])
    assert ax.get_xlabel() == "phase ωt + τ (mod 2π)"
    zoomed = wr.plot.poincare(sim, x="x2", y="v2", zoom=(0.1, 0.2, -0.5, 0.5))
    assert zoomed.get_xlim() == (0.1, 0.2) and zoomed.get_ylabel() == "ẋ₂ (bogie velocity)"


def test_phase_plane_time_history_and_spectrum(sim):
    ax = wr.plot.phase_plane(sim)
    x, y = ax.lines[0].get_data()
    assert np.array_equal(x, sim.timeseries["x1"]) and np.array_equal(y, sim.timeseries["v1"])
    ax = wr.plot.time_history(sim, y="x2", periods=3)
    t, _ = ax.lines[0].get_data()
    assert t[-1] <= t[0] + 3 * sim.period + 1e-12 and ax.get_ylabel().startswith("x₂")
    ax = wr.plot.spectrum(sim)
    assert ax.get_xlim()[1] == pytest.approx(6 * sim.model.omega)
    w, a = ax.lines[0].get_data()
    assert np.array_equal(a, sim.spectrum["x1"])
    with pytest.raises(ValueError, match="unknown diagram"):
        sim.plot("histogram")


def test_bifurcation_overlays_both_directions():
    both = wr.sweep("omega", 1.14, 1.15, 3, follow="both", transient=60, record=5)
    ax = both.plot()
    assert len(ax.collections) == 2
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["sweep up", "sweep down"]
    pts = np.asarray(ax.collections[0].get_offsets())
    assert np.array_equal(pts, both.up.points.array[:, [0, 4]])


def test_unknown_column_names_the_columns(sim):
    with pytest.raises(KeyError, match="unknown column `v3`; columns: t, phase"):
        wr.plot.poincare(sim, y="v3")


@pytest.fixture(scope="module")
def continued():
    return wr.continuation(wr.Model(), "omega", 1.15, 1.08, transient=300, record=20,
                           method="dp5")


def test_branch_diagram_draws_stable_solid_unstable_dashed_and_marks_bifurcations(continued):
    ax = wr.plot.branch(continued)
    b = continued.main
    solid = [ln for ln in ax.lines if ln.get_linestyle() == "-"]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    # Stable above the first Neimark-Sacker point and below the second, unstable between.
    assert len(solid) == 2 and len(dashed) == 1
    ns1, ns2 = continued.bifurcations
    x, y = dashed[0].get_data()
    # The unstable part runs exactly from one located point to the other.
    assert (x[0], x[-1]) == (ns1.value, ns2.value) and (y[0], y[-1]) == (ns1.state[0],
                                                                         ns2.state[0])
    inner = np.asarray(x[1:-1])
    assert np.array_equal(inner, b.values[~b.stable])
    # Every branch point is drawn once (the junctions are shared), and both points marked.
    drawn = np.concatenate([ln.get_data()[0] for ln in solid + dashed])
    assert set(b.values) <= set(drawn)
    markers = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert [(m.get_data()[0][0]) for m in markers] == [ns1.value, ns2.value]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["stable", "unstable", "Neimark-Sacker"]
    assert ax.get_xlabel() == "ω"
    ax = continued.plot(y="max_modulus")
    assert ax.get_ylabel() == "largest |μ| (Floquet multiplier)"
    with pytest.raises(ValueError, match="unknown ordinate `x3`"):
        wr.plot.branch(continued, y="x3")


def test_multiplier_plot_shows_the_unit_circle_and_the_multipliers(continued):
    o = continued.start_orbit
    ax = wr.plot.multipliers(o)
    circle = ax.lines[0]
    x, y = circle.get_data()
    assert np.allclose(np.hypot(x, y), 1.0)
    pts = np.asarray(ax.collections[0].get_offsets())
    assert np.array_equal(pts[:, 0], o.multipliers.real)
    assert np.array_equal(pts[:, 1], o.multipliers.imag)
    assert "q = 1/1" in ax.get_title()
    # Along a branch: every point's four multipliers, coloured by ω; the critical pairs of
    # the two Neimark-Sacker points on the circle.
    ax = wr.plot.multipliers(continued)
    assert len(ax.collections[0].get_offsets()) == 4 * len(continued.main)
    marked = [ln for ln in ax.lines if ln.get_marker() == "o"]
    for ln in marked:
        mx, my = ln.get_data()
        assert len(mx) == 2 and np.allclose(np.hypot(mx, my), 1.0, atol=1e-6)


def test_branch_on_the_impact_section_runs_through_the_impacts(continued):
    ax = wr.plot.branch(continued, y="v1", section="impact")
    b = continued.main
    lines = [ln for ln in ax.lines if ln.get_linestyle() in ("-", "--")]
    drawn = {(float(x), float(y)) for ln in lines for x, y in zip(*ln.get_data())}
    # Every impact of every branch point (one per period on the 1/1 branch) is drawn.
    assert len(b.impact_points) == len(b)
    for i, v in zip(b.impact_points["point"].astype(int), b.impact_points["v1"]):
        assert (float(b.values[i]), float(v)) in drawn
    # The Neimark-Sacker points sit at their own impact states (one map at the point).
    for bf in continued.bifurcations:
        imp = bf.impact_states()
        assert len(imp) == 1 and abs(imp["x1"][0] - wr.Model().b) < 1e-12
        assert (bf.value, float(imp["v1"][0])) in drawn
    assert ax.get_title() == "Continuation in ω (impact section)"
    with pytest.raises(ValueError, match="unknown section `poincare`"):
        wr.plot.branch(continued, section="poincare")
    with pytest.raises(ValueError, match="unknown ordinate `max_modulus` on the impact section"):
        wr.plot.branch(continued, y="max_modulus", section="impact")
