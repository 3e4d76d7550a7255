//! A parameter sweep of any periodically forced system (a bifurcation diagram): each value
//! of one parameter ([`Forced::with_param`]) is run for a transient and a recorded window of
//! stroboscopic points, and labelled by the one rule ([`crate::analysis::classify()`]), with
//! the convergence gate ([`crate::analysis::convergence`]) and λ1 where asked.
//!
//! - [`SweepMode::Independent`]: every point starts from the same state at the first time
//!   its forcing phase is the section's; the points run in parallel on the core's worker
//!   pool ([`crate::analysis::pool`]), and the results do not depend on the thread count.
//! - [`SweepMode::Follow`]: a continuation in increasing ([`Direction::Up`]) or decreasing
//!   ([`Direction::Down`]) order of the values: each point starts from the final state of
//!   the point before it. Every run ends after whole forcing periods, on the section's
//!   phase, so the next point, started at its own first time of that phase, continues the
//!   motion without a jump in forcing phase (the wheel-rail sweep's rule). A point whose
//!   integration fails keeps its error, and the next starts where the failed one started.
//!
//! The wheel-rail model's own sweep (`wheelrail::analysis::sweep`) is this rule for the
//! built-in model, with its CSV files, journal and blocks.
//!
//! ```
//! use wheelrail_core::analysis::param_sweep::{SweepMode, SweepOptions, sweep};
//! use wheelrail_core::reference::{Duffing, DuffingParam};
//! // A damped, weakly forced linear oscillator (β = 0): a 1/1 orbit at every amplitude.
//! let sys = Duffing { delta: 0.5, alpha: 1.0, beta: 0.0, gamma: 0.1, omega: 1.0 };
//! let opts = SweepOptions { transient: 60, record: 8, ..SweepOptions::default() };
//! let s = sweep(&sys, DuffingParam::Gamma, &[0.1, 0.2], [0.0, 0.0], &opts).unwrap();
//! assert!(s.iter().all(|p| p.outcome.as_ref().unwrap().periodicity.q() == "0/1"));
//! ```

use crate::analysis::classify::{ExponentEvidence, MotionClass, classify};
use crate::analysis::convergence::{GateEvidence, GateVerdict};
use crate::analysis::gate_evidence::{GateOptions, GateRecord, gate_evidence_of};
use crate::analysis::lyapunov::{
    DEFAULT_D0, DEFAULT_SETTLE_INTERVALS, LyapunovOptions, largest_exponent,
};
use crate::analysis::lyapunov_spectrum::{SpectrumOptions, lyapunov_spectrum};
use crate::analysis::pool::{PoolError, worker_pool};
use crate::analysis::{Periodicity, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError, check_finite, check_positive};
use crate::integrate::{Solver, SolverOptions, Stats};
use crate::section::{Recorder, SectionPoint};
use crate::stability::MapOptions;
use crate::system::Forced;
use crate::tangent::TangentDim;
use rayon::prelude::*;

/// The most points a sweep (or a grid of [`crate::analysis::param_map`]) may have; each keeps
/// its section points in memory.
pub const MAX_POINTS: usize = 1_000_000;

/// The order of a continuation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Increasing values.
    Up,
    /// Decreasing values.
    Down,
}

/// How the points of a sweep are started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepMode {
    /// Every point from the start state, in parallel.
    Independent,
    /// Each point from the final state of the one before it, in this order.
    Follow(Direction),
}

/// Options of [`sweep`] (and of each cell of a map or a basin grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// The integrator.
    pub solver: SolverOptions,
    /// Forcing periods run before recording.
    pub transient: u64,
    /// Forcing periods recorded (at least 2).
    pub record: u64,
    /// The phase ωt + τ of the stroboscopic section; `None`: τ (the phase at t = 0).
    pub phase: Option<f64>,
    /// The periodicity test q = p/n.
    pub periodicity: PeriodicityOptions,
    /// Independent runs or a continuation.
    pub mode: SweepMode,
    /// λ1 averaged over this many forcing periods (at least 2) from each point's final
    /// state, renormalised once per period after [`DEFAULT_SETTLE_INTERVALS`] periods;
    /// `None`: not computed.
    pub lyapunov: Option<u64>,
    /// The convergence gate with these options (the transient of a point that is not
    /// settled is then extended, doubling it up to the cap); `None`: off.
    pub gate: Option<GateOptions>,
    /// The map options of the gate's shooting.
    pub gate_map: MapOptions,
    /// Worker threads (all cores when `None`).
    pub threads: Option<i64>,
}

impl Default for SweepOptions {
    /// 500 periods of transient, 100 recorded, the section at τ, the default periodicity
    /// test, independent runs, no exponent and no gate.
    fn default() -> Self {
        SweepOptions {
            solver: SolverOptions::default(),
            transient: 500,
            record: 100,
            phase: None,
            periodicity: PeriodicityOptions::default(),
            mode: SweepMode::Independent,
            lyapunov: None,
            gate: None,
            gate_map: MapOptions::default(),
            threads: None,
        }
    }
}

impl SweepOptions {
    /// Checks the options (the integrator's, the record, the periodicity test, λ1's periods,
    /// the gate and the section phase).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.solver.validate()?;
        if self.record < 2 {
            return Err(ParamError::new(
                "record",
                self.record as f64,
                "must be >= 2 forcing periods (the periodicity test compares points)",
            ));
        }
        check_positive("periodicity tol", self.periodicity.tol)?;
        if self.periodicity.n_max < 1 {
            return Err(ParamError::new("n_max", 0.0, "must be >= 1"));
        }
        if let Some(l) = self.lyapunov
            && l < 2
        {
            return Err(ParamError::new(
                "lyapunov periods",
                l as f64,
                "must be >= 2",
            ));
        }
        if let Some(g) = self.gate {
            g.validate()?;
        }
        if let Some(p) = self.phase {
            check_finite("phase", p)?;
        }
        Ok(())
    }
}

/// What the convergence gate found at a point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointGate {
    /// The verdict: the label that stands and its convergence state.
    pub verdict: GateVerdict,
    /// The evidence it was read from (of the last record).
    pub evidence: GateEvidence,
    /// Extensions of the transient (each doubling it).
    pub extensions: usize,
}

/// What one point produced.
#[derive(Debug, Clone, PartialEq)]
pub struct PointData<const N: usize> {
    /// The stroboscopic points of the recorded window.
    pub section: Vec<SectionPoint<N>>,
    /// The times of the impacts in the recorded window ([`Forced::impact_section`]).
    pub impacts: Vec<f64>,
    /// q = p/n of the record.
    pub periodicity: Periodicity,
    /// The label of the one rule on the record (with λ1 where computed).
    pub class: MotionClass,
    /// λ1 with its evidence, where computed.
    pub lyapunov: Option<ExponentEvidence>,
    /// Why λ1 failed, where it did (the point's other results stand).
    pub lyapunov_error: Option<IntegrationError>,
    /// The gate's verdict, where asked for.
    pub gate: Option<PointGate>,
    /// Forcing periods integrated before the record (extensions of the gate included).
    pub transient_used: u64,
    /// The final state (on the section), the start of the next point of a continuation.
    pub final_state: [f64; N],
    /// The time of the final state.
    pub final_time: f64,
    /// Work counters of the run (of its last record, when the gate extended it).
    pub stats: Stats,
}

impl<const N: usize> PointData<N> {
    /// The label that stands for the point: the gate's when it ran, else the one rule's.
    pub fn gated_class(&self) -> MotionClass {
        match &self.gate {
            Some(g) => g.verdict.class(),
            None => self.class,
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint<const N: usize> {
    /// Its index in the list of values.
    pub index: usize,
    /// The parameter value.
    pub value: f64,
    /// The state it started from.
    pub start: [f64; N],
    /// Its data, or the error that stopped its integration.
    pub outcome: Result<PointData<N>, IntegrationError>,
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A value, the start state or an option breaks its rule.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The worker pool could not be made.
    #[error(transparent)]
    Pool(#[from] PoolError),
    /// The caller's cancel test said stop (Ctrl-C in Python) before every point had run.
    #[error("the sweep was cancelled")]
    Cancelled,
}

/// Checks a list of parameter values: not empty, at most [`MAX_POINTS`], every value
/// finite and accepted by the system's rule for `param` ([`Forced::with_param`]).
pub fn check_values<S: Forced<N>, const N: usize>(
    sys: &S,
    param: S::Param,
    values: &[f64],
) -> Result<(), ParamError> {
    if values.is_empty() {
        return Err(ParamError::new(
            "values",
            0.0,
            "must hold at least one parameter value (the list is empty)",
        ));
    }
    if values.len() > MAX_POINTS {
        return Err(ParamError::new(
            "values",
            values.len() as f64,
            format!("must hold at most {MAX_POINTS} points"),
        ));
    }
    for (i, v) in values.iter().enumerate() {
        check_finite(&format!("values[{i}] ({param})"), *v)?;
        sys.with_param(param, *v)?;
    }
    Ok(())
}

/// Checks that every component of a start state is finite.
pub fn check_state<const N: usize>(name: &str, y: &[f64; N]) -> Result<(), ParamError> {
    for (i, v) in y.iter().enumerate() {
        check_finite(&format!("{name}[{i}]"), *v)?;
    }
    Ok(())
}

/// Sweeps `param` of `sys` over `values` from `start` (the rule of the module docs).
/// Results are in the order of `values`; a point whose integration fails keeps its error.
pub fn sweep<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    param: S::Param,
    values: &[f64],
    start: [f64; N],
    opts: &SweepOptions,
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    sweep_cancellable(sys, param, values, start, opts, &|| false)
}

/// [`sweep`], asking `cancel` before each point: once it says true no new point starts, the
/// running ones finish, and the result is [`SweepError::Cancelled`].
pub fn sweep_cancellable<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    param: S::Param,
    values: &[f64],
    start: [f64; N],
    opts: &SweepOptions,
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    opts.validate()?;
    check_values(sys, param, values)?;
    check_state("start", &start)?;
    let at = |k: usize, y0: [f64; N]| SweepPoint {
        index: k,
        value: values[k],
        start: y0,
        outcome: sys
            .with_param(param, values[k])
            .map_err(IntegrationError::from)
            .and_then(|s| run_point(&s, y0, opts)),
    };
    match opts.mode {
        SweepMode::Independent => {
            let (pool, _) = worker_pool(opts.threads)?;
            let points: Option<Vec<SweepPoint<N>>> = pool.install(|| {
                (0..values.len())
                    .into_par_iter()
                    .map(|k| (!cancel()).then(|| at(k, start)))
                    .collect()
            });
            points.ok_or(SweepError::Cancelled)
        }
        SweepMode::Follow(direction) => {
            let mut order: Vec<usize> = (0..values.len()).collect();
            order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
            if direction == Direction::Down {
                order.reverse();
            }
            let mut out: Vec<Option<SweepPoint<N>>> = vec![None; values.len()];
            let mut y = start;
            for k in order {
                if cancel() {
                    return Err(SweepError::Cancelled);
                }
                let point = at(k, y);
                if let Ok(d) = &point.outcome {
                    y = d.final_state;
                }
                out[k] = Some(point);
            }
            Ok(out.into_iter().flatten().collect())
        }
    }
}

/// Runs one point of `sys` from `y0` (at the first time its forcing phase is the section's):
/// the transient, the record, its label, the gate and λ1 as `opts` asks. The options are
/// taken as checked ([`SweepOptions::validate`]).
pub fn run_point<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    y0: [f64; N],
    opts: &SweepOptions,
) -> Result<PointData<N>, IntegrationError> {
    let forcing = sys.forcing();
    let phase = opts.phase.unwrap_or(forcing.tau);
    let t0 = forcing.time_of_phase(phase);
    let mut rec = record(sys, t0, y0, opts.transient, phase, opts)?;
    let mut transient = opts.transient;
    let mut gate = None;
    if let Some(g) = opts.gate {
        let mut extensions = 0;
        loop {
            let strobe: Vec<[f64; N]> = rec.section.iter().map(|p| p.state).collect();
            let record_of = GateRecord {
                strobe: &strobe,
                final_state: rec.final_state,
                periodicity: rec.periodicity,
                phase,
                transient,
            };
            let (evidence, verdict) =
                gate_evidence_of(sys, &record_of, &g, &opts.gate_map, || {
                    let s = SpectrumOptions::new(
                        forcing.period(),
                        opts.record.max(2),
                        DEFAULT_SETTLE_INTERVALS,
                    );
                    lyapunov_spectrum(sys, rec.final_time, rec.final_state, opts.solver, &s)
                        .map(|s| s.evidence)
                })?;
            if verdict.settled() || transient >= g.cap {
                gate = Some(PointGate {
                    verdict,
                    evidence,
                    extensions,
                });
                break;
            }
            // Double the transient (the new record starts at 2T, at least one record
            // later), up to the cap: the rule of the wheel-rail model's gate.
            let target = (2 * transient).min(g.cap).max(transient + opts.record);
            let more = target - transient - opts.record;
            rec = record(sys, rec.final_time, rec.final_state, more, phase, opts)?;
            transient = target;
            extensions += 1;
        }
    }
    let (lyapunov, lyapunov_error) = match opts.lyapunov {
        Some(periods) => {
            let l = LyapunovOptions {
                d0: DEFAULT_D0,
                interval: forcing.period(),
                intervals: periods,
                settle_intervals: DEFAULT_SETTLE_INTERVALS,
            };
            match largest_exponent(sys, rec.final_time, rec.final_state, opts.solver, l) {
                Ok(e) => (Some(e.evidence), None),
                Err(e) => (None, Some(e)),
            }
        }
        None => (None, None),
    };
    let class = classify(&rec.periodicity, lyapunov.as_ref());
    Ok(PointData {
        section: rec.section,
        impacts: rec.impacts,
        periodicity: rec.periodicity,
        class,
        lyapunov,
        lyapunov_error,
        gate,
        transient_used: transient,
        final_state: rec.final_state,
        final_time: rec.final_time,
        stats: rec.stats,
    })
}

/// One record: `transient` periods from `(t0, y0)`, then `opts.record` periods recorded.
struct Record<const N: usize> {
    section: Vec<SectionPoint<N>>,
    impacts: Vec<f64>,
    periodicity: Periodicity,
    final_state: [f64; N],
    final_time: f64,
    stats: Stats,
}

fn record<S: Forced<N>, const N: usize>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    transient: u64,
    phase: f64,
    opts: &SweepOptions,
) -> Result<Record<N>, IntegrationError> {
    let forcing = sys.forcing();
    let period = forcing.period();
    let mut solver = Solver::new(sys, t0, y0, opts.solver)?;
    let record_start = t0 + transient as f64 * period;
    solver.integrate_to(record_start, &mut ())?;
    let mut rec = Recorder::<N, S::Mode>::new(forcing.omega, forcing.tau, record_start)
        .with_strobe_phase(phase);
    if let Some((surface, direction)) = sys.impact_section() {
        rec = rec.with_impacts(surface).with_impact_direction(direction);
    }
    let end = record_start + opts.record as f64 * period;
    solver.integrate_to(end, &mut rec)?;
    let strobe: Vec<[f64; N]> = rec.strobe.iter().map(|p| p.state).collect();
    let impacts: Vec<f64> = rec.impacts.iter().map(|p| p.t).collect();
    let strobe_t0 = rec.strobe.first().map_or(record_start, |p| p.t);
    let periodicity = detect_period(&strobe, strobe_t0, period, &impacts, opts.periodicity);
    Ok(Record {
        section: rec.strobe,
        impacts,
        periodicity,
        final_state: solver.state(),
        final_time: solver.time(),
        stats: solver.stats(),
    })
}
