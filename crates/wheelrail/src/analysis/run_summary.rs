//! The analyses `wheelrail simulate` attaches to one run, as library functions so that every
//! front end (the CLI, the Python package) computes them the same way: the amplitude spectra
//! of the four coordinates with the peaks and base frequencies of x1, the largest Lyapunov
//! exponent or the whole spectrum of the motion the run ended on, and the 0-1 test.

use crate::analysis::lyapunov::{LyapunovEstimate, LyapunovOptions, largest_exponent};
use crate::analysis::lyapunov_spectrum::{
    LyapunovSpectrum, SpectrumOptions as LyapunovSpectrumOptions, lyapunov_spectrum,
};
use crate::analysis::spectrum::{
    FrequencyBasis, FrequencyBasisOptions, MIN_SAMPLES, Peak, PeakOptions, Spectrum,
    SpectrumOptions, amplitude_spectrum, base_frequencies, find_peaks,
};
use crate::analysis::zero_one::{ZeroOne, ZeroOneOptions, zero_one_test};
use crate::error::{IntegrationError, ParamError};
use crate::model::WheelRail;
use crate::run::{RunOutput, RunSpec};
use crate::tangent::TangentOptions;

/// Spectra of the four coordinates of a run's time samples, with the peaks and base
/// frequencies of x1.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpectra {
    /// One spectrum per coordinate x1, x1', x2, x2' (default [`SpectrumOptions`]: Hann
    /// window, mean removed).
    pub coords: Vec<Spectrum>,
    /// Peaks of the x1 spectrum (default [`PeakOptions`]).
    pub peaks: Vec<Peak>,
    /// Base frequencies of the x1 spectrum ([`FrequencyBasisOptions::for_spectrum`]).
    pub basis: FrequencyBasis,
}

/// Spectra of uniform samples `(t, state)` taken every `dt`; `None` with fewer than
/// [`MIN_SAMPLES`] samples.
///
/// ```
/// use wheelrail::analysis::run_summary::state_spectra;
/// // x1 = sin(2t): the x1 spectrum peaks at angular frequency 2 with amplitude 1.
/// let dt = 0.05;
/// let samples: Vec<(f64, [f64; 4])> = (0..2000)
///     .map(|k| { let t = k as f64 * dt; (t, [(2.0 * t).sin(), 0.0, 0.0, 0.0]) })
///     .collect();
/// let s = state_spectra(&samples, dt).unwrap().unwrap();
/// assert!((s.peaks[0].omega - 2.0).abs() < 1e-3);
/// assert!((s.peaks[0].amplitude - 1.0).abs() < 1e-2);
/// assert!(state_spectra(&samples[..3], dt).unwrap().is_none());
/// ```
pub fn state_spectra(
    samples: &[(f64, [f64; 4])],
    dt: f64,
) -> Result<Option<StateSpectra>, ParamError> {
    if samples.len() < MIN_SAMPLES {
        return Ok(None);
    }
    let opts = SpectrumOptions::default();
    let mut coords = Vec::with_capacity(4);
    for c in 0..4 {
        let x: Vec<f64> = samples.iter().map(|(_, y)| y[c]).collect();
        coords.push(amplitude_spectrum(&x, dt, &opts)?);
    }
    let peaks = find_peaks(&coords[0], &PeakOptions::default());
    let basis = base_frequencies(&peaks, &FrequencyBasisOptions::for_spectrum(&coords[0]));
    Ok(Some(StateSpectra {
        coords,
        peaks,
        basis,
    }))
}

/// Settling intervals (forcing periods) of [`lyapunov_after_run`] before averaging starts.
pub const LYAPUNOV_SETTLE_PERIODS: u64 = 20;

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
    let sys = WheelRail::new(spec.params, spec.contact)?;
    let opts = LyapunovOptions {
        d0,
        interval: out.period,
        intervals: periods.max(2),
        settle_intervals: LYAPUNOV_SETTLE_PERIODS,
    };
    largest_exponent(&sys, 0.0, out.final_state, spec.solver, opts)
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
    let sys = WheelRail::new(spec.params, spec.contact)?;
    let opts = LyapunovSpectrumOptions {
        interval: out.period,
        intervals: periods.max(2),
        settle_intervals: LYAPUNOV_SETTLE_PERIODS,
        tangent: TangentOptions::default(),
    };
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
