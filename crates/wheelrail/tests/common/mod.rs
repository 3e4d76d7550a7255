//! Shared helpers of the integration tests.
#![allow(dead_code)]

use wheelrail::integrate::{Crossing, Flow, Observer, Segment};
use wheelrail::model::ContactMode;
use wheelrail::{Method, SolverOptions, Tolerances, WheelRail, WheelRailParams};

/// Options that force constant steps of size `h`: the tolerance is so loose that no step
/// is rejected and `h_max` caps the growth.
pub fn fixed_step(method: Method, h: f64) -> SolverOptions {
    SolverOptions {
        method,
        tol: Tolerances {
            rtol: 0.5,
            atol: 1e30,
        },
        h_max: h,
        h_init: Some(h),
        ..SolverOptions::default()
    }
}

/// Options with tolerance pair `(rtol, atol = rtol * 1e-3)`.
pub fn tolerant(method: Method, rtol: f64) -> SolverOptions {
    SolverOptions {
        method,
        tol: Tolerances {
            rtol,
            atol: rtol * 1e-3,
        },
        ..SolverOptions::default()
    }
}

/// Records every crossing.
pub struct Crossings<const N: usize, M> {
    pub all: Vec<Crossing<N, M>>,
}

impl<const N: usize, M> Default for Crossings<N, M> {
    fn default() -> Self {
        Crossings { all: Vec::new() }
    }
}

impl<const N: usize, M: Copy> Observer<N, M> for Crossings<N, M> {
    fn on_crossing(&mut self, c: &Crossing<N, M>) -> Flow {
        self.all.push(*c);
        Flow::Continue
    }
}

/// Stops at the first crossing that `pick` accepts.
pub struct StopAt<const N: usize, M, F: Fn(&Crossing<N, M>) -> bool> {
    pub pick: F,
    pub hit: Option<Crossing<N, M>>,
}

impl<const N: usize, M: Copy, F: Fn(&Crossing<N, M>) -> bool> Observer<N, M> for StopAt<N, M, F> {
    fn on_crossing(&mut self, c: &Crossing<N, M>) -> Flow {
        if (self.pick)(c) {
            self.hit = Some(*c);
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

/// Records the dense output at the midpoint of every segment.
#[derive(Default)]
pub struct Midpoints<const N: usize> {
    pub points: Vec<(f64, [f64; N])>,
}

impl<const N: usize, M> Observer<N, M> for Midpoints<N> {
    fn on_segment(&mut self, s: &Segment<'_, N, M>) {
        let t = 0.5 * (s.t_start + s.t_end);
        self.points.push((t, s.dense.state(t)));
    }
}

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

/// Largest absolute difference of two states.
pub fn max_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Poincaré-map options with DOP853 at tolerance pair `(rtol, rtol * 1e-3)`.
pub fn map_options(rtol: f64) -> wheelrail::stability::MapOptions {
    wheelrail::stability::MapOptions {
        solver: tolerant(Method::Dop853, rtol),
        ..wheelrail::stability::MapOptions::default()
    }
}
