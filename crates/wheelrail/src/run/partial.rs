//! A run that fails returns what it integrated with the typed error, as scipy's
//! `solve_ivp` returns the partial solution with status −1.
//!
//! The solver leaves its state at the last accepted step when a step fails (a failed
//! attempt never overwrites the state, and the observer has seen every accepted step), so
//! what the recorder holds then is the exact prefix of the run that did not fail: the
//! recorded window up to that step, and the time, state and counters where it stopped.

use super::{RunOutput, RunSpec, TrajectoryRequest, simulate_with};
use crate::error::IntegrationError;

/// A failed run: the typed error and, when it failed after its start, the output up to its
/// last accepted step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct RunFailure {
    /// Why the run stopped.
    pub error: IntegrationError,
    /// What it recorded before: the section points, samples and impacts of the recorded
    /// window up to the failing step (empty when it failed in the transient), with
    /// `final_time`, `final_state` and `stats` at the last accepted step. `None` when the
    /// run failed before its first step (bad input).
    pub partial: Option<Box<RunOutput>>,
}

impl RunFailure {
    /// A failure before the first step: nothing was integrated.
    pub(crate) fn before_start(error: impl Into<IntegrationError>) -> RunFailure {
        RunFailure {
            error: error.into(),
            partial: None,
        }
    }

    /// A failure after the start, with what was recorded.
    pub(crate) fn with_partial(error: IntegrationError, partial: RunOutput) -> RunFailure {
        RunFailure {
            error,
            partial: Some(Box::new(partial)),
        }
    }
}

/// [`super::simulate`] (with the trajectory of [`super::simulate_with_trajectory`] when
/// `trajectory` is given), returning on failure the partial output with the typed error.
/// A run that does not fail is the same, bit for bit, as [`super::simulate`]'s.
///
/// ```
/// use wheelrail::IntegrationError;
/// use wheelrail::run::{RunSpec, simulate_partial};
/// let mut spec = RunSpec { transient_periods: 5, record_periods: 40, ..RunSpec::default() };
/// spec.sample_dt = Some(spec.default_sample_dt());
/// spec.solver.max_steps = 2_000;
/// let failure = simulate_partial(&spec, None).unwrap_err();
/// assert!(matches!(failure.error, IntegrationError::MaxSteps { .. }));
/// let partial = failure.partial.unwrap();
/// // It stopped inside the recorded window, with the samples up to there.
/// assert!(partial.final_time > partial.record_start && !partial.samples.is_empty());
/// ```
pub fn simulate_partial(
    spec: &RunSpec,
    trajectory: Option<TrajectoryRequest>,
) -> Result<RunOutput, RunFailure> {
    if let Some(r) = trajectory {
        crate::error::check_positive("trajectory dt", r.dt).map_err(RunFailure::before_start)?;
    }
    simulate_with(spec, trajectory, &|| false)
        .map(|out| out.expect("a run never cancelled finishes"))
}
