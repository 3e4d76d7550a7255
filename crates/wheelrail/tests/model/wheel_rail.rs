//! The wheel-rail model of paper Eq 8 with the one-sided contact: agreement of the methods
//! and of a slow oracle on a periodic orbit, energy conservation without damping and
//! forcing, and the stable 1/1 orbit of the `paper` preset at ω = 1.15.

use crate::common::{Crossings, StopAt, max_diff, oracle_next_impact, paper_at, tolerant};
use std::f64::consts::TAU;
use wheelrail::integrate::{ActionKind, Crossing};
use wheelrail::model::ContactMode;
use wheelrail::system::CrossingDirection;
use wheelrail::{ContactLaw, Method, Solver, WheelRail, WheelRailParams};

/// A point near the 1/1 orbit of the paper preset at ω = 1.15 (an initial guess, refined
/// by the tests): an impact (x1 = b, entering the rail) at phase 1.588.
const NEAR_1_1: (f64, [f64; 4]) = (1.588, [0.55, 1.19, 0.127, 0.0036]);

fn is_impact(c: &Crossing<4, ContactMode>) -> bool {
    c.direction == CrossingDirection::Rising && c.action == ActionKind::Switch
}

/// Converges onto the 1/1 orbit from the guess and returns the last impact (t, state) and
/// the impacts of the last `keep` periods.
fn settle_on_1_1(method: Method, rtol: f64, periods: u32) -> Vec<(f64, [f64; 4])> {
    let p = paper_at(1.15);
    let sys = WheelRail::new(p, ContactLaw::OneSided).unwrap();
    let t0 = NEAR_1_1.0 / p.omega;
    let mut s = Solver::new(&sys, t0, NEAR_1_1.1, tolerant(method, rtol)).unwrap();
    let mut rec = Crossings::default();
    s.integrate_to(t0 + periods as f64 * p.forcing_period(), &mut rec)
        .unwrap();
    rec.all
        .iter()
        .filter(|c| is_impact(c))
        .map(|c| (c.t, c.state_before))
        .collect()
}

/// The "done" criterion of the core engine: a long transient settles on a stable 1/1
/// orbit whose impact velocity and phase repeat to better than 1e-8 from impact to impact.
#[test]
fn paper_preset_settles_on_a_stable_1_1_orbit() {
    let impacts = settle_on_1_1(Method::Dp5, 1e-9, 300);
    let omega = 1.15;
    let last = &impacts[impacts.len() - 10..];
    for w in last.windows(2) {
        let (ta, ya) = w[0];
        let (tb, yb) = w[1];
        // One impact per forcing period.
        assert!((tb - ta - TAU / omega).abs() < 1e-8, "period {}", tb - ta);
        assert!(
            (yb[1] - ya[1]).abs() < 1e-8,
            "impact velocity {} vs {}",
            ya[1],
            yb[1]
        );
        let dphase = ((omega * tb).rem_euclid(TAU) - (omega * ta).rem_euclid(TAU)).abs();
        assert!(dphase < 1e-8, "phase change {dphase}");
        assert!(
            (ya[0] - 0.55).abs() < 1e-14,
            "impact on the surface: x1 = {}",
            ya[0]
        );
    }
}

/// DP5 and DOP853 agree on the 1/1 orbit to 1e-7, and both agree with the slow oracle
/// (RK4, h = 2e-5, bisection-located switches) and with RK4 step doubling.
#[test]
fn methods_and_oracle_agree_on_the_1_1_orbit() {
    let impacts = settle_on_1_1(Method::Dp5, 1e-11, 300);
    let (t0, y0) = *impacts.last().unwrap();
    let p = paper_at(1.15);
    let sys = WheelRail::new(p, ContactLaw::OneSided).unwrap();
    let next = |method: Method| {
        let mut s = Solver::new(&sys, t0, y0, tolerant(method, 1e-11)).unwrap();
        let mut stop = StopAt {
            pick: is_impact,
            hit: None,
        };
        s.integrate_to(t0 + 2.0 * p.forcing_period(), &mut stop)
            .unwrap();
        let c = stop.hit.unwrap();
        (c.t, c.state_before)
    };
    let (t_dp5, y_dp5) = next(Method::Dp5);
    let (t_853, y_853) = next(Method::Dop853);
    let (t_rk4, y_rk4) = next(Method::Rk4);
    let (t_or, y_or) = oracle_next_impact(&sys, t0, y0, 2e-5);
    // On the orbit, the next impact is the start point one period later.
    assert!((t_dp5 - t0 - p.forcing_period()).abs() < 1e-8);
    assert!(max_diff(&y_dp5, &y0) < 1e-8);
    assert!((t_dp5 - t_853).abs() < 1e-7, "{t_dp5} vs {t_853}");
    assert!(max_diff(&y_dp5, &y_853) < 1e-7, "{y_dp5:?} vs {y_853:?}");
    assert!((t_dp5 - t_rk4).abs() < 1e-7, "{t_dp5} vs {t_rk4}");
    assert!(max_diff(&y_dp5, &y_rk4) < 1e-7, "{y_dp5:?} vs {y_rk4:?}");
    // The oracle's RK4 at h = 2e-5 has a truncation error below 1e-12 over one period
    // (halving h changes its result by less than that); the adaptive runs at rtol 1e-11
    // differ from each other by a few 1e-11.
    assert!((t_dp5 - t_or).abs() < 1e-9, "{t_dp5} vs oracle {t_or}");
    assert!(
        max_diff(&y_dp5, &y_or) < 1e-9,
        "{y_dp5:?} vs oracle {y_or:?}"
    );
}

/// At ω = 1.15 a stable 2/2 orbit coexists with the 1/1 orbit (a finding of this
/// implementation: which one the rest state reaches depends on the integration tolerance).
/// Both methods keep it.
#[test]
fn a_2_2_orbit_coexists_at_omega_1_15() {
    // Impact state of the 2/2 orbit, found from rest with DOP853 at rtol 1e-9.
    let guess = (1.5964, [0.55, 1.1949, 0.0998, -0.2135]);
    let p = paper_at(1.15);
    let sys = WheelRail::new(p, ContactLaw::OneSided).unwrap();
    for method in [Method::Dp5, Method::Dop853] {
        let t0 = guess.0 / p.omega;
        let mut s = Solver::new(&sys, t0, guess.1, tolerant(method, 1e-10)).unwrap();
        let mut rec = Crossings::default();
        s.integrate_to(t0 + 400.0 * p.forcing_period(), &mut rec)
            .unwrap();
        let v: Vec<f64> = rec
            .all
            .iter()
            .filter(|c| is_impact(c))
            .map(|c| c.state_before[1])
            .collect();
        let n = v.len();
        // Alternating impact velocities 1.1949 and 1.1542, repeating every second impact.
        assert!((v[n - 1] - v[n - 3]).abs() < 1e-8, "{}", method.name());
        assert!((v[n - 1] - v[n - 2]).abs() > 0.03, "{}", method.name());
    }
}

/// With ζ = 0 and no forcing the system is conservative, and the contact spring force is
/// continuous at x1 = b: the energy is conserved across every contact to the tolerance.
#[test]
fn energy_is_conserved_across_contacts_without_damping_and_forcing() {
    let p = WheelRailParams {
        zeta: 0.0,
        forcing: 0.0,
        ..WheelRailParams::paper()
    };
    let sys = WheelRail::new(p, ContactLaw::OneSided).unwrap();
    let y0 = [0.3, 1.0, 0.05, 0.0];
    let e0 = sys.energy(&y0, ContactMode::Free);
    for method in Method::ALL {
        let mut drifts = Vec::new();
        for rtol in [1e-8, 1e-11] {
            let mut s = Solver::new(&sys, 0.0, y0, tolerant(method, rtol)).unwrap();
            let mut rec = Crossings::default();
            s.integrate_to(200.0, &mut rec).unwrap();
            assert!(
                rec.all.len() > 40,
                "{}: only {} crossings",
                method.name(),
                rec.all.len()
            );
            let mut worst = 0.0f64;
            for c in &rec.all {
                // At x1 = b the contact energy term vanishes in both modes.
                let e = sys.energy(&c.state_before, c.mode_before);
                worst = worst.max((e - e0).abs() / e0);
            }
            // Error per step is about rtol; over the ~10^4 steps of this run the drift is
            // bounded by steps × rtol.
            let steps = s.stats().accepted_steps as f64;
            assert!(
                worst < steps * rtol,
                "{} rtol {rtol:e}: drift {worst:e}",
                method.name()
            );
            drifts.push(worst);
        }
        assert!(
            drifts[1] < 1e-2 * drifts[0],
            "{}: {drifts:?}",
            method.name()
        );
    }
}
