//! A failed run returns what it integrated with its typed error (scipy's `solve_ivp` returns
//! the partial solution with status −1): the partial output is the exact prefix of the run
//! that did not fail.

use wheelrail::IntegrationError;
use wheelrail::run::{RunSpec, simulate, simulate_partial};

fn spec(max_steps: u64) -> RunSpec {
    let mut spec = RunSpec {
        transient_periods: 5,
        record_periods: 40,
        ..RunSpec::default()
    };
    spec.sample_dt = Some(spec.default_sample_dt());
    spec.solver.max_steps = max_steps;
    spec
}

#[test]
fn a_run_that_runs_out_of_steps_returns_the_prefix_it_integrated() {
    let full = simulate(&spec(u64::MAX / 4)).unwrap();
    let failure = simulate_partial(&spec(2_000), None).unwrap_err();
    let IntegrationError::MaxSteps { t, ref state, .. } = failure.error else {
        panic!("{:?}", failure.error)
    };
    let partial = failure.partial.expect("it failed after its start");
    // It stopped where the error says, inside the recorded window, before the end.
    assert_eq!(partial.final_time, t);
    assert_eq!(partial.final_state.to_vec(), *state);
    assert!(partial.final_time > partial.record_start && partial.final_time < full.final_time);
    // Every sample, section and impact point up to there is the full run's, bit for bit,
    // and nothing after the stop is invented.
    let n = partial.samples.len();
    assert!(
        n > 0 && n < full.samples.len(),
        "{n} of {}",
        full.samples.len()
    );
    assert_eq!(partial.samples[..], full.samples[..n]);
    assert!(partial.samples.iter().all(|(ts, _)| *ts <= t));
    let k = partial.section.len();
    assert_eq!(partial.section[..], full.section[..k]);
    let i = partial.impacts.len();
    assert_eq!(partial.impacts[..], full.impacts[..i]);
    assert_eq!(
        partial.stats.accepted_steps + partial.stats.rejected_steps,
        2_000
    );
}

#[test]
fn a_run_that_succeeds_is_the_same_as_simulate_and_bad_input_has_no_partial() {
    let ok = spec(u64::MAX / 4);
    assert_eq!(simulate_partial(&ok, None).unwrap(), simulate(&ok).unwrap());
    let mut bad = ok;
    bad.params.zeta = -1.0;
    let failure = simulate_partial(&bad, None).unwrap_err();
    assert!(
        matches!(failure.error, IntegrationError::Invalid(_)),
        "{:?}",
        failure.error
    );
    assert!(failure.partial.is_none());
    assert_eq!(failure.to_string(), simulate(&bad).unwrap_err().to_string());
}
