//! Sweeps: the grid, validation, and bit-for-bit equality of parallel, serial and resumed
//! runs.

use wheelrail::Param;
use wheelrail::analysis::sweep::{PointResult, SweepMode, SweepSpec, run_sweep};
use wheelrail::run::RunSpec;

fn spec(mode: SweepMode, blocks: usize) -> SweepSpec {
    SweepSpec {
        base: RunSpec {
            transient_periods: 20,
            record_periods: 8,
            ..RunSpec::default()
        },
        param: Param::Omega,
        from: 1.15,
        to: 1.10,
        points: 7,
        mode,
        blocks,
        analyses: Default::default(),
    }
}

fn run_with_threads(
    s: &SweepSpec,
    threads: usize,
    done: &[Option<PointResult>],
) -> Vec<PointResult> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| run_sweep(s, done, &|_| {}))
}

#[test]
fn grid_runs_from_from_to_to_with_exact_ends() {
    let s = spec(SweepMode::Independent, 1);
    let v = s.values();
    assert_eq!(v.len(), 7);
    assert_eq!(v[0], 1.15);
    assert_eq!(v[6], 1.10);
    for w in v.windows(2) {
        assert!((w[0] - w[1] - 0.05 / 6.0).abs() < 1e-15);
    }
    let one = SweepSpec { points: 1, ..s };
    assert_eq!(one.values(), vec![1.15]);
}

#[test]
fn bad_ranges_are_rejected_with_the_value_named() {
    let s = spec(SweepMode::Independent, 1);
    let e = SweepSpec { to: 1.15, ..s }.validate().unwrap_err();
    assert!(e.to_string().contains("empty"), "{e}");
    let e = SweepSpec { points: 0, ..s }.validate().unwrap_err();
    assert_eq!(e.name, "points");
    let e = SweepSpec { from: -1.0, ..s }.validate().unwrap_err();
    assert_eq!(e.name, "omega");
    let e = SweepSpec { to: f64::NAN, ..s }.validate().unwrap_err();
    assert_eq!(e.name, "to");
    let e = SweepSpec {
        mode: SweepMode::Follow,
        blocks: 0,
        ..s
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "blocks");
}

#[test]
fn parallel_equals_serial_bit_for_bit() {
    for (mode, blocks) in [
        (SweepMode::Independent, 1),
        (SweepMode::Follow, 1),
        (SweepMode::Follow, 3),
    ] {
        let s = spec(mode, blocks);
        let none = vec![None; s.points];
        let serial = run_with_threads(&s, 1, &none);
        let parallel = run_with_threads(&s, 2, &none);
        assert_eq!(serial, parallel, "{mode:?} with {blocks} blocks");
        assert_eq!(serial.len(), s.points);
        assert!(serial.iter().all(|r| r.outcome.is_ok()));
    }
}

#[test]
fn continuation_starts_each_point_from_the_one_before() {
    let s = spec(SweepMode::Follow, 1);
    let r = run_with_threads(&s, 2, &vec![None; s.points]);
    assert_eq!(r[0].start, s.base.initial);
    for w in r.windows(2) {
        assert_eq!(w[1].start, w[0].outcome.as_ref().unwrap().final_state);
    }
    // Three blocks: blocks start from the initial state.
    let s3 = spec(SweepMode::Follow, 3);
    let starts: Vec<usize> = s3.blocks().iter().map(|b| b.start).collect();
    let r3 = run_with_threads(&s3, 2, &vec![None; s3.points]);
    for i in starts {
        assert_eq!(r3[i].start, s3.base.initial);
    }
}

#[test]
fn resumed_sweep_equals_uninterrupted() {
    for mode in [SweepMode::Independent, SweepMode::Follow] {
        let s = spec(mode, 2);
        let full = run_with_threads(&s, 2, &vec![None; s.points]);
        // An interrupted run finished points 0, 1 and 4.
        let mut done: Vec<Option<PointResult>> = vec![None; s.points];
        for i in [0, 1, 4] {
            done[i] = Some(full[i].clone());
        }
        let computed = std::sync::Mutex::new(Vec::new());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let resumed =
            pool.install(|| run_sweep(&s, &done, &|r| computed.lock().unwrap().push(r.index)));
        assert_eq!(resumed, full, "{mode:?}");
        let mut c = computed.into_inner().unwrap();
        c.sort();
        assert_eq!(c, vec![2, 3, 5, 6], "only the missing points are computed");
    }
}

/// A failed point keeps its typed error through the journal's JSON, non-finite values
/// included: a resumed sweep reads back the same failure it wrote.
#[test]
fn a_failed_point_round_trips_through_json_with_its_typed_error() {
    use wheelrail::{IntegrationError, ParamError, Tolerances};
    let s = SweepSpec {
        base: RunSpec {
            solver: wheelrail::SolverOptions {
                max_steps: 50,
                ..wheelrail::SolverOptions::default()
            },
            ..spec(SweepMode::Independent, 1).base
        },
        ..spec(SweepMode::Independent, 1)
    };
    let failed = s.run_point(0, [0.0; 4]);
    assert!(
        matches!(
            failed.outcome,
            Err(IntegrationError::MaxSteps { max_steps: 50, .. })
        ),
        "{:?}",
        failed.outcome
    );
    let text = serde_json::to_string(&failed).unwrap();
    assert!(text.contains(r#""kind":"max-steps""#), "{text}");
    let back: PointResult = serde_json::from_str(&text).unwrap();
    assert_eq!(back, failed);
    // A parameter error with a NaN value survives too (JSON has no NaN).
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.5] {
        let e = IntegrationError::Invalid(ParamError::new("zeta", value, "must be >= 0"));
        let back: IntegrationError =
            serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
        match back {
            IntegrationError::Invalid(p) if value.is_nan() => assert!(p.value.is_nan()),
            other => assert_eq!(other, e),
        }
    }
    let e = IntegrationError::Chattering {
        t: 1.5,
        events: 32,
        window: 1e-3,
        state: vec![0.55, 0.0, 0.1, -0.2],
        tol: Tolerances::default(),
    };
    let back: IntegrationError = serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
    assert_eq!(back, e);
}
