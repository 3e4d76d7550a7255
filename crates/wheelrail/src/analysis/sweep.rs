//! Parameter sweeps (bifurcation diagrams): independent runs or continuation, in parallel.
//!
//! - [`SweepMode::Independent`]: every point starts from the same initial state at t = 0
//!   and runs the full transient. Points are computed in parallel.
//! - [`SweepMode::Follow`]: a continuation. Each point starts from the final state of the
//!   point before it in the sweep direction. Every run ends after a whole number of forcing
//!   periods, so the final state sits at phase τ and the next run, started at t = 0 with the
//!   same τ, continues the motion without a jump in forcing phase. To use several cores, the
//!   ordered values are cut into `blocks` contiguous blocks; each block starts from the
//!   initial state (with the normal transient, like an independent point) and continues
//!   within itself, and blocks run in parallel. The result depends on `blocks`, never on the
//!   number of threads; `blocks = 1` is a pure continuation.
//!
//! Results are identical bit for bit whatever the number of threads: each point's
//! computation depends only on its specification and its start state.

use crate::analysis::Periodicity;
use crate::analysis::classify::{ExponentEvidence, MotionClass, classify};
use crate::analysis::convergence::{GateCounts, GateEvidence, GateVerdict};
use crate::analysis::gate_run::{GateOptions, gate_evidence, gate_run};
use crate::analysis::lyapunov_spectrum::SPECTRUM_ERROR_CONTROL;
use crate::analysis::run_summary::{lyapunov_spectrum_after_run_with, zero_one_of_run};
use crate::analysis::shard::Shard;
use crate::error::{IntegrationError, ParamError, check_finite};
use crate::integrate::Stats;
use crate::model::Param;
use crate::run::RunOutput;
use crate::run::{RunSpec, simulate};
use crate::section::SectionPoint;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The most points a sweep may have. Each keeps its result, with its section points, in
/// memory until the sweep is written.
pub const MAX_POINTS: usize = 1_000_000;

/// How the points of a sweep are started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepMode {
    /// Every point from the same initial state.
    Independent,
    /// Continuation: each point from the final state of the one before it.
    Follow,
}

/// A sweep of one parameter over evenly spaced values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// Everything but the swept parameter; `base.initial` is the start state.
    pub base: RunSpec,
    /// The swept parameter.
    pub param: Param,
    /// First value.
    pub from: f64,
    /// Last value (may lie below `from`).
    pub to: f64,
    /// Number of values, both ends included.
    pub points: usize,
    /// Independent runs or continuation.
    pub mode: SweepMode,
    /// Continuation blocks (ignored for independent runs).
    pub blocks: usize,
    /// Optional per-point analyses (off by default; absent in journals written before
    /// they existed).
    #[serde(default)]
    pub analyses: PointAnalyses,
}

/// Optional analyses of each sweep point, from its final state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PointAnalyses {
    /// The Lyapunov spectrum over the recorded periods
    /// ([`crate::analysis::run_summary::lyapunov_spectrum_after_run_with`]).
    pub lyapunov_spectrum: bool,
    /// What the step control of the spectrum's tangent dynamics watches; `None` is the
    /// library's default ([`crate::analysis::lyapunov_spectrum::SPECTRUM_ERROR_CONTROL`]).
    #[serde(default)]
    pub spectrum_error_control: Option<crate::tangent::TangentErrorControl>,
    /// The 0-1 test on the stroboscopic x1 of the recorded window
    /// ([`crate::analysis::run_summary::zero_one_of_run`]; needs at least 100 recorded
    /// periods).
    pub zero_one: bool,
    /// The convergence gate ([`crate::analysis::convergence`]) with these options: the
    /// point's label stands only as the gate says, and a point that is not settled has its
    /// transient extended (its data are then those of the last record). Off when `None`
    /// (and in journals written before it existed).
    #[serde(default)]
    pub convergence_gate: Option<GateOptions>,
}

/// What the optional analyses of a point found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointStability {
    /// The Lyapunov exponents, largest first, when computed.
    pub exponents: Option<Vec<f64>>,
    /// The error evidence of λ1, when computed.
    pub lambda1: Option<ExponentEvidence>,
    /// K of the 0-1 test, when computed.
    pub zero_one: Option<f64>,
    /// Why an analysis failed, if one did (the point's other results stand).
    pub error: Option<String>,
}

/// What one point produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointData {
    /// Section points of the recorded window.
    pub section: Vec<SectionPointRecord>,
    /// q = p/n of the point.
    pub periodicity: Periodicity,
    /// Final state, the start of the next point in a continuation.
    pub final_state: [f64; 4],
    /// Work counters.
    pub stats: Stats,
    /// Fraction of the recorded time in contact.
    pub contact_fraction: f64,
    /// Forcing periods of transient integrated (fewer than the specification's with early
    /// exit on settled motion, [`crate::run::SettleOptions`]; 0 in journals written before
    /// this field existed).
    #[serde(default)]
    pub transient_used: u64,
    /// The label of the one rule ([`crate::analysis::classify()`]), with λ1 from the
    /// Lyapunov spectrum when it was computed (absent in older journals).
    #[serde(default)]
    pub class: Option<MotionClass>,
    /// The optional analyses, when any was asked for.
    #[serde(default)]
    pub stability: Option<PointStability>,
    /// The convergence gate's verdict, when it was asked for (absent in older journals).
    #[serde(default)]
    pub gate: Option<PointGate>,
}

/// What the convergence gate found at a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointGate {
    /// The verdict: the label that stands and its convergence state.
    pub verdict: GateVerdict,
    /// The evidence it was read from (of the last record).
    pub evidence: GateEvidence,
    /// Extensions of the transient (each doubling it).
    pub extensions: usize,
    /// Why the gate could not finish (an integration failure during an extension or the
    /// exponents); the point's data and the verdict are then those of its first record.
    #[serde(default)]
    pub error: Option<String>,
}

impl PointData {
    /// The label that stands for the point: the gate's when it ran, else the one rule of
    /// [`crate::analysis::classify()`] on the record.
    pub fn gated_class(&self) -> Option<MotionClass> {
        match &self.gate {
            Some(g) => Some(g.verdict.class()),
            None => self.class,
        }
    }
}

/// A section point as stored in sweep results: t, phase and the state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectionPointRecord {
    /// Time.
    pub t: f64,
    /// Forcing phase.
    pub phase: f64,
    /// State.
    pub state: [f64; 4],
}

impl SectionPointRecord {
    /// The point as a row `[t, phase, x1, x1', x2, x2']`, the column order of the CSV files.
    pub fn row(&self) -> [f64; 6] {
        [
            self.t,
            self.phase,
            self.state[0],
            self.state[1],
            self.state[2],
            self.state[3],
        ]
    }
}

impl From<&SectionPoint<4>> for SectionPointRecord {
    fn from(p: &SectionPoint<4>) -> Self {
        SectionPointRecord {
            t: p.t,
            phase: p.phase,
            state: p.state,
        }
    }
}

/// One point of a sweep: its position, value, start state and outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Index in the order of [`SweepSpec::values`].
    pub index: usize,
    /// Parameter value.
    pub value: f64,
    /// State the run started from.
    pub start: [f64; 4],
    /// The data, or the error that stopped the integration. In JSON (the sweep journal):
    /// `{"Ok": {…}}` or `{"Err": {"kind": "max-steps", …}}`.
    pub outcome: Result<PointData, IntegrationError>,
}

impl SweepSpec {
    /// The values from `from` to `to`, evenly spaced, both ends included exactly.
    ///
    /// ```
    /// use wheelrail::analysis::sweep::{SweepMode, SweepSpec};
    /// use wheelrail::{Param, run::RunSpec};
    /// let s = SweepSpec { base: RunSpec::default(), param: Param::Omega, from: 1.15, to: 1.08,
    ///                     points: 8, mode: SweepMode::Independent, blocks: 1,
    ///                     analyses: Default::default() };
    /// let v = s.values();
    /// assert_eq!((v[0], v[7]), (1.15, 1.08));
    /// assert!((v[1] - 1.14).abs() < 1e-15);
    /// ```
    pub fn values(&self) -> Vec<f64> {
        crate::analysis::map2d::evenly_spaced(self.from, self.to, self.points)
    }

    /// Checks the range, the count, the blocks and every value against the parameter's rule.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_finite("from", self.from)?;
        check_finite("to", self.to)?;
        if self.points < 1 {
            return Err(ParamError::new(
                "points",
                self.points as f64,
                "must be >= 1",
            ));
        }
        if self.points > MAX_POINTS {
            return Err(ParamError::new(
                "points",
                self.points as f64,
                format!(
                    "must be at most {MAX_POINTS}: every point keeps its section points in \
                     memory"
                ),
            ));
        }
        if self.points == 1 && self.from != self.to {
            return Err(ParamError::new(
                "points",
                1.0,
                format!(
                    "one point runs only `from` = {}, but `to` = {} differs: give at least 2 \
                     points, or `to` equal to `from`",
                    self.from, self.to
                ),
            ));
        }
        if self.points > 1 && self.from == self.to {
            return Err(ParamError::new(
                "to",
                self.to,
                format!(
                    "equals `from`: the range is empty, but {} points were asked for",
                    self.points
                ),
            ));
        }
        if self.mode == SweepMode::Follow && self.blocks < 1 {
            return Err(ParamError::new(
                "blocks",
                self.blocks as f64,
                "must be >= 1",
            ));
        }
        self.param.check(self.from)?;
        self.param.check(self.to)?;
        for v in self.values() {
            self.point_spec(v, self.base.initial).validate()?;
        }
        Ok(())
    }

    /// Refuses, before any point runs, a sweep whose points would run over the step budget:
    /// the pilot of [`crate::run::budget::check_step_budget`] at both ends of the range.
    /// Call it after [`SweepSpec::validate`].
    pub fn check_step_budget(&self) -> Result<(), ParamError> {
        let name = self.param.name();
        crate::run::budget::check_points_budget([self.from, self.to].into_iter().map(|v| {
            (
                format!("{name} = {v}"),
                self.point_spec(v, self.base.initial),
            )
        }))
    }

    /// The run specification of the point at `value` started from `start`.
    pub fn point_spec(&self, value: f64, start: [f64; 4]) -> RunSpec {
        let mut spec = self.base;
        // Validated by `validate`; a bad value surfaces there.
        let _ = spec.params.set(self.param, value);
        spec.initial = start;
        spec.sample_dt = None;
        spec
    }

    /// Index ranges of the continuation blocks (one range per block; all points in one
    /// range each for independent runs).
    pub fn blocks(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.points;
        match self.mode {
            SweepMode::Independent => (0..n).map(|i| i..i + 1).collect(),
            SweepMode::Follow => {
                let b = self.blocks.clamp(1, n.max(1));
                (0..b)
                    .map(|k| (k * n / b)..((k + 1) * n / b))
                    .filter(|r| !r.is_empty())
                    .collect()
            }
        }
    }

    /// The optional analyses of a finished point, if any was asked for.
    fn stability_of(&self, spec: &RunSpec, out: &RunOutput) -> Option<PointStability> {
        let a = self.analyses;
        if !(a.lyapunov_spectrum || a.zero_one) {
            return None;
        }
        let mut result = PointStability {
            exponents: None,
            lambda1: None,
            zero_one: None,
            error: None,
        };
        let mut errors = Vec::new();
        if a.lyapunov_spectrum {
            let control = a.spectrum_error_control.unwrap_or(SPECTRUM_ERROR_CONTROL);
            match lyapunov_spectrum_after_run_with(spec, out, spec.record_periods, control) {
                Ok(s) => {
                    result.lambda1 = s.evidence.first().copied();
                    result.exponents = Some(s.exponents);
                }
                Err(e) => errors.push(format!("Lyapunov spectrum: {e}")),
            }
        }
        if a.zero_one {
            match zero_one_of_run(out) {
                Ok(z) => result.zero_one = Some(z.k),
                Err(e) => errors.push(format!("0-1 test: {e}")),
            }
        }
        if !errors.is_empty() {
            result.error = Some(errors.join("; "));
        }
        Some(result)
    }

    /// The gate of a finished point, when asked for: the output it leaves (extended or
    /// not), its verdict, and the transient used in all.
    fn gate_of(&self, spec: &RunSpec, out: RunOutput) -> (RunOutput, Option<PointGate>, u64) {
        let Some(opts) = self.analyses.convergence_gate else {
            let used = out.transient_used;
            return (out, None, used);
        };
        // The record as it was, in case an extension fails.
        let kept = out.clone();
        match gate_run(spec, out, &opts) {
            Ok(g) => (
                g.output,
                Some(PointGate {
                    verdict: g.verdict,
                    evidence: g.evidence,
                    extensions: g.extensions,
                    error: None,
                }),
                g.transient,
            ),
            Err(e) => {
                let used = kept.transient_used;
                let first = gate_evidence(spec, &kept, &opts);
                let gate = first.ok().map(|(evidence, verdict)| PointGate {
                    verdict,
                    evidence,
                    extensions: 0,
                    error: Some(e.to_string()),
                });
                (kept, gate, used)
            }
        }
    }

    /// Runs one point.
    pub fn run_point(&self, index: usize, start: [f64; 4]) -> PointResult {
        let value = self.values()[index];
        let spec = self.point_spec(value, start);
        let outcome = simulate(&spec).map(|out| {
            let (out, gate, transient_used) = self.gate_of(&spec, out);
            let stability = self.stability_of(&spec, &out);
            let evidence = stability.as_ref().and_then(|s| s.lambda1);
            PointData {
                section: out.section.iter().map(SectionPointRecord::from).collect(),
                periodicity: out.periodicity,
                final_state: out.final_state,
                stats: out.stats,
                contact_fraction: out.contact_fraction,
                transient_used,
                class: Some(classify(&out.periodicity, evidence.as_ref())),
                stability,
                gate,
            }
        });
        PointResult {
            index,
            value,
            start,
            outcome,
        }
    }
}

/// Runs the sweep in parallel on the current rayon pool. `done[i]`, when present, is a
/// point finished earlier (a resumed sweep): it is not recomputed, and in a continuation its
/// final state starts the next point. `on_point` is called (from worker threads) for each
/// newly computed point as soon as it is finished. Returns all points in index order.
///
/// In a continuation, a point whose integration failed passes the start state it was given
/// on to the next point.
///
/// ```
/// use wheelrail::analysis::sweep::{SweepMode, SweepSpec, run_sweep};
/// use wheelrail::{Param, run::RunSpec};
/// let base = RunSpec { transient_periods: 10, record_periods: 4, ..RunSpec::default() };
/// let spec = SweepSpec { base, param: Param::Omega, from: 1.15, to: 1.13, points: 3,
///                        mode: SweepMode::Follow, blocks: 1, analyses: Default::default() };
/// let points = run_sweep(&spec, &[], &|_| {});
/// assert_eq!(points.len(), 3);
/// // A continuation: each point starts where the one before it ended.
/// let end = points[0].outcome.as_ref().unwrap().final_state;
/// assert_eq!(points[1].start, end);
/// ```
pub fn run_sweep(
    spec: &SweepSpec,
    done: &[Option<PointResult>],
    on_point: &(dyn Fn(&PointResult) + Sync),
) -> Vec<PointResult> {
    run_sweep_cancellable(spec, done, on_point, &|| false)
        .expect("a sweep that is never cancelled finishes")
}

pub use wheelrail_core::analysis::shard::Cancelled;

/// [`run_sweep`] with a cancellation hook: `cancel` is asked (from worker threads) before
/// each point is computed, and once it returns `true` no further point starts. Points that
/// were already running finish (and are passed to `on_point`, so a journal stays valid);
/// then the sweep returns [`Cancelled`]. A front end uses this to stop a long sweep
/// cleanly on Ctrl-C.
///
/// ```
/// use wheelrail::analysis::sweep::{SweepMode, SweepSpec, run_sweep_cancellable};
/// use wheelrail::{Param, run::RunSpec};
/// let base = RunSpec { transient_periods: 5, record_periods: 2, ..RunSpec::default() };
/// let s = SweepSpec { base, param: Param::Omega, from: 1.1, to: 1.15, points: 4,
///                     mode: SweepMode::Follow, blocks: 1, analyses: Default::default() };
/// let stopped = run_sweep_cancellable(&s, &[], &|_| {}, &|| true).unwrap_err();
/// assert_eq!((stopped.finished, stopped.points), (0, 4));
/// assert_eq!(run_sweep_cancellable(&s, &[], &|_| {}, &|| false).unwrap().len(), 4);
/// ```
pub fn run_sweep_cancellable(
    spec: &SweepSpec,
    done: &[Option<PointResult>],
    on_point: &(dyn Fn(&PointResult) + Sync),
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<PointResult>, Cancelled> {
    run_sweep_shard(spec, Shard::WHOLE, done, on_point, cancel)
}

/// [`run_sweep_cancellable`] for one [`Shard`] of the sweep: it runs only the blocks of
/// [`SweepSpec::blocks`] that the shard owns (block k belongs to shard `k mod n`; for
/// independent runs a block is one point), and returns their points in index order. The
/// points of all shards together are those of the whole sweep, bit for bit.
///
/// ```
/// use wheelrail::analysis::shard::Shard;
/// use wheelrail::analysis::sweep::{SweepMode, SweepSpec, run_sweep, run_sweep_shard};
/// use wheelrail::{Param, run::RunSpec};
/// let base = RunSpec { transient_periods: 5, record_periods: 2, ..RunSpec::default() };
/// let s = SweepSpec { base, param: Param::Omega, from: 1.1, to: 1.15, points: 5,
///                     mode: SweepMode::Independent, blocks: 1, analyses: Default::default() };
/// let odd = run_sweep_shard(&s, Shard { index: 1, count: 2 }, &[], &|_| {}, &|| false).unwrap();
/// assert_eq!(odd.iter().map(|p| p.index).collect::<Vec<_>>(), vec![1, 3]);
/// assert_eq!(odd[1], run_sweep(&s, &[], &|_| {})[3]);
/// ```
pub fn run_sweep_shard(
    spec: &SweepSpec,
    shard: Shard,
    done: &[Option<PointResult>],
    on_point: &(dyn Fn(&PointResult) + Sync),
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<PointResult>, Cancelled> {
    let blocks: Vec<std::ops::Range<usize>> = spec
        .blocks()
        .into_iter()
        .enumerate()
        .filter(|(k, _)| shard.owns(*k))
        .map(|(_, r)| r)
        .collect();
    let wanted: usize = blocks.iter().map(|r| r.len()).sum();
    let per_block: Vec<Vec<PointResult>> = blocks
        .into_par_iter()
        .map(|range| {
            let mut out = Vec::with_capacity(range.len());
            let mut start = spec.base.initial;
            for index in range {
                let result = match done.get(index).and_then(|d| d.clone()) {
                    Some(r) => r,
                    None if cancel() => break,
                    None => {
                        let r = spec.run_point(index, start);
                        on_point(&r);
                        r
                    }
                };
                if spec.mode == SweepMode::Follow
                    && let Ok(d) = &result.outcome
                {
                    start = d.final_state;
                }
                out.push(result);
            }
            out
        })
        .collect();
    let finished: usize = per_block.iter().map(Vec::len).sum();
    if finished < wanted {
        return Err(Cancelled {
            finished,
            points: wanted,
        });
    }
    Ok(per_block.into_iter().flatten().collect())
}

/// What a sweep point shows, for grouping consecutive points into regimes: the q = p/n of
/// the periodicity test, aperiodic, or failed. (Telling quasi-periodic from chaotic motion
/// needs a Lyapunov exponent, see [`crate::analysis::classify`](mod@crate::analysis::classify).)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "label", rename_all = "kebab-case")]
pub enum PointLabel {
    /// Periodic with p impacts in n forcing periods.
    Periodic {
        /// Impacts per period of the motion.
        p: usize,
        /// Forcing periods per period of the motion.
        n: usize,
    },
    /// No period n up to the largest tried.
    Aperiodic,
    /// The integration failed.
    Failed,
}

impl PointLabel {
    /// The label of a point.
    pub fn of(point: &PointResult) -> PointLabel {
        match &point.outcome {
            Ok(d) if d.periodicity.label == crate::analysis::MotionLabel::Periodic => {
                PointLabel::Periodic {
                    p: d.periodicity.p,
                    n: d.periodicity.n,
                }
            }
            Ok(_) => PointLabel::Aperiodic,
            Err(_) => PointLabel::Failed,
        }
    }

    /// `p/n`, `aperiodic` or `failed`.
    pub fn name(&self) -> String {
        match self {
            PointLabel::Periodic { p, n } => format!("{p}/{n}"),
            PointLabel::Aperiodic => "aperiodic".into(),
            PointLabel::Failed => "failed".into(),
        }
    }
}

/// A maximal run of consecutive sweep points with the same [`PointLabel`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Regime {
    /// Parameter value of the first point of the run (in the order of the points).
    pub from: f64,
    /// Parameter value of the last point.
    pub to: f64,
    /// Position of the first point in the slice the regimes were read from.
    pub first: usize,
    /// Position of the last point.
    pub last: usize,
    /// The label shared by the run.
    pub label: PointLabel,
}

/// The regimes of a sweep, in the order of `points` (the sweep direction).
///
/// ```
/// use wheelrail::analysis::sweep::{regimes, PointLabel, PointResult};
/// use wheelrail::IntegrationError;
/// let failed = |value: f64| PointResult {
///     index: 0, value, start: [0.0; 4],
///     outcome: Err(IntegrationError::NonFinite { t: 0.0, state: vec![], tol: Default::default() }),
/// };
/// let r = regimes(&[failed(1.0), failed(1.1)]);
/// assert_eq!(r.len(), 1);
/// assert_eq!((r[0].from, r[0].to, r[0].label), (1.0, 1.1, PointLabel::Failed));
/// ```
pub fn regimes(points: &[PointResult]) -> Vec<Regime> {
    let mut out: Vec<Regime> = Vec::new();
    for (i, r) in points.iter().enumerate() {
        let label = PointLabel::of(r);
        match out.last_mut() {
            Some(last) if last.label == label => {
                last.to = r.value;
                last.last = i;
            }
            _ => out.push(Regime {
                from: r.value,
                to: r.value,
                first: i,
                last: i,
                label,
            }),
        }
    }
    out
}

/// The near-miss counts of a sweep's gated points ([`GateCounts`]); `None` when no point
/// went through the gate.
///
/// ```
/// use wheelrail::analysis::sweep::gate_counts;
/// assert_eq!(gate_counts(&[]), None);
/// ```
pub fn gate_counts(points: &[PointResult]) -> Option<GateCounts> {
    let verdicts: Vec<&GateVerdict> = points
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok()?.gate.as_ref().map(|g| &g.verdict))
        .collect();
    (!verdicts.is_empty()).then(|| GateCounts::of(verdicts))
}
