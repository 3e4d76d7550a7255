//! Impact handling: no crossing reported twice, none missed, chattering caught.

use crate::common::{Crossings, fixed_step, tolerant};
use wheelrail::integrate::{Observer, Segment};
use wheelrail::reference::{FreeFall, HarmonicOscillator};
use wheelrail::system::CrossingDirection;
use wheelrail::{
    ContactLaw, IntegrationError, Method, PiecewiseSmooth, Solver, SolverOptions, WheelRail,
    WheelRailParams,
};

/// Lowest height seen on the dense output.
struct Lowest(f64);

impl<M> Observer<2, M> for Lowest {
    fn on_segment(&mut self, s: &Segment<'_, 2, M>) {
        for i in 0..=8 {
            let t = s.t_start + (s.t_end - s.t_start) * i as f64 / 8.0;
            self.0 = self.0.min(s.dense.state(t)[0]);
        }
    }
}

/// After an impact the next step must not report the same crossing again, and the ball
/// must not fall through the floor (DifferentialEquations.jl issue 138).
#[test]
fn no_double_detection_and_no_fall_through() {
    for method in Method::ALL {
        let sys = FreeFall {
            g: 9.8,
            floor: 0.0,
            restitution: 0.9,
            cubic_surface: false,
        };
        // Impacts accumulate at t1 (1 + 2e/(1 − e)) = 60.7; stop at 40.
        let mut s = Solver::new(&sys, 0.0, [50.0, 0.0], tolerant(method, 1e-9)).unwrap();
        let mut rec = Crossings::default();
        s.integrate_to(40.0, &mut rec).unwrap();
        assert!(rec.all.len() > 5);
        let v1 = (2.0 * 9.8 * 50.0f64).sqrt();
        for (k, w) in rec.all.windows(2).enumerate() {
            // The k-th flight lasts 2 e^(k+1) v1 / g: a duplicate report would show as a
            // gap of rounding size, a missed impact as a double gap.
            let flight = 2.0 * 0.9f64.powi(k as i32 + 1) * v1 / 9.8;
            let gap = w[1].t - w[0].t;
            assert!(
                (gap - flight).abs() < 1e-6 * flight,
                "{}: gap {gap} vs {flight}",
                method.name()
            );
            assert_eq!(w[1].direction, CrossingDirection::Falling);
        }
        let mut s = Solver::new(&sys, 0.0, [50.0, 0.0], tolerant(method, 1e-9)).unwrap();
        let mut low = Lowest(f64::INFINITY);
        s.integrate_to(40.0, &mut low).unwrap();
        assert!(
            low.0 > -1e-9,
            "{}: fell through to {}",
            method.name(),
            low.0
        );
    }
}

/// A crossing that enters and leaves within one step (scipy issue 9228): y = sin t passes
/// above the level 0.99 between asin 0.99 and π − asin 0.99, inside a single step [1.0, 2.2]
/// whose end points both lie below the level.
#[test]
fn crossing_pair_inside_one_step_is_caught() {
    for method in Method::ALL {
        let sys = HarmonicOscillator { level: Some(0.99) };
        let y0 = [1.0f64.sin(), 1.0f64.cos()];
        let mut s = Solver::new(&sys, 1.0, y0, fixed_step(method, 1.2)).unwrap();
        let mut rec = Crossings::default();
        s.integrate_to(2.2, &mut rec).unwrap();
        assert_eq!(s.stats().accepted_steps, 1, "{}", method.name());
        assert_eq!(rec.all.len(), 2, "{}: {:?}", method.name(), rec.all);
        let a = 0.99f64.asin();
        let b = std::f64::consts::PI - a;
        assert_eq!(rec.all[0].direction, CrossingDirection::Rising);
        assert_eq!(rec.all[1].direction, CrossingDirection::Falling);
        // One step of length 1.2 has a dense-output error of order 1e-3, so the times are
        // only that accurate; the point of the test is that neither crossing is missed.
        assert!(
            (rec.all[0].t - a).abs() < 0.05,
            "{} {}",
            method.name(),
            rec.all[0].t
        );
        assert!(
            (rec.all[1].t - b).abs() < 0.05,
            "{} {}",
            method.name(),
            rec.all[1].t
        );
    }
}

/// Interior samples change nothing when the end-point test already sees every crossing.
#[test]
fn interior_samples_find_the_same_crossings() {
    let sys = HarmonicOscillator { level: Some(0.3) };
    let mut times = Vec::new();
    for samples in [0, 3] {
        let opts = SolverOptions {
            interior_samples: samples,
            ..tolerant(Method::Dp5, 1e-10)
        };
        let mut s = Solver::new(&sys, 0.0, [0.0, 1.0], opts).unwrap();
        let mut rec = Crossings::default();
        s.integrate_to(30.0, &mut rec).unwrap();
        times.push(rec.all.iter().map(|c| c.t).collect::<Vec<_>>());
    }
    assert_eq!(times[0].len(), times[1].len());
    for (a, b) in times[0].iter().zip(&times[1]) {
        assert!((a - b).abs() < 1e-12);
    }
}

/// A ball bouncing with e = 0.5 on a floor comes to rest after infinitely many impacts in
/// finite time: the integrator must report chattering, not hang.
#[test]
fn chattering_is_reported() {
    let sys = FreeFall {
        g: 9.8,
        floor: 0.0,
        restitution: 0.5,
        cubic_surface: false,
    };
    let t1 = (100.0f64 / 9.8).sqrt();
    // Accumulation time t1 + 2 e v1 / (g (1 − e)).
    let t_inf = t1 + 2.0 * 0.5 * 9.8 * t1 / (9.8 * 0.5);
    for method in Method::ALL {
        let mut s = Solver::new(&sys, 0.0, [50.0, 0.0], tolerant(method, 1e-9)).unwrap();
        let err = s.integrate_to(t_inf + 1.0, &mut ()).unwrap_err();
        match err {
            IntegrationError::Chattering { t, .. } => {
                assert!(
                    (t - t_inf).abs() < 1e-3,
                    "{}: t = {t}, t_inf = {t_inf}",
                    method.name()
                )
            }
            other => panic!("{}: expected chattering, got {other}", method.name()),
        }
    }
}

/// The rigid wheel-rail law with r = 0 makes the wheel stick to the rail while the forcing
/// pushes it down: reported as chattering.
#[test]
fn rigid_contact_without_restitution_chatters() {
    let p = WheelRailParams {
        restitution: 0.0,
        ..WheelRailParams::paper()
    };
    let sys = WheelRail::new(p, ContactLaw::Rigid).unwrap();
    let mut s = Solver::new(&sys, 0.0, [0.0; 4], SolverOptions::default()).unwrap();
    let err = s.integrate_to(200.0, &mut ()).unwrap_err();
    assert!(matches!(err, IntegrationError::Chattering { .. }), "{err}");
    // The message names the time, the state and the tolerances.
    let msg = err.to_string();
    assert!(
        msg.contains("chattering at t =") && msg.contains("rtol"),
        "{msg}"
    );
}

/// A system that blows up: y' = y², y(0) = 1, y = 1/(1 − t).
struct BlowUp;

impl PiecewiseSmooth<1> for BlowUp {
    type Mode = ();
    fn initial_mode(&self, _t: f64, _y: &[f64; 1]) {}
    fn rhs(&self, _m: (), _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
        dy[0] = y[0] * y[0];
    }
}

#[test]
fn guards_give_typed_errors() {
    // Blow-up: step size underflow or non-finite state near t = 1, never a hang or NaN.
    // (DP5, as when this test was written; the default DOP853 stops at 1 + 8e-11, inside
    // its rtol 1e-9 of the blow-up time.)
    let dp5 = SolverOptions {
        method: wheelrail::Method::Dp5,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&BlowUp, 0.0, [1.0], dp5).unwrap();
    match s.integrate_to(2.0, &mut ()).unwrap_err() {
        IntegrationError::StepSizeUnderflow { t, .. } | IntegrationError::NonFinite { t, .. } => {
            assert!(t > 0.99 && t <= 1.0, "t = {t}")
        }
        other => panic!("unexpected {other}"),
    }
    // Step budget.
    let opts = SolverOptions {
        max_steps: 10,
        ..SolverOptions::default()
    };
    let sys = HarmonicOscillator::default();
    let mut s = Solver::new(&sys, 0.0, [0.0, 1.0], opts).unwrap();
    let err = s.integrate_to(1000.0, &mut ()).unwrap_err();
    assert!(
        matches!(err, IntegrationError::MaxSteps { max_steps: 10, .. }),
        "{err}"
    );
    // Bad input.
    assert!(matches!(
        Solver::new(&sys, 0.0, [f64::NAN, 1.0], SolverOptions::default()),
        Err(IntegrationError::Invalid(_))
    ));
    let mut s = Solver::new(&sys, 1.0, [0.0, 1.0], SolverOptions::default()).unwrap();
    assert!(matches!(
        s.integrate_to(0.5, &mut ()),
        Err(IntegrationError::Invalid(_))
    ));
    assert!(matches!(
        s.integrate_to(f64::INFINITY, &mut ()),
        Err(IntegrationError::Invalid(_))
    ));
}
