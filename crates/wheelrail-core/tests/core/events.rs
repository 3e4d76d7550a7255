//! Event times against closed forms (`known-values.md`).

use crate::common::{Crossings, tolerant};
use wheelrail_core::integrate::ActionKind;
use wheelrail_core::reference::{FreeFall, HarmonicOscillator};
use wheelrail_core::system::CrossingDirection;
use wheelrail_core::{Method, Solver};

const G: f64 = 9.8;

fn fall(cubic: bool, e: f64) -> FreeFall {
    FreeFall {
        g: G,
        floor: 0.0,
        restitution: e,
        cubic_surface: cubic,
    }
}

/// How exactly a method's dense output can place an event when the solution is a
/// polynomial it integrates exactly: 1e-12 here, except for Verner 6(5), whose interpolant
/// weighs its twelve stages with coefficients up to 1.2e5 that cancel to O(1): their
/// rounding (and that of the sums) leaves errors of about 1e-11 · h |f| in the interpolated
/// state (measured: 2e-11 in x at θ = ½ of a unit step of this fall), so the time is good to
/// about 1e-11 on the long steps a quadratic allows.
fn event_time_floor(method: Method) -> f64 {
    if method == Method::Vern6 {
        1e-10
    } else {
        1e-12
    }
}

/// From height 50 with g = 9.8 the first impact is at sqrt(100/9.8) (known-values.md); the
/// degenerate surface x³ (DiffEqBase issue 671) must give the same time.
#[test]
fn free_fall_first_impact_time() {
    let exact = (100.0f64 / G).sqrt();
    for method in Method::ALL {
        for cubic in [false, true] {
            for rtol in [1e-6, 1e-9, 1e-12] {
                let sys = fall(cubic, 0.8);
                let mut s = Solver::new(&sys, 0.0, [50.0, 0.0], tolerant(method, rtol)).unwrap();
                let mut rec = Crossings::default();
                s.integrate_to(4.0, &mut rec).unwrap();
                assert_eq!(rec.all.len(), 1, "{} cubic={cubic}", method.name());
                let c = rec.all[0];
                // The solution is a quadratic, which every method integrates exactly, so the
                // time is limited by root finding and rounding only.
                assert!(
                    (c.t - exact).abs() < event_time_floor(method),
                    "{} cubic={cubic} rtol={rtol:e}: t = {} vs {exact}",
                    method.name(),
                    c.t
                );
                assert_eq!(c.direction, CrossingDirection::Falling);
                assert_eq!(c.action, ActionKind::Reset);
                // Both one-sided states are kept: v⁻ = −g t1, v⁺ = −e v⁻.
                assert!((c.state_before[1] + G * exact).abs() < 1e-9);
                assert!((c.state_after[1] - 0.8 * G * exact).abs() < 1e-9);
                assert_eq!(c.state_after[0], 0.0);
            }
        }
    }
}

/// With restitution e the impact times form a geometric series: the k-th flight lasts
/// 2 e^k v1 / g.
#[test]
fn free_fall_impact_times_form_a_geometric_series() {
    let e = 0.8;
    let t1 = (100.0f64 / G).sqrt();
    let v1 = G * t1;
    let sys = fall(false, e);
    let mut s = Solver::new(&sys, 0.0, [50.0, 0.0], tolerant(Method::Dp5, 1e-10)).unwrap();
    let mut rec = Crossings::default();
    // The impacts accumulate at t1 + 2 e v1 / (g (1 − e)) = 28.75; stop well before.
    s.integrate_to(20.0, &mut rec).unwrap();
    let mut expected = t1;
    for (k, c) in rec.all.iter().enumerate() {
        assert!(
            (c.t - expected).abs() < 1e-9 * expected,
            "impact {k}: {} vs {expected}",
            c.t
        );
        expected += 2.0 * e.powi(k as i32 + 1) * v1 / G;
    }
    // Impacts until t = 20: t1 + 2 v1/g Σ_{k=1}^{m} e^k <= 20.
    let mut count = 1;
    let mut t = t1;
    while t + 2.0 * e.powi(count) * v1 / G <= 20.0 {
        t += 2.0 * e.powi(count) * v1 / G;
        count += 1;
    }
    assert_eq!(rec.all.len(), count as usize);
}

/// y = sin t reaches the level 0.5 at π/6 + 2πk (rising) and 5π/6 + 2πk (falling); the
/// located times converge with the tolerance.
#[test]
fn harmonic_oscillator_level_crossings_converge_with_tolerance() {
    use std::f64::consts::PI;
    for method in Method::ALL {
        let mut errors = Vec::new();
        for rtol in [1e-5, 1e-8, 1e-11] {
            let sys = HarmonicOscillator { level: Some(0.5) };
            let mut s = Solver::new(&sys, 0.0, [0.0, 1.0], tolerant(method, rtol)).unwrap();
            let mut rec = Crossings::default();
            s.integrate_to(20.0, &mut rec).unwrap();
            let mut exact = Vec::new();
            for k in 0..4 {
                let base = 2.0 * PI * k as f64;
                for (t, d) in [
                    (base + PI / 6.0, CrossingDirection::Rising),
                    (base + 5.0 * PI / 6.0, CrossingDirection::Falling),
                ] {
                    if t < 20.0 {
                        exact.push((t, d));
                    }
                }
            }
            assert_eq!(
                rec.all.len(),
                exact.len(),
                "{} rtol {rtol:e}",
                method.name()
            );
            let err = rec
                .all
                .iter()
                .zip(&exact)
                .map(|(c, (t, d))| {
                    assert_eq!(c.direction, *d);
                    (c.t - t).abs()
                })
                .fold(0.0, f64::max);
            // DP5 and DOP853 propagate the higher-order solution (local extrapolation), so
            // their local errors sit well below the tolerance. RK4 with step doubling
            // propagates the very solution whose error it estimates, so its global error
            // grows like (number of steps) × rtol: a few thousand steps here.
            let factor = if method == Method::Rk4 { 1e4 } else { 100.0 };
            assert!(
                err < factor * rtol,
                "{} rtol {rtol:e}: error {err:e}",
                method.name()
            );
            errors.push(err);
        }
        assert!(
            errors[2] < errors[0] * 1e-3,
            "{}: errors do not shrink: {errors:?}",
            method.name()
        );
    }
}
