//! Shared helpers of the integration tests (the `wheelrail` crate's tests include this
//! file too, beside their model-specific helpers).
#![allow(dead_code)]

use wheelrail_core::integrate::{Crossing, Flow, Observer, Segment};
use wheelrail_core::{Method, SolverOptions, Tolerances};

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

/// Largest absolute difference of two states.
pub fn max_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Poincaré-map options with DOP853 at tolerance pair `(rtol, rtol * 1e-3)`.
pub fn map_options(rtol: f64) -> wheelrail_core::stability::MapOptions {
    wheelrail_core::stability::MapOptions {
        solver: tolerant(Method::Dop853, rtol),
        ..wheelrail_core::stability::MapOptions::default()
    }
}
