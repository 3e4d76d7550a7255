//! The judge of the paper study on synthetic evidence: for every kind of claim each verdict
//! is reached, and each threshold of the rules (the shift bound of a twentieth of the
//! section's window, the grid resolution,
//! the half-step exclusion, the crisis ratio, the torus resonance, the failure rule) is
//! tested on both sides, so that a change flipping any verdict fails here.

use wheelrail::analysis::classify::ExponentEvidence;
use wheelrail::analysis::crisis::{Collision, CrisisVerdict};
use wheelrail::analysis::frequency::{BroadbandReason, FrequencyContent, FrequencyVerdict};
use wheelrail::analysis::{MotionLabel, Periodicity};
use wheelrail::{IntegrationError, Param, Tolerances, WheelRailParams};
use wheelrail_study::evidence::{
    CaseMeasure, PointSummary, ProbeEvidence, SweepPointEvidence, probe_point,
};
use wheelrail_study::judge::{Finding, Mechanism, NotJudged, SHIFT_BOUND};
use wheelrail_study::{
    BifurcationKind, CaseEvidence, Claim, ContinuationEvidence, CrisisCollision, Direction,
    Evidence, LocatedBifurcation, PaperSection, Rules, StartSource, SweepEvidence, Verdict, judge,
    paper_claims,
};

fn claim(id: &str) -> Claim {
    paper_claims()
        .into_iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

fn periodic(p: usize, n: usize) -> Periodicity {
    Periodicity {
        p,
        n,
        label: MotionLabel::Periodic,
        impacts_per_period: p as f64 / n as f64,
        mismatch: Some(1e-10),
        tol_abs: 1e-6,
        points: 100,
    }
}

fn aperiodic() -> Periodicity {
    Periodicity {
        p: 0,
        n: 0,
        label: MotionLabel::Aperiodic,
        impacts_per_period: 1.0,
        mismatch: Some(1e-2),
        tol_abs: 1e-6,
        points: 100,
    }
}

/// λ1 = `exponent` with a standard error of 0.001 and no drift: bound ε = 0.003.
fn lyapunov(exponent: f64) -> ExponentEvidence {
    ExponentEvidence {
        exponent,
        standard_error: 0.001,
        drift: 0.0,
        time: 1000.0,
    }
}

fn failure() -> IntegrationError {
    IntegrationError::MaxSteps {
        max_steps: 10,
        t: 1.0,
        state: vec![0.0; 4],
        tol: Tolerances::default(),
    }
}

/// A synthetic state of a run or a sweep point.
#[derive(Debug, Clone, Copy, PartialEq)]
enum S {
    Q(usize, usize),
    Quasi,
    Chaos,
    Unsettled,
    Fail,
}

fn measure(s: S) -> Result<CaseMeasure, IntegrationError> {
    let (periodicity, lyap) = match s {
        S::Q(p, n) => (periodic(p, n), None),
        S::Quasi => (aperiodic(), Some(Ok(lyapunov(0.001)))),
        S::Chaos => (aperiodic(), Some(Ok(lyapunov(0.07)))),
        S::Unsettled => (aperiodic(), Some(Ok(lyapunov(-0.05)))),
        S::Fail => return Err(failure()),
    };
    Ok(CaseMeasure {
        periodicity,
        lyapunov: lyap,
        section_span: [0.0, 0.1, 0.01, 0.1],
        section_points: 100,
        contact_fraction: 0.01,
        spectral_class: None,
        base_frequencies: Vec::new(),
        frequencies: None,
        gate: None,
        transient: None,
    })
}

fn case(param: Param, value: f64, s: S) -> CaseEvidence {
    CaseEvidence {
        name: format!("case-{value}"),
        param,
        value,
        params: WheelRailParams::paper(),
        start: StartSource::Rest,
        outcome: measure(s),
    }
}

/// A sweep from `from` in steps of `step` (negative: decreasing) with the given states;
/// each aperiodic band gets a probe at its middle point with that point's state, and the
/// span of the ordinate at each point is `spans[i]` (default 0.01).
fn sweep(param: Param, from: f64, step: f64, states: &[S], spans: &[f64]) -> SweepEvidence {
    let points: Vec<SweepPointEvidence> = states
        .iter()
        .enumerate()
        .map(|(i, s)| SweepPointEvidence {
            value: from + step * i as f64,
            outcome: match s {
                S::Fail => Err(failure()),
                other => Ok(PointSummary {
                    periodicity: match other {
                        S::Q(p, n) => periodic(*p, *n),
                        _ => aperiodic(),
                    },
                    section_span: [0.0, 0.0, spans.get(i).copied().unwrap_or(0.01), 0.0],
                    section_points: 50,
                    gate: None,
                }),
            },
        })
        .collect();
    let aperiodic_state = |s: &S| matches!(s, S::Quasi | S::Chaos | S::Unsettled);
    let mut probes = Vec::new();
    let mut i = 0;
    while i < states.len() {
        if aperiodic_state(&states[i]) {
            let first = i;
            while i + 1 < states.len() && aperiodic_state(&states[i + 1]) {
                i += 1;
            }
            let k = probe_point(first, i);
            probes.push(ProbeEvidence {
                point: k,
                case: case(param, points[k].value, states[k]),
            });
        }
        i += 1;
    }
    SweepEvidence {
        name: "synthetic".into(),
        param,
        direction: if step > 0.0 {
            Direction::Increasing
        } else {
            Direction::Decreasing
        },
        step: step.abs(),
        ordinate: 2,
        start: StartSource::Rest,
        points,
        probes,
        gate: None,
    }
}

/// `n` copies of a state.
fn run(s: S, n: usize) -> Vec<S> {
    vec![s; n]
}

fn cat(parts: &[Vec<S>]) -> Vec<S> {
    parts.concat()
}

fn verdict(c: &Claim, e: &Evidence) -> Verdict {
    judge(c, e, &Rules::default()).verdict
}

fn shifted(v: &Verdict) -> (f64, f64, f64) {
    match v {
        Verdict::Shifted { paper, ours, shift } => (*paper, *ours, *shift),
        other => panic!("expected a shift, got {other:?}"),
    }
}

fn not_judged(v: &Verdict) -> &NotJudged {
    match v {
        Verdict::CouldNotJudge { reason } => reason,
        other => panic!("expected could-not-judge, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------
// State claims: chaos at ω = 1.0935 (Fig 19).

/// A sweep down from 1.1 with step 0.001 holding `states` (index i at 1.1 − i·0.001).
fn omega_sweep(states: &[S]) -> SweepEvidence {
    sweep(Param::Omega, 1.1, -0.001, states, &[])
}

#[test]
fn state_claim_reaches_every_verdict() {
    let c = claim("5.1-fig19");
    let at = |s: S| Some(case(Param::Omega, 1.0935, s));
    // Reproduced: the run at the value is chaotic.
    let e = Evidence {
        case: at(S::Chaos),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::Reproduced);
    // Not reproduced without a sweep.
    let e = Evidence {
        case: at(S::Quasi),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    // Shifted: quasi-periodic at the value, chaos on the sweep from 1.091 down (index 9),
    // shift −0.0025, inside a twentieth of §5.1's window (0.0035).
    let s = omega_sweep(&cat(&[run(S::Q(1, 1), 9), run(S::Chaos, 5)]));
    let e = Evidence {
        case: at(S::Quasi),
        sweep: Some(s),
        ..Evidence::default()
    };
    let (paper, ours, shift) = shifted(&verdict(&c, &e));
    assert_eq!(paper, 1.0935);
    assert!((ours - 1.091).abs() < 1e-12 && (shift + 0.0025).abs() < 1e-12);
    // Beyond the bound: chaos only from 1.089 (shift −0.0045).
    let s = omega_sweep(&cat(&[run(S::Q(1, 1), 11), run(S::Chaos, 5)]));
    let e = Evidence {
        case: at(S::Quasi),
        sweep: Some(s.clone()),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    // The same, with a failed point within the bound: could not be judged.
    let mut failed = s;
    failed.points[5].outcome = Err(failure());
    let e = Evidence {
        case: at(S::Quasi),
        sweep: Some(failed),
        ..Evidence::default()
    };
    assert!(matches!(
        not_judged(&verdict(&c, &e)),
        NotJudged::RunFailed { .. }
    ));
    // The run failed, or its λ1 failed, or there is no run: could not be judged.
    let e = Evidence {
        case: at(S::Fail),
        ..Evidence::default()
    };
    assert!(matches!(
        not_judged(&verdict(&c, &e)),
        NotJudged::RunFailed { .. }
    ));
    let mut lost = case(Param::Omega, 1.0935, S::Chaos);
    if let Ok(m) = &mut lost.outcome {
        m.lyapunov = Some(Err(failure()));
    }
    let e = Evidence {
        case: Some(lost),
        ..Evidence::default()
    };
    assert!(matches!(
        not_judged(&verdict(&c, &e)),
        NotJudged::RunFailed { .. }
    ));
    assert!(matches!(
        not_judged(&verdict(&c, &Evidence::default())),
        NotJudged::MissingEvidence { .. }
    ));
}

/// The shift bound is a twentieth of the section's window (§5.3: μk22 ∈ [100, 1450], so
/// ±67.5), on both sides of the paper's value; a bound relative to the value (2 % of 1377 =
/// 27.5) or to another fraction fails this test.
#[test]
fn state_shift_bound_is_a_twentieth_of_the_window() {
    let c = claim("5.3-fig24c"); // chaos at μk22 = 1377
    let bound = SHIFT_BOUND * PaperSection::S53.window().width();
    assert!((bound - 67.5).abs() < 1e-9);
    let at = Some(case(Param::MuK22, 1377.0, S::Quasi));
    for (chaos_at, expected_shifted) in [
        (1309.5, true),
        (1309.0, false),
        (1444.5, true),
        (1445.0, false),
    ] {
        // A sweep up in steps of 0.5 with chaos only at `chaos_at`.
        let from = 1300.0;
        let n = 320;
        let states: Vec<S> = (0..n)
            .map(|i| {
                if (from + 0.5 * i as f64 - chaos_at).abs() < 1e-9 {
                    S::Chaos
                } else {
                    S::Q(2, 2)
                }
            })
            .collect();
        let e = Evidence {
            case: at.clone(),
            sweep: Some(sweep(Param::MuK22, from, 0.5, &states, &[])),
            ..Evidence::default()
        };
        let v = verdict(&c, &e);
        assert_eq!(
            matches!(v, Verdict::Shifted { .. }),
            expected_shifted,
            "chaos at {chaos_at}: {v:?}"
        );
        if !expected_shifted {
            assert_eq!(v, Verdict::NotReproduced);
        }
    }
}

/// The run at the value overrides the sweep's point there: a 4/4 sweep point within half a
/// step of the value is not a shift; the next one is.
#[test]
fn state_claim_ignores_the_grid_point_at_the_value() {
    let c = claim("5.2-fig21b"); // 4/4 at μk22 = 900
    let at = Some(case(Param::MuK22, 900.0, S::Quasi));
    // Points 890, 895, 900, 905: 4/4 only at 900 (the value itself).
    let s = sweep(
        Param::MuK22,
        890.0,
        5.0,
        &[S::Q(2, 2), S::Q(2, 2), S::Q(4, 4), S::Quasi],
        &[],
    );
    let e = Evidence {
        case: at.clone(),
        sweep: Some(s),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    // 4/4 at 895 and 900: the shift is −5, one step.
    let s = sweep(
        Param::MuK22,
        890.0,
        5.0,
        &[S::Q(2, 2), S::Q(4, 4), S::Q(4, 4), S::Quasi],
        &[],
    );
    let e = Evidence {
        case: at,
        sweep: Some(s),
        ..Evidence::default()
    };
    assert_eq!(shifted(&verdict(&c, &e)), (900.0, 895.0, -5.0));
    // The grid point nearest an off-grid value (1090 for 1091, half a step away at most)
    // is the value's own point: the run there overrides it.
    let chaos = claim("5.2-fig21c");
    let s = sweep(
        Param::MuK22,
        1080.0,
        5.0,
        &[S::Q(2, 2), S::Q(2, 2), S::Chaos, S::Q(2, 2)],
        &[],
    );
    let e = Evidence {
        case: Some(case(Param::MuK22, 1091.0, S::Quasi)),
        sweep: Some(s),
        ..Evidence::default()
    };
    assert_eq!(verdict(&chaos, &e), Verdict::NotReproduced);
    // A 4/4 run at the value is reproduced.
    let e = Evidence {
        case: Some(case(Param::MuK22, 900.0, S::Q(4, 4))),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::Reproduced);
    // An aperiodic band whose probe is quasi-periodic is not 4/4.
    let e = Evidence {
        case: Some(case(Param::MuK22, 900.0, S::Q(2, 2))),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
}

/// A case whose x1 was measured with the frequency verdict `v`.
fn with_frequencies(mut c: CaseEvidence, v: FrequencyVerdict) -> CaseEvidence {
    if let Ok(m) = c.outcome.as_mut() {
        m.frequencies = Some(FrequencyContent {
            lines: Vec::new(),
            bases: Vec::new(),
            verdict: v,
            residual_fraction: 0.0,
            d_omega: 1e-3,
            duration: 6283.0,
        });
    }
    c
}

/// The frequency rule (Fig 11: quasi-periodic with two frequencies at 1.13775): every
/// outcome. State reproduced and 2 measured: reproduced; 3 measured or broadband: not
/// reproduced; no measurement: could not be judged; the state only at a shifted value:
/// the count is an unmeasured part; the state not reproduced: not reproduced whatever the
/// count.
#[test]
fn frequency_claims_are_judged_by_the_measured_count() {
    let c = claim("5.1-fig11");
    assert_eq!(c.frequencies, Some(2));
    let at = |s: S, v: Option<FrequencyVerdict>| {
        let e = case(Param::Omega, 1.13775, s);
        Evidence {
            case: Some(match v {
                Some(v) => with_frequencies(e, v),
                None => e,
            }),
            ..Evidence::default()
        }
    };
    let count = |k| Some(FrequencyVerdict::Frequencies { count: k });
    assert_eq!(verdict(&c, &at(S::Quasi, count(2))), Verdict::Reproduced);
    assert_eq!(verdict(&c, &at(S::Quasi, count(3))), Verdict::NotReproduced);
    assert_eq!(verdict(&c, &at(S::Quasi, count(1))), Verdict::NotReproduced);
    let broadband = Some(FrequencyVerdict::Broadband {
        reason: BroadbandReason::UnresolvedLine,
    });
    assert_eq!(
        verdict(&c, &at(S::Quasi, broadband)),
        Verdict::NotReproduced
    );
    assert!(matches!(
        not_judged(&verdict(&c, &at(S::Quasi, None))),
        NotJudged::MissingEvidence { .. }
    ));
    // The state not reproduced: the count does not rescue it.
    assert_eq!(
        verdict(&c, &at(S::Q(1, 1), count(2))),
        Verdict::NotReproduced
    );
    // Shifted: 1/1 at the value, quasi-periodic on the sweep from 1.135.
    let mut e = at(S::Q(1, 1), count(1));
    e.sweep = Some(sweep(
        Param::Omega,
        1.14,
        -0.001,
        &cat(&[run(S::Q(1, 1), 5), run(S::Quasi, 5)]),
        &[],
    ));
    match not_judged(&verdict(&c, &e)) {
        NotJudged::Unmeasured { measured, .. } => {
            assert!(matches!(**measured, Verdict::Shifted { .. }))
        }
        other => panic!("{other:?}"),
    }
    // A claim without a frequency count ignores the measurement.
    let c19 = claim("5.1-fig19");
    let e = Evidence {
        case: Some(with_frequencies(
            case(Param::Omega, 1.0935, S::Chaos),
            FrequencyVerdict::Frequencies { count: 1 },
        )),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c19, &e), Verdict::Reproduced);
}

/// A claim with an unmeasured part is never reproduced; the measured verdict is kept.
#[test]
fn unmeasured_parts_are_not_judged() {
    let c = claim("5.1-fig14"); // quasi-periodic at 1.13415, 3 frequencies, an unmeasured NS
    let three = FrequencyVerdict::Frequencies { count: 3 };
    let e = Evidence {
        case: Some(with_frequencies(
            case(Param::Omega, 1.13415, S::Quasi),
            three,
        )),
        ..Evidence::default()
    };
    match not_judged(&verdict(&c, &e)) {
        NotJudged::Unmeasured { measured, .. } => assert_eq!(**measured, Verdict::Reproduced),
        other => panic!("{other:?}"),
    }
    let e = Evidence {
        case: Some(case(Param::Omega, 1.13415, S::Q(1, 1))),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
}

// ---------------------------------------------------------------------------------------
// Range claims: 1/1 on [1.1382, 1.15] read on the down sweep.

/// A down sweep from 1.15 in steps of 0.0002, 1/1 for `n11` points, then quasi-periodic.
fn range_sweep(n11: usize, rest: S) -> SweepEvidence {
    sweep(
        Param::Omega,
        1.15,
        -0.0002,
        &cat(&[run(S::Q(1, 1), n11), run(rest, 400 - n11)]),
        &[],
    )
}

#[test]
fn range_claim_reaches_every_verdict() {
    let c = claim("5.1-range-1/1");
    let e = |s| Evidence {
        sweep: Some(s),
        ..Evidence::default()
    };
    // 1/1 down to 1.15 − 59·0.0002 = 1.1382: reproduced.
    assert_eq!(
        verdict(&c, &e(range_sweep(60, S::Quasi))),
        Verdict::Reproduced
    );
    // Down to 1.1384 (one step short): within the resolution, reproduced.
    assert_eq!(
        verdict(&c, &e(range_sweep(59, S::Quasi))),
        Verdict::Reproduced
    );
    // Down to 1.1386: two steps short, shifted by +0.0004.
    let (p, o, _) = shifted(&verdict(&c, &e(range_sweep(58, S::Quasi))));
    assert_eq!(p, 1.1382);
    assert!((o - 1.1386).abs() < 1e-12);
    // Down to 1.1352 (shift −0.003, inside the bound 0.0035): shifted.
    let (_, o, s) = shifted(&verdict(&c, &e(range_sweep(75, S::Quasi))));
    assert!((o - 1.1352).abs() < 1e-9 && (s + 0.003).abs() < 1e-9);
    // Down to 1.1342 (shift −0.004): beyond the bound.
    assert_eq!(
        verdict(&c, &e(range_sweep(80, S::Quasi))),
        Verdict::NotReproduced
    );
    // No 1/1 at all.
    assert_eq!(
        verdict(&c, &e(range_sweep(0, S::Q(2, 2)))),
        Verdict::NotReproduced
    );
    // No 1/1 and failed points in the range: could not be judged.
    assert!(matches!(
        not_judged(&verdict(&c, &e(range_sweep(0, S::Fail)))),
        NotJudged::RunFailed { .. }
    ));
    assert!(matches!(
        not_judged(&verdict(&c, &Evidence::default())),
        NotJudged::MissingEvidence { .. }
    ));
}

// ---------------------------------------------------------------------------------------
// Window claims: 27/27 somewhere in [1.1352, 1.13775].

#[test]
fn window_claim_reaches_every_verdict() {
    let c = claim("5.1-fig12b");
    // A down sweep from 1.15 in steps of 0.0005 with 27/27 at index k only.
    let with_lock_at = |k: usize, other: S| {
        let states: Vec<S> = (0..150)
            .map(|i| if i == k { S::Q(27, 27) } else { other })
            .collect();
        Evidence {
            sweep: Some(sweep(Param::Omega, 1.15, -0.0005, &states, &[])),
            ..Evidence::default()
        }
    };
    // 1.15 − 54·0.0005 = 1.123 ... index 26 is 1.137: inside.
    assert_eq!(
        verdict(&c, &with_lock_at(26, S::Quasi)),
        Verdict::Reproduced
    );
    // Index 33: 1.1335, below the window by 0.0017: shifted (bound 0.0035).
    let (p, o, s) = shifted(&verdict(&c, &with_lock_at(33, S::Quasi)));
    assert_eq!(p, 1.1352);
    assert!((o - 1.1335).abs() < 1e-12 && (s + 0.0017).abs() < 1e-9);
    // Index 38: 1.131, 0.0042 below: not reproduced.
    assert_eq!(
        verdict(&c, &with_lock_at(38, S::Quasi)),
        Verdict::NotReproduced
    );
    // None at all, but failed points in the window: could not be judged.
    assert!(matches!(
        not_judged(&verdict(&c, &with_lock_at(1000, S::Fail))),
        NotJudged::RunFailed { .. }
    ));
    // The quasi-periodic window claim of Fig 12(a) takes its class from the probe.
    let qp = claim("5.1-fig12a");
    assert_eq!(
        verdict(&qp, &with_lock_at(1000, S::Quasi)),
        Verdict::Reproduced
    );
    assert_eq!(
        verdict(&qp, &with_lock_at(1000, S::Chaos)),
        Verdict::NotReproduced
    );
}

// ---------------------------------------------------------------------------------------
// Torus (Hopf) bifurcation of 1/1 at 1.13805, ω decreasing.

/// A down sweep from 1.15 in steps of 0.001: 1/1 for `n11` points, then `after`.
fn hopf_sweep(n11: usize, after: &[Vec<S>]) -> Evidence {
    let mut parts = vec![run(S::Q(1, 1), n11)];
    parts.extend_from_slice(after);
    Evidence {
        sweep: Some(sweep(Param::Omega, 1.15, -0.001, &cat(&parts), &[])),
        ..Evidence::default()
    }
}

fn mechanism(c: &Claim, e: &Evidence) -> Mechanism {
    match judge(c, e, &Rules::default()).finding {
        Finding::Transition { sweep: Some(t), .. } => t.mechanism,
        other => panic!("{other:?}"),
    }
}

#[test]
fn torus_claim_reaches_every_verdict_and_names_the_mechanism() {
    let c = claim("5.1-hopf");
    // 1/1 down to 1.138, then quasi-periodic: reproduced (|1.138 − 1.13805| < step).
    let e = hopf_sweep(13, &[run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::Reproduced);
    assert_eq!(mechanism(&c, &e), Mechanism::Torus { lock: None });
    // 1/1 down to 1.135, a 5/5 lock, then quasi-periodic: a torus, shifted by −0.00305
    // (inside the bound 0.0035).
    let e = hopf_sweep(16, &[run(S::Q(5, 5), 2), run(S::Quasi, 20)]);
    let (_, o, _) = shifted(&verdict(&c, &e));
    assert!((o - 1.135).abs() < 1e-12);
    assert_eq!(mechanism(&c, &e), Mechanism::Torus { lock: Some((5, 5)) });
    // Down to 1.133 (shift −0.00505): beyond the bound.
    let e = hopf_sweep(18, &[run(S::Q(5, 5), 2), run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    // A 3/3 lock is the smallest resonance on a torus; 2/2 is a period doubling.
    let e = hopf_sweep(16, &[run(S::Q(3, 3), 2), run(S::Quasi, 20)]);
    assert!(matches!(verdict(&c, &e), Verdict::Shifted { .. }));
    let e = hopf_sweep(16, &[run(S::Q(2, 2), 2), run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    assert_eq!(mechanism(&c, &e), Mechanism::PeriodDoubling);
    // A not-settled band between is skipped (slow convergence next to the bifurcation).
    let e = hopf_sweep(13, &[run(S::Unsettled, 1), run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::Reproduced);
    // Chaos straight after the 1/1 motion: a jump, not a torus.
    let e = hopf_sweep(13, &[run(S::Chaos, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    assert!(matches!(mechanism(&c, &e), Mechanism::Jump { .. }));
    // A torus too far away: 1/1 down to 1.11 (shift −0.028 > 0.0035).
    let e = hopf_sweep(41, &[run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    // Failed points after the 1/1 motion: could not be judged.
    let e = hopf_sweep(13, &[run(S::Fail, 20)]);
    assert!(matches!(
        not_judged(&verdict(&c, &e)),
        NotJudged::RunFailed { .. }
    ));
    // No sweep.
    assert!(matches!(
        not_judged(&verdict(&c, &Evidence::default())),
        NotJudged::MissingEvidence { .. }
    ));
}

/// Continuation evidence decides a torus claim when present, whatever the sweep says.
#[test]
fn continuation_evidence_is_preferred_to_the_sweep() {
    let c = claim("5.1-hopf");
    let located = |kind: BifurcationKind, value: f64| ContinuationEvidence {
        from: 1.15,
        to: 1.08,
        tolerance: 1e-6,
        located: vec![LocatedBifurcation {
            uncertainty: Some(1e-6),
            bracket: 1e-9,
            kind,
            value,
            orbit: Some((1, 1)),
            multipliers: vec![(0.5, 0.866), (0.5, -0.866)],
        }],
    };
    // The sweep shows a period doubling; continuation locates the torus at 1.13805.
    let mut e = hopf_sweep(23, &[run(S::Q(2, 2), 5), run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    e.continuation = Some(located(BifurcationKind::Torus, 1.13805));
    assert_eq!(verdict(&c, &e), Verdict::Reproduced);
    // Located at 1.1379: outside the continuation's tolerance, a shift of −0.00015.
    e.continuation = Some(located(BifurcationKind::Torus, 1.1379));
    let (_, o, _) = shifted(&verdict(&c, &e));
    assert_eq!(o, 1.1379);
    // It locates only a period doubling there: not reproduced, although the sweep below
    // may show a torus.
    let mut e2 = hopf_sweep(13, &[run(S::Quasi, 20)]);
    assert_eq!(verdict(&c, &e2), Verdict::Reproduced);
    e2.continuation = Some(located(BifurcationKind::PeriodDoubling, 1.138));
    assert_eq!(verdict(&c, &e2), Verdict::NotReproduced);
    // The sweep's reading stays in the finding.
    match judge(&c, &e2, &Rules::default()).finding {
        Finding::Transition {
            sweep: Some(_),
            located: None,
            ..
        } => {}
        other => panic!("{other:?}"),
    }
    // A continuation that does not cover the location cannot judge.
    e2.continuation = Some(ContinuationEvidence {
        from: 1.15,
        to: 1.145,
        tolerance: 1e-6,
        located: vec![],
    });
    assert!(matches!(
        not_judged(&verdict(&c, &e2)),
        NotJudged::MissingEvidence { .. }
    ));
}

// ---------------------------------------------------------------------------------------
// Period doubling of 2/2 into 4/4 between μk22 = 750 and 900 (increasing).

/// An up sweep from 700 in steps of 5: 2/2 for `n22` points, then 4/4, then chaos.
fn pd_sweep(n22: usize, next: S) -> Evidence {
    let states = cat(&[
        run(S::Q(1, 1), 5),
        run(S::Q(2, 2), n22),
        run(next, 5),
        run(S::Chaos, 10),
    ]);
    Evidence {
        sweep: Some(sweep(Param::MuK22, 700.0, 5.0, &states, &[])),
        ..Evidence::default()
    }
}

#[test]
fn period_doubling_claim_reaches_every_verdict() {
    let c = claim("5.2-pd");
    // 2/2 on 725…885, then 4/4: the doubling at 885 lies inside [750, 900].
    assert_eq!(verdict(&c, &pd_sweep(33, S::Q(4, 4))), Verdict::Reproduced);
    // 2/2 up to 905 (one step past 900): within the resolution.
    assert_eq!(verdict(&c, &pd_sweep(37, S::Q(4, 4))), Verdict::Reproduced);
    // Up to 945: shifted by 45 (bound 50, a twentieth of §5.2's window).
    assert_eq!(
        shifted(&verdict(&c, &pd_sweep(45, S::Q(4, 4)))),
        (900.0, 945.0, 45.0)
    );
    // Up to 955: 55 > 50.
    assert_eq!(
        verdict(&c, &pd_sweep(47, S::Q(4, 4))),
        Verdict::NotReproduced
    );
    // The 2/2 motion ends in chaos or in a 6/6 state: not a period doubling.
    assert_eq!(verdict(&c, &pd_sweep(33, S::Chaos)), Verdict::NotReproduced);
    assert_eq!(
        verdict(&c, &pd_sweep(33, S::Q(6, 6))),
        Verdict::NotReproduced
    );
    // No 2/2 band at all: the finding says so.
    let e = pd_sweep(0, S::Q(4, 4));
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    assert!(matches!(
        judge(&c, &e, &Rules::default()).finding,
        Finding::Transition {
            before_found: false,
            ..
        }
    ));
    // 5.3's doubling of 1/1 into 2/2 follows the same rule.
    let c53 = claim("5.3-pd");
    let states = cat(&[
        run(S::Q(1, 1), 100),
        run(S::Unsettled, 1),
        run(S::Q(2, 2), 20),
    ]);
    let e = Evidence {
        sweep: Some(sweep(Param::MuK22, 100.0, 5.0, &states, &[])),
        ..Evidence::default()
    };
    assert_eq!(verdict(&c53, &e), Verdict::Reproduced);
}

// ---------------------------------------------------------------------------------------
// Boundary crisis at μk22 = 1377 (increasing).

/// An up sweep from 1300 in steps of 5: 2/2 up to index k − 1, chaos from index k, the
/// span growing from 0.01 by `ratio` at the entry, and the 2/2 orbit continued to the entry
/// at `distance` from the attractor (contact distance 1e-3), unstable there.
fn crisis_sweep_at(k: usize, ratio: f64, distance: Option<f64>, stable: bool) -> Evidence {
    crisis_sweep_sized(k, 0.01, ratio, distance, stable)
}

fn crisis_sweep_sized(
    k: usize,
    size: f64,
    ratio: f64,
    distance: Option<f64>,
    stable: bool,
) -> Evidence {
    let n = 30;
    let states: Vec<S> = (0..n)
        .map(|i| if i < k { S::Q(2, 2) } else { S::Chaos })
        .collect();
    let spans: Vec<f64> = (0..n)
        .map(|i| if i < k { size } else { size * ratio })
        .collect();
    let sweep = sweep(Param::MuK22, 1300.0, 5.0, &states, &spans);
    let collisions = match (distance, sweep.points.get(k)) {
        (Some(distance), Some(entry)) => vec![CrisisCollision {
            value: entry.value,
            orbit: (2, 2),
            stable,
            collision: Collision {
                distance,
                contact: 1e-3,
            },
        }],
        _ => Vec::new(),
    };
    Evidence {
        sweep: Some(sweep),
        collisions,
        ..Evidence::default()
    }
}

/// A touching, unstable orbit at the entry.
fn crisis_sweep(k: usize, ratio: f64) -> Evidence {
    crisis_sweep_at(k, ratio, Some(0.0), false)
}

#[test]
fn crisis_claim_reaches_every_verdict() {
    let c = claim("5.3-crisis");
    // Chaos from 1375 with a threefold growth touching the unstable 2/2: reproduced
    // (|1375 − 1377| ≤ 5).
    assert_eq!(verdict(&c, &crisis_sweep(15, 3.0)), Verdict::Reproduced);
    assert!(matches!(
        mechanism(&c, &crisis_sweep(15, 3.0)),
        Mechanism::Crisis(CrisisVerdict::BoundaryCrisis { .. })
    ));
    // A growth of exactly ×2 is sudden; ×1.99 is not.
    assert_eq!(verdict(&c, &crisis_sweep(15, 2.0)), Verdict::Reproduced);
    let e = crisis_sweep(15, 1.99);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    assert!(matches!(
        mechanism(&c, &e),
        Mechanism::Crisis(CrisisVerdict::GradualGrowth { .. })
    ));
    // From 1310: shifted by −67 (bound 67.5, a twentieth of §5.3's window); from 1305: −72,
    // not reproduced.
    assert_eq!(
        shifted(&verdict(&c, &crisis_sweep(2, 3.0))),
        (1377.0, 1310.0, -67.0)
    );
    assert_eq!(verdict(&c, &crisis_sweep(1, 3.0)), Verdict::NotReproduced);
    // No chaos at all.
    assert_eq!(verdict(&c, &crisis_sweep(100, 3.0)), Verdict::NotReproduced);
}

#[test]
fn a_crisis_needs_a_collision_with_an_unstable_orbit() {
    let c = claim("5.3-crisis");
    for (e, what) in [
        (
            crisis_sweep_at(15, 3.0, None, false),
            "no orbit continued to the entry",
        ),
        (
            crisis_sweep_at(15, 3.0, Some(2e-3), false),
            "the orbit outside the contact distance",
        ),
        (
            crisis_sweep_at(15, 3.0, Some(0.0), true),
            "a touching orbit that is still stable",
        ),
    ] {
        assert_eq!(verdict(&c, &e), Verdict::NotReproduced, "{what}");
        assert!(
            matches!(
                mechanism(&c, &e),
                Mechanism::Crisis(CrisisVerdict::SuddenNoCollision { .. })
            ),
            "{what}"
        );
    }
    // At the contact distance it touches.
    assert_eq!(
        verdict(&c, &crisis_sweep_at(15, 3.0, Some(1e-3), false)),
        Verdict::Reproduced
    );
}

#[test]
fn a_crisis_size_jump_below_the_absolute_floor_is_noise() {
    // Issue 15: section spans of 3.1e-7 and 9.0e-7 (below the periodicity tolerance) gave
    // a "×2.90 sudden growth". The floor (1e-3) makes it gradual.
    let c = claim("5.3-crisis");
    let e = crisis_sweep_sized(15, 3.1e-7, 9.0 / 3.1, Some(0.0), false);
    assert_eq!(verdict(&c, &e), Verdict::NotReproduced);
    assert!(matches!(
        mechanism(&c, &e),
        Mechanism::Crisis(CrisisVerdict::GradualGrowth { .. })
    ));
}

// ---------------------------------------------------------------------------------------
// Routes.

#[test]
fn route_claim_reaches_every_verdict() {
    let c = claim("5.2-route"); // 2/2, 4/4, chaos as μk22 increases
    let from = |start: f64| {
        move |states: Vec<S>| Evidence {
            sweep: Some(sweep(Param::MuK22, start, 5.0, &states, &[])),
            ..Evidence::default()
        }
    };
    let e = from(800.0);
    let good = cat(&[
        run(S::Q(1, 1), 5),
        run(S::Q(2, 2), 5),
        run(S::Q(4, 4), 2),
        run(S::Chaos, 5),
    ]);
    assert_eq!(verdict(&c, &e(good.clone())), Verdict::Reproduced);
    // The same route far below the paper's span (750 to 1091, widened by the bound 50, a
    // twentieth of §5.2's window) does not count.
    assert_eq!(
        verdict(&c, &from(100.0)(good.clone())),
        Verdict::NotReproduced
    );
    // Chaos from 1065 (inside 1091 + 50): it counts.
    assert_eq!(
        verdict(&c, &from(1005.0)(good.clone())),
        Verdict::Reproduced
    );
    // Chaos from 1145 (beyond 1141): it does not; from 1140 it does.
    assert_eq!(
        verdict(&c, &from(1085.0)(good.clone())),
        Verdict::NotReproduced
    );
    assert_eq!(verdict(&c, &from(1080.0)(good)), Verdict::Reproduced);
    // Out of order: chaos before 4/4, and no chaos after it.
    let bad = cat(&[run(S::Q(2, 2), 5), run(S::Chaos, 5), run(S::Q(4, 4), 2)]);
    let j = judge(&c, &e(bad.clone()), &Rules::default());
    assert_eq!(j.verdict, Verdict::NotReproduced);
    assert!(matches!(
        j.finding,
        Finding::Route {
            missing: Some(_),
            ..
        }
    ));
    // The aperiodic band after 4/4 is quasi-periodic, not chaotic.
    let qp = cat(&[run(S::Q(2, 2), 5), run(S::Q(4, 4), 2), run(S::Quasi, 5)]);
    assert_eq!(verdict(&c, &e(qp)), Verdict::NotReproduced);
    // Failed points where chaos should follow: could not be judged.
    let failed = cat(&[run(S::Q(2, 2), 5), run(S::Q(4, 4), 2), run(S::Fail, 5)]);
    assert!(matches!(
        not_judged(&verdict(&c, &e(failed))),
        NotJudged::RunFailed { .. }
    ));
    assert!(matches!(
        not_judged(&verdict(&c, &Evidence::default())),
        NotJudged::MissingEvidence { .. }
    ));
}

/// The judge is a pure function of the written evidence: JSON round trips give the same
/// verdict.
#[test]
fn judging_the_evidence_read_back_gives_the_same_verdict() {
    let c = claim("5.1-hopf");
    let e = hopf_sweep(
        23,
        &[run(S::Q(5, 5), 2), run(S::Quasi, 20), run(S::Fail, 1)],
    );
    let back: Evidence = serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
    assert_eq!(back, e);
    assert_eq!(
        judge(&c, &back, &Rules::default()),
        judge(&c, &e, &Rules::default())
    );
}

/// The continuation's resolution at 1 %: a located point within 0.99 × its tolerance of the
/// paper's value is reproduced, one at 1.01 × on either side is shifted (a rule that
/// widened or narrowed the resolution by more than 1 % fails here).
#[test]
fn the_continuation_resolution_on_both_sides_at_one_percent() {
    let c = claim("5.1-hopf");
    let tol = 1e-6;
    let at = |value: f64| {
        let mut e = hopf_sweep(13, &[run(S::Quasi, 20)]);
        e.continuation = Some(ContinuationEvidence {
            from: 1.15,
            to: 1.08,
            tolerance: tol,
            located: vec![LocatedBifurcation {
                kind: BifurcationKind::Torus,
                value,
                orbit: Some((1, 1)),
                multipliers: vec![(0.5, 0.866), (0.5, -0.866)],
                uncertainty: Some(tol),
                bracket: 1e-9,
            }],
        });
        verdict(&c, &e)
    };
    assert_eq!(at(1.13805 + 0.99 * tol), Verdict::Reproduced);
    assert_eq!(at(1.13805 - 0.99 * tol), Verdict::Reproduced);
    assert!(matches!(at(1.13805 + 1.01 * tol), Verdict::Shifted { .. }));
    assert!(matches!(at(1.13805 - 1.01 * tol), Verdict::Shifted { .. }));
}
