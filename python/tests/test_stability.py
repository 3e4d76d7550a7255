"""Stability from Python: orbit() and continuation() equal `wheelrail orbit` and `wheelrail
continue` bit for bit, the map primitives against finite differences and Floquet theory,
shapes, dtypes and bad input."""

import json
import subprocess

import numpy as np
import pytest

import wheelrail as wr
from conftest import read_text_csv

# The 1/1 orbit of the paper preset at ω = 1.15: DP5 from rest reaches it (the default
# DOP853 reaches the coexisting 2/2 orbit; README).
RUN = dict(transient=300, record=20, method="dp5")
RUN_ARGS = ["--transient", "300", "--record", "20", "--method", "dp5"]


def cli_json(cli, tmp_path, *args):
    subprocess.run([str(cli), *args, "--out", str(tmp_path)], check=True, capture_output=True)
    name = "orbit.json" if args[0] == "orbit" else "run.json"
    return json.loads((tmp_path / name).read_text())


def check_floquet(record, floquet):
    mus = record["multipliers"]
    assert [m["re"] for m in mus] == floquet.multipliers.real.tolist()
    assert [m["im"] for m in mus] == floquet.multipliers.imag.tolist()
    assert [m["modulus"] for m in mus] == floquet.moduli.tolist()
    assert [m["kind"]["type"] for m in mus] == list(floquet.kinds)
    args = [m["kind"].get("argument", np.nan) for m in mus]
    assert np.array_equal(args, floquet.arguments, equal_nan=True)
    assert record["determinant"] == floquet.determinant
    assert record["unstable"] == floquet.unstable
    assert record.get("stable", floquet.stable) == floquet.stable


ORBIT_CASES = [
    # From the end of a run (the run's own period n).
    (dict(model=wr.Model(omega=1.15), **RUN), ["--set", "omega=1.15", *RUN_ARGS]),
    # From a given state, with the period, the map's tolerance and Newton's given: the
    # unstable 1/1 orbit at ω = 1.10, between the Neimark-Sacker points.
    (dict(model=wr.Model(omega=1.10), start_state=(-0.6, 0.4, -0.1, 0.05), period=1,
          map_rtol=1e-10, map_atol=1e-10 * 1e-3, newton_tol=1e-9, map_method="vern6"),
     ["--set", "omega=1.10", "--start-state", "-0.6,0.4,-0.1,0.05", "--period", "1",
      "--map-rtol", "1e-10", "--newton-tol", "1e-9", "--map-method", "vern6"]),
    # The 2/2 orbit DOP853 reaches from rest at ω = 1.15, with the early exit.
    (dict(model=wr.Model(omega=1.15), transient=400, record=20, settle=True),
     ["--set", "omega=1.15", "--transient", "400", "--record", "20", "--settle"]),
]


@pytest.mark.parametrize("case", range(len(ORBIT_CASES)))
def test_orbit_equals_the_cli_bit_for_bit(cli, tmp_path, case):
    kwargs, args = ORBIT_CASES[case]
    kwargs = dict(kwargs)
    o = wr.orbit(kwargs.pop("model"), **kwargs)
    rec = cli_json(cli, tmp_path, "orbit", *args)
    assert rec["state"] == o.state.tolist()
    for key in ("phase", "periods", "impacts", "q", "residual", "iterations", "start",
                "start_q"):
        assert rec[key] == getattr(o, key), key
    assert rec["residual_history"] == o.residual_history.tolist()
    assert rec["monodromy"] == o.monodromy.tolist()
    check_floquet(rec["floquet"], o.floquet)
    assert rec["liouville"] == o.liouville
    assert rec["impact_states"] == o.impact_states.array[:, 1:].tolist()
    assert rec["map"]["solver"]["method"] == o.options["map_method"]
    assert rec["map"]["solver"]["tol"] == {"rtol": o.options["map_rtol"],
                                           "atol": o.options["map_atol"]}


def test_orbit_results_have_the_documented_shapes_and_types():
    o = wr.orbit(wr.Model(omega=1.15), **RUN)
    assert (o.q, o.periods, o.impacts, o.start, o.start_q) == ("1/1", 1, 1, "run", "1/1")
    assert o.state.shape == (4,) and o.state.dtype == np.float64
    assert o.monodromy.shape == (4, 4) and o.monodromy.dtype == np.float64
    assert o.multipliers.shape == (4,) and o.multipliers.dtype == np.complex128
    assert o.floquet.moduli.dtype == np.float64 and o.floquet.arguments.shape == (4,)
    assert o.residual_history.ndim == 1 and o.residual_history[-1] == o.residual
    assert o.impact_states.columns == ("t", "x1", "v1", "x2", "v2")
    assert len(o.impact_states) == o.impacts
    # Impacts are at the rail, arriving (x1 = b, x1' > 0).
    assert np.allclose(o.impact_states["x1"], o.model.b, rtol=0, atol=1e-12)
    assert (o.impact_states["v1"] > 0).all()
    # The multipliers are the eigenvalues of the monodromy matrix, sorted by modulus, and
    # their product is its determinant.
    eig = np.linalg.eigvals(o.monodromy)
    assert np.allclose(sorted(np.abs(eig)), sorted(o.floquet.moduli), rtol=1e-10)
    assert np.isclose(np.prod(o.multipliers).real, o.floquet.determinant, rtol=1e-10)
    assert list(o.floquet.moduli) == sorted(o.floquet.moduli, reverse=True)
    assert o.floquet.kinds == ("complex-pair",) * 4 and o.stable and o.floquet.unstable == 0
    # Liouville's formula with jumps: det DP = exp(∫ tr J dt + Σ ln |det S|).
    assert abs(o.liouville["product"] / o.floquet.determinant - 1) < 1e-8
    assert "q = 1/1" in repr(o)


def test_orbit_from_a_given_state_equals_the_orbit_from_a_run():
    a = wr.orbit(wr.Model(omega=1.15), **RUN)
    b = wr.orbit(wr.Model(omega=1.15), start_state=a.state + 1e-3)
    assert b.start == "start-state" and b.start_q is None
    assert np.allclose(a.state, b.state, rtol=0, atol=1e-11)
    assert np.allclose(a.multipliers, b.multipliers, rtol=0, atol=1e-8)
    # Newton converges quadratically with the exact Jacobian: r(k+1) <= C r(k)² (C about
    # 1 to 25 here; a linearly converging iteration from r = 4e-4 would give r ~ 1e-5).
    h = b.residual_history
    assert len(h) >= 3 and h[-1] < 1e-12
    assert all(h[k + 1] <= 30 * h[k] ** 2 for k in range(1, len(h) - 1)), h


def test_orbit_bad_input():
    with pytest.raises(ValueError, match="`start_state` needs four numbers x1, v1, x2, v2"):
        wr.orbit(start_state=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="invalid value 0 for `period`: must be >= 1"):
        wr.orbit(start_state=(0.0, 0.0, 0.0, 0.0), period=0)
    with pytest.raises(ValueError, match="invalid value 1.5 for `period`: must be an integer"):
        wr.orbit(period=1.5)
    with pytest.raises(ValueError, match="unknown method `rk45`; known: dp5, dop853"):
        wr.orbit(map_method="rk45")
    with pytest.raises(ValueError, match="invalid value 0 for `map_rtol`"):
        wr.orbit(map_rtol=0.0)
    with pytest.raises(ValueError, match="invalid value -1 for `newton tol`: must be > 0"):
        wr.orbit(newton_tol=-1.0)
    with pytest.raises(ValueError, match="invalid value NaN for `map start state component 0`"):
        wr.orbit(start_state=(float("nan"), 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="invalid value -1 for `transient`"):
        wr.orbit(wr.Model(omega=1.15), transient=-1)
    with pytest.raises(wr.StabilityFailed, match="no periodic orbit found from start_state: "
                       "Newton's method did not converge in 30 iterations"):
        wr.orbit(wr.Model(omega=1.15), start_state=(0.55, 3.0, 0.0, 0.0), period=2)
    assert issubclass(wr.StabilityFailed, RuntimeError)


def test_stroboscopic_map_derivatives_equal_finite_differences():
    m = wr.Model(omega=1.13)
    x = np.array([-0.64, 0.45, -0.108, 0.055])
    img = wr.stroboscopic_map(m, x, param="omega")
    assert img.coordinates == ("x1", "v1", "x2", "v2")
    h = 1e-6
    fd = np.column_stack([
        (wr.stroboscopic_map(m, x + h * e).coords - wr.stroboscopic_map(m, x - h * e).coords)
        / (2 * h) for e in np.eye(4)])
    assert np.abs(fd - img.jacobian).max() < 1e-5 * np.abs(img.jacobian).max()
    dp = (wr.stroboscopic_map(m.replace(omega=1.13 + h), x).coords
          - wr.stroboscopic_map(m.replace(omega=1.13 - h), x).coords) / (2 * h)
    assert np.abs(dp - img.param_derivative).max() < 1e-5 * np.abs(dp).max()
    # Two periods at once equal the map applied twice, and DP² = DP(P(x)) DP(x).
    two = wr.stroboscopic_map(m, x, periods=2)
    first = wr.stroboscopic_map(m, x)
    second = wr.stroboscopic_map(m, first.coords)
    assert np.allclose(two.coords, second.coords, rtol=0, atol=1e-9)
    assert np.allclose(two.jacobian, second.jacobian @ first.jacobian, rtol=1e-6, atol=1e-9)
    assert img.t_end - img.t_start == pytest.approx(m.forcing_period, rel=1e-14)
    assert img.crossings.columns[:4] == ("t", "surface", "direction", "det_saltation")
    assert img.impacts == int((img.crossings["direction"] == 1).sum())
    assert wr.stroboscopic_map(m, x).param_derivative is None


def test_the_map_at_the_orbit_is_the_orbit_monodromy_bit_for_bit():
    o = wr.orbit(wr.Model(omega=1.15), **RUN)
    img = wr.stroboscopic_map(o.model, o.state)
    assert np.array_equal(img.jacobian, o.monodromy)
    assert np.abs(img.coords - o.state).max() == o.residual


def test_natural_continuation_in_python_follows_the_library_branch():
    # A few steps of natural-parameter continuation written in Python with the primitive:
    # the tangent predictor x' = x − (DP − I)⁻¹ ∂P/∂ω Δω, then Newton at the new ω.
    c = wr.continuation(wr.Model(), "omega", 1.15, 1.14, step=0.5, step_max=0.5,
                        step_min=1e-6, **RUN)
    x, w = c.start_orbit.state.copy(), 1.15
    for _ in range(4):
        img = wr.stroboscopic_map(wr.Model(omega=w), x, param="omega")
        dw = -0.0025
        x = x - np.linalg.solve(img.jacobian - np.eye(4), img.param_derivative * dw)
        w += dw
        for _ in range(4):
            img = wr.stroboscopic_map(wr.Model(omega=w), x)
            x = x - np.linalg.solve(img.jacobian - np.eye(4), img.coords - x)
    o = wr.orbit(wr.Model(omega=1.14), start_state=x)
    assert np.abs(x - o.state).max() < 1e-11


def test_impact_map_fixed_point_and_multipliers():
    o = wr.orbit(wr.Model(omega=1.15), **RUN)
    t, *y = o.impact_states.array[0]
    img = wr.impact_map(o.model, t, y, param="mu_k22")
    assert img.coordinates == ("t", "v1", "x2", "v2") and img.impacts == 1
    shift = np.array([o.model.forcing_period, 0, 0, 0])
    u = np.array([t, y[1], y[2], y[3]])
    assert np.abs(img.coords - u - shift).max() < 1e-9
    # The impact map of a periodic orbit has the orbit's multipliers (Floquet theory: the
    # return maps of two transversal sections are conjugate).
    mu = np.linalg.eigvals(img.jacobian)
    assert np.allclose(sorted(np.abs(mu)), sorted(o.floquet.moduli), rtol=0, atol=1e-7)
    # ∂P/∂μk22 against a central difference at fixed start coordinates.
    h = 1e-3
    up = wr.impact_map(o.model.replace(mu_k22=1091 + h), t, y).coords
    down = wr.impact_map(o.model.replace(mu_k22=1091 - h), t, y).coords
    assert np.abs((up - down) / (2 * h) - img.param_derivative).max() < 1e-6
    # Two iterates reach the second impact.
    two = wr.impact_map(o.model, t, y, iterates=2)
    assert abs(two.coords[0] - t - 2 * o.model.forcing_period) < 1e-8


def test_map_bad_input():
    m = wr.Model()
    with pytest.raises(ValueError, match="invalid value 0 for `periods`: must be >= 1"):
        wr.stroboscopic_map(m, [0, 0, 0, 0], periods=0)
    with pytest.raises(ValueError, match="unknown parameter `omga`"):
        wr.stroboscopic_map(m, [0, 0, 0, 0], param="omga")
    with pytest.raises(ValueError, match="`x` needs four numbers"):
        wr.stroboscopic_map(m, [0, 0])
    with pytest.raises(ValueError, match="invalid value inf for `section phase`"):
        wr.stroboscopic_map(m, [0, 0, 0, 0], phase=float("inf"))
    with pytest.raises(ValueError, match="unknown mode `touching`; known: free, contact"):
        wr.impact_map(m, 0.0, [0.55, 1.0, 0.0, 0.0], mode="touching")
    with pytest.raises(ValueError, match="invalid value -1 for `iterates`: must be >= 1"):
        wr.impact_map(m, 0.0, [0.55, 1.0, 0.0, 0.0], iterates=-1)
    with pytest.raises(ValueError, match="the start point is not a crossing of the section"):
        wr.impact_map(m, 0.0, [0.55, 0.0, 0.0, 0.0])


def check_branches_against_cli(c, folder):
    rows = read_text_csv(folder / "branch.csv")
    lines = (folder / "branch.csv").read_text().splitlines()
    assert tuple(lines[0].split(",")) == ("branch",) + c.main.points.columns
    for b in c.branches:
        mine = [r for r in rows if r["branch"] == b.name]
        arr = np.array([[float(v) for k, v in r.items() if k != "branch"] for r in mine])
        assert arr.shape == b.points.shape, b.name
        assert np.array_equal(arr, b.points.array, equal_nan=True), b.name
    assert {r["branch"] for r in rows} == {b.name for b in c.branches}
    bifs = read_text_csv(folder / "bifurcations.csv")
    assert len(bifs) == len(c.bifurcations)
    for row, b in zip(bifs, c.bifurcations):
        assert (row["branch"], row["type"]) == (b.branch, b.kind)
        assert float(row[c.param]) == b.value and float(row["uncertainty"]) == b.uncertainty
        assert float(row["bracket"]) == b.bracket
        assert [float(row[k]) for k in ("x1", "v1", "x2", "v2")] == b.state.tolist()
        for k in ("argument", "rotation_number"):
            assert np.array_equal(float(row[k]), getattr(b, k), equal_nan=True), k
        want = lambda v: None if v in ("", "end") else int(v)  # noqa: E731
        assert want(row["impacts_before"]) == b.impacts_before
        assert want(row["impacts_after"]) == b.impacts_after
    run = json.loads((folder / "run.json").read_text())
    assert [r["name"] for r in run["branches"]] == [b.name for b in c.branches]
    for rec, b in zip(run["branches"], c.branches):
        assert rec["periods"] == b.periods and rec["points"] == len(b)
        assert rec["end"] == b.end and rec["start_end"] == b.start_end
        for rb, bb in zip(rec["bifurcations"], b.bifurcations):
            assert rb["param"] == bb.value and rb["state"] == bb.state.tolist()
            assert rb["tangent"] == bb.tangent.tolist()
            assert tuple(rb["between"]) == bb.between
            check_floquet(rb["floquet"], bb.floquet)
    assert run["start_orbit"]["state"] == c.start_orbit.state.tolist()
    assert run["start_q"] == c.start_orbit.start_q
    return run


def test_continuation_equals_the_cli_bit_for_bit(cli, tmp_path):
    c = wr.continuation(wr.Model(), "omega", 1.15, 1.08, **RUN)
    subprocess.run([str(cli), "continue", "--param", "omega", "--from", "1.15", "--to",
                    "1.08", *RUN_ARGS, "--out", str(tmp_path)], check=True,
                   capture_output=True)
    check_branches_against_cli(c, tmp_path)
    # The two Neimark-Sacker points of the 1/1 orbit (crates/wheelrail/tests/
    # wheel_rail_bifurcations.rs: ω_NS = 1.12233; the second, 1.08917, where it regains
    # its stability).
    assert [b.kind for b in c.bifurcations] == ["neimark-sacker"] * 2
    assert abs(c.bifurcations[0].value - 1.12233) < 1e-5
    assert abs(c.bifurcations[1].value - 1.08917) < 1e-5
    i, j = c.bifurcations[0].between
    assert c.main.stable[i] and not c.main.stable[j]
    i, j = c.bifurcations[1].between
    assert not c.main.stable[i] and c.main.stable[j]
    for b in c.bifurcations:
        # A complex pair on the unit circle at the located point.
        crit = np.abs(b.floquet.moduli - 1) < 1e-6
        assert crit.sum() == 2 and b.floquet.kinds[0] == "complex-pair"
        assert b.rotation_number == b.argument / (2 * np.pi)


def test_branch_switching_equals_the_cli(cli, tmp_path):
    # ζ = 0.013, ω = 1.09: from the unstable 1/1 orbit at μk22 = 1100 down to 650; the
    # orbit passes two Neimark-Sacker points and period-doubles twice
    # (wheel_rail_bifurcations.rs), and the switch at the first period doubling gives a
    # period-2 branch (the second switch fails and is a warning, as in the CLI).
    m = wr.Model(zeta=0.013, omega=1.09)
    with pytest.warns(RuntimeWarning, match="no switch at the period doubling at 720.05"):
        c = wr.continuation(m, "mu_k22", 1100, 650, switch=True, transient=300, record=40,
                            method="dp5")
    subprocess.run([str(cli), "continue", "--set", "zeta=0.013", "--set", "omega=1.09",
                    "--param", "mu_k22", "--from", "1100", "--to", "650", "--switch",
                    "--transient", "300", "--record", "40", "--method", "dp5", "--out",
                    str(tmp_path)], check=True, capture_output=True)
    check_branches_against_cli(c, tmp_path)
    assert [b.name for b in c.branches] == ["main", "doubled-1"]
    assert c.branches[1].periods == 2 and c.branches[1].points["periods"][0] == 2
    assert [b.kind for b in c.main.bifurcations] == ["neimark-sacker"] * 2 + [
        "period-doubling"] * 2
    pd = c.main.bifurcations[2]
    assert abs(pd.value - 835.217) < 1e-3
    assert pd.floquet.kinds[np.argmin(np.abs(pd.floquet.moduli - 1))] == "real-negative"
    assert len(c.warnings) == 1


def test_two_parameter_curves_equal_the_cli(cli, tmp_path):
    c = wr.continuation(wr.Model(), "omega", 1.15, 1.08, second="zeta",
                        second_range=(0.013, 0.016), **RUN)
    subprocess.run([str(cli), "continue", "--param", "omega", "--from", "1.15", "--to",
                    "1.08", "--second", "zeta", "--second-from", "0.013", "--second-to",
                    "0.016", *RUN_ARGS, "--out", str(tmp_path)], check=True,
                   capture_output=True)
    run = check_branches_against_cli(c, tmp_path)
    rows = read_text_csv(tmp_path / "curves.csv")
    assert len(c.curves) == 2 == len(run["curves"])
    for k, curve in enumerate(c.curves):
        mine = [r for r in rows if r["curve"] == str(k + 1)]
        assert {r["type"] for r in mine} == {curve.kind}
        arr = np.array([[float(v) for n, v in r.items() if n not in ("curve", "type")]
                        for r in mine])
        assert np.array_equal(arr, curve.points.array, equal_nan=True)
        assert run["curves"][k]["end"] == curve.end
        assert curve.multipliers.shape == (len(curve), 4)
    # The same curve from the located point, by continue_bifurcation with the options the
    # continuation used.
    alone = wr.continue_bifurcation(c.bifurcations[0], "zeta", (0.013, 0.016))
    assert alone.points == c.curves[0].points and alone.end == c.curves[0].end


def test_continuation_results_have_the_documented_shapes_and_types():
    c = wr.continuation(wr.Model(), "omega", 1.15, 1.08, **RUN)
    b = c.main
    k = len(b)
    assert b.points.shape == (k, 26) and b.points.array.dtype == np.float64
    assert b.values.shape == (k,) and b.states.shape == (k, 4)
    assert b.stable.dtype == np.bool_ and b.multipliers.dtype == np.complex128
    assert b.multipliers.shape == (k, 4) and b.tangents.shape == (k, 5)
    assert np.allclose(np.linalg.norm(b.tangents, axis=1), 1.0, rtol=1e-12)
    assert np.allclose(np.abs(b.multipliers), b.points.array[:, 11:21:3], rtol=1e-14)
    assert b.start_end is None and b.end == {"reason": "bound", "value": 1.08}
    assert b.impact_points.columns == ("point", "x1", "v1", "x2", "v2")
    assert set(b.impact_points["point"].astype(int)) <= set(range(k))
    assert np.allclose(b.impact_points["x1"], wr.Model().b, rtol=0, atol=1e-12)
    # The arclength grows along the branch; the bifurcations lie between their points.
    assert (np.diff(b.points["arclength"]) > 0).all()
    for bf in b.bifurcations:
        i, j = bf.between
        lo, hi = sorted((b.values[i], b.values[j]))
        assert j == i + 1 and lo <= bf.value <= hi and bf.bracket < 1e-9
        assert bf.bracket <= bf.uncertainty < 1e-7
        assert bf.state.shape == (4,) and bf.tangent.shape == (5,)
        assert bf.param == "omega" and bf.branch == "main"
    df = c.to_dataframe()
    assert list(df.columns[:2]) == ["branch", "omega"] and len(df) == k
    assert len(c.to_dataframe("bifurcations")) == 2
    with pytest.raises(ValueError, match="unknown table `points`"):
        c.to_dataframe("points")
    assert "neimark-sacker at 1.12233" in repr(c)
    # direction="both": a backward part first; from an end of the range it stops at once.
    both = wr.continuation(wr.Model(), "omega", 1.15, 1.08, direction="both", **RUN)
    assert both.main.start_end == {"reason": "bound", "value": 1.15}
    assert both.main.values[-1] == b.values[-1]


def test_continuation_bad_input():
    m = wr.Model()
    with pytest.raises(ValueError, match="unknown parameter `omga`"):
        wr.continuation(m, "omga", 1.15, 1.08)
    with pytest.raises(ValueError, match="unknown parameter `zita`"):
        wr.continuation(m, "omega", 1.15, 1.08, second="zita", second_range=(0, 1))
    with pytest.raises(ValueError, match="`second` needs `second_range`"):
        wr.continuation(m, "omega", 1.15, 1.08, second="zeta")
    with pytest.raises(ValueError, match="unknown direction `sideways`; known: forward"):
        wr.continuation(m, "omega", 1.15, 1.08, direction="sideways")
    with pytest.raises(ValueError, match=r"invalid value 0.5 for `step`: must lie in \[step_min"):
        wr.continuation(m, "omega", 1.15, 1.08, step=0.5)
    with pytest.raises(ValueError, match="invalid value 1 for `max_points`: must be >= 2"):
        wr.continuation(m, "omega", 1.15, 1.08, max_points=1)
    with pytest.raises(ValueError, match="invalid value -1.15 for `omega`: must be > 0"):
        wr.continuation(m, "omega", -1.15, 1.08)
    with pytest.raises(TypeError, match="bifurcation must be a Bifurcation"):
        wr.continue_bifurcation("fold", "zeta", (0.0, 0.1))
