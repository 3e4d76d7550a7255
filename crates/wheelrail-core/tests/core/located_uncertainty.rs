//! The uncertainty of a located bifurcation point (`stability::relocate`): the shift of the
//! point when it is located again with the map's tolerances tightened ×1/100, doubled,
//! against the true error to a closed form. The bracket of the location is far smaller
//! than the true error at a loose map tolerance, so a program that reported the bracket as
//! the uncertainty fails these tests.

use crate::common::map_options;
use wheelrail_core::reference::{
    BouncingBall, BouncingBallParam, ImpactOscillator, ImpactOscillatorParam,
};
use wheelrail_core::stability::{
    BifurcationKind, BranchSpec, ContinuationOptions, SAFETY, continue_orbit,
};
use wheelrail_core::{Solver, SolverOptions};

/// The linear impact oscillator's grazing amplitude A_gr = d sqrt((k − ω²)² + (cω)²)
/// (known-values.md; 0.751665 at ω = 0.5 and 1.258968 at ω = 1.5 for k = 1, c = 0.1, d = 1),
/// located at the loose map tolerance rtol 1e-6: the flight is integrated, so the map's
/// error moves the grazing by about 1e-7, three orders above the bracket.
#[test]
fn a_grazing_uncertainty_covers_the_closed_form_error_far_above_the_bracket() {
    for omega in [0.5, 1.5] {
        let sys = ImpactOscillator {
            c: 0.1,
            k: 1.0,
            amplitude: 0.6,
            omega,
            stop: 1.0,
            restitution: 0.8,
        };
        let exact = sys.grazing_amplitude();
        let period = std::f64::consts::TAU / omega;
        let mut run = Solver::new(&sys, 0.0, [0.0, 0.0], SolverOptions::default()).unwrap();
        run.integrate_to(300.0 * period, &mut ()).unwrap();
        let spec = BranchSpec {
            param: ImpactOscillatorParam::Amplitude,
            from: sys.amplitude,
            to: 1.2 * exact,
            phase: 0.0,
            periods: 1,
        };
        let branch = continue_orbit(
            &sys,
            run.state(),
            &spec,
            &ContinuationOptions::default(),
            &map_options(1e-6),
        )
        .unwrap();
        let g = branch
            .bifurcations
            .iter()
            .find(|b| matches!(b.kind, BifurcationKind::Grazing { .. }))
            .unwrap_or_else(|| panic!("ω = {omega}: no grazing; end {:?}", branch.end));
        let error = (g.param - exact).abs();
        let u = g
            .uncertainty
            .unwrap_or_else(|| panic!("ω = {omega}: the relocation failed"));
        assert!(
            error > 1e-8,
            "ω = {omega}: the map's error must be visible here ({error:e})"
        );
        assert!(
            u >= error,
            "ω = {omega}: uncertainty {u:e} below the true error {error:e}"
        );
        // Not a vacuous bound: within the safety factor (and a margin) of the error.
        assert!(u <= 2.0 * SAFETY * error, "ω = {omega}: {u:e} vs {error:e}");
        assert!(
            g.bracket < 0.01 * error,
            "ω = {omega}: bracket {:e} vs error {error:e}",
            g.bracket
        );
    }
}

/// The bouncing ball's Γ_PD (Holmes 1982) at map rtol 1e-8: the ball's flight is a
/// parabola that the integrator follows exactly, so the true error is at rounding level
/// (about 2e-14); the uncertainty still covers it and is never below the bracket.
#[test]
fn the_bouncing_ball_period_doubling_uncertainty_covers_its_error() {
    for e in [0.5, 0.8] {
        let ball = BouncingBall {
            gamma: BouncingBall::gamma_period1(e) * 1.3,
            restitution: e,
        };
        let phi = ball.period1_phase().unwrap();
        let pi = std::f64::consts::PI;
        let spec = BranchSpec {
            param: BouncingBallParam::Gamma,
            from: ball.gamma,
            to: 2.0,
            phase: phi + 1.0,
            periods: 1,
        };
        let start = [ball.table(phi) + pi - 0.5, pi - 1.0];
        let branch = continue_orbit(
            &ball,
            start,
            &spec,
            &ContinuationOptions::default(),
            &map_options(1e-8),
        )
        .unwrap();
        let pd = branch
            .bifurcations
            .iter()
            .find(|b| b.kind == BifurcationKind::PeriodDoubling)
            .unwrap();
        let error = (pd.param - BouncingBall::gamma_period_doubling(e)).abs();
        let u = pd.uncertainty.expect("relocated");
        assert!(u >= error && u >= pd.bracket, "e = {e}: {u:e} vs {error:e}");
        assert!(u < 1e-12, "e = {e}: {u:e}");
    }
}

/// Two-parameter curve points carry the uncertainty of their first parameter by the same
/// rule (the point corrected again at its second parameter with the map tightened ×1/100):
/// on the bouncing ball's period-doubling curve Γ_PD(e) (Holmes 1982) at map rtol 1e-8,
/// every point has one, it covers the error to the closed form and is at least the
/// corrector's tolerance, and it is not inflated (the flight is exact, so the error is at
/// rounding level).
#[test]
fn curve_points_carry_an_uncertainty_that_covers_their_error() {
    use wheelrail_core::stability::{CurveSpec, NewtonOptions, continue_bifurcation};
    let e = 0.5;
    let ball = BouncingBall {
        gamma: BouncingBall::gamma_period1(e) * 1.3,
        restitution: e,
    };
    let phi = ball.period1_phase().unwrap();
    let pi = std::f64::consts::PI;
    let spec = BranchSpec {
        param: BouncingBallParam::Gamma,
        from: ball.gamma,
        to: 2.0,
        phase: phi + 1.0,
        periods: 1,
    };
    let start = [ball.table(phi) + pi - 0.5, pi - 1.0];
    let (opts, map) = (ContinuationOptions::default(), map_options(1e-8));
    let branch = continue_orbit(&ball, start, &spec, &opts, &map).unwrap();
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .unwrap();
    let curve = continue_bifurcation(
        &ball,
        pd,
        &CurveSpec {
            first: BouncingBallParam::Gamma,
            first_range: (0.5, 3.0),
            second: BouncingBallParam::Restitution,
            second_range: (0.5, 0.7),
            phase: phi + 1.0,
            periods: 1,
        },
        &opts,
        &map,
    )
    .unwrap();
    assert!(curve.points.len() > 3, "{} points", curve.points.len());
    let floor = NewtonOptions::default().tol * (3.0 - 0.5);
    for p in &curve.points {
        let u = p
            .uncertainty
            .unwrap_or_else(|| panic!("e = {}: none", p.second));
        let error = (p.first - BouncingBall::gamma_period_doubling(p.second)).abs();
        assert!(
            u >= error && u >= floor,
            "e = {}: {u:e} vs {error:e}",
            p.second
        );
        assert!(u < 1e-8, "e = {}: {u:e}", p.second);
    }
}
