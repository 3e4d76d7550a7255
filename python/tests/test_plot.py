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
