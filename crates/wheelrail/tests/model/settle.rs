//! Early exit from the transient on settled motion (`run::run_transient`,
//! `RunSpec::settle`), against the closed-form periodic response of a damped linear
//! oscillator, on motions that never settle, and on each way a repeating window can fail
//! the rule: an approach that turns by nearly a fifth of a turn per period (it repeats with
//! n = 5 long before it repeats with the orbit's own n = 1), an unstable orbit, and a
//! window whose period is no whole number of forcing periods.

use std::f64::consts::TAU;
use wheelrail::analysis::PeriodicityOptions;
use wheelrail::analysis::{MotionLabel, detect_period};
use wheelrail::reference::Duffing;
use wheelrail::run::{RunSpec, SettleOptions, SettleWatch, run_transient, simulate};
use wheelrail::{Method, Solver, SolverOptions, Tolerances};

/// x'' + δx' + x = γ cos ωt (Duffing with α = 1, β = 0): every motion decays at rate δ/2
/// onto x_p = γ/((1 − ω²)² + (δω)²) · ((1 − ω²) cos ωt + δω sin ωt).
fn linear() -> Duffing {
    Duffing {
        delta: 0.5,
        alpha: 1.0,
        beta: 0.0,
        gamma: 1.0,
        omega: 1.3,
    }
}

fn steady(sys: &Duffing, t: f64) -> [f64; 2] {
    let w = sys.omega;
    let d = (1.0 - w * w).powi(2) + (sys.delta * w).powi(2);
    let (a, b) = (sys.gamma * (1.0 - w * w) / d, sys.gamma * sys.delta * w / d);
    let (s, c) = (w * t).sin_cos();
    [a * c + b * s, w * (-a * s + b * c)]
}

fn opts() -> SolverOptions {
    SolverOptions {
        method: Method::Dop853,
        tol: Tolerances {
            rtol: 1e-11,
            atol: 1e-13,
        },
        ..SolverOptions::default()
    }
}

const PERIODICITY: PeriodicityOptions = PeriodicityOptions {
    tol: 1e-6,
    n_max: 64,
};

#[test]
fn a_decaying_motion_stops_once_it_repeats_and_is_on_the_periodic_orbit() {
    let sys = linear();
    let period = TAU / sys.omega;
    let mut s = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
    let settle = SettleOptions {
        min_transient: 5,
        window: 8,
    };
    let used = run_transient(&mut s, period, 500, Some(settle), PERIODICITY).unwrap();
    // The decay factor per period is e^(−δT/2) ≈ 0.30, so the points repeat to 1e-6 after
    // about a dozen periods; far fewer than 500, and never fewer than the minimum.
    assert!((5..60).contains(&used), "used {used} periods");
    // The solver stopped within the step that reached the settling period.
    assert!(s.time() <= used as f64 * period && s.time() > (used - 1) as f64 * period);
    // The whole window repeats to tol (scale about 1.3 here), so its newest point lies
    // within tol·λ^window/(1 − λ) of the orbit, λ ≈ 0.30; and it stopped at the first
    // period that allows this, not later: by then the distance had fallen at most a few
    // decay factors below that.
    let y = s.state();
    let p = steady(&sys, s.time());
    let dist = (y[0] - p[0]).abs().max((y[1] - p[1]).abs());
    let lambda = (-0.5 * sys.delta * period).exp();
    let bound = 1.3e-6 * lambda.powi(8) / (1.0 - lambda);
    assert!(
        dist < bound,
        "distance to the periodic orbit {dist:e} > {bound:e}"
    );
    assert!(
        dist > bound * lambda.powi(3),
        "stopped later than needed: {dist:e}"
    );
}

#[test]
fn a_period_two_sampling_settles_only_when_the_window_can_show_it() {
    // Sampled every half forcing period, the periodic response alternates: n = 2.
    let sys = linear();
    let half = 0.5 * TAU / sys.omega;
    let run = |window: u64| {
        let mut s = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
        let settle = SettleOptions {
            min_transient: 5,
            window,
        };
        run_transient(&mut s, half, 300, Some(settle), PERIODICITY).unwrap()
    };
    assert!(run(8) < 300, "n = 2 fits a window of 8");
    // A window of 3 periods tests n = 1 only, which never holds.
    assert_eq!(run(3), 300);
}

#[test]
fn chaotic_motion_runs_the_full_transient() {
    let sys = Duffing::chaotic();
    let mut s = Solver::new(&sys, 0.0, [0.1, 0.0], opts()).unwrap();
    let used = run_transient(
        &mut s,
        TAU / sys.omega,
        200,
        Some(SettleOptions::default()),
        PERIODICITY,
    )
    .unwrap();
    assert_eq!(used, 200);
    assert!((s.time() - 200.0 * TAU).abs() < 1e-9);
}

#[test]
fn the_minimum_transient_and_no_option_give_the_full_transient() {
    let sys = linear();
    let period = TAU / sys.omega;
    let mut a = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
    let settle = SettleOptions {
        min_transient: 400,
        window: 8,
    };
    assert_eq!(
        run_transient(&mut a, period, 150, Some(settle), PERIODICITY).unwrap(),
        150
    );
    // Without the option it is one plain integration.
    let mut b = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
    assert_eq!(
        run_transient(&mut b, period, 150, None, PERIODICITY).unwrap(),
        150
    );
    let mut c = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
    c.integrate_to(150.0 * period, &mut ()).unwrap();
    assert_eq!(b.state(), c.state());
}

#[test]
fn a_window_below_two_periods_is_an_error_naming_the_rule() {
    let spec = RunSpec {
        settle: Some(SettleOptions {
            min_transient: 10,
            window: 1,
        }),
        ..RunSpec::default()
    };
    let err = simulate(&spec).unwrap_err().to_string();
    assert!(
        err.contains("settle window") && err.contains(">= 2"),
        "{err}"
    );
}

#[test]
fn wheel_rail_runs_record_how_much_transient_they_used() {
    let base = RunSpec {
        transient_periods: 300,
        record_periods: 20,
        ..RunSpec::default()
    };
    let full = simulate(&base).unwrap();
    assert_eq!(full.transient_used, 300);
    let early = simulate(&RunSpec {
        settle: Some(SettleOptions::default()),
        ..base
    })
    .unwrap();
    assert!(early.transient_used >= 100 && early.transient_used < 300);
    assert_eq!(early.periodicity.q(), full.periodicity.q());
    assert_eq!(
        early.record_start,
        early.transient_used as f64 * early.period
    );
    // The recorded window is as long as asked.
    assert_eq!(early.strobe.len(), full.strobe.len());
}

/// A linear Duffing oscillator x'' + δx' + αx = γ cos t whose free motion decays by `r`
/// per forcing period (2π) and turns by 2π·ω_d per period, ω_d = sqrt(α − δ²/4).
fn linear_turning(r: f64, omega_d: f64) -> Duffing {
    let delta = -r.ln() / std::f64::consts::PI;
    Duffing {
        delta,
        alpha: omega_d * omega_d + delta * delta / 4.0,
        beta: 0.0,
        gamma: 1.0,
        omega: 1.0,
    }
}

/// The periodic response of x'' + δx' + αx = γ cos ωt at time t.
fn steady_general(sys: &Duffing, t: f64) -> [f64; 2] {
    let w = sys.omega;
    let k = sys.alpha - w * w;
    let d = k * k + (sys.delta * w).powi(2);
    let (a, b) = (sys.gamma * k / d, sys.gamma * sys.delta * w / d);
    let (s, c) = (w * t).sin_cos();
    [a * c + b * s, w * (-a * s + b * c)]
}

/// The q of the `record` periods after the solver's time (a whole number of periods).
fn label_after(s: &mut Solver<'_, Duffing, 2>, period: f64, record: usize) -> (MotionLabel, usize) {
    let t0 = s.time();
    let mut points = vec![s.state()];
    for k in 1..=record {
        s.integrate_to(t0 + k as f64 * period, &mut ()).unwrap();
        points.push(s.state());
    }
    let p = detect_period(&points, t0, period, &[], PERIODICITY);
    (p.label, p.n)
}

#[test]
fn an_approach_that_repeats_with_five_periods_waits_for_the_orbits_own_period() {
    // Multiplier 0.995·e^(±2πi·1.2) per period: μ⁵ = 0.995⁵ is real, so over a window the
    // points repeat with n = 5 (|μ⁵ − 1| = 0.025) about 47 times sooner than with n = 1
    // (|μ − 1| = 1.17). The orbit is the 1/1 response.
    let sys = linear_turning(0.995, 1.2);
    let period = TAU;
    let start = {
        let p = steady_general(&sys, 0.0);
        [p[0] + 2e-4, p[1]]
    };
    let settle = SettleOptions {
        min_transient: 100,
        window: 32,
    };
    // The window test alone stops on n = 5 (the trap of the rule's step 1).
    let mut s = Solver::new(&sys, 0.0, start, opts()).unwrap();
    let mut watch = SettleWatch::new(0.0, start, period, 1500, settle, PERIODICITY);
    s.integrate_to(1500.0 * period, &mut watch).unwrap();
    assert_eq!(watch.window_period(), 5);
    let trap = watch.settled_at().unwrap();
    // The rule waits for n = 1 (|μ − 1| d must fall 47 times lower: ln 47 / 0.005 = 770
    // periods later) and ends the transient there, before the full 1500.
    let mut early = Solver::new(&sys, 0.0, start, opts()).unwrap();
    let used = run_transient(&mut early, period, 1500, Some(settle), PERIODICITY).unwrap();
    assert!(
        used > trap + 600 && used < 1400,
        "window trap at {trap}, used {used}"
    );
    let mut full = Solver::new(&sys, 0.0, start, opts()).unwrap();
    full.integrate_to(1500.0 * period, &mut ()).unwrap();
    // Both label the recorded window 1/1: the same label as the full transient.
    let label = label_after(&mut early, period, 100);
    assert_eq!(label, (MotionLabel::Periodic, 1));
    assert_eq!(label, label_after(&mut full, period, 100));
}

#[test]
fn a_window_near_an_unstable_orbit_runs_the_full_transient() {
    // Negative damping: the periodic response is unstable, |μ| = e^(0.001·2π) = 1.0063, so a
    // motion started 1e-9 from it repeats to 1e-6 for about a thousand periods before it
    // leaves.
    let sys = Duffing {
        delta: -0.002,
        alpha: 1.44,
        beta: 0.0,
        gamma: 1.0,
        omega: 1.0,
    };
    let period = TAU;
    let start = {
        let p = steady_general(&sys, 0.0);
        [p[0] + 1e-9, p[1]]
    };
    let settle = SettleOptions {
        min_transient: 100,
        window: 32,
    };
    let mut s = Solver::new(&sys, 0.0, start, opts()).unwrap();
    let mut watch = SettleWatch::new(0.0, start, period, 400, settle, PERIODICITY);
    s.integrate_to(400.0 * period, &mut watch).unwrap();
    assert_eq!(watch.settled_at(), Some(100), "the window repeats at once");
    let mut run = Solver::new(&sys, 0.0, start, opts()).unwrap();
    assert_eq!(
        run_transient(&mut run, period, 400, Some(settle), PERIODICITY).unwrap(),
        400
    );
}

#[test]
fn a_window_period_that_is_no_whole_number_of_forcing_periods_finds_no_orbit() {
    // A free damped oscillator (no forcing) sampled every 1.5 forcing periods: the motion
    // decays onto the origin and the points soon repeat with n = 1, but no stroboscopic map
    // spans 1.5 forcing periods, so the rule cannot confirm the orbit and runs the full
    // transient (a map over 2 periods would have found the stable origin and ended early).
    let sys = Duffing {
        delta: 0.2,
        alpha: 4.0 / 9.0,
        beta: 0.0,
        gamma: 0.0,
        omega: 1.0,
    };
    let sample = 1.5 * TAU;
    let settle = SettleOptions {
        min_transient: 10,
        window: 8,
    };
    let mut s = Solver::new(&sys, 0.0, [0.3, 0.0], opts()).unwrap();
    let mut watch = SettleWatch::new(0.0, [0.3, 0.0], sample, 60, settle, PERIODICITY);
    s.integrate_to(60.0 * sample, &mut watch).unwrap();
    assert!(watch.settled_at().is_some_and(|k| k < 40));
    let mut run = Solver::new(&sys, 0.0, [0.3, 0.0], opts()).unwrap();
    assert_eq!(
        run_transient(&mut run, sample, 60, Some(settle), PERIODICITY).unwrap(),
        60
    );
}

#[test]
fn an_early_end_keeps_the_full_transients_phase_on_a_period_two_orbit() {
    // Sampled every half forcing period the response alternates (n = 2): the transient ends
    // on a period of the same parity as the full one, so the recording starts at the same
    // point of the orbit.
    let sys = linear();
    let half = 0.5 * TAU / sys.omega;
    let settle = SettleOptions {
        min_transient: 5,
        window: 8,
    };
    for full in [300u64, 301] {
        let mut s = Solver::new(&sys, 0.0, [2.0, 0.0], opts()).unwrap();
        let used = run_transient(&mut s, half, full, Some(settle), PERIODICITY).unwrap();
        assert!(used < full);
        assert_eq!(used % 2, full % 2, "full {full}, used {used}");
        // The solver stands at the aligned period boundary, past the stop.
        assert!(s.time() <= used as f64 * half && s.time() > (used - 2) as f64 * half);
    }
}

#[test]
fn a_wheel_rail_period_two_run_records_from_the_full_transients_point_of_the_orbit() {
    // DOP853 from rest at ω = 1.15 reaches the 2/2 orbit (README).
    for transient in [300u64, 301] {
        let base = RunSpec {
            transient_periods: transient,
            record_periods: 20,
            ..RunSpec::default()
        };
        let full = simulate(&base).unwrap();
        let early = simulate(&RunSpec {
            settle: Some(SettleOptions::default()),
            ..base
        })
        .unwrap();
        assert_eq!(full.periodicity.q(), "2/2");
        assert_eq!(early.periodicity.q(), "2/2");
        assert!(early.transient_used < transient);
        assert_eq!(early.transient_used % 2, transient % 2);
        // The first impact of the recorded window is the same point of the orbit, to the
        // periodicity tolerance (the two points of the orbit lie 0.04 apart in x1').
        let (a, b) = (full.impacts[0].state, early.impacts[0].state);
        let d = (0..4).fold(0.0f64, |m, i| m.max((a[i] - b[i]).abs()));
        assert!(d < 1e-5, "first impacts differ by {d:e}");
        let d_end = (0..4).fold(0.0f64, |m, i| {
            m.max((full.final_state[i] - early.final_state[i]).abs())
        });
        assert!(d_end < 1e-5, "final states differ by {d_end:e}");
    }
}
