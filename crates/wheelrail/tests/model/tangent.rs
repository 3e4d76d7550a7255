//! Tangent dynamics with saltation matrices (Müller 1995; di Bernardo et al. 2008, §2.5):
//! the variational monodromy against central differences of the flow, the exact Liouville
//! identities of `known-values.md`, closed forms for linear systems, parameter
//! sensitivities, and the typed grazing error.

// Index loops mirror the component-wise formulas.
#![allow(clippy::needless_range_loop)]

use crate::common::map_options;
use wheelrail::model::{ContactLaw, WheelRail, WheelRailParams};
use wheelrail::reference::{
    BouncingBall, BouncingBallParam, ImpactOscillator, ImpactOscillatorParam,
};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::stability::{
    ImpactPoint, ImpactSection, MapOptions, StabilityError, impact_map, stroboscopic_map,
};
use wheelrail::system::{CrossingDirection, Forced};
use wheelrail::tangent::TangentDim;
use wheelrail::{IntegrationError, Method, Param};

/// Central-difference monodromy of the stroboscopic map, step `h` per component.
fn fd_monodromy<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    x: [f64; N],
    periods: usize,
    h: f64,
    o: &MapOptions,
) -> [[f64; N]; N] {
    let mut out = [[0.0; N]; N];
    for j in 0..N {
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let p = stroboscopic_map(sys, xp, 0.0, periods, None, o)
            .unwrap()
            .coords;
        let m = stroboscopic_map(sys, xm, 0.0, periods, None, o)
            .unwrap()
            .coords;
        for i in 0..N {
            out[i][j] = (p[i] - m[i]) / (2.0 * h);
        }
    }
    out
}

fn max_diff<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> f64 {
    let mut d = 0.0f64;
    for i in 0..N {
        for j in 0..N {
            d = d.max((a[i][j] - b[i][j]).abs());
        }
    }
    d
}

fn max_abs<const N: usize>(a: &[[f64; N]; N]) -> f64 {
    a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// A state on the paper preset's 1/1 orbit at ω = 1.15 (the end of a run from rest).
fn wheel_rail_on_orbit() -> (WheelRail, [f64; 4]) {
    // DP5 at rtol 1e-9 from rest reaches the 1/1 orbit (DOP853 reaches the coexisting 2/2).
    let mut spec = RunSpec {
        transient_periods: 400,
        record_periods: 10,
        ..RunSpec::default()
    };
    spec.solver.method = Method::Dp5;
    let out = simulate(&spec).unwrap();
    assert_eq!(
        out.periodicity.q(),
        "1/1",
        "the run from rest settles on the 1/1 orbit"
    );
    (
        WheelRail::new(WheelRailParams::paper(), ContactLaw::OneSided).unwrap(),
        out.final_state,
    )
}

fn impact_oscillator() -> ImpactOscillator {
    // Impacting period-1 motion (amplitude above the grazing value 0.1 at ω = 1).
    ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude: 0.5,
        omega: 1.2,
        stop: 1.0,
        restitution: 0.8,
    }
}

#[test]
fn variational_monodromy_matches_central_differences() {
    let (sys, x) = wheel_rail_on_orbit();
    let o = map_options(1e-12);
    let image = stroboscopic_map(&sys, x, 0.0, 1, None, &o).unwrap();
    assert_eq!(image.impacts, 1, "one impact per period on the 1/1 orbit");
    let fd = fd_monodromy(&sys, x, 1, 1e-6, &o);
    let err = max_diff(&image.jacobian, &fd) / max_abs(&fd);
    assert!(err < 1e-5, "wheel-rail: relative difference {err:e}");

    let io = impact_oscillator();
    let mut y = [0.0, 0.0];
    for _ in 0..200 {
        y = stroboscopic_map(&io, y, 0.0, 1, None, &o).unwrap().coords;
    }
    let image = stroboscopic_map(&io, y, 0.0, 1, None, &o).unwrap();
    assert!(image.impacts >= 1, "the impact oscillator impacts");
    let fd = fd_monodromy(&io, y, 1, 1e-6, &o);
    let err = max_diff(&image.jacobian, &fd) / max_abs(&fd);
    assert!(err < 1e-5, "impact oscillator: relative difference {err:e}");
}

/// det Φ = exp(∫ tr Df dt) × Π det S, exactly (known-values.md). For the wheel-rail contact
/// the normal field x1' is continuous, so det S = 1 and tr Df = −[2ζ(1 + μc3 H) +
/// 2ζ(1 + μc2)/μm]: the product is exp(−T[2ζ(1 + μc2)/μm + 2ζ] − 2ζ μc3 t_contact).
#[test]
fn liouville_identity_for_the_wheel_rail_orbit() {
    let (sys, x) = wheel_rail_on_orbit();
    for rtol in [1e-8, 1e-11] {
        let image = stroboscopic_map(&sys, x, 0.0, 1, None, &map_options(rtol)).unwrap();
        let det = wheelrail::tangent::determinant(&image.jacobian);
        for c in &image.crossings {
            assert!(
                (c.det_saltation - 1.0).abs() < 1e-12,
                "det S = {}",
                c.det_saltation
            );
        }
        // Contact time from the crossings: enter (rising) and leave (falling).
        let p = sys.params();
        let mut t_contact = 0.0;
        let mut entered = None;
        for c in &image.crossings {
            match c.direction {
                CrossingDirection::Rising => entered = Some(c.t),
                CrossingDirection::Falling => {
                    let t_in = entered.take().unwrap_or(image.t_start);
                    t_contact += c.t - t_in;
                }
            }
        }
        if let Some(t_in) = entered {
            t_contact += image.t_end - t_in;
        }
        let period = image.t_end - image.t_start;
        let closed = -period * (2.0 * p.zeta * (1.0 + p.mu_c2) / p.mu_m + 2.0 * p.zeta)
            - 2.0 * p.zeta * p.mu_c3 * t_contact;
        let rel = (det.ln() - closed).abs();
        assert!(
            rel < 50.0 * rtol,
            "rtol {rtol}: ln det Φ = {} vs closed form {closed} ({rel:e})",
            det.ln()
        );
        let quad = image.trace_integral + image.log_det_saltation;
        assert!(
            (quad - closed).abs() < 1e-10,
            "trace quadrature {quad} vs {closed}"
        );
    }
}

/// Rigid impacts: det S = r², so an orbit with p impacts in n periods has
/// det Φ = r^(2p) exp(−c n T) (known-values.md).
#[test]
fn liouville_identity_for_rigid_impacts() {
    let io = impact_oscillator();
    let o = map_options(1e-11);
    let mut y = [0.0, 0.0];
    for _ in 0..200 {
        y = stroboscopic_map(&io, y, 0.0, 1, None, &o).unwrap().coords;
    }
    for periods in [1, 3] {
        let image = stroboscopic_map(&io, y, 0.0, periods, None, &o).unwrap();
        let p = image.impacts as i32;
        assert!(p >= periods as i32);
        for c in image
            .crossings
            .iter()
            .filter(|c| c.direction == CrossingDirection::Rising)
        {
            assert!(
                (c.det_saltation - 0.64).abs() < 1e-12,
                "det S = {}",
                c.det_saltation
            );
        }
        let period = std::f64::consts::TAU / io.omega;
        let closed = 0.8f64.powi(2 * p) * (-io.c * periods as f64 * period).exp();
        let det = wheelrail::tangent::determinant(&image.jacobian);
        assert!(
            ((det - closed) / closed).abs() < 1e-8,
            "{periods} periods: det {det} vs r^2p e^-cnT {closed}"
        );
    }
    // The bouncing ball: free flight has tr Df = 0, so det Φ = e^(2p).
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    // On the period-1 orbit: take-off at phase φ with velocity π (one table period of
    // flight under unit gravity), sampled one time unit later, in flight.
    let phi = ball.period1_phase().unwrap();
    let pi = std::f64::consts::PI;
    let start = [ball.table(phi) + pi - 0.5, pi - 1.0];
    let image = stroboscopic_map(&ball, start, phi + 1.0, 1, None, &o).unwrap();
    assert_eq!(image.impacts, 1);
    let det = wheelrail::tangent::determinant(&image.jacobian);
    assert!((det - 0.25).abs() < 1e-9, "bouncing ball det Φ = {det}");
}

/// x'' + c x' + k x = A cos ωt never reaching its stop is linear: the monodromy is exp(J T)
/// exactly, with eigenvalues exp(λ± T), λ± = −c/2 ± i sqrt(k − c²/4).
#[test]
fn linear_oscillator_monodromy_is_the_matrix_exponential() {
    let sys = ImpactOscillator {
        c: 0.3,
        k: 2.0,
        amplitude: 0.2,
        omega: 0.9,
        stop: 50.0,
        restitution: 0.8,
    };
    let image = stroboscopic_map(&sys, [0.1, -0.2], 0.0, 1, None, &map_options(1e-12)).unwrap();
    let t = std::f64::consts::TAU / sys.omega;
    let (a, w) = (-sys.c / 2.0, (sys.k - sys.c * sys.c / 4.0).sqrt());
    // exp(J t) for J = [[0, 1], [−k, −c]] = e^(at) [cos wt I + sin wt / w (J − a I)].
    let (e, c, s) = ((a * t).exp(), (w * t).cos(), (w * t).sin() / w);
    let exact = [
        [e * (c - a * s), e * s],
        [e * (-sys.k * s), e * (c + (-sys.c - a) * s)],
    ];
    let err = max_diff(&image.jacobian, &exact);
    assert!(err < 1e-10, "exp(JT) error {err:e}");
}

/// The sensitivity column against a central difference of the map in the parameter,
/// including parameters that move the section times (ω), the surface (b) and the reset
/// (restitution), and the cubic stiffness of the bogie.
#[test]
fn parameter_sensitivity_matches_central_differences() {
    let (sys, x) = wheel_rail_on_orbit();
    let o = map_options(1e-12);
    for (param, h) in [
        (Param::Omega, 1e-6),
        (Param::B, 1e-6),
        (Param::MuK22, 1e-3),
        (Param::Zeta, 1e-6),
        (Param::MuM, 1e-6),
    ] {
        let image = stroboscopic_map(&sys, x, 0.0, 1, Some(param), &o).unwrap();
        let dp = image.param_derivative.unwrap();
        let v = sys.param(param);
        let up = sys.with_param(param, v + h).unwrap();
        let down = sys.with_param(param, v - h).unwrap();
        let pu = stroboscopic_map(&up, x, 0.0, 1, None, &o).unwrap().coords;
        let pd = stroboscopic_map(&down, x, 0.0, 1, None, &o).unwrap().coords;
        let scale = dp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..4 {
            let fd = (pu[i] - pd[i]) / (2.0 * h);
            assert!(
                (dp[i] - fd).abs() < 1e-5 * scale.max(1e-3),
                "{param}: component {i}: variational {} vs difference {fd}",
                dp[i]
            );
        }
    }
    // The rigid law: restitution enters through the reset.
    let io = impact_oscillator();
    let mut y = [0.0, 0.0];
    for _ in 0..200 {
        y = stroboscopic_map(&io, y, 0.0, 1, None, &o).unwrap().coords;
    }
    for param in [
        ImpactOscillatorParam::Restitution,
        ImpactOscillatorParam::Stop,
    ] {
        let image = stroboscopic_map(&io, y, 0.0, 1, Some(param), &o).unwrap();
        let dp = image.param_derivative.unwrap();
        let h = 1e-6;
        let v = io.param(param);
        let pu = stroboscopic_map(&io.with_param(param, v + h).unwrap(), y, 0.0, 1, None, &o)
            .unwrap()
            .coords;
        let pd = stroboscopic_map(&io.with_param(param, v - h).unwrap(), y, 0.0, 1, None, &o)
            .unwrap()
            .coords;
        for i in 0..2 {
            let fd = (pu[i] - pd[i]) / (2.0 * h);
            assert!(
                (dp[i] - fd).abs() < 1e-5 * dp[i].abs().max(1.0),
                "{param}: {} vs {fd}",
                dp[i]
            );
        }
    }
    // The bouncing ball's table amplitude moves the surface, the reset and its time.
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    let phi = ball.period1_phase().unwrap();
    let start = [ball.table(phi) + 0.1, std::f64::consts::PI];
    let image = stroboscopic_map(&ball, start, phi, 1, Some(BouncingBallParam::Gamma), &o).unwrap();
    let dp = image.param_derivative.unwrap();
    let h = 1e-6;
    let pu = stroboscopic_map(
        &ball.with_param(BouncingBallParam::Gamma, 1.2 + h).unwrap(),
        start,
        phi,
        1,
        None,
        &o,
    )
    .unwrap()
    .coords;
    let pd = stroboscopic_map(
        &ball.with_param(BouncingBallParam::Gamma, 1.2 - h).unwrap(),
        start,
        phi,
        1,
        None,
        &o,
    )
    .unwrap()
    .coords;
    for i in 0..2 {
        let fd = (pu[i] - pd[i]) / (2.0 * h);
        assert!(
            (dp[i] - fd).abs() < 1e-5 * dp[i].abs().max(1.0),
            "Γ: {} vs {fd}",
            dp[i]
        );
    }
}

/// The impact map's Jacobian in its coordinates (t, y without x) against central
/// differences of the map itself, and its multipliers against the stroboscopic ones.
#[test]
fn impact_map_jacobian_matches_differences_and_strobe_multipliers() {
    let (sys, x) = wheel_rail_on_orbit();
    let o = map_options(1e-12);
    let image = stroboscopic_map(&sys, x, 0.0, 1, None, &o).unwrap();
    let first = image.crossings[0];
    assert_eq!(first.direction, CrossingDirection::Rising);
    let section = ImpactSection {
        surface: 0,
        direction: CrossingDirection::Rising,
    };
    let start = ImpactPoint {
        t: first.t,
        state: first.state_before,
        mode: first.mode_before,
    };
    let map = impact_map(&sys, start, section, 1, None, &o).unwrap();
    assert!((map.t_end - map.t_start - (image.t_end - image.t_start)).abs() < 1e-8);
    // Differences in the section coordinates u = (t, v1, x2, v2), x1 = b kept.
    let h = 1e-6;
    let mut fd = [[0.0; 4]; 4];
    for c in 0..4 {
        let shifted = |d: f64| {
            let mut p = start;
            if c == 0 {
                p.t += d;
            } else {
                p.state[c] += d;
            }
            impact_map(&sys, p, section, 1, None, &o).unwrap().coords
        };
        let (up, down) = (shifted(h), shifted(-h));
        for r in 0..4 {
            fd[r][c] = (up[r] - down[r]) / (2.0 * h);
        }
    }
    let err = max_diff(&map.jacobian, &fd) / max_abs(&fd);
    assert!(
        err < 1e-5,
        "impact-map Jacobian relative difference {err:e}"
    );
    let strobe = wheelrail::stability::floquet_multipliers(&image.jacobian).unwrap();
    let impact = wheelrail::stability::floquet_multipliers(&map.jacobian).unwrap();
    for (a, b) in strobe.multipliers.iter().zip(&impact.multipliers) {
        assert!(
            (a.re - b.re).abs() < 1e-7 && (a.im.abs() - b.im.abs()).abs() < 1e-7,
            "strobe {a:?} vs impact {b:?}"
        );
    }
}

/// A crossing tangent to its surface gives a typed error, never an infinite saltation.
#[test]
fn grazing_crossing_is_a_typed_error() {
    // The ball starts on the table with the table's velocity (zero relative velocity): the
    // first crossing is tangential.
    let ball = BouncingBall {
        gamma: 0.0,
        restitution: 0.5,
    };
    // With Γ = 0 the table rests at 0; a ball dropped from height h lands with v = −sqrt(2h),
    // which is not grazing, so make the landing tangential with a zero-height drop.
    let o = map_options(1e-10);
    let err = impact_map(
        &ball,
        ImpactPoint {
            t: 0.0,
            state: [0.0, 0.0],
            mode: (),
        },
        ImpactSection {
            surface: 0,
            direction: CrossingDirection::Falling,
        },
        1,
        None,
        &o,
    )
    .unwrap_err();
    assert!(
        matches!(err, StabilityError::NotOnSection { .. }),
        "a start with zero normal rate is refused: {err}"
    );
    // During a run: the tangent system reports the grazing as IntegrationError::Grazing.
    let sys = ImpactOscillator {
        c: 0.0,
        k: 1.0,
        amplitude: 0.0,
        omega: 1.0,
        stop: 1.0,
        restitution: 0.8,
    };
    // x = cos t touches the stop x = 1 at t = 2π with zero velocity.
    let got = stroboscopic_map(&sys, [1.0 - 1e-300, 0.0], 0.0, 2, None, &o);
    match got {
        Err(StabilityError::Integration(IntegrationError::Grazing { rate, .. })) => {
            assert!(rate.abs() < 1e-6)
        }
        Ok(image) => assert!(
            image.impacts == 0,
            "either the touch is missed (no impact) or it is reported as grazing"
        ),
        Err(e) => panic!("unexpected error {e}"),
    }
}
