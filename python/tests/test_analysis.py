"""lyapunov_spectrum() against Floquet theory, Liouville's formula and the two-orbit λ1;
zero_one_test() on regular and chaotic series; shapes, dtypes and bad input."""

import json
import subprocess

import numpy as np
import pytest

import wheelrail as wr

RUN = dict(transient=300, record=20, method="dp5")


def test_spectrum_of_a_periodic_orbit_is_log_of_its_multipliers():
    # On a periodic orbit of period T the exponents are ln|μ_i|/T (Floquet theory; the
    # multipliers from shooting, the exponents from tangent dynamics along a long run).
    o = wr.orbit(wr.Model(omega=1.15), **RUN)
    expected = np.log(o.floquet.moduli) / o.model.forcing_period
    short = wr.lyapunov_spectrum(wr.Model(omega=1.15), periods=200, **RUN)
    s = wr.lyapunov_spectrum(wr.Model(omega=1.15), periods=400, **RUN)
    assert np.abs(s.exponents - expected).max() < 5e-4, (s.exponents, expected)
    # Two complex pairs: each pair's mean converges to ln|μ|/T like 1/t (the finite-time
    # offset of the start), so doubling the time halves the error.
    err = lambda x: x.exponents[:2].mean() - expected[0]  # noqa: E731
    assert abs(err(s)) < 1.5e-4 and 0.4 < err(s) / err(short) < 0.6, (err(s), err(short))
    # Liouville's formula with jumps: the sum is the mean trace plus the saltation rate.
    assert s.liouville_error < 1e-8, s.liouville_error
    assert s.sum == pytest.approx(np.log(abs(o.floquet.determinant)) / o.model.forcing_period,
                                  abs=1e-5)
    assert s.motion.kind == "periodic" and s.q == "1/1"
    assert s.kaplan_yorke_dimension == 0.0


def test_spectrum_of_a_chaotic_motion():
    # ω = 1.105: aperiodic with λ1 ≈ 0.08 by the two-orbit estimate (our Fig 9 sweep).
    m = wr.Model(omega=1.105)
    s = wr.lyapunov_spectrum(m, transient=500, record=20, periods=600)
    two = wr.simulate(m, transient=500, record=600, lyapunov=True)
    assert s.exponents[0] > 3 * s.bounds[0] > 0, s
    assert s.motion.kind == "chaotic" and s.q == "aperiodic"
    # Both estimates of λ1 agree within their error bounds (different start points on the
    # same attractor).
    assert abs(s.exponents[0] - two.lyapunov.exponent) < 3 * (s.bounds[0] + two.lyapunov.bound)
    assert s.liouville_error < 1e-8
    assert list(s.exponents) == sorted(s.exponents, reverse=True)
    assert 1.0 < s.kaplan_yorke_dimension < 4.0
    # The one-sided law switches the damping force, not x1': det S = 1 at every switch.
    assert s.crossings > 0 and s.saltation_rate == 0.0


def test_liouville_check_with_the_jumps_of_a_rigid_impact():
    # Newton restitution r = 0.8: every impact contracts phase volume by det S ≠ 1, which
    # the exponents' sum must include.
    m = wr.Model(omega=1.15, contact="rigid", restitution=0.8)
    s = wr.lyapunov_spectrum(m, periods=200, **RUN)
    assert s.saltation_rate < -0.01
    assert s.liouville_error < 1e-8
    assert abs(s.sum - s.trace_average) > 0.01


def cli_has(cli, flag):
    out = subprocess.run([str(cli), "simulate", "--help"], capture_output=True, text=True)
    return flag in out.stdout


def test_spectrum_and_zero_one_equal_the_cli_bit_for_bit(cli, tmp_path):
    # `wheelrail simulate --lyapunov-spectrum --zero-one` (issue 6): the spectrum over the
    # recorded periods from the final state, the 0-1 test on the stroboscopic x1.
    if not cli_has(cli, "--lyapunov-spectrum"):
        pytest.skip("this CLI has no `simulate --lyapunov-spectrum` yet")
    m = wr.Model(omega=1.105)
    s = wr.lyapunov_spectrum(m, transient=300, record=120)
    sim = wr.simulate(m, transient=300, record=120)
    z = wr.zero_one_test(sim.strobe["x1"])
    subprocess.run([str(cli), "simulate", "--set", "omega=1.105", "--transient", "300",
                    "--record", "120", "--lyapunov-spectrum", "--zero-one", "--out",
                    str(tmp_path)], check=True, capture_output=True)
    run = json.loads((tmp_path / "run.json").read_text())
    rec = run["lyapunov_spectrum"]
    assert rec["spectrum"]["exponents"] == s.exponents.tolist()
    ev = rec["spectrum"]["evidence"]
    assert [e["standard_error"] for e in ev] == s.standard_errors.tolist()
    assert [e["drift"] for e in ev] == s.drifts.tolist()
    for key in ("time", "trace_average", "saltation_rate", "crossings"):
        assert rec["spectrum"][key] == getattr(s, key), key
    assert (rec["sum"], rec["liouville_sum"], rec["kaplan_yorke_dimension"]) == (
        s.sum, s.liouville_sum, s.kaplan_yorke_dimension)
    assert run["motion_class"]["class"] == s.motion.kind.replace(" ", "-")
    zr = run["zero_one"]["result"]
    assert (zr["k"], tuple(zr["k_range"]), zr["samples"]) == (z.k, (z.k_min, z.k_max), z.samples)


def test_spectrum_error_control_is_full_by_default_and_an_option():
    # Without forcing the model decays to rest as the damped linear 2-DOF system (paper
    # Eq 8 with H = 0; its cubic spring vanishes to first order at x2 = 0): the exponents
    # are the real parts of its eigenvalues, each complex pair's twice. The state-only step
    # control lets the steps grow with the decaying state and gets lambda_3,4 wrong
    # (-0.0325 for -0.0256, issue 16).
    m = wr.Model(forcing=0.0)
    p = m.params
    z, mm, c2, k21 = p["zeta"], p["mu_m"], p["mu_c2"], p["mu_k21"]
    a = np.array([[0, 1, 0, 0],
                  [-1, -2 * z, 1, 2 * z],
                  [0, 0, 0, 1],
                  [1 / mm, 2 * z / mm, -(1 + k21) / mm, -2 * z * (1 + c2) / mm]])
    expected = np.sort(np.linalg.eigvals(a).real)[::-1]
    x0 = (1e-3, 0.0, 5e-4, 0.0)
    full = wr.lyapunov_spectrum(m, start_state=x0, periods=600, settle_periods=20)
    assert full.error_control == "full"
    assert np.abs(full.exponents - expected).max() < 1e-3, (full.exponents, expected)
    state = wr.lyapunov_spectrum(m, start_state=x0, periods=600, settle_periods=20,
                                 error_control="state-only")
    assert state.error_control == "state-only"
    assert state.rhs_evals < full.rhs_evals
    with pytest.raises(ValueError, match="one of full, state-only"):
        wr.lyapunov_spectrum(m, start_state=x0, periods=2, error_control="tangent")


def test_spectrum_shapes_types_and_start():
    x0 = wr.orbit(wr.Model(omega=1.15), **RUN).state
    s = wr.lyapunov_spectrum(wr.Model(omega=1.15), start_state=x0, periods=20,
                             settle_periods=0)
    for a in (s.exponents, s.standard_errors, s.drifts, s.bounds, s.start_state):
        assert a.shape == (4,) and a.dtype == np.float64
    assert np.array_equal(s.start_state, x0)
    assert s.motion is None and s.q is None
    assert s.time == pytest.approx(20 * wr.Model(omega=1.15).forcing_period, rel=1e-14)
    assert np.array_equal(s.bounds, np.maximum(3 * s.standard_errors, s.drifts))
    assert "Liouville error" in repr(s)


def test_spectrum_bad_input():
    with pytest.raises(ValueError, match="invalid value 1 for `periods`: must be >= 2"):
        wr.lyapunov_spectrum(periods=1)
    with pytest.raises(ValueError, match="invalid value -1 for `settle_periods`"):
        wr.lyapunov_spectrum(settle_periods=-1)
    with pytest.raises(ValueError, match="invalid value 0 for `grazing_tol`: must be > 0"):
        wr.lyapunov_spectrum(grazing_tol=0.0, start_state=(0, 0, 0, 0))
    with pytest.raises(ValueError, match="`start_state` needs four numbers"):
        wr.lyapunov_spectrum(start_state=(0.0,))
    with pytest.raises(ValueError, match="unknown method `euler`"):
        wr.lyapunov_spectrum(method="euler")


def test_zero_one_on_regular_and_chaotic_series():
    n = np.arange(3000)
    # Regular: a period-3 sequence, and a quasi-periodic one (two incommensurate
    # frequencies): K ≈ 0 (Gottwald & Melbourne 2004, Fig 1 and §3).
    assert abs(wr.zero_one_test(np.tile([0.1, 0.7, 0.4], 1000)).k) < 0.1
    quasi = np.sin(0.7 * n) + 0.5 * np.sin(0.7 * np.sqrt(2) * n)
    assert abs(wr.zero_one_test(quasi).k) < 0.1
    # Chaotic: the logistic map at r = 3.97 (their test case): K ≈ 1.
    x, chaos = 0.4, []
    for _ in range(3000):
        x = 3.97 * x * (1 - x)
        chaos.append(x)
    r = wr.zero_one_test(chaos)
    assert r.k > 0.9 and r.samples == 3000 and r.k_min <= r.k <= r.k_max
    # The motion of the model: the 1/1 orbit is regular, ω = 1.105 is chaotic.
    regular = wr.simulate(wr.Model(omega=1.15), transient=300, record=300, method="dp5",
                          section="strobe")
    assert abs(wr.zero_one_test(regular.strobe["x1"]).k) < 0.1
    chaotic = wr.simulate(wr.Model(omega=1.105), transient=500, record=2000, section="strobe")
    assert wr.zero_one_test(chaotic.strobe["x1"]).k > 0.8


def test_zero_one_is_deterministic_for_a_seed():
    x = np.random.default_rng(1).standard_normal(500)
    a = wr.zero_one_test(x)
    assert a == wr.zero_one_test(x) == wr.zero_one_test(list(x))
    assert a == wr.zero_one_test(x, seed=wr.ANALYSIS_DEFAULTS["zero_one_seed"])
    b = wr.zero_one_test(x, seed=7)
    assert b != a and abs(b.k - a.k) < 0.2
    one = wr.zero_one_test(x, frequencies=1)
    assert one.k == one.k_min == one.k_max


def test_zero_one_bad_input():
    with pytest.raises(ValueError, match="invalid value 99 for `samples`: the 0-1 test needs "
                       "at least 100 samples"):
        wr.zero_one_test(np.zeros(99))
    with pytest.raises(ValueError, match="invalid value NaN for `sample`: must be finite"):
        wr.zero_one_test(np.r_[np.zeros(200), np.nan])
    with pytest.raises(ValueError, match="invalid value 0 for `frequencies`: must be >= 1"):
        wr.zero_one_test(np.zeros(200), frequencies=0)
    with pytest.raises(ValueError, match=r"`series` must be one-dimensional, got shape \(10, 20\)"):
        wr.zero_one_test(np.zeros((10, 20)))
    with pytest.raises(ValueError, match="invalid value -1 for `seed`"):
        wr.zero_one_test(np.zeros(200), seed=-1)
