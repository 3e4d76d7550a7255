//! One trajectory of the wheel-rail model, from a run specification to its section points,
//! samples, counters and periodicity: what `wheelrail simulate` does.

use crate::analysis::lyapunov::{LyapunovEstimate, LyapunovOptions, largest_exponent};
use crate::analysis::{Periodicity, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError};
use crate::integrate::{Solver, SolverOptions, Stats};
use crate::model::{CONTACT_SURFACE, ContactLaw, ContactMode, WheelRail, WheelRailParams};
use crate::section::{
    PlaneDirection, Recorder, SectionPoint, SectionSpec, TrajectorySample, plane_of,
};
use serde::Serialize;

/// Everything that defines one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
        if self.record_periods == 0 {
            return Err(ParamError::new(
                "record",
                0.0,
                "must be >= 1 forcing period",
            ));
        }
        if let Some(dt) = self.sample_dt {
            crate::error::check_positive("dt", dt)?;
            let n = self.record_periods as f64 * self.params.forcing_period() / dt;
            if n > 5e7 {
                return Err(ParamError::new(
                    "dt",
                    dt,
                    format!("gives {n:.3e} samples; at most 5e7 are allowed"),
                ));
            }
        }
        crate::error::check_positive("periodicity tolerance", self.periodicity.tol)?;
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
    let record_start = spec.transient_periods as f64 * period;
    let t_end = record_start + spec.record_periods as f64 * period;
    let mut solver = Solver::new(&sys, 0.0, spec.initial, spec.solver)?;
    let strobe_phase = match spec.section {
        SectionSpec::Strobe { phase } => phase,
        _ => spec.params.tau,
    };
    let mut rec = Recorder::<4, ContactMode>::new(spec.params.omega, spec.params.tau, record_start)
        .with_impacts(CONTACT_SURFACE)
        .with_strobe_phase(strobe_phase)
        .with_contact_mode(ContactMode::Contact);
    if let Some(plane) = plane_of(&spec.section) {
        solver.watch(plane)?;
        let dir = match spec.section {
            SectionSpec::Plane { direction, .. } => direction,
            _ => PlaneDirection::Both,
        };
        rec = rec.with_plane(dir);
    }
    if let Some(dt) = spec.sample_dt {
        rec = rec.with_samples(dt);
    }
    if let Some(r) = trajectory {
        let from = t_end - r.last_periods.min(spec.record_periods) as f64 * period;
        rec = rec.with_trajectory(from, r.dt);
    }
    solver.integrate_to(t_end, &mut rec)?;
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
