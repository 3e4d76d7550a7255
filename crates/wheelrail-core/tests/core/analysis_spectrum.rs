//! Amplitude spectra, peaks and base frequencies on synthetic signals whose tones are known.
//!
//! Bounds used below, for the periodic Hann window (Harris 1978, Proc. IEEE 66(1):51–83):
//! a tone at offset δ ∈ [−½, ½] bin from the nearest bin shows there the height
//! A·sinc(δ)/(1 − δ²) (large-N kernel), lowest at δ = ½: A·8/(3π) = 0.849·A, the scalloping
//! loss of 15.1 %; the nearest bin is at most d_omega/2 from the tone. The two-bin ratio
//! estimator of `find_peaks` (Grandke 1983) inverts that kernel and is exact for an isolated
//! tone; what is left is the leakage of the other tones, which for Hann falls as 1/x³ with
//! the distance x in bins, hence the much tighter bounds after interpolation.

use std::f64::consts::PI;
use wheelrail_core::analysis::spectrum::{
    FrequencyBasis, FrequencyBasisOptions, MIN_SAMPLES, Peak, PeakOptions, SpectralClass, Spectrum,
    SpectrumOptions, Window, amplitude_spectrum, base_frequencies, direct_dft_amplitude,
    find_peaks,
};

/// Hann scalloping loss 1 − 8/(3π): the largest relative drop of a tone's nearest bin.
const HANN_SCALLOP: f64 = 1.0 - 8.0 / (3.0 * PI);

/// The golden mean (√5 − 1)/2, the "most irrational" ratio (its continued fraction is all 1s).
fn golden() -> f64 {
    (5f64.sqrt() - 1.0) / 2.0
}

/// splitmix64 (Steele, Lea & Flood 2014): a small deterministic generator, uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Σ a·sin(ω t + φ) over `tones` = [(a, ω, φ)], sampled at t = i·dt.
fn sines(n: usize, dt: f64, tones: &[(f64, f64, f64)]) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            tones.iter().map(|(a, w, p)| a * (w * t + p).sin()).sum()
        })
        .collect()
}

/// The peak closest in frequency to `omega`.
fn nearest(peaks: &[Peak], omega: f64) -> Peak {
    *peaks
        .iter()
        .min_by(|p, q| (p.omega - omega).abs().total_cmp(&(q.omega - omega).abs()))
        .expect("some peaks")
}

/// Spectrum (Hann, mean removed), peaks and basis with the default options.
fn analyse(x: &[f64], dt: f64) -> (Spectrum, Vec<Peak>, FrequencyBasis) {
    let s = amplitude_spectrum(x, dt, &SpectrumOptions::default()).unwrap();
    let peaks = find_peaks(&s, &PeakOptions::default());
    let basis = base_frequencies(&peaks, &FrequencyBasisOptions::for_spectrum(&s));
    (s, peaks, basis)
}

/// The combination vector of the component at frequency `omega`.
fn combination_at(basis: &FrequencyBasis, omega: f64) -> Option<Vec<i32>> {
    basis
        .components
        .iter()
        .min_by(|p, q| (p.omega - omega).abs().total_cmp(&(q.omega - omega).abs()))
        .and_then(|c| c.combination.clone())
}

#[test]
fn sum_of_sines_frequencies_and_amplitudes() {
    // Not a power of two, and no tone on a bin.
    let (n, dt) = (20_000, 0.2);
    let tones = [(1.0, 1.15, 0.0), (0.3, 2.3, 0.4), (0.05, 0.431, 0.0)];
    let x = sines(n, dt, &tones);
    let s = amplitude_spectrum(&x, dt, &SpectrumOptions::default()).unwrap();
    assert_eq!(s.len, n);
    assert_eq!(s.omega.len(), n / 2 + 1);
    assert!((s.d_omega - 2.0 * PI / (n as f64 * dt)).abs() < 1e-15);
    let peaks = find_peaks(&s, &PeakOptions::default());
    // Nothing but the three tones is above 1e-3 of the highest.
    assert_eq!(peaks.len(), 3, "{peaks:?}");
    for (k, &(a, w, _)) in tones.iter().enumerate() {
        let p = nearest(&peaks, w);
        assert_eq!(p, peaks[k], "peaks sorted by decreasing amplitude");
        // Before interpolation: the bin is within half a bin, its height within the
        // scalloping loss.
        let raw_omega = s.omega[p.bin];
        let raw_amp = s.amplitude[p.bin];
        assert!(
            (raw_omega - w).abs() <= 0.5 * s.d_omega + 1e-12,
            "tone {w}: bin at {raw_omega}"
        );
        assert!(
            raw_amp <= a * (1.0 + 1e-6) && raw_amp >= a * (1.0 - HANN_SCALLOP - 1e-6),
            "tone {w}: bin height {raw_amp} vs {a}"
        );
        // After interpolation.
        assert!(
            (p.omega - w).abs() < 1e-3 * s.d_omega,
            "tone {w}: {} off by {} bins",
            p.omega,
            (p.omega - w) / s.d_omega
        );
        assert!(
            (p.amplitude - a).abs() < 1e-3 * a,
            "tone {w}: amplitude {} vs {a}",
            p.amplitude
        );
    }
}

#[test]
fn worst_case_scalloping_is_corrected() {
    // A tone exactly half-way between two bins: the grid shows 8/(3π) of it.
    let (n, dt) = (4096, 0.25);
    let d_omega = 2.0 * PI / (n as f64 * dt);
    let w = 300.5 * d_omega;
    let x = sines(n, dt, &[(0.6, w, 0.9)]);
    let s = amplitude_spectrum(&x, dt, &SpectrumOptions::default()).unwrap();
    let top = s.amplitude[300].max(s.amplitude[301]);
    assert!((top / 0.6 - (1.0 - HANN_SCALLOP)).abs() < 1e-3, "{top}");
    let p = find_peaks(&s, &PeakOptions::default())[0];
    assert!((p.omega - w).abs() < 1e-4 * d_omega);
    assert!((p.amplitude - 0.6).abs() < 1e-4 * 0.6);
}

#[test]
fn sine_on_a_bin_has_exact_amplitude_with_both_windows() {
    for (n, m) in [(1024, 37), (999, 101), (1000, 1)] {
        let dt = 0.1;
        let w = 2.0 * PI * m as f64 / (n as f64 * dt);
        let x = sines(n, dt, &[(0.8, w, 1.1)]);
        for window in [Window::Hann, Window::Rectangular] {
            let opts = SpectrumOptions {
                window,
                remove_mean: true,
            };
            let s = amplitude_spectrum(&x, dt, &opts).unwrap();
            assert_eq!(s.window, window);
            assert!((s.omega[m] - w).abs() < 1e-12);
            assert!(
                (s.amplitude[m] - 0.8).abs() < 1e-12,
                "{window:?} n = {n}: {}",
                s.amplitude[m]
            );
            // The Hann kernel on the grid is ½ at the neighbours and 0 elsewhere; the
            // rectangular one is 0 off the tone's bin.
            let neighbour = match window {
                Window::Hann => 0.4,
                Window::Rectangular => 0.0,
            };
            assert!((s.amplitude[m + 1] - neighbour).abs() < 1e-12);
            assert!(s.amplitude[m + 3] < 1e-12);
            let p = find_peaks(&s, &PeakOptions::default())[0];
            assert_eq!(p.bin, m);
            assert!((p.omega - w).abs() < 1e-9 * w, "{window:?} n = {n}");
            assert!((p.amplitude - 0.8).abs() < 1e-9, "{window:?} n = {n}");
        }
    }
}

#[test]
fn constant_shows_at_dc_unless_removed() {
    let x = vec![2.5; 64];
    let kept = SpectrumOptions {
        window: Window::Hann,
        remove_mean: false,
    };
    let s = amplitude_spectrum(&x, 0.1, &kept).unwrap();
    assert!((s.amplitude[0] - 2.5).abs() < 1e-12);
    let s = amplitude_spectrum(&x, 0.1, &SpectrumOptions::default()).unwrap();
    assert!(s.amplitude.iter().all(|&a| a < 1e-12));
    let (_, peaks, basis) = analyse(&x, 0.1);
    assert!(peaks.is_empty());
    assert_eq!(basis.class, SpectralClass::NoPeaks);
    assert_eq!(basis.independent, 0);
}

#[test]
fn fast_spectrum_matches_direct_dft() {
    let mut rng = Rng(7);
    for n in [64, 100, 101, 127] {
        let x: Vec<f64> = (0..n)
            .map(|i| rng.uniform() - 0.3 + (0.7 * i as f64).sin())
            .collect();
        for window in [Window::Hann, Window::Rectangular] {
            for remove_mean in [true, false] {
                let opts = SpectrumOptions {
                    window,
                    remove_mean,
                };
                let fast = amplitude_spectrum(&x, 0.3, &opts).unwrap();
                let slow = direct_dft_amplitude(&x, 0.3, &opts).unwrap();
                assert_eq!(fast.omega, slow.omega);
                assert_eq!(fast.amplitude.len(), n / 2 + 1);
                let scale = slow.amplitude.iter().fold(0.0f64, |m, &a| m.max(a));
                let err = fast
                    .amplitude
                    .iter()
                    .zip(&slow.amplitude)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(
                    err <= 1e-12 * scale,
                    "n = {n}, {window:?}, mean removed {remove_mean}: {err:e} of {scale}"
                );
            }
        }
    }
}

#[test]
fn periodic_signal_has_one_base_frequency() {
    // Forcing frequency and harmonics only, the 8th beyond max_order = 6.
    let (n, dt) = (32_768, 0.25);
    let w = 1.12;
    let tones = [
        (1.0, w, 0.0),
        (0.4, 2.0 * w, 0.3),
        (0.1, 3.0 * w, 1.0),
        (0.02, 5.0 * w, 2.0),
        (0.01, 8.0 * w, 0.5),
    ];
    let (_, peaks, basis) = analyse(&sines(n, dt, &tones), dt);
    assert_eq!(peaks.len(), tones.len());
    assert_eq!(basis.bases.len(), 1);
    assert!((basis.bases[0].omega - w).abs() < 1e-6);
    assert_eq!(basis.independent, 1);
    assert_eq!(basis.class, SpectralClass::Periodic);
    for (h, (_, wh, _)) in [1, 2, 3, 5, 8].iter().zip(&tones) {
        assert_eq!(combination_at(&basis, *wh), Some(vec![*h]));
    }
    assert_eq!(basis.unexplained_fraction, 0.0);
}

#[test]
fn subharmonic_is_a_commensurate_base() {
    // A period-2 motion: ω/2 and 3ω/2 beside ω.
    let (n, dt) = (32_768, 0.25);
    let w = 1.1;
    let tones = [(1.0, w, 0.0), (0.3, w / 2.0, 0.2), (0.1, 1.5 * w, 0.7)];
    let (_, _, basis) = analyse(&sines(n, dt, &tones), dt);
    assert_eq!(basis.bases.len(), 2);
    assert!(!basis.bases[1].incommensurate);
    assert_eq!(basis.bases[1].nearest_rational, [1, 2]);
    assert_eq!(basis.independent, 1);
    assert_eq!(basis.class, SpectralClass::Periodic);
    // 3ω/2 = ω + ω/2.
    assert_eq!(combination_at(&basis, 1.5 * w), Some(vec![1, 1]));
}

#[test]
fn rational_ratio_is_not_incommensurate() {
    // ω2 = (3/5)ω1: a second base, but in low-order rational ratio.
    let (n, dt) = (32_768, 0.25);
    let w1 = 1.15;
    let tones = [(1.0, w1, 0.0), (0.5, 0.6 * w1, 0.0)];
    let (_, _, basis) = analyse(&sines(n, dt, &tones), dt);
    assert_eq!(basis.bases.len(), 2);
    assert_eq!(basis.bases[1].nearest_rational, [3, 5]);
    assert!(basis.bases[1].rational_distance <= basis.bases[1].ratio_tol);
    assert!(!basis.bases[1].incommensurate);
    assert_eq!(basis.class, SpectralClass::Periodic);
}

#[test]
fn golden_mean_two_frequency_signal() {
    let (n, dt) = (32_768, 0.25);
    let w1 = 1.15;
    let w2 = w1 * golden();
    let tones = [
        (1.0, w1, 0.0),
        (0.5, w2, 0.3),
        (0.2, w1 + w2, 0.1),
        (0.1, 2.0 * w1 - w2, 0.9),
        (0.08, w1 - w2, 1.7),
        (0.05, 2.0 * w1, 0.4),
        (0.03, 2.0 * w2 + w1, 2.2),
    ];
    let (s, peaks, basis) = analyse(&sines(n, dt, &tones), dt);
    assert_eq!(peaks.len(), tones.len());
    assert_eq!(basis.bases.len(), 2, "{basis:?}");
    assert!((basis.bases[0].omega - w1).abs() < 0.01 * s.d_omega);
    assert!((basis.bases[1].omega - w2).abs() < 0.01 * s.d_omega);
    assert!((basis.bases[1].ratio - golden()).abs() < 1e-5);
    assert!(basis.bases[1].incommensurate, "{:?}", basis.bases[1]);
    // The closest q ≤ 10 rational to the golden mean is 5/8.
    assert_eq!(basis.bases[1].nearest_rational, [5, 8]);
    assert_eq!(basis.independent, 2);
    assert_eq!(basis.class, SpectralClass::TwoFrequency);
    assert_eq!(basis.unexplained_fraction, 0.0);
    // The combination tones are explained, not new bases.
    assert_eq!(combination_at(&basis, w1 + w2), Some(vec![1, 1]));
    assert_eq!(combination_at(&basis, 2.0 * w1 - w2), Some(vec![2, -1]));
    assert_eq!(combination_at(&basis, w1 - w2), Some(vec![1, -1]));
    assert_eq!(combination_at(&basis, 2.0 * w1), Some(vec![2, 0]));
    assert_eq!(combination_at(&basis, 2.0 * w2 + w1), Some(vec![1, 2]));
}

#[test]
fn three_frequency_signal() {
    let (n, dt) = (32_768, 0.25);
    let w1 = 1.15;
    let w2 = w1 * golden();
    let w3 = w1 * (2f64.sqrt() - 1.0);
    let tones = [
        (1.0, w1, 0.0),
        (0.6, w2, 0.3),
        (0.4, w3, 1.3),
        (0.15, w1 + w2, 0.1),
        (0.1, w1 - w3, 0.5),
        (0.07, w2 + w3, 2.0),
        (0.04, w1 - w2 + w3, 0.6),
        (0.02, 2.0 * w1 - w2, 1.0),
    ];
    let (_, peaks, basis) = analyse(&sines(n, dt, &tones), dt);
    assert_eq!(peaks.len(), tones.len());
    assert_eq!(basis.bases.len(), 3, "{basis:?}");
    assert!(basis.bases[1].incommensurate && basis.bases[2].incommensurate);
    assert_eq!(basis.independent, 3);
    assert_eq!(basis.class, SpectralClass::ThreeFrequency);
    assert_eq!(combination_at(&basis, w1 + w2), Some(vec![1, 1, 0]));
    assert_eq!(combination_at(&basis, w1 - w3), Some(vec![1, 0, -1]));
    assert_eq!(combination_at(&basis, w2 + w3), Some(vec![0, 1, 1]));
    assert_eq!(combination_at(&basis, w1 - w2 + w3), Some(vec![1, -1, 1]));
    assert_eq!(combination_at(&basis, 2.0 * w1 - w2), Some(vec![2, -1, 0]));
}

#[test]
fn white_noise_is_broadband() {
    let mut rng = Rng(42);
    let x: Vec<f64> = (0..8192).map(|_| rng.uniform() - 0.5).collect();
    let (_, peaks, basis) = analyse(&x, 0.25);
    assert_eq!(peaks.len(), PeakOptions::default().max_peaks);
    assert_eq!(basis.class, SpectralClass::Broadband, "{basis:?}");
}

#[test]
fn bad_input_is_rejected_naming_the_value() {
    let opts = SpectrumOptions::default();
    let good: Vec<f64> = (0..64).map(|i| (0.3 * i as f64).sin()).collect();
    for f in [amplitude_spectrum, direct_dft_amplitude] {
        let e = f(&good[..MIN_SAMPLES - 1], 0.1, &opts).unwrap_err();
        assert_eq!(e.name, "samples.len()");
        assert_eq!(e.value, (MIN_SAMPLES - 1) as f64);
        assert!(f(&good[..MIN_SAMPLES], 0.1, &opts).is_ok());

        let mut bad = good.clone();
        bad[5] = f64::NAN;
        let e = f(&bad, 0.1, &opts).unwrap_err();
        assert_eq!(e.name, "samples[5]");
        assert!(e.value.is_nan());
        assert!(e.to_string().contains("samples[5]"), "{e}");

        bad[5] = 0.0;
        bad[40] = f64::NEG_INFINITY;
        let e = f(&bad, 0.1, &opts).unwrap_err();
        assert_eq!(e.name, "samples[40]");
        assert_eq!(e.value, f64::NEG_INFINITY);

        for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            let e = f(&good, dt, &opts).unwrap_err();
            assert_eq!(e.name, "dt");
            assert!(e.value == dt || (dt.is_nan() && e.value.is_nan()));
        }
    }
    let e = FrequencyBasisOptions::new(0.0).unwrap_err();
    assert_eq!(e.name, "tol");
}

#[test]
fn results_are_serialisable() {
    fn serialize<T: serde::Serialize>(_: &T) {}
    let (s, peaks, basis) = analyse(&sines(256, 0.25, &[(1.0, 1.1, 0.0)]), 0.25);
    serialize(&s);
    serialize(&peaks);
    serialize(&basis);
    serialize(&SpectrumOptions::default());
    serialize(&PeakOptions::default());
    serialize(&FrequencyBasisOptions::for_spectrum(&s));
}
