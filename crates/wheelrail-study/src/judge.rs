//! The judge: a pure function from a claim and its evidence to a verdict, by the rules
//! stated once in [`Rules`] and below.
//!
//! **Labels.** A motion is periodic, quasi-periodic, chaotic or not settled by the one rule
//! of [`wheelrail::analysis::classify`](mod@wheelrail::analysis::classify). A sweep is read as [`bands`]: runs of consecutive
//! points with the same q; an aperiodic band takes the class of its probe.
//!
//! **Verdicts** (the same bound for every claim):
//! - *reproduced*: the claim holds at the paper's value; for a value read off a sweep
//!   (a range end, a bifurcation), within one grid step of it;
//! - *reproduced at a shifted value*: it holds at another value, |shift| ≤
//!   [`SHIFT_BOUND`] × the width of the parameter window the claim's section studies
//!   ([`PaperSection::window`](crate::claims::PaperSection::window));
//! - *not reproduced*: otherwise;
//! - *could not be judged*: the evidence is missing, a run it needs failed (a failure within
//!   the bound of the claimed value turns "not reproduced" into this, since it may hide the
//!   state), or the claim has a part this program does not measure (then the verdict of the
//!   measured part is kept in the finding).
//!
//! **Rules per claim kind.**
//! - *State* at v: the run at v decides; if it shows another state, the nearest sweep point
//!   (more than half a step from v) of a band with the claimed state gives the shift.
//! - *Range* [a, b]: the band of the claimed state with the largest overlap; each end of the
//!   range that lies inside the sweep is compared with the band's end, read by the band-end
//!   rule of [`band_end`] (from continuation where a branch of the band's orbit is known).
//! - *Window* [a, b]: a band of the claimed state overlapping the window, else the nearest.
//! - *Bifurcation* (torus, period doubling): where each band of the state before it ends, in
//!   the claim's direction, the next band (skipping not-settled ones) names the mechanism:
//!   2p/2n is a period doubling; quasi-periodic is a torus, also when a locked band of
//!   period k·n with k ≥ [`TORUS_MIN_RESONANCE`] lies between (a resonance on the torus:
//!   k = 1 and 2 would be a fold and a period doubling); anything else is a jump. The end
//!   nearest the paper's location decides: its mechanism must be the claimed kind, and its
//!   value gives the shift. With continuation evidence the located point of the claimed kind
//!   nearest the paper's location decides instead (reproduced within the continuation's
//!   tolerance), the sweep's reading is kept beside it, and a continuation that does not
//!   reach the paper's location cannot judge.
//! - *Boundary crisis*: the entry into a chaotic band nearest the paper's value, read by the
//!   crisis rule of [`wheelrail::analysis::crisis`](mod@wheelrail::analysis::crisis): the
//!   attractor's size on the section (the span of the sweep's ordinate) must grow suddenly
//!   (by the ratio and above the absolute floor of [`Rules::crisis`]) and the chaotic
//!   attractor must touch the orbit of the point before, continued to the entry and unstable
//!   there ([`Evidence::collisions`]). Only a boundary crisis reproduces the claim; gradual
//!   growth or a sudden change without collision does not, and an entry next to a
//!   not-settled point cannot be judged.
//! - *Route*: the states occur as bands in this order along the claim's direction, among
//!   the bands within the paper's span of the route widened by the bound.
//!
//! **Frequency claims** (a claim with [`Claim::frequencies`] = k, Figs 10, 11, 13, 14, 18).
//! The number of incommensurate frequencies is measured by the one rule of
//! [`wheelrail::analysis::frequency`](mod@wheelrail::analysis::frequency) on x1 of the run at the
//! paper's value. When the state part is reproduced there, the claim stays reproduced if the
//! measured count is k and is not reproduced otherwise (another count, or broadband); with
//! no measured frequencies (a record too short) it could not be judged. When the state is
//! only found at a shifted value, the count there is not measured: the frequency part is an
//! unmeasured part. Other verdicts stand.
//!
//! **Claims with an unmeasured part** (one rule, after the frequency rule): when every
//! measured part holds (reproduced or shifted), the claim could not be judged, with the
//! measured verdict kept; when a measured part fails (not reproduced, could not be judged),
//! that verdict is the claim's.

use crate::claims::{BifurcationKind, Claim, ClaimKind, ClaimedState, Location};
use crate::evidence::{
    Band, ContinuationEvidence, CrisisCollision, Evidence, LocatedBifurcation, StartSource,
    SweepEvidence, bands,
};
use serde::{Deserialize, Serialize};
use wheelrail::analysis::classify::{ExponentEvidence, MotionClass};
use wheelrail::analysis::convergence::GateVerdict;
use wheelrail::analysis::crisis::{
    AttractorSample, CrisisOptions, CrisisVerdict, SampleState, judge_crisis,
};
use wheelrail::error::IntegrationError;

/// The largest shift that still counts as "reproduced at a shifted value", as a fraction of
/// the width of the parameter window the paper's section studies
/// ([`PaperSection::window`](crate::claims::PaperSection::window)): a twentieth, about 0.0035
/// in ω (0.8 km/h) in §5.1, 50 in μk22 in §5.2 and 67.5 in §5.3.
///
/// Why a twentieth of the window: the paper reads its values off bifurcation diagrams of that
/// window (Figs 9, 20 and 23, each about 8 cm wide in print); two locations a twentieth of
/// the width apart (4 mm) are visibly different places on such a figure, so a larger shift
/// is not the paper's location read with the figure's precision but another place. The bound
/// is relative to the window, not to the value: 2 % of ω ≈ 1.1 was ±0.023, a third of the
/// §5.1 window and six times the spread of all its claims.
pub const SHIFT_BOUND: f64 = 0.05;

/// The smallest resonance k of a locked band of period k·n read as lying on a torus born from
/// a period-n motion.
pub const TORUS_MIN_RESONANCE: usize = 3;

/// The numbers of the judging rules, stated once in the report.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rules {
    /// See [`SHIFT_BOUND`].
    pub shift_bound: f64,
    /// The thresholds of the crisis rule ([`wheelrail::analysis::crisis`](mod@wheelrail::analysis::crisis)).
    pub crisis: CrisisOptions,
    /// See [`TORUS_MIN_RESONANCE`].
    pub torus_min_resonance: usize,
}

impl Default for Rules {
    fn default() -> Self {
        Rules {
            shift_bound: SHIFT_BOUND,
            crisis: CrisisOptions::default(),
            torus_min_resonance: TORUS_MIN_RESONANCE,
        }
    }
}

/// Why a claim could not be judged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "why", rename_all = "kebab-case")]
pub enum NotJudged {
    /// A run the verdict needs failed.
    RunFailed {
        /// Which run.
        run: String,
        /// Its error.
        error: IntegrationError,
    },
    /// The evidence lacks what the rule needs.
    MissingEvidence {
        /// What is missing.
        what: String,
    },
    /// A band's end read off the sweep and the continued branch's located point there differ
    /// by more than the sweep's step, and the two readings give different verdicts
    /// ([`band_end`]).
    EndsDisagree {
        /// The paper's end of the range.
        paper: f64,
        /// The band's end on the sweep.
        sweep: f64,
        /// The located point on the continued branch.
        continuation: f64,
    },
    /// The claim has a part this program does not measure.
    Unmeasured {
        /// The part.
        part: String,
        /// The verdict of the measured part.
        measured: Box<Verdict>,
    },
}

/// A verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum Verdict {
    /// At the paper's value (within the resolution of the evidence).
    Reproduced,
    /// At another value within the bound.
    Shifted {
        /// The paper's value.
        paper: f64,
        /// Ours.
        ours: f64,
        /// ours − paper.
        shift: f64,
    },
    /// Not found within the bound.
    NotReproduced,
    /// See [`NotJudged`].
    CouldNotJudge {
        /// Why.
        reason: NotJudged,
    },
}

impl Verdict {
    /// `reproduced`, `reproduced at a shifted value`, `not reproduced` or `could not be
    /// judged`.
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Shifted { .. } => "reproduced at a shifted value",
            Verdict::NotReproduced => "not reproduced",
            Verdict::CouldNotJudge { .. } => "could not be judged",
        }
    }
}

/// A probe as a finding shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeSummary {
    /// The probe run's name.
    pub name: String,
    /// Its parameter value.
    pub value: f64,
    /// Its exponent, when computed.
    pub exponent: Option<ExponentEvidence>,
}

/// A band as a finding shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandSummary {
    /// Value of the first point (sweep order).
    pub from: f64,
    /// Value of the last point.
    pub to: f64,
    /// The class, or the error.
    pub class: Result<MotionClass, IntegrationError>,
    /// The probe that classified it.
    pub probe: Option<ProbeSummary>,
}

/// How a band of a periodic state ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mechanism", rename_all = "kebab-case")]
pub enum Mechanism {
    /// p/n followed by 2p/2n.
    PeriodDoubling,
    /// A quasi-periodic band follows, directly or after a locked band (`lock`).
    Torus {
        /// The locked q = (p, n) between, if any.
        lock: Option<(usize, usize)>,
    },
    /// Another state follows.
    Jump {
        /// Its class.
        to: MotionClass,
    },
    /// Failed points follow.
    Failed,
    /// The sweep ends.
    EndOfSweep,
    /// Chaos begins: what the crisis rule reads there.
    Crisis(CrisisVerdict),
}

/// A transition read off a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepTransition {
    /// The value where it happens: the last point of the band before (torus, period
    /// doubling) or the first chaotic point (crisis).
    pub at: f64,
    /// Its mechanism.
    pub mechanism: Mechanism,
    /// The band before.
    pub before: BandSummary,
    /// The bands after, up to the one that named the mechanism.
    pub after: Vec<BandSummary>,
}

/// What the judge found, as data; the renderer writes it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "finding", rename_all = "kebab-case")]
pub enum Finding {
    /// Nothing could be read.
    Nothing,
    /// A state claim.
    State {
        /// The run at the claimed value: its name, class and exponent.
        run: String,
        /// The value it ran at.
        value: f64,
        /// Its class, if it did not fail.
        class: Option<MotionClass>,
        /// Its exponent, when computed.
        exponent: Option<ExponentEvidence>,
        /// The convergence gate's verdict where it decided the class
        /// ([`crate::CaseMeasure::decided`]).
        #[serde(default)]
        gate: Option<GateVerdict>,
        /// Where it started.
        start: StartSource,
        /// The nearest sweep point with the claimed state, when the run did not show it.
        nearest: Option<(f64, BandSummary)>,
    },
    /// A range claim: the band compared.
    Range {
        /// The band of the claimed state with the largest overlap, if any.
        band: Option<BandSummary>,
        /// The bands overlapping the claimed range.
        inside: Vec<BandSummary>,
        /// Each end of the range inside the sweep, with the band's end there and how it was
        /// read ([`band_end`]).
        #[serde(default)]
        ends: Vec<BandEnd>,
    },
    /// A window claim: the nearest band with the claimed state.
    Window {
        /// The band, if any.
        nearest: Option<BandSummary>,
        /// The grid step of the sweep (a window narrower than it can be missed).
        step: f64,
    },
    /// A bifurcation claim.
    Transition {
        /// The claimed kind.
        kind: BifurcationKind,
        /// Whether the sweep has a band of the state before (always true for a crisis).
        before_found: bool,
        /// The sweep's reading nearest the paper's location.
        sweep: Option<SweepTransition>,
        /// The located point that decided, with continuation evidence.
        located: Option<LocatedBifurcation>,
    },
    /// A route claim: the bands matched in order, and the first state missing.
    Route {
        /// The matched bands.
        matched: Vec<BandSummary>,
        /// The first state not found.
        missing: Option<ClaimedState>,
    },
}

/// A verdict with what it rests on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Judgement {
    /// The verdict.
    pub verdict: Verdict,
    /// The finding.
    pub finding: Finding,
}

/// How one end of a periodic band was read, by the rule of [`band_end`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum EndMethod {
    /// No located point of the band's orbit lies within the shift bound of the sweep's end
    /// (no branch known there): the sweep's end stands.
    Sweep,
    /// The nearest located point of the band's orbit lies within one sweep step of the
    /// sweep's end: its value is the end.
    Continuation {
        /// The located point.
        located: LocatedBifurcation,
    },
    /// The nearest located point of the band's orbit lies farther than one step from the
    /// sweep's end but within the bound: both readings are kept, neither is picked.
    Disagree {
        /// The located point.
        located: LocatedBifurcation,
    },
}

/// One end of the band a range claim is compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandEnd {
    /// The paper's end of the range.
    pub paper: f64,
    /// The band's end on the sweep (its last point on that side).
    pub sweep: f64,
    /// The sweep's grid step.
    pub step: f64,
    /// How the end was read.
    pub method: EndMethod,
}

impl BandEnd {
    /// The located point, when continuation gave one (agreeing or not).
    pub fn located(&self) -> Option<&LocatedBifurcation> {
        match &self.method {
            EndMethod::Sweep => None,
            EndMethod::Continuation { located } | EndMethod::Disagree { located } => Some(located),
        }
    }
}

/// The band-end rule: the end of a band of periodic p/n at `sweep_end` (its last point on
/// that side, inside the sweep) comes from continuation where a branch of that orbit is
/// known. The located point (fold, period doubling, torus or grazing) of the p/n orbit nearest
/// the sweep's end is the branch's end of the band, when it lies within `bound` (the claim's
/// shift bound: farther away it is another place on the paper's diagram, not this end). Within
/// one grid `step` of the sweep's end the two agree and the located value is the end
/// ([`EndMethod::Continuation`]); farther, they disagree and both are kept
/// ([`EndMethod::Disagree`]); with no such point, or no continuation, the sweep's end stands
/// ([`EndMethod::Sweep`]).
///
/// ```
/// use wheelrail_study::evidence::{ContinuationEvidence, LocatedBifurcation};
/// use wheelrail_study::judge::{EndMethod, band_end};
/// use wheelrail_study::BifurcationKind;
/// let ns = LocatedBifurcation { kind: BifurcationKind::Torus, value: 1.12233, orbit: Some((1, 1)),
///     multipliers: vec![], uncertainty: Some(5e-12), bracket: 1e-12 };
/// let c = ContinuationEvidence { from: 1.08, to: 1.15, tolerance: 1e-11, located: vec![ns] };
/// // The sweep's last 1/1 point 1.1224, one step of 0.0002 from the located point: agree.
/// let end = band_end(1.1382, 1.1224, (1, 1), Some(&c), 0.0002, 0.0035);
/// assert!(matches!(end.method, EndMethod::Continuation { .. }));
/// // 1.1226 is 0.00027 away, more than the step: both are kept.
/// let end = band_end(1.1382, 1.1226, (1, 1), Some(&c), 0.0002, 0.0035);
/// assert!(matches!(end.method, EndMethod::Disagree { .. }));
/// // No branch: the sweep's end stands.
/// let end = band_end(1.1382, 1.1226, (1, 1), None, 0.0002, 0.0035);
/// assert_eq!(end.method, EndMethod::Sweep);
/// ```
pub fn band_end(
    paper: f64,
    sweep_end: f64,
    orbit: (usize, usize),
    continuation: Option<&ContinuationEvidence>,
    step: f64,
    bound: f64,
) -> BandEnd {
    let nearest = continuation.and_then(|c| {
        c.located
            .iter()
            .filter(|l| l.orbit.is_none_or(|o| o == orbit))
            .filter(|l| (l.value - sweep_end).abs() <= bound)
            .min_by(|a, b| {
                (a.value - sweep_end)
                    .abs()
                    .total_cmp(&(b.value - sweep_end).abs())
            })
    });
    let method = match nearest {
        None => EndMethod::Sweep,
        Some(l) if (l.value - sweep_end).abs() <= step => {
            EndMethod::Continuation { located: l.clone() }
        }
        Some(l) => EndMethod::Disagree { located: l.clone() },
    };
    BandEnd {
        paper,
        sweep: sweep_end,
        step,
        method,
    }
}

/// Judges a claim on its evidence by the rules of this module.
///
/// ```
/// use wheelrail_study::{judge, paper_claims, Evidence, Rules, Verdict};
/// let claim = paper_claims().into_iter().find(|c| c.id == "5.1-fig19").unwrap();
/// // No run at ω = 1.0935: the claim cannot be judged.
/// let j = judge(&claim, &Evidence::default(), &Rules::default());
/// assert!(matches!(j.verdict, Verdict::CouldNotJudge { .. }));
/// ```
pub fn judge(claim: &Claim, evidence: &Evidence, method: &Rules) -> Judgement {
    let bound = method.shift_bound * claim.section.window().width();
    let j = match &claim.kind {
        ClaimKind::State { value, state } => judge_state(*value, state, evidence, bound),
        ClaimKind::Range { from, to, state } => judge_range(
            (*from, *to),
            state,
            evidence.sweep.as_ref(),
            evidence.continuation.as_ref(),
            bound,
        ),
        ClaimKind::Window { from, to, state } => {
            judge_window(*from, *to, state, evidence.sweep.as_ref(), bound)
        }
        ClaimKind::Bifurcation {
            bifurcation,
            at,
            before,
            after,
        } => judge_bifurcation(
            *bifurcation,
            at,
            before.as_ref(),
            after,
            evidence,
            method,
            bound,
        ),
        ClaimKind::Route { states, from, to } => {
            judge_route(states, (*from, *to), evidence.sweep.as_ref(), bound)
        }
    };
    let j = match claim.frequencies {
        Some(k) => judge_frequencies(k, evidence, j),
        None => j,
    };
    match (&claim.unmeasured, &j.verdict) {
        (Some(part), Verdict::Reproduced | Verdict::Shifted { .. }) => Judgement {
            verdict: Verdict::CouldNotJudge {
                reason: NotJudged::Unmeasured {
                    part: part.clone(),
                    measured: Box::new(j.verdict.clone()),
                },
            },
            finding: j.finding,
        },
        _ => j,
    }
}

/// The frequency rule of the module documentation, applied to the verdict `j` of the
/// claim's state part.
fn judge_frequencies(k: usize, ev: &Evidence, j: Judgement) -> Judgement {
    let measured = ev
        .case
        .as_ref()
        .and_then(|c| c.outcome.as_ref().ok())
        .and_then(|m| m.frequencies.as_ref());
    let verdict = match (&j.verdict, measured) {
        (Verdict::Reproduced, Some(f)) if f.verdict.count() == Some(k) => Verdict::Reproduced,
        (Verdict::Reproduced, Some(_)) => Verdict::NotReproduced,
        (Verdict::Reproduced, None) => Verdict::CouldNotJudge {
            reason: NotJudged::MissingEvidence {
                what: "the measured frequencies of the run at the paper's value".into(),
            },
        },
        (Verdict::Shifted { .. }, _) => Verdict::CouldNotJudge {
            reason: NotJudged::Unmeasured {
                part: format!(
                    "{k} frequencies at the shifted value (measured at the paper's only)"
                ),
                measured: Box::new(j.verdict.clone()),
            },
        },
        (other, _) => other.clone(),
    };
    Judgement {
        verdict,
        finding: j.finding,
    }
}

fn missing(what: impl Into<String>) -> Judgement {
    Judgement {
        verdict: Verdict::CouldNotJudge {
            reason: NotJudged::MissingEvidence { what: what.into() },
        },
        finding: Finding::Nothing,
    }
}

/// Reproduced within `resolution`, shifted within the bound, else not reproduced.
fn shift_verdict(paper: f64, ours: f64, resolution: f64, bound: f64) -> Verdict {
    let shift = ours - paper;
    if shift.abs() <= resolution {
        Verdict::Reproduced
    } else if shift.abs() <= bound {
        Verdict::Shifted { paper, ours, shift }
    } else {
        Verdict::NotReproduced
    }
}

fn summary(sweep: &SweepEvidence, b: &Band) -> BandSummary {
    BandSummary {
        from: b.from,
        to: b.to,
        class: b.class.clone(),
        probe: b.probe.map(|k| {
            let p = &sweep.probes[k];
            ProbeSummary {
                name: p.case.name.clone(),
                value: p.case.value,
                exponent: p
                    .case
                    .outcome
                    .as_ref()
                    .ok()
                    .and_then(|m| m.exponent().copied()),
            }
        }),
    }
}

fn band_matches(b: &Band, state: &ClaimedState) -> bool {
    b.class.as_ref().is_ok_and(|c| state.matches(c))
}

/// The first failure (failed points or a failed probe) of a band overlapping [lo, hi].
fn failure_within(sweep: &SweepEvidence, all: &[Band], lo: f64, hi: f64) -> Option<NotJudged> {
    all.iter().find_map(|b| {
        let (a, c) = b.span();
        let error = b.class.as_ref().err()?;
        if c < lo || a > hi {
            return None;
        }
        let run = match b.probe {
            Some(k) => format!("probe {}", sweep.probes[k].case.name),
            None if b.first == b.last => format!("{} point at {}", sweep.name, b.from),
            None => format!("{} points {} to {}", sweep.name, b.from, b.to),
        };
        Some(NotJudged::RunFailed {
            run,
            error: error.clone(),
        })
    })
}

/// Turns "not reproduced" into "could not be judged" when a run within the bound failed.
fn unless_failed(
    verdict: Verdict,
    sweep: &SweepEvidence,
    all: &[Band],
    lo: f64,
    hi: f64,
) -> Verdict {
    match verdict {
        Verdict::NotReproduced => match failure_within(sweep, all, lo, hi) {
            Some(reason) => Verdict::CouldNotJudge { reason },
            None => Verdict::NotReproduced,
        },
        v => v,
    }
}

fn judge_state(value: f64, state: &ClaimedState, ev: &Evidence, bound: f64) -> Judgement {
    let Some(case) = &ev.case else {
        return missing(format!("a run at {value}"));
    };
    let class = match case.class() {
        Ok(c) => c,
        Err(error) => {
            let run = match &case.start {
                StartSource::Unstarted { sweep } => {
                    format!("{} (no start: every point of {sweep} failed)", case.name)
                }
                _ => case.name.clone(),
            };
            return Judgement {
                verdict: Verdict::CouldNotJudge {
                    reason: NotJudged::RunFailed { run, error },
                },
                finding: Finding::State {
                    run: case.name.clone(),
                    value: case.value,
                    class: None,
                    exponent: None,
                    gate: None,
                    start: case.start.clone(),
                    nearest: None,
                },
            };
        }
    };
    let exponent = case
        .outcome
        .as_ref()
        .ok()
        .and_then(|mm| mm.exponent().copied());
    let gate = case
        .outcome
        .as_ref()
        .ok()
        .and_then(|mm| mm.decided().copied());
    let finding = |nearest| Finding::State {
        run: case.name.clone(),
        value: case.value,
        class: Some(class),
        exponent,
        gate,
        start: case.start.clone(),
        nearest,
    };
    if state.matches(&class) {
        return Judgement {
            verdict: Verdict::Reproduced,
            finding: finding(None),
        };
    }
    let Some(sweep) = &ev.sweep else {
        return Judgement {
            verdict: Verdict::NotReproduced,
            finding: finding(None),
        };
    };
    let all = bands(sweep);
    let half = 0.5 * sweep.step;
    let nearest = all
        .iter()
        .filter(|b| band_matches(b, state))
        .flat_map(|b| (b.first..=b.last).map(move |i| (sweep.points[i].value, b)))
        .filter(|(v, _)| (v - value).abs() > half)
        .min_by(|a, b| (a.0 - value).abs().total_cmp(&(b.0 - value).abs()));
    let verdict = match nearest {
        Some((v, _)) => shift_verdict(value, v, 0.0, bound),
        None => Verdict::NotReproduced,
    };
    let verdict = unless_failed(verdict, sweep, &all, value - bound, value + bound);
    let shown = match (&verdict, nearest) {
        (Verdict::Shifted { .. }, Some((v, b))) => Some((v, summary(sweep, b))),
        _ => None,
    };
    Judgement {
        verdict,
        finding: finding(shown),
    }
}

/// Whether `v` lies inside the sweep's span by more than half a step.
fn inside_sweep(sweep: &SweepEvidence, v: f64) -> bool {
    let (lo, hi) = sweep
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.value), b.max(p.value))
        });
    v > lo + 0.5 * sweep.step && v < hi - 0.5 * sweep.step
}

fn judge_range(
    (from, to): (f64, f64),
    state: &ClaimedState,
    sweep: Option<&SweepEvidence>,
    continuation: Option<&ContinuationEvidence>,
    bound: f64,
) -> Judgement {
    let Some(sweep) = sweep else {
        return missing("a sweep over the range");
    };
    let all = bands(sweep);
    let overlap = |b: &Band| {
        let (a, c) = b.span();
        (c.min(to) - a.max(from)).max(-1.0)
    };
    let inside: Vec<BandSummary> = all
        .iter()
        .filter(|b| overlap(b) >= 0.0)
        .map(|b| summary(sweep, b))
        .collect();
    let best = all
        .iter()
        .filter(|b| band_matches(b, state) && overlap(b) >= 0.0)
        .max_by(|a, b| overlap(a).total_cmp(&overlap(b)));
    let mut ends: Vec<BandEnd> = Vec::new();
    let verdict = match best {
        None => Verdict::NotReproduced,
        Some(b) => {
            let (lo, hi) = b.span();
            let (first, last) = sweep_span(sweep);
            let orbit = match state {
                ClaimedState::Periodic { p, n } => Some((*p, *n)),
                _ => None,
            };
            for (paper, ours) in [(from, lo), (to, hi)] {
                if inside_sweep(sweep, paper) {
                    // A band that reaches the sweep's edge ends there by the sweep, not by an
                    // event of its orbit.
                    let branch = continuation.filter(|_| ours > first && ours < last);
                    ends.push(match orbit {
                        Some(o) => band_end(paper, ours, o, branch, sweep.step, bound),
                        None => band_end(paper, ours, (0, 0), None, sweep.step, bound),
                    });
                }
            }
            range_verdict(&ends, continuation.map_or(0.0, |c| c.tolerance), bound)
        }
    };
    let verdict = unless_failed(verdict, sweep, &all, from - bound, to + bound);
    Judgement {
        verdict,
        finding: Finding::Range {
            band: best.map(|b| summary(sweep, b)),
            inside,
            ends,
        },
    }
}

/// The smallest and the largest value of a sweep's points.
fn sweep_span(sweep: &SweepEvidence) -> (f64, f64) {
    sweep
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.value), b.max(p.value))
        })
}

/// The verdict of a range from its band's ends: the end farthest from the paper's decides,
/// within one grid step of a sweep's end or the continuation's tolerance of a located one.
/// Where an end's two readings disagree ([`EndMethod::Disagree`]), the verdict is read with
/// the sweep's ends and with the continuation's; the same label stands (with the sweep's
/// numbers, both printed in the finding), different labels cannot be judged.
fn range_verdict(ends: &[BandEnd], tolerance: f64, bound: f64) -> Verdict {
    let read = |sweep_side: bool| {
        let mut worst: Option<(f64, f64, f64)> = None;
        for e in ends {
            let (ours, resolution) = match &e.method {
                EndMethod::Continuation { located } => (located.value, tolerance),
                EndMethod::Disagree { located } if !sweep_side => (located.value, tolerance),
                _ => (e.sweep, e.step),
            };
            if worst.is_none_or(|(p, o, _)| (ours - e.paper).abs() > (o - p).abs()) {
                worst = Some((e.paper, ours, resolution));
            }
        }
        match worst {
            Some((paper, ours, resolution)) => shift_verdict(paper, ours, resolution, bound),
            None => Verdict::Reproduced,
        }
    };
    let (by_sweep, by_branch) = (read(true), read(false));
    if by_sweep.label() == by_branch.label() {
        return by_sweep;
    }
    match ends
        .iter()
        .find(|e| matches!(e.method, EndMethod::Disagree { .. }))
    {
        Some(e) => Verdict::CouldNotJudge {
            reason: NotJudged::EndsDisagree {
                paper: e.paper,
                sweep: e.sweep,
                continuation: e.located().map_or(e.sweep, |l| l.value),
            },
        },
        None => by_sweep,
    }
}

fn judge_window(
    from: f64,
    to: f64,
    state: &ClaimedState,
    sweep: Option<&SweepEvidence>,
    bound: f64,
) -> Judgement {
    let Some(sweep) = sweep else {
        return missing("a sweep over the window");
    };
    let all = bands(sweep);
    // Distance between the band and the window, and the nearest (paper, ours) ends.
    let gap = |b: &Band| {
        let (a, c) = b.span();
        if c < from {
            (from - c, from, c)
        } else if a > to {
            (a - to, to, a)
        } else {
            (0.0, from, from)
        }
    };
    let nearest = all
        .iter()
        .filter(|b| band_matches(b, state))
        .min_by(|a, b| gap(a).0.total_cmp(&gap(b).0));
    let verdict = match nearest.map(gap) {
        Some((d, _, _)) if d <= 0.0 => Verdict::Reproduced,
        Some((_, paper, ours)) => shift_verdict(paper, ours, 0.0, bound),
        None => Verdict::NotReproduced,
    };
    let verdict = unless_failed(verdict, sweep, &all, from - bound, to + bound);
    Judgement {
        verdict,
        finding: Finding::Window {
            nearest: nearest.map(|b| summary(sweep, b)),
            step: sweep.step,
        },
    }
}

/// How band `i` (periodic p/n) ends, and the bands that show it.
fn mechanism_after(
    all: &[Band],
    i: usize,
    (p, n): (usize, usize),
    m: &Rules,
) -> (Mechanism, usize) {
    let next = |from: usize| (from..all.len()).find(|&j| !all[j].not_settled());
    let Some(k) = next(i + 1) else {
        return (Mechanism::EndOfSweep, all.len() - 1);
    };
    let mech = match &all[k].class {
        Err(_) => Mechanism::Failed,
        Ok(MotionClass::Periodic { p: a, n: b }) if *a == 2 * p && *b == 2 * n => {
            Mechanism::PeriodDoubling
        }
        Ok(MotionClass::Periodic { p: a, n: b })
            if *b % n == 0 && *b / n >= m.torus_min_resonance =>
        {
            match next(k + 1).map(|j| (j, &all[j].class)) {
                Some((j, Ok(MotionClass::QuasiPeriodic))) => {
                    return (
                        Mechanism::Torus {
                            lock: Some((*a, *b)),
                        },
                        j,
                    );
                }
                _ => Mechanism::Jump {
                    to: MotionClass::Periodic { p: *a, n: *b },
                },
            }
        }
        Ok(MotionClass::QuasiPeriodic) => Mechanism::Torus { lock: None },
        Ok(c) => Mechanism::Jump { to: *c },
    };
    (mech, k)
}

/// The sweep's transitions of `kind` candidates: for each band of `before`, where it ends.
fn sweep_transitions(
    sweep: &SweepEvidence,
    all: &[Band],
    kind: BifurcationKind,
    before: Option<&ClaimedState>,
    collisions: &[CrisisCollision],
    m: &Rules,
) -> Vec<SweepTransition> {
    let mut out = Vec::new();
    match kind {
        BifurcationKind::BoundaryCrisis => {
            for (k, b) in all.iter().enumerate() {
                if k == 0 || !matches!(b.class, Ok(MotionClass::Chaotic)) || b.first == 0 {
                    continue;
                }
                let Some(i) = (0..k).rev().find(|&j| !all[j].not_settled()) else {
                    continue;
                };
                if matches!(all[i].class, Ok(MotionClass::Chaotic) | Err(_)) {
                    continue;
                }
                let o = sweep.ordinate;
                let span = |idx: usize| match &sweep.points[idx].outcome {
                    Ok(s) => Some(s.section_span[o]),
                    Err(_) => None,
                };
                let (Some(a), Some(c)) = (span(b.first - 1), span(b.first)) else {
                    continue;
                };
                let state = |band: &Band| match &band.class {
                    Ok(MotionClass::Chaotic) => SampleState::Chaotic,
                    Ok(MotionClass::Periodic { .. } | MotionClass::QuasiPeriodic) => {
                        SampleState::Regular
                    }
                    _ => SampleState::NotSettled,
                };
                let before_sample = AttractorSample {
                    param: sweep.points[b.first - 1].value,
                    state: state(&all[k - 1]),
                    size: a,
                };
                let after_sample = AttractorSample {
                    param: b.from,
                    state: SampleState::Chaotic,
                    size: c,
                };
                // The orbit of the point before, continued to the entry, unstable there.
                let contact = collisions
                    .iter()
                    .find(|x| x.value == b.from && !x.stable)
                    .map(|x| x.collision);
                let mechanism = Mechanism::Crisis(judge_crisis(
                    &before_sample,
                    &after_sample,
                    contact.as_ref(),
                    &m.crisis,
                ));
                out.push(SweepTransition {
                    at: b.from,
                    mechanism,
                    before: summary(sweep, &all[i]),
                    after: all[i + 1..=k].iter().map(|x| summary(sweep, x)).collect(),
                });
            }
        }
        _ => {
            let Some(ClaimedState::Periodic { p, n }) = before else {
                return out;
            };
            for (i, b) in all.iter().enumerate() {
                if !band_matches(b, &ClaimedState::Periodic { p: *p, n: *n }) {
                    continue;
                }
                let (mechanism, k) = mechanism_after(all, i, (*p, *n), m);
                if mechanism == Mechanism::EndOfSweep {
                    continue;
                }
                out.push(SweepTransition {
                    at: b.to,
                    mechanism,
                    before: summary(sweep, b),
                    after: all[i + 1..=k].iter().map(|x| summary(sweep, x)).collect(),
                });
            }
        }
    }
    out
}

fn mechanism_is(kind: BifurcationKind, mech: &Mechanism) -> bool {
    matches!(
        (kind, mech),
        (BifurcationKind::Torus, Mechanism::Torus { .. })
            | (BifurcationKind::PeriodDoubling, Mechanism::PeriodDoubling)
            | (
                BifurcationKind::BoundaryCrisis,
                Mechanism::Crisis(CrisisVerdict::BoundaryCrisis { .. })
            )
    )
}

fn judge_from_continuation(
    kind: BifurcationKind,
    at: &Location,
    before: Option<&ClaimedState>,
    c: &ContinuationEvidence,
    bound: f64,
) -> (Verdict, Option<LocatedBifurcation>) {
    let orbit = match before {
        Some(ClaimedState::Periodic { p, n }) => Some((*p, *n)),
        _ => None,
    };
    let best = c
        .located
        .iter()
        .filter(|l| l.kind == kind && (l.orbit.is_none() || orbit.is_none() || l.orbit == orbit))
        .min_by(|a, b| at.distance(a.value).0.total_cmp(&at.distance(b.value).0));
    match best {
        Some(l) => {
            let (_, paper) = at.distance(l.value);
            (
                shift_verdict(paper, l.value, c.tolerance, bound),
                Some(l.clone()),
            )
        }
        None => {
            let (lo, hi) = (c.from.min(c.to), c.from.max(c.to));
            // The continuation must reach the paper's location to say it is not there.
            let (need_lo, need_hi) = match *at {
                Location::At { value } => (value, value),
                Location::Between { lo, hi } => (lo, hi),
            };
            if lo > need_lo || hi < need_hi {
                (
                    Verdict::CouldNotJudge {
                        reason: NotJudged::MissingEvidence {
                            what: format!(
                                "continuation over [{need_lo}, {need_hi}] (it covers [{lo}, {hi}])"
                            ),
                        },
                    },
                    None,
                )
            } else {
                (Verdict::NotReproduced, None)
            }
        }
    }
}

fn judge_bifurcation(
    kind: BifurcationKind,
    at: &Location,
    before: Option<&ClaimedState>,
    after: &ClaimedState,
    ev: &Evidence,
    m: &Rules,
    bound: f64,
) -> Judgement {
    let sweep_reading = ev.sweep.as_ref().map(|sweep| {
        let all = bands(sweep);
        let nearest = sweep_transitions(sweep, &all, kind, before, &ev.collisions, m)
            .into_iter()
            .min_by(|a, b| at.distance(a.at).0.total_cmp(&at.distance(b.at).0));
        (sweep, all, nearest)
    });
    let before_found = match (&sweep_reading, before) {
        (Some((_, all, _)), Some(b)) => all.iter().any(|x| band_matches(x, b)),
        _ => true,
    };
    let locatable = matches!(
        kind,
        BifurcationKind::Torus
            | BifurcationKind::PeriodDoubling
            | BifurcationKind::Fold
            | BifurcationKind::Grazing
    );
    if let (true, Some(c)) = (locatable, &ev.continuation) {
        let (verdict, located) = judge_from_continuation(kind, at, before, c, bound);
        return Judgement {
            verdict,
            finding: Finding::Transition {
                kind,
                before_found,
                sweep: sweep_reading.and_then(|(_, _, t)| t),
                located,
            },
        };
    }
    if matches!(kind, BifurcationKind::Fold | BifurcationKind::Grazing) {
        return Judgement {
            verdict: Verdict::CouldNotJudge {
                reason: NotJudged::MissingEvidence {
                    what: format!("continuation: a {} is not seen in a sweep", kind.name()),
                },
            },
            finding: Finding::Nothing,
        };
    }
    let Some((sweep, all, nearest)) = sweep_reading else {
        return missing("a sweep across the bifurcation");
    };
    let verdict = match &nearest {
        None => Verdict::NotReproduced,
        Some(t) if mechanism_is(kind, &t.mechanism) => {
            // The state after must be the claimed one (a period doubling: 2p/2n).
            let after_ok = match (&t.mechanism, t.after.last().map(|b| &b.class)) {
                (Mechanism::PeriodDoubling, Some(Ok(c))) => after.matches(c),
                _ => true,
            };
            if after_ok {
                let (_, paper) = at.distance(t.at);
                shift_verdict(paper, t.at, sweep.step, bound)
            } else {
                Verdict::NotReproduced
            }
        }
        Some(t) if t.mechanism == Mechanism::Crisis(CrisisVerdict::NotSettled) => {
            Verdict::CouldNotJudge {
                reason: NotJudged::MissingEvidence {
                    what: "settled motion on both sides of the entry into chaos".into(),
                },
            }
        }
        Some(t) if t.mechanism == Mechanism::Failed => Verdict::CouldNotJudge {
            reason: failure_within(sweep, &all, f64::NEG_INFINITY, f64::INFINITY).unwrap_or(
                NotJudged::MissingEvidence {
                    what: "the points after the transition".into(),
                },
            ),
        },
        Some(_) => Verdict::NotReproduced,
    };
    let (lo, hi) = match *at {
        Location::At { value } => (value - bound, value + bound),
        Location::Between { lo, hi } => (lo - bound, hi + bound),
    };
    let verdict = unless_failed(verdict, sweep, &all, lo, hi);
    Judgement {
        verdict,
        finding: Finding::Transition {
            kind,
            before_found,
            sweep: nearest,
            located: None,
        },
    }
}

fn judge_route(
    states: &[ClaimedState],
    (from, to): (f64, f64),
    sweep: Option<&SweepEvidence>,
    bound: f64,
) -> Judgement {
    let Some(sweep) = sweep else {
        return missing("a sweep along the route");
    };
    let all = bands(sweep);
    // Only bands within the paper's span of the route, widened by the bound, count.
    let (lo, hi) = (from - bound, to + bound);
    let within = |b: &Band| {
        let (a, c) = b.span();
        c >= lo && a <= hi
    };
    let mut matched = Vec::new();
    let mut next = 0;
    let mut missing_state = None;
    for s in states {
        match (next..all.len()).find(|&j| within(&all[j]) && band_matches(&all[j], s)) {
            Some(j) => {
                matched.push(summary(sweep, &all[j]));
                next = j + 1;
            }
            None => {
                missing_state = Some(*s);
                break;
            }
        }
    }
    let verdict = if missing_state.is_none() {
        Verdict::Reproduced
    } else {
        match all[next.min(all.len())..]
            .iter()
            .find(|b| within(b) && b.class.is_err())
            .map(|b| b.from)
        {
            Some(v) => Verdict::CouldNotJudge {
                reason: failure_within(sweep, &all, v, v).unwrap_or(NotJudged::MissingEvidence {
                    what: "the failed points".into(),
                }),
            },
            None => Verdict::NotReproduced,
        }
    };
    Judgement {
        verdict,
        finding: Finding::Route {
            matched,
            missing: missing_state,
        },
    }
}
