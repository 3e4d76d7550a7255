//! The exact bouncing-ball model (known-values.md; Holmes 1982, J. Sound Vib. 84; Luck &
//! Mehta 1993): period-1 existence at Γ = π(1−e)/(1+e), period doubling at
//! Γ_PD = sqrt[(π(1−e)/(1+e))² + (2(1+e²)/(1+e)²)²], and det J = e² on the period-1 orbit.

use crate::common::{StopAt, tolerant};
use std::f64::consts::{PI, TAU};
use wheelrail_core::integrate::Crossing;
use wheelrail_core::reference::BouncingBall;
use wheelrail_core::{Method, Solver};

/// One impact-to-impact map: from take-off at time t with velocity u (on the table) to the
/// next take-off.
fn next_impact(sys: &BouncingBall, method: Method, t: f64, u: f64) -> (f64, f64) {
    let y0 = [sys.table(t), u];
    let mut s = Solver::new(sys, t, y0, tolerant(method, 1e-12)).unwrap();
    let mut stop = StopAt {
        pick: |_: &Crossing<2, ()>| true,
        hit: None,
    };
    s.integrate_to(t + 100.0, &mut stop).unwrap();
    let c = stop.hit.expect("the ball lands within 100 time units");
    (c.t, c.state_after[1])
}

/// Impact phases (mod 2π) of `count` successive impacts after `skip` transient ones.
fn phases(
    sys: &BouncingBall,
    method: Method,
    t0: f64,
    u0: f64,
    skip: usize,
    count: usize,
) -> Vec<(f64, f64)> {
    let (mut t, mut u) = (t0, u0);
    let mut out = Vec::new();
    for k in 0..skip + count {
        let (tn, un) = next_impact(sys, method, t, u);
        if k >= skip {
            out.push((tn, un));
        }
        t = tn;
        u = un;
    }
    out
}

fn period1_start(sys: &BouncingBall) -> (f64, f64) {
    let phi = sys.period1_phase().expect("period-1 orbit exists");
    // Take-off at phase φ with velocity π: one table period of flight under unit gravity.
    (phi, PI)
}

/// Just above Γ_min the analytic period-1 orbit exists and the integrator keeps it: every
/// flight lasts exactly one table period and the impact phase is arccos(Γ_min/Γ).
#[test]
fn period1_orbit_exists_above_threshold() {
    for e in [0.5, 0.8] {
        let gmin = BouncingBall::gamma_period1(e);
        let sys = BouncingBall {
            gamma: 1.05 * gmin,
            restitution: e,
        };
        let (t0, u0) = period1_start(&sys);
        let phi = sys.period1_phase().unwrap();
        for method in Method::ALL {
            let seq = phases(&sys, method, t0, u0, 0, 20);
            let mut t_prev = t0;
            for (t, u) in seq {
                assert!(
                    (t - t_prev - TAU).abs() < 1e-7,
                    "{} e={e}: flight {}",
                    method.name(),
                    t - t_prev
                );
                assert!(
                    (t.rem_euclid(TAU) - phi).abs() < 1e-7,
                    "{} e={e}",
                    method.name()
                );
                assert!((u - PI).abs() < 1e-7);
                t_prev = t;
            }
        }
    }
}

/// Below Γ_min no period-1 orbit exists: started at phase 0 with velocity π (the would-be
/// orbit at the threshold), the ball does not keep bouncing once per table period.
#[test]
fn no_period1_orbit_below_threshold() {
    let e = 0.5;
    let sys = BouncingBall {
        gamma: 0.95 * BouncingBall::gamma_period1(e),
        restitution: e,
    };
    assert!(sys.period1_phase().is_none());
    let (mut t, mut u) = (0.0, PI);
    let mut kept = true;
    for _ in 0..20 {
        let y0 = [sys.table(t), u];
        let mut s = Solver::new(&sys, t, y0, tolerant(Method::Dp5, 1e-10)).unwrap();
        let mut stop = StopAt {
            pick: |_: &Crossing<2, ()>| true,
            hit: None,
        };
        match s.integrate_to(t + 100.0, &mut stop) {
            Ok(_) => {}
            Err(_) => {
                // Chattering to rest on the table: certainly not period 1.
                kept = false;
                break;
            }
        }
        let c = stop.hit.unwrap();
        if (c.t - t - TAU).abs() > 1e-3 {
            kept = false;
            break;
        }
        t = c.t;
        u = c.state_after[1];
    }
    assert!(!kept, "a period-1 orbit persisted below Γ_min");
}

/// Below Γ_PD a perturbed period-1 orbit converges back; above it the impacts alternate
/// (period 2).
#[test]
fn period_doubling_threshold() {
    for e in [0.5, 0.8] {
        let gpd = BouncingBall::gamma_period_doubling(e);
        for (factor, expect_period) in [(0.97, 1usize), (1.03, 2usize)] {
            let sys = BouncingBall {
                gamma: factor * gpd,
                restitution: e,
            };
            let (t0, u0) = period1_start(&sys);
            // Perturb the take-off velocity.
            let seq = phases(&sys, Method::Dp5, t0, u0 + 1e-3, 3000, 8);
            let ph: Vec<f64> = seq.iter().map(|(t, _)| t.rem_euclid(TAU)).collect();
            let one = ph
                .windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max);
            let two = ph
                .windows(3)
                .map(|w| (w[2] - w[0]).abs())
                .fold(0.0, f64::max);
            let period = if one < 1e-6 {
                1
            } else if two < 1e-6 {
                2
            } else {
                0
            };
            assert_eq!(
                period, expect_period,
                "e={e} Γ={:.4} (Γ_PD={gpd:.6}): phases {ph:?}",
                sys.gamma
            );
        }
    }
}

/// On the period-1 orbit the impact map (take-off time, take-off velocity) has
/// det J = e²: the ratio of relative impact velocities that the exact map carries
/// telescopes to one on a periodic orbit. A strong check of event location and reset.
#[test]
fn impact_map_determinant_is_e_squared_on_the_period1_orbit() {
    for e in [0.5, 0.8] {
        let sys = BouncingBall {
            gamma: 1.2 * BouncingBall::gamma_period1(e),
            restitution: e,
        };
        let (t0, u0) = period1_start(&sys);
        for method in Method::ALL {
            let d = 1e-6;
            let f = |t: f64, u: f64| next_impact(&sys, method, t, u);
            let (tp, up) = f(t0 + d, u0);
            let (tm, um) = f(t0 - d, u0);
            let (tq, uq) = f(t0, u0 + d);
            let (tr, ur) = f(t0, u0 - d);
            let j11 = (tp - tm) / (2.0 * d);
            let j21 = (up - um) / (2.0 * d);
            let j12 = (tq - tr) / (2.0 * d);
            let j22 = (uq - ur) / (2.0 * d);
            let det = j11 * j22 - j12 * j21;
            assert!(
                (det - e * e).abs() < 1e-5,
                "{} e={e}: det = {det}, e² = {}",
                method.name(),
                e * e
            );
        }
    }
}
