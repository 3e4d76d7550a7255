//! Early exit from the transient on settled motion (`run::run_transient`,
//! `RunSpec::settle`), against the closed-form periodic response of a damped linear
//! oscillator and on motions that never settle.

use std::f64::consts::TAU;
use wheelrail::analysis::PeriodicityOptions;
use wheelrail::reference::Duffing;
use wheelrail::run::{RunSpec, SettleOptions, run_transient, simulate};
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
