//! One trajectory of the wheel-rail model, from a run specification to its section points,
//! samples, counters and periodicity: what `wheelrail simulate` does.

use crate::analysis::{Periodicity, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError};
use crate::integrate::{Solver, SolverOptions, Stats};
use crate::model::{CONTACT_SURFACE, ContactLaw, ContactMode, WheelRail, WheelRailParams};
use crate::section::{Recorder, SectionPoint, SectionSpec, plane_of};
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

impl RunSpec {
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

/// Runs the transient, then records the requested window.
///
/// ```
/// use wheelrail::run::{RunSpec, simulate};
/// let spec = RunSpec { transient_periods: 20, record_periods: 2, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// assert_eq!(out.strobe.len(), 3);
/// ```
pub fn simulate(spec: &RunSpec) -> Result<RunOutput, IntegrationError> {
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
