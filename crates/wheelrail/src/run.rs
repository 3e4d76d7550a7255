//! One trajectory of the wheel-rail model, from a run specification to its section points,
//! samples, counters and periodicity: what `wheelrail simulate` does.

use crate::analysis::lyapunov::{LyapunovEstimate, LyapunovOptions, largest_exponent};
use crate::analysis::{Periodicity, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError};
use crate::integrate::{Solver, SolverOptions, Stats};
use crate::model::{CONTACT_SURFACE, ContactLaw, ContactMode, WheelRail, WheelRailParams};
use crate::section::{Recorder, SectionPoint, SectionSpec, TrajectorySample, plane_of};
use crate::system::PiecewiseSmooth;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Early exit from the transient once the motion has settled (for sweeps and maps).
///
/// After at least `min_transient` forcing periods, the transient ends at the first whole
/// period at which the last `window` + 1 stroboscopic points (one per period, at the
/// forcing phase the run started with) repeat with some period n ≤ `window` / 2 (and ≤ the
/// periodicity test's `n_max`), to the periodicity tolerance: the same test, the same
/// tolerance and the same scale as [`crate::analysis::detect_period`], which the window is
/// handed to. A motion that never passes (quasi-periodic, chaotic, or periodic with a
/// longer period) runs the full transient. The recorded window then follows as usual, so
/// its classification is unchanged in kind; only where it starts moves.
///
/// ```
/// use wheelrail::run::{RunSpec, SettleOptions, simulate};
/// let spec = RunSpec { settle: Some(SettleOptions::default()), ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// // The paper preset at ω = 1.15 settles on a periodic orbit well before 500 periods.
/// assert!((100..500).contains(&out.transient_used));
/// assert_eq!(out.periodicity.label, wheelrail::analysis::MotionLabel::Periodic);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SettleOptions {
    /// Forcing periods always integrated before the test starts.
    pub min_transient: u64,
    /// Forcing periods over which the stroboscopic points must repeat.
    pub window: u64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            min_transient: 100,
            window: 32,
        }
    }
}

impl SettleOptions {
    /// Checks the options: a window of at least 2 periods.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.window < 2 {
            return Err(ParamError::new(
                "settle window",
                self.window as f64,
                "must be >= 2 forcing periods",
            ));
        }
        Ok(())
    }
}

/// The observer of [`SettleOptions`]: it samples the stroboscopic points `t0 + k T` on the
/// dense output and asks the solver to stop after the step in which the rule first holds.
/// It never cuts a step, so the trajectory up to the stop is bit for bit the one of an
/// uninterrupted integration. Combine it with other observers to decide, for example, where
/// a recording starts.
#[derive(Debug, Clone)]
pub struct SettleWatch<const N: usize> {
    t0: f64,
    period: f64,
    max_periods: u64,
    settle: SettleOptions,
    opts: PeriodicityOptions,
    next: u64,
    recent: VecDeque<[f64; N]>,
    settled_at: Option<u64>,
}

impl<const N: usize> SettleWatch<N> {
    /// Watches periods `1..=max_periods` after `t0`, whose point at `t0` is `y0`.
    pub fn new(
        t0: f64,
        y0: [f64; N],
        period: f64,
        max_periods: u64,
        settle: SettleOptions,
        periodicity: PeriodicityOptions,
    ) -> Self {
        let window = settle.window as usize;
        let mut recent = VecDeque::with_capacity(window + 2);
        recent.push_back(y0);
        SettleWatch {
            t0,
            period,
            max_periods,
            settle,
            opts: PeriodicityOptions {
                tol: periodicity.tol,
                n_max: periodicity.n_max.min(window / 2).max(1),
            },
            next: 1,
            recent,
            settled_at: None,
        }
    }

    /// The period k at which the points were found to repeat, if they were.
    pub fn settled_at(&self) -> Option<u64> {
        self.settled_at
    }

    /// The whole number of periods from `t0` to the first period boundary at or after `t`
    /// (where a recording that follows the stop can start).
    pub fn periods_to(&self, t: f64) -> u64 {
        let k = ((t - self.t0) / self.period).ceil().max(0.0) as u64;
        // Guard the rounding of the division: the boundary must not lie before t.
        if self.t0 + (k as f64) * self.period < t {
            k + 1
        } else {
            k
        }
    }
}

impl<const N: usize, M> crate::integrate::Observer<N, M> for SettleWatch<N> {
    fn on_segment(&mut self, seg: &crate::integrate::Segment<'_, N, M>) {
        let window = self.settle.window as usize;
        while self.settled_at.is_none() && self.next <= self.max_periods {
            let tk = self.t0 + self.next as f64 * self.period;
            if tk > seg.t_end {
                break;
            }
            if tk >= seg.t_start {
                self.recent.push_back(seg.dense.state(tk));
                if self.recent.len() > window + 1 {
                    self.recent.pop_front();
                }
                if self.next >= self.settle.min_transient && self.recent.len() == window + 1 {
                    let points: Vec<[f64; N]> = self.recent.iter().copied().collect();
                    let test = detect_period(&points, 0.0, self.period, &[], self.opts);
                    if test.label == crate::analysis::MotionLabel::Periodic {
                        self.settled_at = Some(self.next);
                    }
                }
            }
            self.next += 1;
        }
    }

    fn stop_requested(&self) -> bool {
        self.settled_at.is_some()
    }
}

/// Integrates the transient of a periodically forced system: up to `max_periods` forcing
/// periods of length `period` from the solver's current time `t0`, ending early once the
/// motion has settled by the rule of [`SettleOptions`] (never when `settle` is `None`:
/// then it is one plain call of [`Solver::integrate_to`]). Returns the number P of periods
/// used. When the transient ended early, the solver stands at the end of the step in which
/// the rule held, at or before `t0 + P·period`; a recording that starts at `t0 + P·period`
/// sees none of the transient.
///
/// Generic over the system, so that any command that runs a transient before sampling (a
/// sweep point, a map) uses the same rule.
pub fn run_transient<S: PiecewiseSmooth<N>, const N: usize>(
    solver: &mut Solver<'_, S, N>,
    period: f64,
    max_periods: u64,
    settle: Option<SettleOptions>,
    periodicity: PeriodicityOptions,
) -> Result<u64, IntegrationError> {
    let t0 = solver.time();
    let t_full = t0 + max_periods as f64 * period;
    let Some(settle) = settle else {
        solver.integrate_to(t_full, &mut ())?;
        return Ok(max_periods);
    };
    settle.validate()?;
    let mut watch = SettleWatch::new(t0, solver.state(), period, max_periods, settle, periodicity);
    solver.integrate_to(t_full, &mut watch)?;
    Ok(match watch.settled_at() {
        Some(_) => watch.periods_to(solver.time()).min(max_periods),
        None => max_periods,
    })
}

/// Two observers fed the same trajectory; the second one's stop request is ignored.
struct Both<'a, A, B>(&'a mut A, &'a mut B);

impl<const N: usize, M, A, B> crate::integrate::Observer<N, M> for Both<'_, A, B>
where
    A: crate::integrate::Observer<N, M>,
    B: crate::integrate::Observer<N, M>,
{
    fn on_segment(&mut self, seg: &crate::integrate::Segment<'_, N, M>) {
        self.0.on_segment(seg);
        self.1.on_segment(seg);
    }
    fn on_crossing(&mut self, c: &crate::integrate::Crossing<N, M>) -> crate::integrate::Flow {
        let a = self.0.on_crossing(c);
        let b = self.1.on_crossing(c);
        if a == crate::integrate::Flow::Stop || b == crate::integrate::Flow::Stop {
            crate::integrate::Flow::Stop
        } else {
            crate::integrate::Flow::Continue
        }
    }
    fn stop_requested(&self) -> bool {
        self.0.stop_requested()
    }
}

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
        let blame_length = || {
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
                blame_length()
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
    simulate_with(spec, None)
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
    simulate_with(spec, Some(request))
}

fn simulate_with(
    spec: &RunSpec,
    trajectory: Option<TrajectoryRequest>,
) -> Result<RunOutput, IntegrationError> {
    let sys = spec.validate()?;
    let period = spec.params.forcing_period();
    let mut solver = Solver::new(&sys, 0.0, spec.initial, spec.solver)?;
    let strobe_phase = match spec.section {
        SectionSpec::Strobe { phase } => phase,
        _ => spec.params.tau,
    };
    if let Some(plane) = plane_of(&spec.section) {
        solver.watch(plane)?;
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
            solver.integrate_to(full_end, &mut rec)?;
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
            solver.integrate_to(full_end, &mut Both(&mut watch, &mut rec))?;
            match watch.settled_at() {
                None => spec.transient_periods,
                Some(_) => {
                    let used = watch.periods_to(solver.time());
                    rec = recorder(used as f64 * period);
                    let end = (used + spec.record_periods) as f64 * period;
                    solver.integrate_to(end, &mut rec)?;
                    used
                }
            }
        }
    };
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
    Ok(RunOutput {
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
    })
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
