//! The band-end rule (`wheelrail_study::judge::band_end`) and the range verdict built on it,
//! on synthetic evidence: a band whose sweep end and branch end agree, one where they differ
//! (with the same verdict and with different ones), and one with no branch; each threshold
//! of the rule (one grid step, the shift bound) just inside and just outside.

use wheelrail::Param;
use wheelrail::analysis::{MotionLabel, Periodicity};
use wheelrail_study::evidence::{PointSummary, SweepPointEvidence};
use wheelrail_study::judge::{BandEnd, EndMethod, Finding, NotJudged, band_end};
use wheelrail_study::{
    BifurcationKind, ContinuationEvidence, Direction, Evidence, LocatedBifurcation, Rules,
    StartSource, SweepEvidence, Verdict, judge, paper_claims,
};

/// The §5.1 shift bound: a twentieth of the window [1.08, 1.15].
const BOUND: f64 = 0.0035;
const STEP: f64 = 0.0002;

fn point(value: f64, p: usize, n: usize) -> SweepPointEvidence {
    let periodicity = Periodicity {
        p,
        n,
        label: MotionLabel::Periodic,
        impacts_per_period: p as f64 / n as f64,
        mismatch: Some(1e-10),
        tol_abs: 1e-6,
        points: 100,
    };
    SweepPointEvidence {
        value,
        outcome: Ok(PointSummary {
            periodicity,
            section_span: [0.0; 4],
            section_points: 50,
            gate: None,
        }),
    }
}

/// A down sweep from 1.15 in steps of 0.0002 (400 points): 1/1 for `n11` points, then 2/2.
fn sweep(n11: usize) -> SweepEvidence {
    SweepEvidence {
        name: "synthetic".into(),
        param: Param::Omega,
        direction: Direction::Decreasing,
        step: STEP,
        ordinate: 1,
        start: StartSource::Rest,
        points: (0..400)
            .map(|i| {
                let (p, n) = if i < n11 { (1, 1) } else { (2, 2) };
                point(1.15 - STEP * i as f64, p, n)
            })
            .collect(),
        probes: vec![],
        gate: None,
    }
}

/// The value of the band's last 1/1 point.
fn last_11(n11: usize) -> f64 {
    1.15 - STEP * (n11 - 1) as f64
}

fn located(value: f64, orbit: (usize, usize)) -> LocatedBifurcation {
    LocatedBifurcation {
        kind: BifurcationKind::Torus,
        value,
        orbit: Some(orbit),
        multipliers: vec![(0.5, 0.866), (0.5, -0.866)],
        uncertainty: Some(1e-11),
        bracket: 1e-12,
    }
}

fn branch(points: Vec<LocatedBifurcation>) -> ContinuationEvidence {
    ContinuationEvidence {
        from: 1.08,
        to: 1.15,
        tolerance: 1e-9,
        located: points,
    }
}

/// The range claim 1/1 on [1.1382, 1.15] judged on the sweep and a continued branch.
fn judged(n11: usize, continuation: Option<ContinuationEvidence>) -> (Verdict, Vec<BandEnd>) {
    let claim = paper_claims()
        .into_iter()
        .find(|c| c.id == "5.1-range-1/1")
        .expect("the claim");
    let ev = Evidence {
        sweep: Some(sweep(n11)),
        continuation,
        ..Evidence::default()
    };
    let j = judge(&claim, &ev, &Rules::default());
    match j.finding {
        Finding::Range { ends, .. } => (j.verdict, ends),
        other => panic!("{other:?}"),
    }
}

#[test]
fn agreeing_ends_take_the_located_value() {
    // The sweep's band ends at 1.1382 (60 points) and the branch's torus lies 0.00005 below:
    // within one step, so the located value is the end, and the paper's 1.1382 is now a
    // shift of −0.00005 (beyond the continuation's tolerance). A judge that ignored the
    // branch would say "reproduced" (within the sweep's step).
    let (v, ends) = judged(60, None);
    assert_eq!(v, Verdict::Reproduced);
    assert_eq!(ends.len(), 1, "only the lower end lies inside the sweep");
    assert_eq!(ends[0].method, EndMethod::Sweep);
    let at = last_11(60) - 0.00005;
    let (v, ends) = judged(60, Some(branch(vec![located(at, (1, 1))])));
    match v {
        Verdict::Shifted { paper, ours, .. } => {
            assert_eq!(paper, 1.1382);
            assert_eq!(ours, at);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(&ends[0].method, EndMethod::Continuation { located } if located.value == at));
    // Located exactly at the paper's end: reproduced within the continuation's tolerance.
    let (v, _) = judged(60, Some(branch(vec![located(1.1382, (1, 1))])));
    assert_eq!(v, Verdict::Reproduced);
}

#[test]
fn disagreeing_ends_keep_both_and_the_verdict_only_when_both_give_it() {
    // Band to 1.1352 (shift −0.003), branch at 1.1356 (0.0004 away, two steps): both
    // readings give "shifted", which stands with the sweep's number; both ends are kept.
    let sweep_end = last_11(75);
    let at = sweep_end + 0.0004;
    let (v, ends) = judged(75, Some(branch(vec![located(at, (1, 1))])));
    match v {
        Verdict::Shifted { ours, .. } => assert_eq!(ours, sweep_end),
        other => panic!("{other:?}"),
    }
    assert_eq!(ends[0].sweep, sweep_end);
    assert!(matches!(&ends[0].method, EndMethod::Disagree { located } if located.value == at));
    // Band to 1.1384 (reproduced within the step), branch at 1.1387 (0.0003 away): the sweep
    // says reproduced, the branch says shifted by +0.0005. Neither is picked.
    let sweep_end = last_11(59);
    let at = sweep_end + 0.0003;
    let (v, _) = judged(59, Some(branch(vec![located(at, (1, 1))])));
    match v {
        Verdict::CouldNotJudge {
            reason:
                NotJudged::EndsDisagree {
                    paper,
                    sweep,
                    continuation,
                },
        } => {
            assert_eq!((paper, sweep, continuation), (1.1382, sweep_end, at));
        }
        other => panic!("{other:?}"),
    }
    // Both beyond the bound: not reproduced by either reading, which stands.
    let sweep_end = last_11(90);
    let (v, ends) = judged(90, Some(branch(vec![located(sweep_end + 0.001, (1, 1))])));
    assert_eq!(v, Verdict::NotReproduced);
    assert!(matches!(ends[0].method, EndMethod::Disagree { .. }));
}

#[test]
fn without_a_branch_of_the_orbit_the_sweep_end_stands() {
    let sweep_end = last_11(75);
    let by_sweep = judged(75, None).0;
    assert!(matches!(by_sweep, Verdict::Shifted { .. }));
    for c in [
        // No located point at all.
        branch(vec![]),
        // A located point of another orbit.
        branch(vec![located(sweep_end - 0.0001, (2, 2))]),
        // A located point of the orbit farther than the bound.
        branch(vec![located(sweep_end - 1.01 * BOUND, (1, 1))]),
    ] {
        let (v, ends) = judged(75, Some(c));
        assert_eq!(v, by_sweep);
        assert_eq!(ends[0].method, EndMethod::Sweep);
    }
    // A band that reaches the sweep's edge ends by the sweep, whatever the branch locates.
    let edge = 1.15 - STEP * 399.0;
    let (_, ends) = judged(400, Some(branch(vec![located(edge + 0.0001, (1, 1))])));
    assert!(ends.iter().all(|e| e.method == EndMethod::Sweep));
}

#[test]
fn the_step_and_the_bound_on_both_sides() {
    let c = |at: f64| branch(vec![located(at, (1, 1)), located(at - 0.05, (1, 1))]);
    let end = 1.12;
    let method = |at: f64| band_end(1.13, end, (1, 1), Some(&c(at)), STEP, BOUND).method;
    for side in [1.0, -1.0] {
        assert!(matches!(
            method(end + side * STEP * 0.99),
            EndMethod::Continuation { .. }
        ));
        assert!(matches!(
            method(end + side * STEP * 1.01),
            EndMethod::Disagree { .. }
        ));
        assert!(matches!(
            method(end + side * BOUND * 0.99),
            EndMethod::Disagree { .. }
        ));
        assert_eq!(method(end + side * BOUND * 1.01), EndMethod::Sweep);
    }
    // The nearest located point decides, not the first listed.
    let two = branch(vec![
        located(end + 0.003, (1, 1)),
        located(end - 0.0001, (1, 1)),
    ]);
    let e = band_end(1.13, end, (1, 1), Some(&two), STEP, BOUND);
    assert_eq!(e.located().map(|l| l.value), Some(end - 0.0001));
}
