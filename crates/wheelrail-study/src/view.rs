//! What the figures of a study show beside the paper's: where our evidence has the motion
//! a state claim names ([`matching`]), and which figure cases show one motion several times
//! ([`same_motion_groups`]). Both read the evidence and the verdicts only; the CLI draws.

use crate::claims::{Claim, ClaimKind};
use crate::evidence::{SweepEvidence, bands};
use crate::judge::Verdict;
use serde::{Deserialize, Serialize};
use wheelrail::analysis::MotionClass;

/// A sweep point where our evidence shows the motion a state claim names: the value of the
/// panel drawn beside the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Matching {
    /// The sweep's name, e.g. `fig09-down`.
    pub sweep: String,
    /// Position of the point in the sweep's points.
    pub point: usize,
    /// Its parameter value.
    pub value: f64,
    /// The class of the point's band.
    pub class: MotionClass,
}

/// Our matching value of a state claim, by one rule:
///
/// - a claim that is not a state claim, or whose verdict is *reproduced*, has none (its
///   figure at the paper's value already shows it);
/// - a verdict *reproduced at a shifted value* gives the sweep point at the verdict's own
///   value (`ours`);
/// - any other verdict gives the point nearest the paper's value among the sweep's bands
///   whose class is the claimed state, at any distance (none when no band has it).
///
/// ```
/// use wheelrail_study::view::matching;
/// use wheelrail_study::{paper_claims, Verdict};
/// let claim = paper_claims().into_iter().find(|c| c.id == "5.1-fig11").unwrap();
/// assert_eq!(matching(&claim, &Verdict::Reproduced, None), None);
/// ```
pub fn matching(
    claim: &Claim,
    verdict: &Verdict,
    sweep: Option<&SweepEvidence>,
) -> Option<Matching> {
    let ClaimKind::State { value, state } = claim.kind else {
        return None;
    };
    let sweep = sweep?;
    let bands = bands(sweep);
    let (target, band) = match verdict {
        Verdict::Reproduced => return None,
        Verdict::Shifted { ours, .. } => {
            let band = bands
                .iter()
                .find(|b| b.span().0 <= *ours && *ours <= b.span().1)?;
            (*ours, band)
        }
        _ => {
            let band = bands
                .iter()
                .filter(|b| b.class.as_ref().is_ok_and(|c| state.matches(c)))
                .min_by(|a, b| a.distance(value).0.total_cmp(&b.distance(value).0))?;
            (band.distance(value).1, band)
        }
    };
    let point = (band.first..=band.last).min_by(|a, b| {
        let d = |i: &usize| (sweep.points[*i].value - target).abs();
        d(a).total_cmp(&d(b))
    })?;
    Some(Matching {
        sweep: sweep.name.clone(),
        point,
        value: sweep.points[point].value,
        class: band.class.clone().ok()?,
    })
}

/// Groups of figure cases that show one motion: maximal runs of at least two consecutive
/// cases (in the order given, the paper's) whose class is the same periodic q = p/n and
/// whose claims are not *reproduced* (each figure names another motion, ours shows the same
/// orbit at each). Each case is `(class, reproduced)`; a failed run (`None`) ends a run.
/// The groups are index lists into `cases`.
///
/// ```
/// use wheelrail::analysis::MotionClass;
/// use wheelrail_study::view::same_motion_groups;
/// let one = Some(MotionClass::Periodic { p: 1, n: 1 });
/// let cases = [(one.clone(), true), (one.clone(), false), (one.clone(), false), (Some(MotionClass::Chaotic), false)];
/// assert_eq!(same_motion_groups(&cases), vec![vec![1, 2]]);
/// ```
pub fn same_motion_groups(cases: &[(Option<MotionClass>, bool)]) -> Vec<Vec<usize>> {
    let joins = |i: usize| match &cases[i] {
        (Some(c @ MotionClass::Periodic { .. }), false) => Some(c),
        _ => None,
    };
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    for i in 0..cases.len() {
        let continues = match (run.last(), joins(i)) {
            (Some(&j), Some(c)) => joins(j) == Some(c),
            _ => false,
        };
        if !continues {
            if run.len() >= 2 {
                groups.push(std::mem::take(&mut run));
            }
            run.clear();
        }
        if joins(i).is_some() {
            run.push(i);
        }
    }
    if run.len() >= 2 {
        groups.push(run);
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::paper_claims;
    use crate::evidence::{PointSummary, StartSource, SweepPointEvidence};
    use crate::{Direction, judge::NotJudged};
    use wheelrail::analysis::periodicity::{MotionLabel, Periodicity};

    fn periodic() -> Periodicity {
        Periodicity {
            label: MotionLabel::Periodic,
            p: 1,
            n: 1,
            impacts_per_period: 1.0,
            mismatch: Some(0.0),
            tol_abs: 1e-6,
            points: 64,
        }
    }

    /// A sweep down over ω = 1.140, 1.139, …: 1/1 for `periodic` points, then aperiodic
    /// (unclassified: no probe).
    fn sweep(periodic_points: usize, total: usize) -> SweepEvidence {
        let points = (0..total)
            .map(|i| {
                let mut p = periodic();
                if i >= periodic_points {
                    (p.label, p.p, p.n) = (MotionLabel::Aperiodic, 0, 0);
                }
                SweepPointEvidence {
                    value: 1.140 - 0.001 * i as f64,
                    outcome: Ok(PointSummary {
                        periodicity: p,
                        section_span: [0.0; 4],
                        section_points: 10,
                        gate: None,
                    }),
                }
            })
            .collect();
        SweepEvidence {
            name: "fig09-down".into(),
            param: wheelrail::Param::Omega,
            direction: Direction::Decreasing,
            step: 0.001,
            ordinate: 1,
            start: StartSource::Rest,
            points,
            probes: vec![],
            gate: None,
        }
    }

    fn claim(id: &str) -> Claim {
        paper_claims().into_iter().find(|c| c.id == id).unwrap()
    }

    /// fig10 claims 1/1 at 1.1382: not reproduced, the nearest 1/1 band's nearest point is
    /// its end 1.136 (points 0..=4), whatever the distance; reproduced, none.
    #[test]
    fn the_nearest_band_of_the_claimed_state() {
        let s = sweep(5, 10);
        let c = claim("5.1-fig10");
        let m = matching(&c, &Verdict::NotReproduced, Some(&s)).unwrap();
        assert_eq!(m.point, 2, "{m:?}");
        assert!((m.value - 1.138).abs() < 1e-12);
        let far = sweep(0, 10);
        assert_eq!(matching(&c, &Verdict::NotReproduced, Some(&far)), None);
        assert_eq!(matching(&c, &Verdict::Reproduced, Some(&s)), None);
        let cannot = Verdict::CouldNotJudge {
            reason: NotJudged::MissingEvidence {
                what: "a run".into(),
            },
        };
        assert_eq!(matching(&c, &cannot, Some(&s)).unwrap().point, 2);
        assert_eq!(matching(&c, &Verdict::NotReproduced, None), None);
    }

    /// A shifted verdict draws its own value, not the nearest band end.
    #[test]
    fn a_shift_draws_the_verdicts_value() {
        let s = sweep(5, 10);
        let c = claim("5.1-fig10");
        let v = Verdict::Shifted {
            paper: 1.1382,
            ours: 1.137,
            shift: -0.0012,
        };
        let m = matching(&c, &v, Some(&s)).unwrap();
        assert_eq!(m.point, 3);
        assert_eq!(m.class, MotionClass::Periodic { p: 1, n: 1 });
        // A bifurcation claim has no figure case.
        assert_eq!(matching(&claim("5.1-hopf"), &v, Some(&s)), None);
    }

    #[test]
    fn groups_need_two_unreproduced_cases_of_one_periodic_class() {
        let q = |p, n| Some(MotionClass::Periodic { p, n });
        let cases = [
            (q(1, 1), true),
            (q(1, 1), false),
            (q(1, 1), false),
            (q(2, 2), false),
            (q(2, 2), false),
            (None, false),
            (q(2, 2), false),
            (Some(MotionClass::QuasiPeriodic), false),
            (Some(MotionClass::QuasiPeriodic), false),
        ];
        assert_eq!(same_motion_groups(&cases), vec![vec![1, 2], vec![3, 4]]);
        assert!(same_motion_groups(&cases[..2]).is_empty());
        assert!(same_motion_groups(&[]).is_empty());
    }
}
