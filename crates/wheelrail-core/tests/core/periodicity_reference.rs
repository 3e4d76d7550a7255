//! q = p/n on reference impact systems whose periodic motions are known.

use std::f64::consts::PI;
use wheelrail_core::analysis::{MotionLabel, PeriodicityOptions, detect_period};
use wheelrail_core::reference::{BouncingBall, ImpactOscillator};
use wheelrail_core::section::Recorder;
use wheelrail_core::system::{CrossingDirection, PiecewiseSmooth};
use wheelrail_core::{Solver, SolverOptions, Tolerances};

/// Integrates `sys` (forcing phase t, period 2π/omega) and detects q from `record` periods
/// after `transient`.
fn q_of<S: PiecewiseSmooth<2, Mode = ()>>(
    sys: &S,
    omega: f64,
    t0: f64,
    y0: [f64; 2],
    direction: CrossingDirection,
    transient: f64,
    record: f64,
) -> (usize, usize, MotionLabel) {
    let period = 2.0 * PI / omega;
    let opts = SolverOptions {
        tol: Tolerances {
            rtol: 1e-11,
            atol: 1e-13,
        },
        ..SolverOptions::default()
    };
    let mut s = Solver::new(sys, t0, y0, opts).unwrap();
    let start = (transient / period).ceil() * period;
    let mut rec = Recorder::<2, ()>::new(omega, 0.0, start)
        .with_impacts(0)
        .with_impact_direction(direction);
    s.integrate_to(start + record * period, &mut rec).unwrap();
    let strobe: Vec<[f64; 2]> = rec.strobe.iter().map(|p| p.state).collect();
    let times: Vec<f64> = rec.impacts.iter().map(|p| p.t).collect();
    let per = detect_period(
        &strobe,
        rec.strobe[0].t,
        period,
        &times,
        PeriodicityOptions::default(),
    );
    (per.p, per.n, per.label)
}

/// The bouncing ball (Holmes 1982): one impact per table period between Γ_min and Γ_PD
/// (q = 1/1), two impacts in two periods just above Γ_PD (q = 2/2).
#[test]
fn bouncing_ball_q_matches_the_known_orbits() {
    let e = 0.5;
    for (gamma, expect) in [
        (1.2 * BouncingBall::gamma_period1(e), (1, 1)),
        (1.03 * BouncingBall::gamma_period_doubling(e), (2, 2)),
    ] {
        let sys = BouncingBall {
            gamma,
            restitution: e,
        };
        // Start near the period-1 orbit: take-off at its phase with velocity π + 1e-3.
        let phi = sys.period1_phase().unwrap();
        let y0 = [sys.table(phi), PI + 1e-3];
        let (p, n, label) = q_of(
            &sys,
            1.0,
            phi,
            y0,
            CrossingDirection::Falling,
            2000.0 * 2.0 * PI,
            40.0,
        );
        assert_eq!(label, MotionLabel::Periodic, "Γ = {gamma}");
        assert_eq!((p, n), expect, "Γ = {gamma}");
    }
}

/// The impact oscillator on its non-impacting periodic orbit below grazing: q = 0/1.
#[test]
fn impact_oscillator_below_grazing_is_0_over_1() {
    let omega = 2.0;
    let mut sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.0,
        omega,
        stop: 1.0,
        restitution: 0.8,
    };
    sys.amplitude = 0.95 * sys.grazing_amplitude();
    let x_amp = sys.amplitude / ((1.0 - omega * omega).powi(2) + (0.1 * omega).powi(2)).sqrt();
    let phi = (0.1 * omega).atan2(1.0 - omega * omega);
    let y0 = [x_amp * phi.cos(), x_amp * omega * phi.sin()];
    let (p, n, label) = q_of(&sys, omega, 0.0, y0, CrossingDirection::Rising, 0.0, 30.0);
    assert_eq!((p, n, label), (0, 1, MotionLabel::Periodic));
}
