//! Continuation of periodic orbits and their bifurcations against closed forms: the bouncing
//! ball's period doubling Γ_PD(e) (Holmes 1982) in one and two parameters, the impact
//! oscillator's grazing amplitude A_gr(ω) (known-values.md), quadratic convergence of the
//! shooting method.

use crate::common::map_options;
use wheelrail_core::reference::{
    BouncingBall, BouncingBallParam, ImpactOscillator, ImpactOscillatorParam,
};
use wheelrail_core::stability::{
    BifurcationKind, BranchSpec, ContinuationOptions, CurveKind, CurveSpec, NewtonOptions,
    continue_bifurcation, continue_orbit, find_orbit, switch_at_period_doubling,
};
use wheelrail_core::{Solver, SolverOptions};

fn ball_start(ball: &BouncingBall) -> ([f64; 2], f64) {
    // On the period-1 orbit, one time unit after take-off at phase φ with velocity π.
    let phi = ball.period1_phase().unwrap();
    let pi = std::f64::consts::PI;
    ([ball.table(phi) + pi - 0.5, pi - 1.0], phi + 1.0)
}

#[test]
fn bouncing_ball_period_doubling_is_located_to_1e_8() {
    for e in [0.5, 0.8] {
        let ball = BouncingBall {
            gamma: BouncingBall::gamma_period1(e) * 1.3,
            restitution: e,
        };
        let (start, phase) = ball_start(&ball);
        let spec = BranchSpec {
            param: BouncingBallParam::Gamma,
            from: ball.gamma,
            to: 2.0,
            phase,
            periods: 1,
        };
        let branch = continue_orbit(
            &ball,
            start,
            &spec,
            &ContinuationOptions::default(),
            &map_options(1e-12),
        )
        .unwrap();
        let pd: Vec<_> = branch
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
            .collect();
        assert_eq!(pd.len(), 1, "e = {e}: one period doubling");
        let exact = BouncingBall::gamma_period_doubling(e);
        assert!(
            (pd[0].param - exact).abs() < 1e-8,
            "e = {e}: Γ_PD located at {} vs {exact}",
            pd[0].param
        );
        // Stable before, unstable after, with one multiplier through −1.
        let (i, j) = pd[0].between;
        assert!(branch.points[i].stable() && !branch.points[j].stable());
        assert_eq!(branch.points[j].floquet.real_below_minus_one, 1);
        // Every point of the branch is a period-1 orbit with one impact.
        assert!(branch.points.iter().all(|p| p.impacts == 1));
    }
}

#[test]
fn bouncing_ball_period_doubling_curve_follows_the_closed_form() {
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    let (start, phase) = ball_start(&ball);
    let spec = BranchSpec {
        param: BouncingBallParam::Gamma,
        from: 1.2,
        to: 2.0,
        phase,
        periods: 1,
    };
    let (opts, m) = (ContinuationOptions::default(), map_options(1e-12));
    let branch = continue_orbit(&ball, start, &spec, &opts, &m).unwrap();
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
            second_range: (0.5, 0.8),
            phase,
            periods: 1,
        },
        &opts,
        &m,
    )
    .unwrap();
    assert_eq!(curve.kind, CurveKind::PeriodDoubling);
    assert!(curve.points.len() > 5, "{} points", curve.points.len());
    let last = curve.points.last().unwrap();
    assert!(last.second > 0.75, "the curve reaches e = {}", last.second);
    for p in &curve.points {
        let exact = BouncingBall::gamma_period_doubling(p.second);
        assert!(
            (p.first - exact).abs() < 1e-7,
            "e = {}: Γ = {} vs Γ_PD = {exact}",
            p.second,
            p.first
        );
    }
}

#[test]
fn bouncing_ball_doubled_branch_is_a_two_period_orbit() {
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    let (start, phase) = ball_start(&ball);
    let spec = BranchSpec {
        param: BouncingBallParam::Gamma,
        from: 1.2,
        to: 1.8,
        phase,
        periods: 1,
    };
    let (opts, m) = (ContinuationOptions::default(), map_options(1e-12));
    let branch = continue_orbit(&ball, start, &spec, &opts, &m).unwrap();
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .unwrap();
    let doubled = switch_at_period_doubling(&ball, pd, &spec, &opts, &m).unwrap();
    assert_eq!(doubled.periods, 2);
    let p = &doubled.points[1];
    assert!(
        p.param > pd.param,
        "a supercritical flip: the 2-cycle lies beyond Γ_PD"
    );
    assert_eq!(p.impacts, 2, "two impacts in two periods");
    assert!(p.stable());
    // It is no fixed point of the single map.
    let sys = ball.with_gamma(p.param);
    let once =
        wheelrail_core::stability::stroboscopic_map(&sys, p.state, phase, 1, None, &m).unwrap();
    let split = (once.coords[0] - p.state[0])
        .abs()
        .max((once.coords[1] - p.state[1]).abs());
    assert!(
        split > 1e-4,
        "the two points of the cycle differ by {split:e}"
    );
}

/// The non-impacting period-1 orbit of x'' + c x' + k x = A cos ωt grazes the stop x = d at
/// A_gr = d sqrt((k − ω²)² + (cω)²): 1.258968 at ω = 1.5 and 0.751665 at ω = 0.5 for
/// k = 1, c = 0.1, d = 1 (known-values.md).
#[test]
fn impact_oscillator_grazing_is_located_at_the_closed_form_amplitude() {
    for (omega, expected) in [(1.5, 1.258968), (0.5, 0.751665)] {
        let sys = ImpactOscillator {
            c: 0.1,
            k: 1.0,
            amplitude: 0.5 * expected,
            omega,
            stop: 1.0,
            restitution: 0.8,
        };
        let exact = sys.grazing_amplitude();
        assert!((exact - expected).abs() < 1e-6);
        // Start on the linear orbit.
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
            &map_options(1e-12),
        )
        .unwrap();
        let graze = branch
            .bifurcations
            .iter()
            .find(|b| matches!(b.kind, BifurcationKind::Grazing { .. }))
            .unwrap_or_else(|| panic!("ω = {omega}: no grazing found; end {:?}", branch.end));
        // The grazing is the only point reported (no fold or PD from the jump there), and
        // the rigid stop's square-root singularity ends the branch at it.
        assert_eq!(
            branch.bifurcations.len(),
            1,
            "ω = {omega}: {:?}",
            branch.bifurcations
        );
        assert_eq!(
            graze.kind,
            BifurcationKind::Grazing {
                impacts_before: 0,
                impacts_after: None
            }
        );
        assert!(
            (graze.param - exact).abs() < 1e-8 * exact,
            "ω = {omega}: grazing at {} vs A_gr = {exact}",
            graze.param
        );
    }
}

/// Newton's method converges quadratically: each residual is at most a constant times the
/// square of the one before, once it is small.
#[test]
fn shooting_converges_quadratically() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.5,
        omega: 1.2,
        stop: 1.0,
        restitution: 0.8,
    };
    let period = std::f64::consts::TAU / sys.omega;
    let mut run = Solver::new(&sys, 0.0, [0.0, 0.0], SolverOptions::default()).unwrap();
    run.integrate_to(8.0 * period, &mut ()).unwrap();
    let orbit = find_orbit(
        &sys,
        run.state(),
        0.0,
        1,
        &NewtonOptions {
            tol: 1e-13,
            ..NewtonOptions::default()
        },
        &map_options(1e-13),
    )
    .unwrap();
    let h = &orbit.residual_history;
    assert!(h.len() >= 3, "history {h:?}");
    assert!(orbit.residual < 1e-12);
    for w in h.windows(2) {
        if w[0] < 1e-2 && w[1] > 1e-12 {
            assert!(w[1] <= 10.0 * w[0] * w[0], "not quadratic: {h:?}");
        }
    }
}

/// A period-1 orbit found by shooting over two periods reports its minimal period: q = 1/1,
/// not 2/2.
#[test]
fn shooting_reports_the_minimal_period() {
    let sys = ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.5,
        omega: 1.2,
        stop: 1.0,
        restitution: 0.8,
    };
    let period = std::f64::consts::TAU / sys.omega;
    let mut run = Solver::new(&sys, 0.0, [0.0, 0.0], SolverOptions::default()).unwrap();
    run.integrate_to(60.0 * period, &mut ()).unwrap();
    let opts = NewtonOptions::default();
    let one = find_orbit(&sys, run.state(), 0.0, 1, &opts, &map_options(1e-12)).unwrap();
    let two = find_orbit(&sys, run.state(), 0.0, 2, &opts, &map_options(1e-12)).unwrap();
    assert_eq!((one.q(), one.minimal_periods), ("1/1".to_string(), 1));
    assert_eq!((two.periods, two.minimal_periods), (2, 1));
    assert_eq!(
        two.image.impacts, 2,
        "two impacts over the two periods solved"
    );
    assert_eq!(two.q(), "1/1");
    // Its multipliers are the squares of the period-1 orbit's.
    let m1 = one.floquet.leading().modulus;
    assert!((two.floquet.leading().modulus - m1 * m1).abs() < 1e-8);
}

/// `Direction::Both` from a start on an end of the range adds nothing beyond that end, and
/// the start appears once.
#[test]
fn both_directions_from_an_end_of_the_range_do_not_repeat_the_start() {
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    let (start, phase) = ball_start(&ball);
    let spec = BranchSpec {
        param: BouncingBallParam::Gamma,
        from: 1.2,
        to: 1.4,
        phase,
        periods: 1,
    };
    let opts = ContinuationOptions {
        direction: wheelrail_core::stability::Direction::Both,
        ..ContinuationOptions::default()
    };
    let branch = continue_orbit(&ball, start, &spec, &opts, &map_options(1e-12)).unwrap();
    let starts = branch.points.iter().filter(|p| p.param == 1.2).count();
    assert_eq!(
        starts,
        1,
        "{:?}",
        branch.points.iter().map(|p| p.param).collect::<Vec<_>>()
    );
    assert!(branch.points.windows(2).all(|w| w[1].param > w[0].param));
    assert_eq!(branch.points.last().unwrap().param, 1.4);
}

/// The Neimark-Sacker test function det(M ⊙ M − I) also vanishes at a real reciprocal pair
/// (a neutral saddle; Kuznetsov, *Elements of Applied Bifurcation Theory*, §10.2). The rule
/// of `neimark_sacker_argument` takes the pair with product nearest 1: the multipliers that
/// `wheelrail continue` once reported as a Neimark-Sacker point with argument NaN on the
/// 2/2 branch at ω = 1.03494 (2.32785, 1.39891, 0.429581, 0.353204: 2.32785 × 0.429581 =
/// 1.0000) are a neutral saddle; a pair on the unit circle beside a real reciprocal pair
/// that misses 1 is a Neimark-Sacker point, whatever the order of the multipliers.
#[test]
fn a_real_reciprocal_pair_is_a_neutral_saddle_not_a_neimark_sacker_point() {
    use wheelrail_core::stability::{floquet_multipliers, neimark_sacker_argument};
    let diag = |d: [f64; 4]| {
        let mut m = [[0.0; 4]; 4];
        for k in 0..4 {
            m[k][k] = d[k];
        }
        m
    };
    let saddle = floquet_multipliers(&diag([
        2.327848466685143,
        1.3989146198449223,
        0.42958122676769095,
        0.35320380875489615,
    ]))
    .unwrap();
    assert_eq!(neimark_sacker_argument(&saddle), None);
    // A rotation by 1.1 rad at modulus 1 + 1e-9 and a real pair (3, 0.3) with product 0.9.
    let (r, a) = (1.0 + 1e-9, 1.1f64);
    let mut m = diag([r * a.cos(), r * a.cos(), 3.0, 0.3]);
    m[0][1] = -r * a.sin();
    m[1][0] = r * a.sin();
    let ns = floquet_multipliers(&m).unwrap();
    let arg = neimark_sacker_argument(&ns).expect("a Neimark-Sacker pair");
    assert!((arg - a).abs() < 1e-12, "{arg}");
    // The same real pair moved to product 1 + 1e-12, nearer 1 than the complex pair's
    // |μ|² = 1 + 2e-9: now the root is the neutral saddle's.
    let mut m2 = m;
    m2[3][3] = (1.0 + 1e-12) / 3.0;
    assert_eq!(
        neimark_sacker_argument(&floquet_multipliers(&m2).unwrap()),
        None
    );
}
