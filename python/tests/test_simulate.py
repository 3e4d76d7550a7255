"""simulate(): equal to `wheelrail simulate` bit for bit, shapes and dtypes, errors."""

import json
import subprocess

import numpy as np
import pytest

import wheelrail as wr
from conftest import read_csv

CASES = [
    # (Python call, the same run as CLI arguments)
    (
        dict(model=wr.Model(omega=1.13), transient=200, record=20, lyapunov=True),
        ["--set", "omega=1.13", "--transient", "200", "--record", "20", "--lyapunov"],
    ),
    (
        dict(
            model=wr.Model(contact="rigid", restitution=0.9, omega=1.1),
            transient=100, record=10, section="strobe", method="dop853", rtol=1e-10,
        ),
        ["--contact", "rigid", "--set", "restitution=0.9", "--set", "omega=1.1",
         "--transient", "100", "--record", "10", "--section", "strobe", "--method", "dop853",
         "--rtol", "1e-10"],
    ),
    (
        dict(
            model=wr.Model("paper-b0055"), transient=50, record=8, section="plane",
            plane_normal=(0, 0, 1, 0), plane_offset=0.1, plane_direction="both", dt=0.05,
            initial=(0.1, 0.0, 0.0, 0.0), method="rk4", periodicity_tol=1e-5, n_max=8,
        ),
        ["--preset", "paper-b0055", "--transient", "50", "--record", "8", "--section",
         "plane", "--plane-normal", "0,0,1,0", "--plane-offset", "0.1", "--plane-direction",
         "both", "--dt", "0.05", "--initial", "0.1,0,0,0", "--method", "rk4",
         "--periodicity-tol", "1e-5", "--n-max", "8"],
    ),
    (
        dict(model=wr.Model(speed=255.0, zeta=0.02), transient=60, record=6, strobe_phase=1.0,
             section="strobe", atol=1e-11, interior_samples=2),
        ["--speed", "255", "--set", "zeta=0.02", "--transient", "60", "--record", "6",
         "--section", "strobe", "--strobe-phase", "1.0", "--atol", "1e-11",
         "--interior-samples", "2"],
    ),
    # The early exit (it settles on the 1/1 orbit at ω = 1.13 well before 400 periods).
    (
        dict(model=wr.Model(omega=1.13), transient=400, record=10, method="tsit5",
             settle=True, settle_min=50, settle_window=16),
        ["--set", "omega=1.13", "--transient", "400", "--record", "10", "--method", "tsit5",
         "--settle", "--settle-min", "50", "--settle-window", "16"],
    ),
    (
        dict(model=wr.Model(omega=1.12), transient=100, record=10, method="vern6", settle=True),
        ["--set", "omega=1.12", "--transient", "100", "--record", "10", "--method", "vern6",
         "--settle"],
    ),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_equals_the_cli_bit_for_bit(cli, tmp_path, case):
    kwargs, args = CASES[case]
    kwargs = dict(kwargs)
    model = kwargs.pop("model")
    sim = wr.simulate(model, **kwargs)
    subprocess.run([str(cli), "simulate", *args, "--out", str(tmp_path)], check=True,
                   capture_output=True)
    for name in ("impacts", "section", "timeseries"):
        header, arr = read_csv(tmp_path / f"{name}.csv")
        table = getattr(sim, name)
        assert header == table.columns
        assert np.array_equal(arr, table.array), name
    header, arr = read_csv(tmp_path / "spectrum.csv")
    assert header == sim.spectrum.columns
    assert np.array_equal(arr, sim.spectrum.array)
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["stats"] == sim.stats
    assert run["q"] == sim.q
    for key in ("p", "n", "impacts_per_period", "mismatch", "tol_abs", "points"):
        assert run["periodicity"][key] == sim.periodicity[key], key
    assert run["final_state"] == sim.final_state.tolist()
    assert run["contact_fraction"] == sim.contact_fraction
    assert run["transient_used"] == sim.transient_used
    assert run["spec"]["solver"]["method"] == sim.options["method"]
    assert run["sample_dt"] == sim.dt
    assert run["spectrum"]["basis"]["class"] == sim.spectral_class
    peaks = [[p["omega"], p["amplitude"]] for p in run["spectrum"]["peaks"]]
    assert np.array_equal(np.array(peaks), sim.peaks.array[: len(peaks)])
    if kwargs.get("lyapunov"):
        est = run["lyapunov"]["estimate"]
        assert est["exponent"] == sim.lyapunov.exponent
        assert est["evidence"]["standard_error"] == sim.lyapunov.standard_error
        assert est["evidence"]["drift"] == sim.lyapunov.drift
    else:
        assert sim.lyapunov is None


def test_settle_ends_the_transient_early():
    full = wr.simulate(wr.Model(omega=1.13), transient=400, record=10)
    early = wr.simulate(wr.Model(omega=1.13), transient=400, record=10, settle=True)
    assert full.transient_used == 400
    # The library's default rule (at least 100 periods, a window of 32) settles here on the
    # same 1/1 orbit (a shorter window can accept a slow transient as 3/3: BENCHMARKS.md).
    assert 100 <= early.transient_used < 400
    assert early.record_start == early.transient_used * early.period
    assert early.q == full.q == "1/1"
    assert abs(early.impacts["v1"][0] - full.impacts["v1"][0]) < 1e-5


def test_arrays_have_the_documented_shapes_and_dtypes():
    sim = wr.simulate(transient=100, record=10, lyapunov=True)
    assert sim.impacts.columns == wr.SECTION_COLUMNS == ("t", "phase", "x1", "v1", "x2", "v2")
    for t in (sim.impacts, sim.section, sim.strobe):
        assert t.array.dtype == np.float64 and t.array.ndim == 2 and t.shape[1] == 6
    assert sim.timeseries.columns == wr.TIMESERIES_COLUMNS == wr.SECTION_COLUMNS + ("contact",)
    assert sim.timeseries.array.dtype == np.float64 and sim.timeseries.shape[1] == 7
    # The contact flag is 0 or 1, and the motion spends part of its time in contact.
    contact = sim.timeseries["contact"]
    assert set(np.unique(contact)) <= {0.0, 1.0} and 0 < contact.mean() < 1
    # Strobe: one point per forcing period over the window (the end point is included when
    # the rounded end time reaches it).
    assert len(sim.strobe) in (10, 11)
    assert np.allclose(np.diff(sim.strobe["t"]), sim.period, rtol=1e-12, atol=0)
    # Default dt = period/64: 10 periods of 64 samples, and the end point.
    assert sim.dt == sim.period / 64 and len(sim.timeseries) in (640, 641)
    assert sim.spectrum.columns == ("omega", "x1", "v1", "x2", "v2")
    assert sim.spectrum.shape == (len(sim.timeseries) // 2 + 1, 5)
    assert sim.final_state.shape == (4,) and sim.final_state.dtype == np.float64
    assert sim.peaks.columns == ("omega", "amplitude")
    # Impacts are rising crossings of x1 = b recorded at the rail.
    assert np.allclose(sim.impacts["x1"], sim.model.b, rtol=0, atol=1e-12)
    assert (sim.impacts["v1"] > 0).all()
    assert isinstance(sim.motion, wr.Motion) and isinstance(sim.lyapunov, wr.LyapunovEstimate)
    df = sim.to_dataframe()
    assert list(df.columns) == list(wr.TIMESERIES_COLUMNS) and len(df) == len(sim.timeseries)
    assert "q = " in repr(sim)


def test_motion_class_follows_the_library_rule():
    # ω = 1.15: DP5 from rest reaches the 1/1 orbit (paper Fig 9), the default DOP853 the
    # coexisting 2/2 (README).
    periodic = wr.simulate(transient=300, record=20, method="dp5")
    assert (periodic.motion.kind, periodic.motion.p, periodic.motion.n) == ("periodic", 1, 1)
    other = wr.simulate(transient=300, record=20)
    assert (other.motion.kind, other.motion.p, other.motion.n) == ("periodic", 2, 2)
    # Without λ1 an aperiodic record is unclassified; with it, λ1 against its bound decides.
    short = wr.simulate(transient=5, record=10)
    assert short.q == "aperiodic" and short.motion.kind == "unclassified"
    lam = wr.simulate(transient=5, record=10, lyapunov=True)
    e = lam.lyapunov
    expected = ("chaotic" if e.exponent > e.bound else
                "quasi-periodic" if e.exponent >= -e.bound else "not settled")
    assert lam.motion.kind == expected
    assert e.bound == max(3 * e.standard_error, e.drift)


def test_bad_input_raises_value_error_with_the_rule():
    with pytest.raises(ValueError, match=r"invalid value 0 for `rtol`: must lie in \[1e-15, 1\)"):
        wr.simulate(rtol=0.0)
    with pytest.raises(ValueError, match="invalid value -1 for `atol`: must be >= 0"):
        wr.simulate(atol=-1.0)
    with pytest.raises(ValueError,
                       match="unknown method `rk45`; known: dp5, dop853, rk4, tsit5, vern6"):
        wr.simulate(method="rk45")
    with pytest.raises(ValueError, match="unknown section `poincare`"):
        wr.simulate(section="poincare")
    with pytest.raises(ValueError, match="needs plane_normal"):
        wr.simulate(section="plane")
    with pytest.raises(ValueError, match="must not be the zero vector"):
        wr.simulate(section="plane", plane_normal=(0, 0, 0, 0))
    with pytest.raises(ValueError, match="unknown plane direction `up-ish`"):
        wr.simulate(section="plane", plane_normal=(1, 0, 0, 0), plane_direction="up-ish")
    with pytest.raises(ValueError, match="`initial` needs four numbers"):
        wr.simulate(initial=(0.0, 0.0))
    with pytest.raises(ValueError, match="`record`: must be >= 1 forcing period"):
        wr.simulate(record=0)
    with pytest.raises(ValueError, match="invalid value 1 for `settle window`: must be >= 2"):
        wr.simulate(settle=True, settle_window=1)
    with pytest.raises(ValueError, match="invalid value -1 for `settle_min`"):
        wr.simulate(settle=True, settle_min=-1)
    with pytest.raises(ValueError, match="`n_max`: must be >= 1"):
        wr.simulate(n_max=0)
    with pytest.raises(ValueError, match="`transient`"):
        wr.simulate(transient=-1)
    with pytest.raises(ValueError, match="`dt`: must be > 0"):
        wr.simulate(dt=0.0)
    with pytest.raises(ValueError, match="invalid value NaN for `initial x1`: must be a finite number"):
        wr.simulate(initial=(float("nan"), 0, 0, 0))
    with pytest.raises(TypeError, match="model must be a Model or a preset name"):
        wr.simulate(42)


def test_a_failed_integration_raises_integration_failed():
    with pytest.raises(wr.IntegrationFailed, match="maximum step count 10 exceeded at t = "):
        wr.simulate(transient=10, record=1, max_steps=10)
    assert issubclass(wr.IntegrationFailed, RuntimeError)
