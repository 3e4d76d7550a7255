//! The step budget of a run, judged before the run starts.
//!
//! [`RunSpec::check_feasible`] bounds the steps from below by the stability limit of
//! explicit Runge-Kutta methods; that bound is loose where accuracy, not stability, limits
//! the step (a smooth motion at rtol 1e-9 takes tens of steps per period, the bound says
//! about one). A run of 10⁷ periods, or one stiffened by a large contact stiffness, then
//! ran for minutes before failing on `max_steps`. This module measures instead: it
//! integrates the first [`PILOT_PERIODS`] forcing periods of the run itself, with the run's
//! method and tolerances, and extrapolates their steps to the whole run. The pilot's own
//! steps are capped at its share of the budget, so a hopeless run is refused after a
//! fraction [`PILOT_PERIODS`]/N·[`PILOT_MARGIN`] of the work it would have wasted.

use super::{RunSpec, simulate};
use crate::error::{IntegrationError, ParamError};

/// Forcing periods integrated by the pilot run.
pub const PILOT_PERIODS: u64 = 10;

/// The factor by which the extrapolated steps must exceed `max_steps` before a run is
/// refused: the first periods from rest may take more steps per period than the settled
/// motion, so a run is refused only when even half its pilot's rate would not fit.
pub const PILOT_MARGIN: f64 = 2.0;

/// Refuses a run whose first [`PILOT_PERIODS`] periods take steps at a rate that, over the
/// whole run, exceeds `max_steps` by more than [`PILOT_MARGIN`]. Runs of at most
/// `10·PILOT_PERIODS` periods are not judged (they are their own pilot). Any other failure
/// of the pilot is left to the run, which reports it in full.
///
/// ```
/// use wheelrail::run::{RunSpec, budget::check_step_budget};
/// assert!(check_step_budget(&RunSpec::default()).is_ok());
/// // Ten million periods at tens of steps each: far over the 1e8 steps allowed.
/// let long = RunSpec { transient_periods: 10_000_000, ..RunSpec::default() };
/// let err = check_step_budget(&long).unwrap_err();
/// assert_eq!(err.name, "transient");
/// ```
pub fn check_step_budget(spec: &RunSpec) -> Result<(), ParamError> {
    let total = spec.total_periods();
    if total <= (10 * PILOT_PERIODS) as f64 {
        return Ok(());
    }
    let budget = spec.solver.max_steps as f64;
    let share = budget * PILOT_PERIODS as f64 / total * PILOT_MARGIN;
    let cap = share.ceil().min(budget) as u64;
    let mut pilot = *spec;
    pilot.transient_periods = PILOT_PERIODS - 1;
    pilot.record_periods = 1;
    pilot.settle = None;
    pilot.sample_dt = None;
    pilot.solver.max_steps = cap.max(1);
    match simulate(&pilot) {
        Err(IntegrationError::MaxSteps { .. }) => {
            let (name, value) = spec.blame_length();
            Err(ParamError::new(
                name,
                value,
                format!(
                    "the first {PILOT_PERIODS} forcing periods took more than {cap} steps, so \
                     the run of {total:.3e} periods needs more than {:.3e} steps, over \
                     max_steps = {} by more than {PILOT_MARGIN}× (refused before the run): \
                     give fewer periods, a larger `max_steps`, or a looser `rtol`",
                    cap as f64 * total / PILOT_PERIODS as f64,
                    spec.solver.max_steps
                ),
            ))
        }
        _ => Ok(()),
    }
}

/// The steps (accepted and rejected) per forcing period of the first [`PILOT_PERIODS`]
/// periods of `spec` (its start, parameters, method and tolerances): the pilot of
/// [`check_step_budget`], for estimating before it starts what a run, or a study of many
/// runs, costs against another.
///
/// ```
/// use wheelrail::ContactLaw;
/// use wheelrail::run::{RunSpec, budget::pilot_steps_per_period};
/// let one_sided = pilot_steps_per_period(&RunSpec::default()).unwrap();
/// // The rail spring on at all times is stiff: many more steps per period.
/// let always_on = RunSpec { contact: ContactLaw::AlwaysOn, ..RunSpec::default() };
/// assert!(pilot_steps_per_period(&always_on).unwrap() > 5.0 * one_sided);
/// ```
pub fn pilot_steps_per_period(spec: &RunSpec) -> Result<f64, IntegrationError> {
    let mut pilot = *spec;
    pilot.transient_periods = PILOT_PERIODS - 1;
    pilot.record_periods = 1;
    pilot.settle = None;
    pilot.sample_dt = None;
    let out = simulate(&pilot)?;
    Ok((out.stats.accepted_steps + out.stats.rejected_steps) as f64 / PILOT_PERIODS as f64)
}

/// [`check_step_budget`] for the points of a sweep or a map, at the given parameter
/// values (the ends of the range, or a map's corners): the forcing period and the contact's
/// stiffness, which set the steps a period takes, are largest at one end of a range of ω,
/// μk22 or μk3. A point between the ends that still runs over `max_steps` fails alone, with
/// its error in its row, as before. The error says at which point the pilot was refused.
pub fn check_points_budget(
    points: impl IntoIterator<Item = (String, RunSpec)>,
) -> Result<(), ParamError> {
    for (at, spec) in points {
        check_step_budget(&spec).map_err(|e| ParamError {
            rule: format!("{} (the pilot at {at})", e.rule),
            ..e
        })?;
    }
    Ok(())
}
