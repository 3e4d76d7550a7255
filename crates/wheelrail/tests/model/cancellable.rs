//! `run::simulate_cancellable`: the hook of the explorer that stops a stale run. Not
//! cancelled, it is `simulate` bit for bit (with and without early exit on settled motion,
//! with a trajectory); cancelled part way, it stops there and returns `None`.

use std::cell::Cell;
use wheelrail::run::{
    RunSpec, SettleOptions, TrajectoryRequest, simulate, simulate_cancellable,
    simulate_with_trajectory,
};

fn spec() -> RunSpec {
    RunSpec {
        transient_periods: 150,
        record_periods: 10,
        ..RunSpec::default()
    }
}

#[test]
fn uncancelled_runs_equal_simulate_bit_for_bit() {
    let s = spec();
    let out = simulate_cancellable(&s, None, &|| false).unwrap().unwrap();
    assert_eq!(out, simulate(&s).unwrap());
    let settled = RunSpec {
        settle: Some(SettleOptions::default()),
        ..s
    };
    let out = simulate_cancellable(&settled, None, &|| false)
        .unwrap()
        .unwrap();
    assert_eq!(out, simulate(&settled).unwrap());
    let r = TrajectoryRequest {
        last_periods: 3,
        dt: s.default_sample_dt(),
    };
    let out = simulate_cancellable(&s, Some(r), &|| false)
        .unwrap()
        .unwrap();
    assert_eq!(out, simulate_with_trajectory(&s, r).unwrap());
}

#[test]
fn a_cancelled_run_stops_where_it_is_asked_to() {
    for settle in [None, Some(SettleOptions::default())] {
        let s = RunSpec { settle, ..spec() };
        let full = simulate(&s).unwrap().stats.accepted_steps;
        // Cancel after 100 checks: the run stops long before its full step count.
        let asked = Cell::new(0u64);
        let cancel = || {
            asked.set(asked.get() + 1);
            asked.get() > 100
        };
        assert!(simulate_cancellable(&s, None, &cancel).unwrap().is_none());
        assert!(
            asked.get() < full / 2,
            "asked {} times, the full run takes {full} steps",
            asked.get()
        );
    }
}

#[test]
fn invalid_input_is_refused_before_the_hook_matters() {
    let mut s = spec();
    s.params.omega = 1e300;
    let e = simulate_cancellable(&s, None, &|| true).unwrap_err();
    assert!(e.to_string().contains("omega"), "{e}");
}
