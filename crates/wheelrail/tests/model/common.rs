//! Helpers of the model tests: the generic ones of the core's tests, and a slow oracle and
//! the paper preset for the wheel-rail model.
#![allow(dead_code)]

#[path = "../../../wheelrail-core/tests/core/common.rs"]
mod generic;
pub use generic::*;

use wheelrail::model::ContactMode;
use wheelrail::{WheelRail, WheelRailParams};

/// The slow, obviously correct oracle for the one-sided wheel-rail model: classical RK4 with
/// a tiny fixed step, and each switch located by bisection on the length of a single RK4
/// step from the last grid point. Returns the time and state of the next impact (rising
/// crossing of x1 = b) after `t0`.
pub fn oracle_next_impact(sys: &WheelRail, t0: f64, y0: [f64; 4], h: f64) -> (f64, [f64; 4]) {
    use wheelrail::PiecewiseSmooth;
    let b = sys.params().b;
    let rk4 = |mode: ContactMode, t: f64, y: &[f64; 4], h: f64| -> [f64; 4] {
        let f = |t: f64, y: &[f64; 4]| {
            let mut d = [0.0; 4];
            sys.rhs(mode, t, y, &mut d);
            d
        };
        let add = |y: &[f64; 4], k: &[f64; 4], s: f64| {
            let mut o = *y;
            for i in 0..4 {
                o[i] += s * k[i];
            }
            o
        };
        let k1 = f(t, y);
        let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
        let k4 = f(t + h, &add(y, &k3, h));
        let mut o = *y;
        for i in 0..4 {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    };
    // Time as base + n·h: summing h a million times at t ~ 3000 would drift by ~1e-9.
    let mut base = t0;
    let mut n = 0u64;
    let mut y = y0;
    let mut mode = sys.initial_mode(t0, &y0);
    let mut first = true;
    loop {
        let t = base + n as f64 * h;
        let yn = rk4(mode, t, &y, h);
        let crossed = match mode {
            ContactMode::Free => yn[0] > b,
            ContactMode::Contact => yn[0] < b,
        };
        if !crossed {
            n += 1;
            y = yn;
            first = false;
            continue;
        }
        // Bisection on the sub-step length s in (0, h].
        let (mut lo, mut hi) = (0.0, h);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let ym = rk4(mode, t, &y, mid);
            let c = match mode {
                ContactMode::Free => ym[0] > b,
                ContactMode::Contact => ym[0] < b,
            };
            if c {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let ys = rk4(mode, t, &y, hi);
        let t = t + hi;
        base = t;
        n = 0;
        y = ys;
        let entering = mode == ContactMode::Free;
        mode = if entering {
            ContactMode::Contact
        } else {
            ContactMode::Free
        };
        if entering && !first {
            return (t, y);
        }
        first = false;
    }
}

/// The paper preset at frequency `omega`.
pub fn paper_at(omega: f64) -> WheelRailParams {
    WheelRailParams {
        omega,
        ..WheelRailParams::paper()
    }
}
