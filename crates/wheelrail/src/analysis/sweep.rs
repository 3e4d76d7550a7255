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
use crate::error::{IntegrationError, ParamError, check_finite};
use crate::integrate::Stats;
use crate::model::Param;
use crate::run::{RunSpec, simulate};
use crate::section::SectionPoint;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
    ///                     points: 8, mode: SweepMode::Independent, blocks: 1 };
    /// let v = s.values();
    /// assert_eq!((v[0], v[7]), (1.15, 1.08));
    /// assert!((v[1] - 1.14).abs() < 1e-15);
    /// ```
    pub fn values(&self) -> Vec<f64> {
        let n = self.points;
        (0..n)
            .map(|i| {
                if i + 1 == n && n > 1 {
                    self.to
                } else if n == 1 {
                    self.from
                } else {
                    self.from + (self.to - self.from) * i as f64 / (n - 1) as f64
                }
            })
            .collect()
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

    /// Runs one point.
    pub fn run_point(&self, index: usize, start: [f64; 4]) -> PointResult {
        let value = self.values()[index];
        let spec = self.point_spec(value, start);
        let outcome = simulate(&spec).map(|out| PointData {
            section: out.section.iter().map(SectionPointRecord::from).collect(),
            periodicity: out.periodicity,
            final_state: out.final_state,
            stats: out.stats,
            contact_fraction: out.contact_fraction,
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
pub fn run_sweep(
    spec: &SweepSpec,
    done: &[Option<PointResult>],
    on_point: &(dyn Fn(&PointResult) + Sync),
) -> Vec<PointResult> {
    let blocks = spec.blocks();
    let per_block: Vec<Vec<PointResult>> = blocks
        .into_par_iter()
        .map(|range| {
            let mut out = Vec::with_capacity(range.len());
            let mut start = spec.base.initial;
            for index in range {
                let result = match done.get(index).and_then(|d| d.clone()) {
                    Some(r) => r,
                    None => {
                        let r = spec.run_point(index, start);
                        on_point(&r);
                        r
                    }
                };
                if spec.mode == SweepMode::Follow {
                    if let Ok(d) = &result.outcome {
                        start = d.final_state;
                    }
                }
                out.push(result);
            }
            out
        })
        .collect();
    per_block.into_iter().flatten().collect()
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
