//! The analyses `wheelrail simulate` attaches to one run, as library functions so that every
//! front end (the CLI, the Python package) computes them the same way: the amplitude spectra
//! of the four coordinates ([`crate::analysis::state_spectra`], re-exported here), the largest
//! Lyapunov exponent or the whole spectrum of the motion the run ended on, and the 0-1 test.

use crate::analysis::lyapunov::{LyapunovEstimate, LyapunovOptions};
use crate::analysis::lyapunov_spectrum::{
    LyapunovSpectrum, SPECTRUM_ERROR_CONTROL, SpectrumOptions as LyapunovSpectrumOptions,
    lyapunov_spectrum,
};
use crate::analysis::zero_one::{ZeroOne, ZeroOneOptions, zero_one_test};
use crate::error::{IntegrationError, ParamError};
use crate::model::WheelRail;
use crate::run::{RunOutput, RunSpec};
use crate::tangent::TangentErrorControl;

pub use crate::analysis::state_spectra::{StateSpectra, state_spectra};

/// Settling intervals (forcing periods) of [`lyapunov_after_run`] and
/// [`lyapunov_spectrum_after_run`] before averaging starts: the library's one default.
pub const LYAPUNOV_SETTLE_PERIODS: u64 = crate::analysis::lyapunov::DEFAULT_SETTLE_INTERVALS;

/// The largest Lyapunov exponent of the motion from the end of `out` (the run of `spec`),
/// averaged over `periods` forcing periods (at least 2) after
/// [`LYAPUNOV_SETTLE_PERIODS`], renormalised every period, with separation `d0`.
///
/// A run ends after a whole number of forcing periods, so the estimate restarts at t = 0
/// from the final state with the same forcing phase.
///
/// ```
/// use wheelrail::analysis::run_summary::lyapunov_after_run;
/// use wheelrail::run::{RunSpec, simulate};
/// let spec = RunSpec { transient_periods: 300, record_periods: 5, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// // The paper preset at ω = 1.15 is a stable 1/1 orbit: λ1 < 0.
/// let l = lyapunov_after_run(&spec, &out, 40, 1e-6).unwrap();
/// assert!(l.exponent < 0.0);
/// ```
pub fn lyapunov_after_run(
    spec: &RunSpec,
    out: &RunOutput,
    periods: u64,
    d0: f64,
) -> Result<LyapunovEstimate, IntegrationError> {
    let opts = LyapunovOptions {
        d0,
        ..LyapunovOptions::every_period(out.period, periods)
    };
    crate::run::largest_exponent_with(spec, out, opts)
}

/// The Lyapunov spectrum of the motion from the end of `out` (the run of `spec`), over
/// `periods` forcing periods (at least 2) after [`LYAPUNOV_SETTLE_PERIODS`], with the
/// tangent vectors re-orthonormalised every forcing period (see
/// [`crate::analysis::lyapunov_spectrum`]).
///
/// ```
/// use wheelrail::analysis::run_summary::lyapunov_spectrum_after_run;
/// use wheelrail::run::{RunSpec, simulate};
/// let spec = RunSpec { transient_periods: 300, record_periods: 5, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// let s = lyapunov_spectrum_after_run(&spec, &out, 40).unwrap();
/// // A stable periodic orbit: every exponent is negative, and they sum to the Liouville rate.
/// assert!(s.exponents[0] < 0.0);
/// assert!((s.sum() - s.liouville_sum()).abs() < 1e-8);
/// ```
pub fn lyapunov_spectrum_after_run(
    spec: &RunSpec,
    out: &RunOutput,
    periods: u64,
) -> Result<LyapunovSpectrum, IntegrationError> {
    lyapunov_spectrum_after_run_with(spec, out, periods, SPECTRUM_ERROR_CONTROL)
}

/// [`lyapunov_spectrum_after_run`] with the step control of the tangent dynamics chosen:
/// [`TangentErrorControl::Full`] (the default) or the cheaper
/// [`TangentErrorControl::StateOnly`], whose exponents can be wrong once the motion
/// settles (see [`crate::analysis::lyapunov_spectrum`]).
///
/// ```
/// use wheelrail::analysis::run_summary::lyapunov_spectrum_after_run_with;
/// use wheelrail::run::{RunSpec, simulate};
/// use wheelrail::tangent::TangentErrorControl;
/// let spec = RunSpec { transient_periods: 300, record_periods: 5, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// let s = lyapunov_spectrum_after_run_with(&spec, &out, 20, TangentErrorControl::StateOnly).unwrap();
/// assert!((s.sum() - s.liouville_sum()).abs() < 1e-8);
/// ```
pub fn lyapunov_spectrum_after_run_with(
    spec: &RunSpec,
    out: &RunOutput,
    periods: u64,
    error_control: TangentErrorControl,
) -> Result<LyapunovSpectrum, IntegrationError> {
    let sys = WheelRail::new(spec.params, spec.contact)?;
    let mut opts =
        LyapunovSpectrumOptions::new(out.period, periods.max(2), LYAPUNOV_SETTLE_PERIODS);
    opts.tangent.error_control = error_control;
    lyapunov_spectrum(&sys, 0.0, out.final_state, spec.solver, &opts)
}

/// The 0-1 test for chaos on the stroboscopic x1 of a run's recorded window (one sample per
/// forcing period); it needs at least 100 recorded periods.
///
/// ```
/// use wheelrail::analysis::run_summary::zero_one_of_run;
/// use wheelrail::run::{RunSpec, simulate};
/// let spec = RunSpec { transient_periods: 300, record_periods: 200, ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// // A periodic motion: K ≈ 0.
/// assert!(zero_one_of_run(&out).unwrap().k.abs() < 0.1);
/// ```
pub fn zero_one_of_run(out: &RunOutput) -> Result<ZeroOne, ParamError> {
    let series: Vec<f64> = out.strobe.iter().map(|p| p.state[0]).collect();
    zero_one_test(&series, &ZeroOneOptions::default())
}
