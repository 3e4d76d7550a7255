//! Amplitude spectra of a sampled coordinate, their peaks, and the base frequencies of a
//! periodic or quasi-periodic motion.
//!
//! The paper tells periodic, two-frequency and three-frequency quasi-periodic motion apart by
//! the amplitude spectrum ("frequency domain diagram") of a coordinate after the transient:
//! periodic motion shows the forcing frequency ω and its harmonics (and, for an n-periodic
//! motion, the subharmonics ω/n); a k-frequency quasi-periodic motion shows k incommensurate
//! base frequencies ω1 … ωk and their combination frequencies Σ mᵢωᵢ. This module computes
//! that spectrum ([`amplitude_spectrum`]), picks its peaks ([`find_peaks`]) and sorts the
//! peaks into base frequencies and combinations ([`base_frequencies`]).
//!
//! Time in the model is dimensionless and the forcing is sin(ωt + τ), so the frequency axis
//! is ANGULAR frequency, radians per unit of dimensionless time: the forcing appears at ω
//! itself.

use crate::error::{ParamError, check_positive};
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fewest samples [`amplitude_spectrum`] accepts.
pub const MIN_SAMPLES: usize = 8;

/// Most base frequencies [`base_frequencies`] looks for; a larger
/// [`FrequencyBasisOptions::max_bases`] is treated as this.
pub const MAX_BASES: usize = 4;

/// Default combination tolerance of [`FrequencyBasisOptions::for_spectrum`], in units of the
/// bin spacing `d_omega`.
pub const TOL_BINS: f64 = 1.5;

/// Data window applied before the transform (Harris 1978, "On the use of windows for
/// harmonic analysis with the discrete Fourier transform", Proc. IEEE 66(1):51–83).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// Periodic ("DFT-even") Hann window w_n = ½ − ½·cos(2πn/N), n = 0 … N−1: coherent gain
    /// ½, highest side lobe −31.5 dB, side lobes falling 18 dB per octave, scalloping loss
    /// 1.42 dB (15.1 %) for a tone half-way between two bins (Harris 1978, Table I).
    #[default]
    Hann,
    /// No window (w_n = 1): coherent gain 1, side lobes −13 dB falling 6 dB per octave,
    /// scalloping loss 3.92 dB (36.3 %). Exact only for tones on a bin.
    Rectangular,
}

impl Window {
    /// `hann` or `rectangular`.
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rectangular => "rectangular",
        }
    }

    /// The `n` weights w_0 … w_{n−1} of the window.
    ///
    /// ```
    /// use wheelrail_core::analysis::spectrum::Window;
    /// let w = Window::Hann.weights(8);
    /// assert_eq!(w[0], 0.0);
    /// assert!((w[4] - 1.0).abs() < 1e-15);
    /// assert!((w.iter().sum::<f64>() - 4.0).abs() < 1e-12); // coherent gain 1/2
    /// ```
    pub fn weights(self, n: usize) -> Vec<f64> {
        match self {
            Window::Hann => (0..n)
                .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
                .collect(),
            Window::Rectangular => vec![1.0; n],
        }
    }
}

/// Options of [`amplitude_spectrum`].
///
/// There is no zero-padding: the transform length is the number of samples, whatever it is
/// (realfft/RustFFT transform any length in O(N log N)). Padding would only interpolate the
/// spectrum between bins, which the peak estimator of [`find_peaks`] already does exactly
/// for an isolated tone, and it would break the on-bin amplitude statement of
/// [`amplitude_spectrum`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectrumOptions {
    /// The data window (default Hann).
    pub window: Window,
    /// Subtract the arithmetic mean of the samples before windowing (default true), so that
    /// the offset of the coordinate does not leak into the lowest bins.
    pub remove_mean: bool,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        SpectrumOptions {
            window: Window::Hann,
            remove_mean: true,
        }
    }
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrum {
    /// Angular frequencies ω_k = 2πk/(N·dt), k = 0 … ⌊N/2⌋ (rad per unit time).
    pub omega: Vec<f64>,
    /// Amplitudes at `omega`, normalised as stated at [`amplitude_spectrum`].
    pub amplitude: Vec<f64>,
    /// Bin spacing 2π/(N·dt), which is also the resolution: tones closer than about two bins
    /// (Hann) are not told apart.
    pub d_omega: f64,
    /// The window used.
    pub window: Window,
    /// Transform length N: the number of samples.
    pub len: usize,
}

/// Checks the input, removes the mean and applies the window: returns the windowed samples
/// and the sum of the window weights.
fn prepare(
    samples: &[f64],
    dt: f64,
    opts: &SpectrumOptions,
) -> Result<(Vec<f64>, f64), ParamError> {
    check_positive("dt", dt)?;
    let n = samples.len();
    if n < MIN_SAMPLES {
        return Err(ParamError::new(
            "samples.len()",
            n as f64,
            format!("must be >= {MIN_SAMPLES}: too few samples for a spectrum"),
        ));
    }
    for (i, &v) in samples.iter().enumerate() {
        if !v.is_finite() {
            return Err(ParamError::new(
                format!("samples[{i}]"),
                v,
                "must be a finite number",
            ));
        }
    }
    let mean = if opts.remove_mean {
        samples.iter().sum::<f64>() / n as f64
    } else {
        0.0
    };
    let w = opts.window.weights(n);
    let sum_w: f64 = w.iter().sum();
    let windowed = samples
        .iter()
        .zip(&w)
        .map(|(x, wi)| (x - mean) * wi)
        .collect();
    Ok((windowed, sum_w))
}

/// Turns the moduli |X_k| of the transform into the normalised one-sided spectrum.
fn finish(moduli: Vec<f64>, n: usize, dt: f64, sum_w: f64, window: Window) -> Spectrum {
    let d_omega = 2.0 * PI / (n as f64 * dt);
    let amplitude = moduli
        .iter()
        .enumerate()
        .map(|(k, m)| {
            // DC and (even N) Nyquist have no mirror image in the negative frequencies.
            let one_sided = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            one_sided * m / sum_w
        })
        .collect();
    Spectrum {
        omega: (0..moduli.len()).map(|k| k as f64 * d_omega).collect(),
        amplitude,
        d_omega,
        window,
        len: n,
    }
}

/// One-sided amplitude spectrum of the real signal `samples`, sampled uniformly with step
/// `dt`, by a real-input FFT (realfft).
///
/// Normalisation: with w_n the window and X_k = Σ_n w_n (x_n − x̄) e^{−2πikn/N} (x̄ = 0 when
/// `remove_mean` is false), the amplitude is |X_k| / Σ_n w_n at k = 0 and, for even N, at
/// the Nyquist bin k = N/2, and 2·|X_k| / Σ_n w_n at every other bin. Dividing by Σ w (N
/// times the window's coherent gain, Harris 1978) makes a pure sinusoid A·sin(ω0·t + φ)
/// sampled over an integer number m of cycles (ω0 = 2πm/(N·dt), 1 ≤ m < N/2, and for the
/// Hann window also m ≠ (N−1)/2) show a peak of height exactly A at ω0 with either window;
/// a constant c shows c at ω = 0 (mean kept), and A·cos(πt/dt) shows A at Nyquist. A tone
/// between two bins is lower on the grid by the scalloping loss (Hann at most 15.1 %,
/// rectangular 36.3 %); [`find_peaks`] corrects for it.
///
/// Errors: `dt` not finite or not > 0; fewer than [`MIN_SAMPLES`] samples; a non-finite
/// sample (the error names its index, e.g. `samples[17]`).
///
/// ```
/// use wheelrail_core::analysis::spectrum::{SpectrumOptions, amplitude_spectrum};
/// // 0.7·sin(ω0 t) with exactly 20 cycles in 1000 samples.
/// let (n, dt) = (1000, 0.05);
/// let omega0 = 2.0 * std::f64::consts::PI * 20.0 / (n as f64 * dt);
/// let x: Vec<f64> = (0..n).map(|i| 0.7 * (omega0 * i as f64 * dt + 0.3).sin()).collect();
/// let s = amplitude_spectrum(&x, dt, &SpectrumOptions::default()).unwrap();
/// assert!((s.omega[20] - omega0).abs() < 1e-12);
/// assert!((s.amplitude[20] - 0.7).abs() < 1e-12);
/// ```
pub fn amplitude_spectrum(
    samples: &[f64],
    dt: f64,
    opts: &SpectrumOptions,
) -> Result<Spectrum, ParamError> {
    let (mut windowed, sum_w) = prepare(samples, dt, opts)?;
    let n = windowed.len();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut out = fft.make_output_vec();
    fft.process(&mut windowed, &mut out)
        .expect("buffers have the lengths of the plan");
    let moduli = out.iter().map(|c| c.norm()).collect();
    Ok(finish(moduli, n, dt, sum_w, opts.window))
}

/// The same spectrum as [`amplitude_spectrum`], by the direct O(N²) sum
/// X_k = Σ_n y_n e^{−2πikn/N} (the phase reduced exactly as (k·n mod N)/N before the
/// cosine and sine): slow and obviously correct, kept as the test oracle of the fast path
/// (as RustFFT keeps a naive DFT for each of its algorithms). Not for long records.
///
/// ```
/// use wheelrail_core::analysis::spectrum::{SpectrumOptions, amplitude_spectrum, direct_dft_amplitude};
/// let x: Vec<f64> = (0..30).map(|i| (0.37 * i as f64).sin() + 0.1 * i as f64).collect();
/// let opts = SpectrumOptions::default();
/// let fast = amplitude_spectrum(&x, 0.1, &opts).unwrap();
/// let slow = direct_dft_amplitude(&x, 0.1, &opts).unwrap();
/// for (a, b) in fast.amplitude.iter().zip(&slow.amplitude) {
///     assert!((a - b).abs() < 1e-12);
/// }
/// ```
pub fn direct_dft_amplitude(
    samples: &[f64],
    dt: f64,
    opts: &SpectrumOptions,
) -> Result<Spectrum, ParamError> {
    let (windowed, sum_w) = prepare(samples, dt, opts)?;
    let n = windowed.len();
    let moduli = (0..=n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, y) in windowed.iter().enumerate() {
                let phase = 2.0 * PI * ((k * j) % n) as f64 / n as f64;
                re += y * phase.cos();
                im -= y * phase.sin();
            }
            re.hypot(im)
        })
        .collect();
    Ok(finish(moduli, n, dt, sum_w, opts.window))
}

/// Options of [`find_peaks`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeakOptions {
    /// Peaks lower than this fraction of the highest peak are dropped (default 1e-3, −60 dB;
    /// the Hann leakage of a tone is below that beyond about 7 bins from it).
    pub min_relative_amplitude: f64,
    /// Two peaks closer than this many bins are merged into the higher one (default 3: a
    /// weaker maximum within the Hann main lobe, half-width 2 bins, of a stronger one is not
    /// resolved).
    pub min_separation_bins: usize,
    /// Most peaks returned (default 32).
    pub max_peaks: usize,
}

impl Default for PeakOptions {
    fn default() -> Self {
        PeakOptions {
            min_relative_amplitude: 1e-3,
            min_separation_bins: 3,
            max_peaks: 32,
        }
    }
}

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Interpolated angular frequency of the peak.
    pub omega: f64,
    /// Interpolated amplitude (the scalloping loss corrected).
    pub amplitude: f64,
    /// The bin of the local maximum.
    pub bin: usize,
}

/// sin(πx)/(πx).
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}

/// Offset (in bins, within ±½) and amplitude of the tone behind the local maximum at bin `k`,
/// from the ratio α of the larger neighbour to the maximum. For a single tone at offset δ
/// from bin k, the large-N window kernels give α = (1 + δ)/(2 − δ) for Hann (Grandke 1983,
/// "Interpolation algorithms for discrete Fourier transforms of weighted signals", IEEE
/// Trans. Instrum. Meas. 32(2):350–355) and α = δ/(1 − δ) for the rectangular window (Rife &
/// Vincent 1970, Bell Syst. Tech. J. 49:197–228); inverted below. Both are exact for an
/// isolated tone up to O(1/N²) and the leakage of the other tones. Parabolic interpolation
/// of ln|X| (Smith & Serra 1987, PARSHL) would leave a bias of up to 0.016 bin and 3.8 % in
/// amplitude for Hann, and fails for the rectangular window.
fn refine(a: &[f64], k: usize, window: Window) -> (f64, f64) {
    let (side, alpha) = if a[k + 1] >= a[k - 1] {
        (1.0, a[k + 1] / a[k])
    } else {
        (-1.0, a[k - 1] / a[k])
    };
    let (delta, gain) = match window {
        Window::Hann => {
            let d = ((2.0 * alpha - 1.0) / (alpha + 1.0)).clamp(0.0, 0.5);
            (d, sinc(d) / (1.0 - d * d))
        }
        Window::Rectangular => {
            let d = (alpha / (1.0 + alpha)).clamp(0.0, 0.5);
            (d, sinc(d))
        }
    };
    (side * delta, a[k] / gain)
}

/// Peaks of `spectrum`: the local maxima (a_k > a_{k−1} and a_k ≥ a_{k+1}; the DC bin and
/// the last bin are never peaks), each refined to the frequency and amplitude of the tone
/// behind it by the two-bin ratio estimator of the window (Grandke 1983 for Hann, Rife &
/// Vincent 1970 for the rectangular window), those below
/// [`PeakOptions::min_relative_amplitude`] times the highest dropped, those within
/// [`PeakOptions::min_separation_bins`] of a higher one dropped, sorted by decreasing
/// amplitude, at most [`PeakOptions::max_peaks`].
///
/// ```
/// use wheelrail_core::analysis::spectrum::{PeakOptions, SpectrumOptions, amplitude_spectrum, find_peaks};
/// let dt = 0.2;
/// let x: Vec<f64> = (0..8192)
///     .map(|i| { let t = i as f64 * dt; 1.0 * (1.15 * t).sin() + 0.3 * (2.3 * t + 0.4).sin() })
///     .collect();
/// let s = amplitude_spectrum(&x, dt, &SpectrumOptions::default()).unwrap();
/// let peaks = find_peaks(&s, &PeakOptions::default());
/// assert!((peaks[0].omega - 1.15).abs() < 1e-3 * s.d_omega);
/// assert!((peaks[0].amplitude - 1.0).abs() < 1e-3);
/// assert!((peaks[1].omega - 2.3).abs() < 1e-3 * s.d_omega);
/// assert!((peaks[1].amplitude - 0.3).abs() < 1e-3);
/// ```
pub fn find_peaks(spectrum: &Spectrum, opts: &PeakOptions) -> Vec<Peak> {
    let a = &spectrum.amplitude;
    if a.len() < 3 {
        return Vec::new();
    }
    let mut candidates: Vec<Peak> = (1..a.len() - 1)
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| {
            let (offset, amplitude) = refine(a, k, spectrum.window);
            Peak {
                omega: (k as f64 + offset) * spectrum.d_omega,
                amplitude,
                bin: k,
            }
        })
        .collect();
    candidates.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    let threshold = match candidates.first() {
        Some(top) => opts.min_relative_amplitude * top.amplitude,
        None => return Vec::new(),
    };
    let mut peaks: Vec<Peak> = Vec::new();
    for c in candidates {
        if peaks.len() >= opts.max_peaks || c.amplitude < threshold {
            break;
        }
        if peaks
            .iter()
            .all(|p| p.bin.abs_diff(c.bin) >= opts.min_separation_bins)
        {
            peaks.push(c);
        }
    }
    peaks
}

/// Options of [`base_frequencies`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrequencyBasisOptions {
    /// Absolute tolerance (rad per unit time) within which a peak matches a combination of
    /// base frequencies, and the uncertainty of each base frequency in the rational test.
    /// [`FrequencyBasisOptions::for_spectrum`] sets it to [`TOL_BINS`] (1.5) bins.
    pub tol: f64,
    /// Highest order Σ|mᵢ| of a combination Σ mᵢωᵢ (default 6). The search costs
    /// (2·max_order + 1)^bases sums per peak.
    pub max_order: u32,
    /// Most base frequencies (default and at most [`MAX_BASES`] = 4).
    pub max_bases: usize,
    /// Largest denominator q of the rationals p/q a frequency ratio is compared with
    /// (default 10).
    pub q_max: u32,
    /// The spectrum is called broadband when more than this fraction of the summed peak
    /// amplitude lies in unexplained peaks (default 0.2).
    pub broadband_fraction: f64,
}

impl FrequencyBasisOptions {
    /// Default options with the combination tolerance `tol` (finite, > 0).
    ///
    /// ```
    /// use wheelrail_core::analysis::spectrum::FrequencyBasisOptions;
    /// assert_eq!(FrequencyBasisOptions::new(1e-3).unwrap().max_order, 6);
    /// assert!(FrequencyBasisOptions::new(-1.0).is_err());
    /// ```
    pub fn new(tol: f64) -> Result<Self, ParamError> {
        check_positive("tol", tol)?;
        Ok(FrequencyBasisOptions {
            tol,
            max_order: 6,
            max_bases: MAX_BASES,
            q_max: 10,
            broadband_fraction: 0.2,
        })
    }

    /// Default options with the tolerance tied to the resolution of `spectrum`:
    /// `tol` = [`TOL_BINS`] · `d_omega`.
    pub fn for_spectrum(spectrum: &Spectrum) -> Self {
        FrequencyBasisOptions {
            tol: TOL_BINS * spectrum.d_omega,
            max_order: 6,
            max_bases: MAX_BASES,
            q_max: 10,
            broadband_fraction: 0.2,
        }
    }
}

/// Heuristic class of a spectrum, read from its base frequencies (see [`base_frequencies`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectralClass {
    /// No peaks at all (e.g. a constant signal).
    NoPeaks,
    /// One independent frequency: every peak is a harmonic or low-order combination of ω1
    /// and of frequencies in low-order rational ratio to it (subharmonics).
    Periodic,
    /// Two incommensurate base frequencies.
    TwoFrequency,
    /// Three incommensurate base frequencies.
    ThreeFrequency,
    /// More than three independent frequencies, or too much amplitude in peaks that no
    /// combination explains: chaotic motion, noise, or a transient not yet died out.
    Broadband,
}

impl SpectralClass {
    /// The name as serialised (`periodic`, `two_frequency`, …).
    pub fn name(self) -> &'static str {
        match self {
            SpectralClass::NoPeaks => "no_peaks",
            SpectralClass::Periodic => "periodic",
            SpectralClass::TwoFrequency => "two_frequency",
            SpectralClass::ThreeFrequency => "three_frequency",
            SpectralClass::Broadband => "broadband",
        }
    }
}

/// A base frequency found by [`base_frequencies`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BaseFrequency {
    /// The frequency ωᵢ (rad per unit time).
    pub omega: f64,
    /// The amplitude of its peak.
    pub amplitude: f64,
    /// ωᵢ/ω1.
    pub ratio: f64,
    /// The rational p/q (q ≤ q_max) matching the ratio with the smallest q, when one lies
    /// within `ratio_tol`; otherwise the closest one. As `[p, q]`.
    pub nearest_rational: [u64; 2],
    /// |ratio − p/q| for `nearest_rational`.
    pub rational_distance: f64,
    /// Uncertainty of the ratio implied by the tolerance: tol·(1 + ratio)/ω1.
    pub ratio_tol: f64,
    /// Whether the ratio is NOT within `ratio_tol` of any p/q with q ≤ q_max. With a finite
    /// record every ratio is rational within the resolution; this only says "not a
    /// low-order rational".
    pub incommensurate: bool,
}

/// A peak as explained by [`base_frequencies`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Component {
    /// Frequency of the peak.
    pub omega: f64,
    /// Amplitude of the peak.
    pub amplitude: f64,
    /// The integers mᵢ with ω ≈ Σ mᵢωᵢ over all the base frequencies found (a base itself
    /// has a unit vector); `None` for a peak left unexplained once `max_bases` bases exist.
    pub combination: Option<Vec<i32>>,
}

/// The result of [`base_frequencies`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyBasis {
    /// Base frequencies ω1, ω2, … in the order found (ω1 is the highest peak).
    pub bases: Vec<BaseFrequency>,
    /// Every peak, by decreasing amplitude, with its combination.
    pub components: Vec<Component>,
    /// Independent frequencies: 1 + the number of bases flagged incommensurate (0 without
    /// peaks).
    pub independent: usize,
    /// Fraction of the summed peak amplitude in unexplained peaks.
    pub unexplained_fraction: f64,
    /// The heuristic class.
    pub class: SpectralClass,
    /// The tolerance used.
    pub tol: f64,
}

/// The lowest-order integer vector m with |Σ|mᵢ| ≤ max_order and |ω − Σ mᵢ·basesᵢ| ≤ tol
/// (ties: the smaller error), or, failing that, a pure harmonic h·basesᵢ of any order h.
fn explain(omega: f64, bases: &[f64], max_order: u32, tol: f64) -> Option<Vec<i32>> {
    let k = bases.len();
    let m_max = max_order as i64;
    let width = 2 * m_max + 1;
    let mut best: Option<(i64, f64, Vec<i32>)> = None;
    for idx in 0..width.pow(k as u32) {
        let m: Vec<i64> = (0..k)
            .map(|i| (idx / width.pow(i as u32)) % width - m_max)
            .collect();
        let order: i64 = m.iter().map(|v| v.abs()).sum();
        if order > m_max {
            continue;
        }
        let value: f64 = m.iter().zip(bases).map(|(&mi, b)| mi as f64 * b).sum();
        let err = (omega - value).abs();
        let better = match &best {
            None => true,
            Some((o, e, _)) => order < *o || (order == *o && err < *e),
        };
        if err <= tol && better {
            best = Some((order, err, m.iter().map(|&v| v as i32).collect()));
        }
    }
    if best.is_none() {
        for (i, b) in bases.iter().enumerate() {
            let h = (omega / b).round();
            if h >= 1.0 && (omega - h * b).abs() <= tol {
                let mut m = vec![0; k];
                m[i] = h as i32;
                return Some(m);
            }
        }
    }
    best.map(|(_, _, m)| m)
}

/// Base frequencies of a set of peaks, by the combination-frequency analysis of experimental
/// nonlinear dynamics (a quasi-periodic spectrum is spanned by integer combinations of a few
/// incommensurate base frequencies; e.g. Moon, *Chaotic and Fractal Dynamics*, 1992, §3;
/// Gollub & Benson 1980, J. Fluid Mech. 100:449–470).
///
/// Greedy: the highest peak is ω1; the other peaks, by decreasing amplitude, are each
/// "explained" when within `tol` of an integer combination Σ mᵢωᵢ of the bases found so far
/// with Σ|mᵢ| ≤ `max_order` (the lowest order wins), or of a pure harmonic h·ωᵢ of any order;
/// a peak within `tol` of 0 is explained by m = 0. An unexplained peak becomes the next base
/// frequency while fewer than `max_bases` exist, and stays unexplained after that. Each base
/// ratio ωᵢ/ω1 is then compared with the rationals p/q, q ≤ `q_max`, within the uncertainty
/// tol·(1 + ratio)/ω1 implied by an error `tol` in each frequency: a base in low-order
/// rational ratio to ω1 (a subharmonic ω/n of an n-periodic motion) does not count as
/// independent.
///
/// The class is [`SpectralClass::Broadband`] when `unexplained_fraction` exceeds
/// `broadband_fraction` or more than three frequencies are independent, else it follows
/// `independent` (1 periodic, 2 or 3 quasi-periodic). This is a heuristic indicator, not a
/// proof: a finite record makes every ratio rational within the resolution, a long
/// transient or a weak broadband floor can pass as extra bases, and it should be read
/// together with the Poincaré section and [`crate::analysis::detect_period`].
///
/// ```
/// use wheelrail_core::analysis::spectrum::*;
/// let (dt, n) = (0.25, 32768);
/// let w1 = 1.15;
/// let w2 = w1 * (5f64.sqrt() - 1.0) / 2.0; // golden-mean ratio
/// let x: Vec<f64> = (0..n)
///     .map(|i| {
///         let t = i as f64 * dt;
///         (w1 * t).sin() + 0.5 * (w2 * t).sin() + 0.2 * ((w1 + w2) * t).sin()
///     })
///     .collect();
/// let s = amplitude_spectrum(&x, dt, &SpectrumOptions::default()).unwrap();
/// let peaks = find_peaks(&s, &PeakOptions::default());
/// let basis = base_frequencies(&peaks, &FrequencyBasisOptions::for_spectrum(&s));
/// assert_eq!(basis.class, SpectralClass::TwoFrequency);
/// assert!(basis.bases[1].incommensurate);
/// assert_eq!(basis.components[2].combination, Some(vec![1, 1]));
/// ```
pub fn base_frequencies(peaks: &[Peak], opts: &FrequencyBasisOptions) -> FrequencyBasis {
    let tol = opts.tol;
    let max_bases = opts.max_bases.clamp(1, MAX_BASES);
    let mut sorted = peaks.to_vec();
    sorted.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));

    let mut base_peaks: Vec<Peak> = Vec::new();
    let mut components: Vec<Component> = Vec::new();
    for p in &sorted {
        let omegas: Vec<f64> = base_peaks.iter().map(|b| b.omega).collect();
        let mut combination = explain(p.omega, &omegas, opts.max_order, tol);
        if combination.is_none() && base_peaks.len() < max_bases {
            base_peaks.push(*p);
            let mut m = vec![0; base_peaks.len()];
            m[base_peaks.len() - 1] = 1;
            combination = Some(m);
        }
        components.push(Component {
            omega: p.omega,
            amplitude: p.amplitude,
            combination,
        });
    }
    for c in &mut components {
        if let Some(m) = c.combination.as_mut() {
            m.resize(base_peaks.len(), 0);
        }
    }

    let omega1 = base_peaks.first().map_or(1.0, |b| b.omega);
    let bases: Vec<BaseFrequency> = base_peaks
        .iter()
        .map(|b| {
            let ratio = b.omega / omega1;
            let ratio_tol = tol * (1.0 + ratio) / omega1;
            let mut nearest = [ratio.round() as u64, 1];
            let mut distance = (ratio - ratio.round()).abs();
            let mut rational = distance <= ratio_tol;
            for q in 2..=opts.q_max.max(1) as u64 {
                if rational {
                    break;
                }
                let p = (ratio * q as f64).round();
                let d = (ratio - p / q as f64).abs();
                if d <= ratio_tol || d < distance {
                    nearest = [p as u64, q];
                    distance = d;
                    rational = d <= ratio_tol;
                }
            }
            BaseFrequency {
                omega: b.omega,
                amplitude: b.amplitude,
                ratio,
                nearest_rational: nearest,
                rational_distance: distance,
                ratio_tol,
                incommensurate: !rational,
            }
        })
        .collect();

    let total: f64 = components.iter().map(|c| c.amplitude).sum();
    let unexplained: f64 = components
        .iter()
        .filter(|c| c.combination.is_none())
        .map(|c| c.amplitude)
        .sum();
    let unexplained_fraction = if total > 0.0 {
        unexplained / total
    } else {
        0.0
    };
    let independent = if bases.is_empty() {
        0
    } else {
        1 + bases.iter().filter(|b| b.incommensurate).count()
    };
    let class = if bases.is_empty() {
        SpectralClass::NoPeaks
    } else if unexplained_fraction > opts.broadband_fraction || independent > 3 {
        SpectralClass::Broadband
    } else {
        match independent {
            1 => SpectralClass::Periodic,
            2 => SpectralClass::TwoFrequency,
            _ => SpectralClass::ThreeFrequency,
        }
    };
    FrequencyBasis {
        bases,
        components,
        independent,
        unexplained_fraction,
        class,
        tol,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(n: usize, dt: f64, a: f64, w: f64, phi: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (w * i as f64 * dt + phi).sin())
            .collect()
    }

    #[test]
    fn hann_weights_sum_to_half_n() {
        for n in [8, 9, 64, 101] {
            let s: f64 = Window::Hann.weights(n).iter().sum();
            assert!((s - n as f64 / 2.0).abs() < 1e-12, "n = {n}: {s}");
        }
    }

    #[test]
    fn constant_and_nyquist_are_not_doubled() {
        let opts = SpectrumOptions {
            window: Window::Rectangular,
            remove_mean: false,
        };
        let x: Vec<f64> = (0..16)
            .map(|i| 2.0 + 0.5 * if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let s = amplitude_spectrum(&x, 1.0, &opts).unwrap();
        assert!((s.amplitude[0] - 2.0).abs() < 1e-14);
        assert!((s.amplitude[8] - 0.5).abs() < 1e-14);
        let removed = amplitude_spectrum(&x, 1.0, &SpectrumOptions::default()).unwrap();
        assert!(removed.amplitude[0] < 1e-14);
    }

    #[test]
    fn refine_recovers_off_bin_tone() {
        let (n, dt) = (4096, 0.1);
        let d_omega = 2.0 * PI / (n as f64 * dt);
        for window in [Window::Hann, Window::Rectangular] {
            for frac in [0.0, 0.1, 0.25, 0.4, 0.5, 0.77] {
                let w = (500.0 + frac) * d_omega;
                let x = tone(n, dt, 1.3, w, 0.2);
                let opts = SpectrumOptions {
                    window,
                    remove_mean: true,
                };
                let s = amplitude_spectrum(&x, dt, &opts).unwrap();
                let p = find_peaks(&s, &PeakOptions::default())[0];
                // Leakage of the negative-frequency image, ~1000 bins away, bounds the error
                // (1/x for the rectangular window, 1/x³ for Hann).
                let (ftol, atol) = match window {
                    Window::Hann => (1e-6, 1e-6),
                    Window::Rectangular => (1e-3, 1e-3),
                };
                assert!((p.omega - w).abs() < ftol * d_omega, "{window:?} {frac}");
                assert!((p.amplitude - 1.3).abs() < atol * 1.3, "{window:?} {frac}");
            }
        }
    }

    #[test]
    fn explain_prefers_low_order() {
        let bases = [1.0, 0.618];
        assert_eq!(explain(1.618, &bases, 6, 1e-3), Some(vec![1, 1]));
        assert_eq!(explain(0.382, &bases, 6, 1e-3), Some(vec![1, -1]));
        assert_eq!(explain(9.0, &bases, 6, 1e-3), Some(vec![9, 0]));
        assert_eq!(explain(0.0005, &bases, 6, 1e-3), Some(vec![0, 0]));
        assert_eq!(explain(0.123456, &bases, 2, 1e-4), None);
    }
}
