//! The convergence gate on the wheel-rail model: the false labels of issue 15 (fig09-down,
//! a continuation at 300 transient periods, labels 5/5 and "aperiodic" on a stable 1/1
//! orbit at ω = 1.1238–1.1224) come out "1/1, converging", and a genuine 2/2 stays 2/2
//! confirmed. The stable 1/1 range ends at the Neimark-Sacker point ω = 1.1223270 that
//! continuation locates (docs/stability.md, and the example of `wheelrail::stability`).

use wheelrail::Method;
use wheelrail::analysis::MotionClass;
use wheelrail::analysis::convergence::GateVerdict;
use wheelrail::analysis::gate_run::{GateOptions, gate_run};
use wheelrail::run::{RunSpec, simulate};

/// The end of 1000 periods from rest at ω = 1.125, on the stable 1/1 orbit, as the sweep's
/// continuation would carry it.
fn on_the_1_1_orbit() -> [f64; 4] {
    let mut spec = RunSpec {
        transient_periods: 1000,
        record_periods: 10,
        ..RunSpec::default()
    };
    spec.params.omega = 1.125;
    let out = simulate(&spec).unwrap();
    assert_eq!(out.periodicity.q(), "1/1");
    out.final_state
}

fn sweep_point(omega: f64, start: [f64; 4]) -> RunSpec {
    let mut spec = RunSpec {
        transient_periods: 300,
        record_periods: 150,
        initial: start,
        ..RunSpec::default()
    };
    spec.params.omega = omega;
    spec
}

#[test]
fn a_false_aperiodic_label_next_to_the_stable_1_1_focus_is_converging() {
    let spec = sweep_point(1.1232, on_the_1_1_orbit());
    let out = simulate(&spec).unwrap();
    // What the sweep's periodicity test says after 300 periods: not 1/1.
    assert_ne!(out.periodicity.q(), "1/1");
    let g = gate_run(&spec, out, &GateOptions::default()).unwrap();
    let GateVerdict::Converging { p, n, modulus, .. } = g.verdict else {
        panic!("{:?}", g.verdict)
    };
    assert_eq!((p, n), (1, 1));
    // Stable, but close to the circle: the Neimark-Sacker point is 9e-4 below.
    assert!(modulus > 0.98 && modulus < 1.0, "{modulus}");
    assert_eq!(g.extensions, 0);
    assert_eq!(g.verdict.class(), MotionClass::Periodic { p: 1, n: 1 });
    assert!(
        g.verdict
            .describe()
            .starts_with("1/1, converging, |μ|max = 0.98")
    );
}

#[test]
fn a_slower_approach_is_extended_up_to_the_cap_and_stays_not_settled() {
    // At ω = 1.1224, |μ|max = 0.999: the record approaches the 1/1 orbit, but from further
    // than 3000 periods can close.
    let mut start = on_the_1_1_orbit();
    for omega in [1.1236, 1.1230, 1.1226] {
        start = simulate(&sweep_point(omega, start)).unwrap().final_state;
    }
    let spec = sweep_point(1.1224, start);
    let out = simulate(&spec).unwrap();
    let opts = GateOptions {
        cap: 1200,
        ..GateOptions::default()
    };
    let g = gate_run(&spec, out, &opts).unwrap();
    assert!(
        matches!(g.verdict, GateVerdict::Approaching { p: 1, n: 1, .. }),
        "{:?}",
        g.verdict
    );
    // 300 → 600 → 1200: two doublings, then the cap.
    assert_eq!((g.extensions, g.transient), (2, 1200));
    assert_eq!(g.verdict.class(), MotionClass::NotSettled);
}

#[test]
fn a_genuine_2_2_stays_2_2_confirmed() {
    // DOP853 from rest at ω = 1.15 reaches the 2/2 orbit that coexists with the 1/1.
    let mut spec = RunSpec {
        transient_periods: 300,
        record_periods: 150,
        ..RunSpec::default()
    };
    spec.solver.method = Method::Dop853;
    let out = simulate(&spec).unwrap();
    assert_eq!(out.periodicity.q(), "2/2");
    let g = gate_run(&spec, out, &GateOptions::default()).unwrap();
    let GateVerdict::Confirmed { p, n, modulus } = g.verdict else {
        panic!("{:?}", g.verdict)
    };
    assert_eq!((p, n), (2, 2));
    assert!(modulus < 1.0);
    assert_eq!(g.extensions, 0);
}

#[test]
fn a_gated_sweep_carries_the_label_that_stands_and_old_journals_still_load() {
    use wheelrail::Param;
    use wheelrail::analysis::sweep::{PointResult, SweepMode, SweepSpec, gate_counts, run_sweep};
    let mut base = sweep_point(1.1238, on_the_1_1_orbit());
    base.transient_periods = 300;
    let spec = SweepSpec {
        base,
        param: Param::Omega,
        from: 1.1238,
        to: 1.1232,
        points: 4,
        mode: SweepMode::Follow,
        blocks: 1,
        analyses: wheelrail::analysis::sweep::PointAnalyses {
            convergence_gate: Some(GateOptions::default()),
            ..Default::default()
        },
    };
    let points = run_sweep(&spec, &[], &|_| {});
    for p in &points {
        let d = p.outcome.as_ref().unwrap();
        assert_eq!(
            d.gated_class(),
            Some(MotionClass::Periodic { p: 1, n: 1 }),
            "{}",
            p.value
        );
    }
    // The record labels were 5/5 or aperiodic: every point is a relabelled near miss.
    let counts = gate_counts(&points).unwrap();
    assert_eq!((counts.points, counts.converging), (4, 4));
    // A journal line written before the gate existed has no `gate` field.
    let mut json = serde_json::to_value(&points[0]).unwrap();
    json["outcome"]["Ok"]
        .as_object_mut()
        .unwrap()
        .remove("gate");
    let old: PointResult = serde_json::from_value(json).unwrap();
    assert_eq!(old.outcome.unwrap().gate, None);
}
