//! The spectra of a run: one amplitude spectrum per state coordinate of the uniform time
//! samples, with the peaks and the base frequencies of the first coordinate (x1 for the
//! wheel-rail model), as `wheelrail simulate` writes them and the paper's frequency-domain
//! diagrams show them.

use crate::analysis::frequency::{FrequencyContent, FrequencyOptions, frequency_content};
use crate::analysis::spectrum::{
    FrequencyBasis, FrequencyBasisOptions, MIN_SAMPLES, Peak, PeakOptions, Spectrum,
    SpectrumOptions, amplitude_spectrum, base_frequencies, find_peaks,
};
use crate::error::ParamError;
use serde::Serialize;

/// The spectra of the state coordinates of uniform samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSpectra {
    /// One spectrum per state coordinate, in state order.
    pub coords: Vec<Spectrum>,
    /// Peaks of the first coordinate's spectrum.
    pub peaks: Vec<Peak>,
    /// Base frequencies of the first coordinate's spectrum.
    pub basis: FrequencyBasis,
}

impl StateSpectra {
    /// The first coordinate's spectrum as (ω, amplitude) and its `peaks` strongest peaks as
    /// (ω, amplitude), for plotting.
    pub fn first_plot_data(&self, peaks: usize) -> (Vec<f64>, Vec<f64>, Vec<(f64, f64)>) {
        (
            self.coords[0].omega.clone(),
            self.coords[0].amplitude.clone(),
            self.peaks
                .iter()
                .take(peaks)
                .map(|k| (k.omega, k.amplitude))
                .collect(),
        )
    }
}

/// The spectra of `samples` (time, state), spaced `dt` apart, with the default options (Hann
/// window, mean removed); `None` with fewer than [`MIN_SAMPLES`] samples.
///
/// ```
/// use wheelrail_core::analysis::state_spectra::state_spectra;
/// let dt = 0.05;
/// let samples: Vec<(f64, [f64; 2])> = (0..4096)
///     .map(|k| { let t = k as f64 * dt; (t, [(1.1 * t).sin(), 0.0]) })
///     .collect();
/// let s = state_spectra(&samples, dt).unwrap().unwrap();
/// assert!((s.peaks[0].omega - 1.1).abs() < 1e-3);
/// assert!(state_spectra(&samples[..4], dt).unwrap().is_none());
/// ```
pub fn state_spectra<const N: usize>(
    samples: &[(f64, [f64; N])],
    dt: f64,
) -> Result<Option<StateSpectra>, ParamError> {
    if samples.len() < MIN_SAMPLES || N == 0 {
        return Ok(None);
    }
    let opts = SpectrumOptions::default();
    let mut coords = Vec::with_capacity(N);
    for c in 0..N {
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

/// The measured frequency content of the first coordinate of `samples` (x1 for the
/// wheel-rail model), spaced `dt` apart, with the forcing frequency `forcing` as the first
/// base ([`crate::analysis::frequency`], default options); `None` with fewer than
/// 2 × [`crate::analysis::frequency::MIN_SAMPLES`] samples (the record and its halves).
///
/// ```
/// use wheelrail_core::analysis::frequency::FrequencyVerdict;
/// use wheelrail_core::analysis::state_spectra::first_frequency_content;
/// let dt = 0.05;
/// let samples: Vec<(f64, [f64; 2])> = (0..8192)
///     .map(|k| { let t = k as f64 * dt; (t, [(1.1 * t).sin() + 0.2 * (2.2 * t).cos(), 0.0]) })
///     .collect();
/// let c = first_frequency_content(&samples, dt, Some(1.1)).unwrap().unwrap();
/// assert_eq!(c.verdict, FrequencyVerdict::Frequencies { count: 1 });
/// assert!(first_frequency_content(&samples[..10], dt, Some(1.1)).unwrap().is_none());
/// ```
pub fn first_frequency_content<const N: usize>(
    samples: &[(f64, [f64; N])],
    dt: f64,
    forcing: Option<f64>,
) -> Result<Option<FrequencyContent>, ParamError> {
    if samples.len() < 2 * crate::analysis::frequency::MIN_SAMPLES || N == 0 {
        return Ok(None);
    }
    let x: Vec<f64> = samples.iter().map(|(_, y)| y[0]).collect();
    frequency_content(&x, dt, forcing, &FrequencyOptions::default()).map(Some)
}
