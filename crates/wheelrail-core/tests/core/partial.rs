//! A failed integration keeps what it integrated: `Solver::integrate_to` returns the typed
//! error with the solver at its last accepted step and the observer holding every segment
//! before it (the core of the partial results of `wheelrail::run::simulate_partial`; scipy's
//! `solve_ivp` returns the partial solution with status −1).

use wheelrail_core::integrate::{Observer, Segment, Solver};
use wheelrail_core::reference::ImpactOscillator;
use wheelrail_core::{IntegrationError, SolverOptions};

#[derive(Default)]
struct Ends(Vec<(f64, [f64; 2])>);

impl<M> Observer<2, M> for Ends {
    fn on_segment(&mut self, s: &Segment<'_, 2, M>) {
        self.0.push((s.t_end, s.dense.state(s.t_end)));
    }
}

fn oscillator() -> ImpactOscillator {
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
fn a_failed_integration_stops_at_its_last_accepted_step_with_the_segments_before_it() {
    let sys = oscillator();
    let mut full = Solver::new(&sys, 0.0, [0.0, 0.0], SolverOptions::default()).unwrap();
    let mut all = Ends::default();
    full.integrate_to(200.0, &mut all).unwrap();
    let opts = SolverOptions {
        max_steps: 300,
        ..SolverOptions::default()
    };
    let mut run = Solver::new(&sys, 0.0, [0.0, 0.0], opts).unwrap();
    let mut seen = Ends::default();
    let err = run.integrate_to(200.0, &mut seen).unwrap_err();
    let IntegrationError::MaxSteps { t, state, .. } = err else {
        panic!("{err:?}")
    };
    // The solver is where the error says, at the end of the last segment the observer saw,
    // and that prefix is the uninterrupted run's.
    assert_eq!(run.time(), t);
    assert_eq!(run.state().to_vec(), state);
    let n = seen.0.len();
    assert!(n > 0 && n < all.0.len());
    assert_eq!(seen.0[..], all.0[..n]);
    assert_eq!(seen.0[n - 1].0, t);
    // It can go on from there: another call finishes the run as the uninterrupted one.
    let mut rest = Ends::default();
    let mut more = run;
    let mut budget_left = more.integrate_to(200.0, &mut rest);
    while let Err(IntegrationError::MaxSteps { .. }) = budget_left {
        budget_left = more.integrate_to(200.0, &mut rest);
    }
    budget_left.unwrap();
    assert_eq!(more.time(), full.time());
    assert_eq!(more.state(), full.state());
}
