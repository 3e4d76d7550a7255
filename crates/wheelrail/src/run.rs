//! One trajectory of the wheel-rail model, from a run specification to its section points,
//! samples, counters and periodicity: what `wheelrail simulate` does.

use crate::analysis::lyapunov::{LyapunovEstimate, LyapunovOptions, largest_exponent};
use crate::analysis::{Periodicity, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError};
use crate::integrate::{Crossing, Flow, Observer, Segment, Solver, SolverOptions, Stats};
use crate::model::{CONTACT_SURFACE, ContactLaw, ContactMode, WheelRail, WheelRailParams};
use crate::section::{Recorder, SectionPoint, SectionSpec, TrajectorySample, plane_of};
use serde::{Deserialize, Serialize};

pub mod budget;
mod partial;
mod settle;

pub use partial::{RunFailure, simulate_partial};

pub use settle::{
    OrbitEvidence, SettleOptions, SettleVerdict, SettleWatch, run_transient, settle_verdict,
};

/// Everything that defines one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Model parameters.
    pub params: WheelRailParams,
    /// Contact law.
    pub contact: ContactLaw,
    /// Integrator options.
    pub solver: SolverOptions,
    /// Forcing periods integrated before recording starts.
    pub transient_periods: u64,
    /// Forcing periods recorded.
    pub record_periods: u64,
    /// The section written to `section.csv`.
    pub section: SectionSpec,
    /// Step of the uniform time samples; none when `None`.
    pub sample_dt: Option<f64>,
    /// Initial state `[x1, x1', x2, x2']` at t = 0.
    pub initial: [f64; 4],
    /// Periodicity detection options.
    pub periodicity: PeriodicityOptions,
    /// Early exit from the transient on settled motion; `None` runs the full transient.
    pub settle: Option<SettleOptions>,
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec {
            params: WheelRailParams::paper(),
            contact: ContactLaw::OneSided,
            solver: SolverOptions::default(),
            transient_periods: 500,
            record_periods: 100,
            section: SectionSpec::Impact,
            sample_dt: None,
            initial: [0.0; 4],
            periodicity: PeriodicityOptions::default(),
            settle: None,
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOutput {
    /// Impacts in the recorded window (state at the stop, before any reset).
    pub impacts: Vec<SectionPoint<4>>,
    /// Points of the chosen section.
    pub section: Vec<SectionPoint<4>>,
    /// Stroboscopic points at the phase of the strobe section (or 0), used for periodicity.
    pub strobe: Vec<SectionPoint<4>>,
    /// Uniform samples (t, state).
    pub samples: Vec<(f64, [f64; 4])>,
    /// The contact mode at each uniform sample, aligned with `samples`.
    pub sample_modes: Vec<ContactMode>,
    /// The resolved trajectory of the last periods, when asked for (see
    /// [`simulate_with_trajectory`]); empty otherwise.
    pub trajectory: Vec<TrajectorySample<4, ContactMode>>,
    /// Work counters.
    pub stats: Stats,
    /// Final time.
    pub final_time: f64,
    /// Final state.
    pub final_state: [f64; 4],
    /// Final contact mode.
    pub final_mode: ContactMode,
    /// Fraction of the recorded time spent in contact.
    pub contact_fraction: f64,
    /// q = p/n.
    pub periodicity: Periodicity,
    /// Start of the recorded window.
    pub record_start: f64,
    /// Forcing period 2π/ω.
    pub period: f64,
    /// Forcing periods of transient actually integrated: `transient_periods`, or fewer
    /// when [`RunSpec::settle`] ended it early.
    pub transient_used: u64,
}

/// Uniform time samples per forcing period when none is asked for: the default step of
/// `wheelrail simulate`'s time series and of the runs of the paper study.
pub const SAMPLES_PER_PERIOD: u32 = 64;

impl RunSpec {
    /// The default sample step: the forcing period over [`SAMPLES_PER_PERIOD`].
    ///
    /// ```
    /// let spec = wheelrail::run::RunSpec::default();
    /// assert_eq!(spec.default_sample_dt(), spec.params.forcing_period() / 64.0);
    /// ```
    pub fn default_sample_dt(&self) -> f64 {
        self.params.forcing_period() / f64::from(SAMPLES_PER_PERIOD)
    }

    /// Checks the whole specification.
    pub fn validate(&self) -> Result<WheelRail, ParamError> {
        let sys = WheelRail::new(self.params, self.contact)?;
        sys.check_initial_state(&self.initial)?;
        self.solver.validate()?;
        self.check_feasible()?;
        if self.record_periods == 0 {
            return Err(ParamError::new(
                "record",
                0.0,
                "must be >= 1 forcing period",
            ));
        }
        if let Some(dt) = self.sample_dt {
            crate::error::check_positive("dt", dt)?;
            let n = self.sample_count(dt);
            if n > MAX_SAMPLES {
                return Err(ParamError::new(
                    "dt",
                    dt,
                    format!(
                        "gives {n:.3e} samples over {} recorded periods; at most {MAX_SAMPLES:e} \
                         are allowed",
                        self.record_periods
                    ),
                ));
            }
        }
        crate::error::check_positive("periodicity tolerance", self.periodicity.tol)?;
        if let Some(settle) = &self.settle {
            settle.validate()?;
        }
        match self.section {
            SectionSpec::Strobe { phase } => crate::error::check_finite("strobe phase", phase)?,
            SectionSpec::Plane { normal, offset, .. } => {
                for v in normal {
                    crate::error::check_finite("plane normal", v)?;
                }
                crate::error::check_finite("plane offset", offset)?;
                if normal.iter().all(|v| *v == 0.0) {
                    return Err(ParamError::new(
                        "plane normal",
                        0.0,
                        "must not be the zero vector",
                    ));
                }
            }
            SectionSpec::Impact => {}
        }
        Ok(sys)
    }
}

/// The most uniform time samples a run may hold (each is 40 bytes: 2 GB at the limit).
pub const MAX_SAMPLES: f64 = 5e7;

/// A bound on the stability region of every method of [`crate::Method`]: an explicit
/// Runge-Kutta step of size `h` is unstable on a mode with eigenvalue λ once `|hλ|` leaves the
/// method's stability region (Hairer & Wanner, *Solving ODEs II*, §IV.2). The regions lie
/// within `|hλ| < 3.0` (RK4), `4.0` (DP5) and `7.1` (DOP853); a step-doubled RK4 attempt of
/// size `h` is two steps of `h/2`, so within `6.0`. A unit test recomputes these radii from the
/// tableaux.
pub const STABILITY_RADIUS_BOUND: f64 = 8.0;

/// A forcing period must span at least this many units of the solver's time resolution
/// `4ε·max(1, |t|)` (below which an interval counts as already reached).
pub const MIN_PERIOD_RESOLUTION: f64 = 1e3;

/// The state may overshoot the static response to the forcing scale by this factor
/// (resonance) in the overflow check of [`RunSpec::check_feasible`].
pub const OVERFLOW_MARGIN: f64 = 1e3;

impl RunSpec {
    /// Forcing periods integrated in all, transient and record (in floating point, so that
    /// huge counts cannot overflow).
    pub fn total_periods(&self) -> f64 {
        self.transient_periods as f64 + self.record_periods as f64
    }

    /// Number of uniform samples over the recorded window at step `dt`.
    pub fn sample_count(&self, dt: f64) -> f64 {
        self.record_periods as f64 * self.params.forcing_period() / dt
    }

    /// A lower bound on the number of step attempts the run needs, from the stability limit
    /// of explicit Runge-Kutta methods: a step `h` must keep `h·ρ(J)` below
    /// [`STABILITY_RADIUS_BOUND`], where the spectral radius ρ(J) of the Jacobian is at least
    /// `|det J|^(1/4)` and `|tr J|/4`. For this model `det J = det(M⁻¹K)` and
    /// `tr J = −tr(M⁻¹C)`; both are smallest out of contact with the cubic spring at rest:
    /// `det = μk21/μm`, `tr = −2ζ(1 + (1 + μc2)/μm)`. Zero when the solution is identically
    /// zero (no forcing, starting at rest), which any step size integrates exactly.
    ///
    /// ```
    /// use wheelrail::run::RunSpec;
    /// let spec = RunSpec::default();
    /// // 600 periods of 2π/1.15 at ρ(J) >= 0.9: a few hundred steps at the very least.
    /// let n = spec.min_steps();
    /// assert!(n > 300.0 && n < 1000.0);
    /// ```
    pub fn min_steps(&self) -> f64 {
        let p = &self.params;
        if p.forcing == 0.0 && self.initial.iter().all(|v| *v == 0.0) {
            return 0.0;
        }
        let det = p.mu_k21 / p.mu_m;
        let trace = 2.0 * p.zeta * (1.0 + (1.0 + p.mu_c2) / p.mu_m);
        let rho = det.abs().powf(0.25).max(trace.abs() / 4.0);
        self.total_periods() * p.forcing_period() * rho / STABILITY_RADIUS_BOUND
    }

    /// The option to blame for a run too long for its step budget: `max_steps` when it was
    /// lowered below the default (the length is then not the surprise), else the longer of
    /// `transient` and `record`.
    pub fn blame_length(&self) -> (&'static str, f64) {
        if self.solver.max_steps < SolverOptions::default().max_steps {
            ("max_steps", self.solver.max_steps as f64)
        } else if self.record_periods >= self.transient_periods {
            ("record", self.record_periods as f64)
        } else {
            ("transient", self.transient_periods as f64)
        }
    }

    /// Refuses, before any step, a run that cannot be carried out: a state that would
    /// overflow double precision, a forcing period too short for the solver's time
    /// resolution, or a run that needs more steps than `solver.max_steps` allows. Each error
    /// names the value to change and gives the reason. [`RunSpec::validate`] calls it.
    ///
    /// ```
    /// use wheelrail::run::RunSpec;
    /// let mut spec = RunSpec::default();
    /// assert!(spec.check_feasible().is_ok());
    /// spec.params.omega = 1e-300; // a forcing period of 6e300 time units
    /// let err = spec.check_feasible().unwrap_err();
    /// assert_eq!(err.name, "omega");
    /// spec.params.omega = 1.15;
    /// spec.params.forcing = 1e200; // the cubic spring force overflows
    /// assert_eq!(spec.check_feasible().unwrap_err().name, "forcing");
    /// ```
    pub fn check_feasible(&self) -> Result<(), ParamError> {
        let p = &self.params;
        // Overflow: the response is of order max(F, |y0|); the cubic spring force μk22·x2³
        // at OVERFLOW_MARGIN times that must stay a finite double.
        let y0 = self.initial.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scale_limit = (f64::MAX / p.mu_k22.max(1.0)).cbrt() / OVERFLOW_MARGIN;
        let (name, value) = if p.forcing >= y0 {
            ("forcing", p.forcing)
        } else {
            ("initial state", y0)
        };
        if value > scale_limit && value <= 1.0 {
            // A motion of the paper's scale overflows only through a huge cubic stiffness.
            let most = f64::MAX / (OVERFLOW_MARGIN * value.max(1.0)).powi(3);
            return Err(ParamError::new(
                "mu_k22",
                p.mu_k22,
                format!(
                    "the cubic spring force μk22·x2³ overflows double precision for a motion \
                     of order {value} ({OVERFLOW_MARGIN:e} times it allowed for resonance); \
                     it must be at most {most:.3e}"
                ),
            ));
        }
        if value > scale_limit {
            return Err(ParamError::new(
                name,
                value,
                format!(
                    "the motion would be of order {value:e}, and the cubic spring force \
                     μk22·x2³ at {OVERFLOW_MARGIN:e} times that overflows double precision; \
                     it must be at most {scale_limit:.3e}"
                ),
            ));
        }
        let period = p.forcing_period();
        let t_end = self.total_periods() * period;
        let blame_length = || self.blame_length();
        let longer = || {
            if self.record_periods >= self.transient_periods {
                ("record", self.record_periods as f64)
            } else {
                ("transient", self.transient_periods as f64)
            }
        };
        // Time resolution: the solver treats an interval below 4ε·max(1, |t|) as reached.
        let resolution = |t: f64| 4.0 * f64::EPSILON * t.abs().max(1.0);
        if period < MIN_PERIOD_RESOLUTION * resolution(t_end) {
            let (name, value) = if period < MIN_PERIOD_RESOLUTION * resolution(period) {
                ("omega", p.omega)
            } else {
                longer()
            };
            return Err(ParamError::new(
                name,
                value,
                format!(
                    "the forcing period 2π/ω = {period:.3e} is too short for the time \
                     resolution 4ε·max(1, t) = {:.3e} at the end of the run (t = {t_end:.3e}); \
                     a period must span at least {MIN_PERIOD_RESOLUTION:e} of those",
                    resolution(t_end)
                ),
            ));
        }
        let needed = self.min_steps();
        let budget = self.solver.max_steps as f64;
        if needed > budget {
            let per_period = needed / self.total_periods();
            let (name, value) = if per_period > budget {
                ("omega", p.omega)
            } else {
                blame_length()
            };
            return Err(ParamError::new(
                name,
                value,
                format!(
                    "the run of {} forcing periods of 2π/ω = {period:.3e} needs at least \
                     {needed:.3e} steps (explicit Runge-Kutta steps are limited by stability \
                     to {:.3e} time units here), more than max_steps = {}",
                    self.total_periods(),
                    t_end / needed,
                    self.solver.max_steps
                ),
            ));
        }
        Ok(())
    }
}

/// Runs the transient, then records the requested window.
///
/// ```
/// use wheelrail::run::{RunSpec, simulate};
/// let spec = RunSpec { transient_periods: 20, record_periods: 2, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// assert_eq!(out.strobe.len(), 3);
/// ```
pub fn simulate(spec: &RunSpec) -> Result<RunOutput, IntegrationError> {
    simulate_with(spec, None, &|| false)
        .map(|out| out.expect("a run never cancelled finishes"))
        .map_err(|f| f.error)
}

/// [`simulate`] (with the trajectory of [`simulate_with_trajectory`] when `trajectory` is
/// given) that asks `cancel` after every accepted step and returns `Ok(None)` as soon as it
/// answers `true`: the hook of an interactive front end, whose newest request makes the
/// running one stale. A run that is not cancelled is the same, bit for bit, as
/// [`simulate`]'s: the check only ends the integration at the end of a step.
///
/// ```
/// use wheelrail::run::{RunSpec, simulate, simulate_cancellable};
/// let spec = RunSpec { transient_periods: 20, record_periods: 2, ..RunSpec::default() };
/// assert!(simulate_cancellable(&spec, None, &|| true).unwrap().is_none());
/// let out = simulate_cancellable(&spec, None, &|| false).unwrap().unwrap();
/// assert_eq!(out, simulate(&spec).unwrap());
/// ```
pub fn simulate_cancellable(
    spec: &RunSpec,
    trajectory: Option<TrajectoryRequest>,
    cancel: &dyn Fn() -> bool,
) -> Result<Option<RunOutput>, IntegrationError> {
    if let Some(r) = trajectory {
        crate::error::check_positive("trajectory dt", r.dt)?;
    }
    simulate_with(spec, trajectory, cancel).map_err(|f| f.error)
}

/// An observer that forwards everything to `inner` and also stops when `cancel` says so.
struct Cancellable<'a, O> {
    inner: &'a mut O,
    cancel: &'a dyn Fn() -> bool,
}

impl<const N: usize, M, O: Observer<N, M>> Observer<N, M> for Cancellable<'_, O> {
    fn on_segment(&mut self, segment: &Segment<'_, N, M>) {
        self.inner.on_segment(segment);
    }
    fn on_crossing(&mut self, crossing: &Crossing<N, M>) -> Flow {
        self.inner.on_crossing(crossing)
    }
    fn stop_requested(&self) -> bool {
        self.inner.stop_requested() || (self.cancel)()
    }
}

/// A resolved trajectory over the last `last_periods` forcing periods of a run, with grid
/// points every `dt` inside long segments (see [`TrajectorySample`]): the data of a phase
/// plane with its contact phases drawn from the dense output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectoryRequest {
    /// Forcing periods at the end of the run (at most the recorded ones).
    pub last_periods: u64,
    /// Largest spacing of the samples inside a segment.
    pub dt: f64,
}

/// [`simulate`], also recording the resolved trajectory of the last periods.
///
/// ```
/// use wheelrail::run::{RunSpec, TrajectoryRequest, simulate_with_trajectory};
/// use wheelrail::ContactMode;
/// let spec = RunSpec { transient_periods: 50, record_periods: 3, ..RunSpec::default() };
/// let dt = spec.default_sample_dt();
/// let out = simulate_with_trajectory(&spec, TrajectoryRequest { last_periods: 2, dt }).unwrap();
/// // Every contact phase is sampled, entry and exit points included.
/// let contact = out.trajectory.iter().filter(|s| s.mode == ContactMode::Contact).count();
/// assert!(contact >= 2 * 2);
/// ```
pub fn simulate_with_trajectory(
    spec: &RunSpec,
    request: TrajectoryRequest,
) -> Result<RunOutput, IntegrationError> {
    crate::error::check_positive("trajectory dt", request.dt)?;
    simulate_with(spec, Some(request), &|| false)
        .map(|out| out.expect("a run never cancelled finishes"))
        .map_err(|f| f.error)
}

/// The run of [`simulate`], [`simulate_cancellable`] and [`simulate_with_trajectory`]; a
/// failure carries what the run recorded up to its last accepted step ([`RunFailure`]).
pub(crate) fn simulate_with(
    spec: &RunSpec,
    trajectory: Option<TrajectoryRequest>,
    cancel: &dyn Fn() -> bool,
) -> Result<Option<RunOutput>, RunFailure> {
    let sys = spec.validate().map_err(RunFailure::before_start)?;
    let period = spec.params.forcing_period();
    let mut solver =
        Solver::new(&sys, 0.0, spec.initial, spec.solver).map_err(RunFailure::before_start)?;
    let strobe_phase = match spec.section {
        SectionSpec::Strobe { phase } => phase,
        _ => spec.params.tau,
    };
    if let Some(plane) = plane_of(&spec.section) {
        solver.watch(plane).map_err(RunFailure::before_start)?;
    }
    let recorder = |record_start: f64| {
        let mut rec =
            Recorder::<4, ContactMode>::new(spec.params.omega, spec.params.tau, record_start)
                .with_impacts(CONTACT_SURFACE)
                .with_strobe_phase(strobe_phase)
                .with_contact_mode(ContactMode::Contact);
        if let SectionSpec::Plane { direction, .. } = spec.section {
            rec = rec.with_plane(direction);
        }
        if let Some(dt) = spec.sample_dt {
            rec = rec.with_samples(dt);
        }
        if let Some(r) = trajectory {
            let end = record_start + spec.record_periods as f64 * period;
            let from = end - r.last_periods.min(spec.record_periods) as f64 * period;
            rec = rec.with_trajectory(from, r.dt);
        }
        rec
    };
    let full_start = spec.transient_periods as f64 * period;
    let full_end = full_start + spec.record_periods as f64 * period;
    let mut rec = recorder(full_start);
    // Without early exit: one integration, the recorder ignores what comes before
    // `record_start`. With it, the same integration also feeds a SettleWatch; if the motion
    // settles, the integration stops after that step (uncut, so the trajectory is the same)
    // and a recorder that starts at the next whole period takes over.
    let transient_used = match spec.settle {
        None => {
            let run = solver.integrate_to(
                full_end,
                &mut Cancellable {
                    inner: &mut rec,
                    cancel,
                },
            );
            if let Err(e) = run {
                let partial = assemble(spec, rec, &solver, spec.transient_periods, period);
                return Err(RunFailure::with_partial(e, partial));
            }
            spec.transient_periods
        }
        Some(settle) => {
            let mut watch = SettleWatch::new(
                0.0,
                spec.initial,
                period,
                spec.transient_periods,
                settle,
                spec.periodicity,
            );
            let settling = settle::integrate_settling(
                &mut solver,
                full_end,
                &mut watch,
                spec.periodicity,
                &mut Cancellable {
                    inner: &mut rec,
                    cancel,
                },
            );
            match settling {
                Err(e) => {
                    let partial = assemble(spec, rec, &solver, spec.transient_periods, period);
                    return Err(RunFailure::with_partial(e, partial));
                }
                Ok(None) => spec.transient_periods,
                Ok(Some(_)) if cancel() => return Ok(None),
                Ok(Some(used)) => {
                    rec = recorder(used as f64 * period);
                    let end = (used + spec.record_periods) as f64 * period;
                    let run = solver.integrate_to(
                        end,
                        &mut Cancellable {
                            inner: &mut rec,
                            cancel,
                        },
                    );
                    if let Err(e) = run {
                        let partial = assemble(spec, rec, &solver, used, period);
                        return Err(RunFailure::with_partial(e, partial));
                    }
                    used
                }
            }
        }
    };
    if cancel() {
        return Ok(None);
    }
    Ok(Some(assemble(spec, rec, &solver, transient_used, period)))
}

/// The output of a run from its recorder and its solver, finished or stopped by a failure
/// (then the solver is at its last accepted step and the recorder holds what came before).
fn assemble(
    spec: &RunSpec,
    mut rec: Recorder<4, ContactMode>,
    solver: &Solver<'_, WheelRail, 4>,
    transient_used: u64,
    period: f64,
) -> RunOutput {
    let record_start = transient_used as f64 * period;
    let strobe_states: Vec<[f64; 4]> = rec.strobe.iter().map(|p| p.state).collect();
    let impact_times: Vec<f64> = rec.impacts.iter().map(|p| p.t).collect();
    let strobe_t0 = rec.strobe.first().map_or(record_start, |p| p.t);
    let periodicity = detect_period(
        &strobe_states,
        strobe_t0,
        period,
        &impact_times,
        spec.periodicity,
    );
    let section = match spec.section {
        SectionSpec::Impact => rec.impacts.clone(),
        SectionSpec::Strobe { .. } => rec.strobe.clone(),
        SectionSpec::Plane { .. } => std::mem::take(&mut rec.plane),
    };
    let contact_fraction = if rec.time_recorded > 0.0 {
        rec.time_in_contact / rec.time_recorded
    } else {
        0.0
    };
    RunOutput {
        impacts: rec.impacts,
        section,
        strobe: rec.strobe,
        samples: rec.samples,
        sample_modes: rec.sample_modes,
        trajectory: rec.trajectory,
        stats: solver.stats(),
        final_time: solver.time(),
        final_state: solver.state(),
        final_mode: solver.mode(),
        contact_fraction,
        periodicity,
        record_start,
        period,
        transient_used,
    }
}

/// The largest Lyapunov exponent of the motion from the end of `out` (the run of `spec`),
/// renormalised every forcing period over `intervals` periods with the default options
/// ([`LyapunovOptions::every_period`]). The final time of a run is a whole number of
/// periods, so the estimate restarts at t = 0 with the same forcing phase.
///
/// ```
/// use wheelrail::run::{RunSpec, largest_exponent_after, simulate};
/// let spec = RunSpec { transient_periods: 100, record_periods: 5, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// // The 1/1 motion at ω = 1.15 is stable: λ1 < 0.
/// let l = largest_exponent_after(&spec, &out, 40).unwrap();
/// assert!(l.exponent < 0.0);
/// ```
pub fn largest_exponent_after(
    spec: &RunSpec,
    out: &RunOutput,
    intervals: u64,
) -> Result<LyapunovEstimate, IntegrationError> {
    largest_exponent_with(
        spec,
        out,
        LyapunovOptions::every_period(out.period, intervals),
    )
}

/// [`largest_exponent_after`] with explicit options.
pub fn largest_exponent_with(
    spec: &RunSpec,
    out: &RunOutput,
    opts: LyapunovOptions,
) -> Result<LyapunovEstimate, IntegrationError> {
    let sys = WheelRail::new(spec.params, spec.contact)?;
    largest_exponent(&sys, 0.0, out.final_state, spec.solver, opts)
}
