//! Observed convergence orders (OrdinaryDiffEq.jl's convergence tests: the error slope over
//! step halvings must match the method's order within 0.2).
//!
//! Problem: the harmonic oscillator y'' = −y from (0, 1), exact solution (sin t, cos t).

mod common;

use common::{Midpoints, fixed_step, max_diff};
use wheelrail::reference::HarmonicOscillator;
use wheelrail::{Method, Solver};

fn exact(t: f64) -> [f64; 2] {
    [t.sin(), t.cos()]
}

/// Global error at t = 4 with constant steps h.
fn global_error(method: Method, h: f64) -> f64 {
    let sys = HarmonicOscillator::default();
    let mut s = Solver::new(&sys, 0.0, [0.0, 1.0], fixed_step(method, h)).unwrap();
    s.integrate_to(4.0, &mut ()).unwrap();
    max_diff(&s.state(), &exact(4.0))
}

/// Local error of one step of size h from the exact solution at t0 = 0.3: at the end of
/// the step (solution), and at θ = 0.37 on the dense output.
fn local_errors(method: Method, h: f64) -> (f64, f64) {
    let sys = HarmonicOscillator::default();
    let t0 = 0.3;
    let mut s = Solver::new(&sys, t0, exact(t0), fixed_step(method, h)).unwrap();
    let mut mid = DenseAt {
        t: t0 + 0.37 * h,
        y: None,
    };
    s.integrate_to(t0 + h, &mut mid).unwrap();
    (
        max_diff(&s.state(), &exact(t0 + h)),
        max_diff(&mid.y.unwrap(), &exact(mid.t)),
    )
}

struct DenseAt {
    t: f64,
    y: Option<[f64; 2]>,
}

impl<M> wheelrail::integrate::Observer<2, M> for DenseAt {
    fn on_segment(&mut self, s: &wheelrail::integrate::Segment<'_, 2, M>) {
        if s.t_start <= self.t && self.t <= s.t_end {
            self.y = Some(s.dense.state(self.t));
        }
    }
}

fn slope(e1: f64, e2: f64) -> f64 {
    (e1 / e2).log2()
}

/// Step sizes chosen so that errors stay well above rounding.
fn steps(method: Method) -> [f64; 3] {
    match method {
        Method::Dp5 | Method::Rk4 => [0.2, 0.1, 0.05],
        Method::Dop853 => [0.5, 0.25, 0.125],
    }
}

#[test]
fn global_order_matches_nominal() {
    for method in Method::ALL {
        let hs = steps(method);
        let e: Vec<f64> = hs.iter().map(|&h| global_error(method, h)).collect();
        for w in e.windows(2) {
            let p = slope(w[0], w[1]);
            assert!(
                (p - method.order() as f64).abs() <= 0.2,
                "{}: global slope {p:.3} (errors {e:?})",
                method.name()
            );
        }
    }
}

#[test]
fn local_order_of_solution_and_dense_output_matches_nominal() {
    for method in Method::ALL {
        let hs = steps(method);
        let e: Vec<(f64, f64)> = hs.iter().map(|&h| local_errors(method, h)).collect();
        for w in e.windows(2) {
            // A local error of order p + 1 means a method of order p.
            let p = slope(w[0].0, w[1].0) - 1.0;
            assert!(
                (p - method.order() as f64).abs() <= 0.2,
                "{}: solution order {p:.3} ({e:?})",
                method.name()
            );
            let q = slope(w[0].1, w[1].1) - 1.0;
            assert!(
                (q - method.dense_order() as f64).abs() <= 0.2,
                "{}: dense-output order {q:.3} ({e:?})",
                method.name()
            );
        }
    }
}

#[test]
fn dense_output_error_shrinks_with_tolerance() {
    // Adaptive run: the dense output at segment midpoints is within a small multiple of the
    // tolerance of the exact solution, and the error falls with the tolerance.
    for method in Method::ALL {
        let mut worst = Vec::new();
        for rtol in [1e-6, 1e-9] {
            let sys = HarmonicOscillator::default();
            let mut s = Solver::new(&sys, 0.0, [0.0, 1.0], common::tolerant(method, rtol)).unwrap();
            let mut mids = Midpoints::default();
            s.integrate_to(20.0, &mut mids).unwrap();
            let e = mids
                .points
                .iter()
                .map(|(t, y)| max_diff(y, &exact(*t)))
                .fold(0.0, f64::max);
            assert!(
                e < 200.0 * rtol,
                "{}: dense error {e:e} at rtol {rtol:e}",
                method.name()
            );
            worst.push(e);
        }
        assert!(worst[1] < worst[0] * 1e-2, "{}: {worst:?}", method.name());
    }
}
