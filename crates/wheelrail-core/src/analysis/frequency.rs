//! Measured frequency content of a sampled real signal: frequencies refined far beyond the
//! FFT bin by Laskar's NAFF, each identified as an integer combination of a minimal set of
//! base frequencies, and the number of incommensurate frequencies of the motion.
//!
//! Generic: the input is a real signal x_n = x(n·dt), n = 0 … N−1, its step `dt` and, when
//! known, the forcing frequency ω₀; nothing of the wheel-rail model. Frequencies are
//! ANGULAR (radians per unit time), as in [`crate::analysis::spectrum`]. T = N·dt is the
//! record length and Δω = 2π/T the FFT bin.
//!
//! **NAFF** ([`naff`]; Laskar 1993, "Frequency analysis for multi-dimensional systems.
//! Global dynamics and diffusion", Physica D 67:257–281; Laskar, Froeschlé & Celletti 1992,
//! Physica D 56:253–269). With the window χ_p(t) ∝ (1 + cos 2π(t − t_c)/T)^p (Hann^p,
//! t_c the centre of the record), repeat: take the highest bin of the windowed FFT of the
//! residual; maximise |φ(ν)|, φ(ν) = Σ χ_n r_n e^{−iν t_n}, over the two bins around it by
//! Brent's bracketing optimiser (Brent 1973, *Algorithms for minimization without
//! derivatives*, ch. 5); orthonormalise cos νt and sin νt against the components found so
//! far (Gram–Schmidt in the χ-weighted inner product, twice for stability) and subtract the
//! residual's projection on them. The amplitudes and phases of all lines are then the
//! χ-weighted least-squares fit on the found frequencies (the Gram–Schmidt triangle solved
//! back). For a quasi-periodic signal the error of each frequency falls like T^−(2p+2)
//! (Laskar 1993, §3); white noise of standard deviation s adds a random error near the
//! Cramér–Rao bound √(24 s²/(A² N³))/dt for a line of amplitude A (Rife & Boorstyn 1974,
//! IEEE Trans. Inf. Theory 20:591–598), somewhat more for the window.
//!
//! **Uncertainty.** NAFF is run on the whole record and on its two halves. The uncertainty
//! σ of a line is the largest of the three pairwise differences of its frequency in the
//! whole record and the two halves (a half-record estimate is at least 2^1.5 times less
//! precise than the whole one, so this bounds the error of the whole from above), and not
//! less than the rounding floor Δω·√(ε√N·2s/A) of [`precision_floor`] (ε the machine
//! epsilon, s the signal's standard deviation, A the line's amplitude). A line whose frequency moves between the halves by
//! more than one half-record bin 2Δω is a different line there: it is *unresolved*.
//!
//! **Identification** ([`identify`]). The lines, by decreasing amplitude, are each matched
//! with an integer combination ν ≈ Σ mᵢ eᵢ of the effective bases eᵢ = bᵢ/qᵢ found so far
//! (b₁ = ω₀ when the forcing is known, exact; otherwise the strongest line): any harmonic
//! m₁ of the first base (impacting motion has many), and |mᵢ| ≤ M·qᵢ for the others
//! (M = [`IdentifyOptions::max_coefficient`]: at most M times each base itself), within the
//! propagated tolerance tol = σ_ν + Σ|mᵢ|σ(eᵢ); the lowest order Σ|mᵢ|/qᵢ wins, then the
//! smallest error. A match counts only when it is *significant*: for each choice of the
//! other coefficients the combinations form a grid of spacing e₁, so a frequency drawn at
//! random lies within tol of one with chance p = 2·tol·Π_{i≥2}(2M qᵢ + 1)/e₁, which must not
//! exceed [`IdentifyOptions::false_match`] (1 %). A line no combination explains is tried as
//! a subharmonic: the first base divided by q, 2 ≤ q, its denominator at most
//! [`IdentifyOptions::max_subharmonic`] (the ω₀/n of an n-periodic motion), the smallest q
//! winning, or else another base halved once (the ω₂/2 of a doubled torus); the base then
//! becomes eⱼ/q (the count of incommensurate frequencies does not change, earlier
//! combinations are rescaled). Failing that, the line becomes a new base while
//! fewer than [`IdentifyOptions::max_bases`] exist, else it stays unidentified. The bases
//! are minimal in this greedy sense: no base is a significant combination of the ones
//! before it.
//!
//! **The verdict** ([`FrequencyVerdict`]), ONE rule. The lines examined are the NAFF lines
//! of amplitude at least [`NaffOptions::min_relative_amplitude`] (10⁻³) times the strongest,
//! at most [`NaffOptions::max_terms`]. The motion is
//! - *steady* when the signal's standard deviation is at the rounding level of its samples
//!   (≤ [`STEADY_ROUNDING`]·ε·max|xₙ|, 64·ε: a few units of rounding of N samples): there
//!   is nothing to analyse;
//! - *broadband* when any examined line is unresolved (it moves by more than a half-record
//!   bin between the halves: not a line), or unidentified (no significant combination of
//!   at most `max_bases` bases explains it), or the examined lines leave more than
//!   [`IdentifyOptions::max_residual_fraction`] (1 %) of the windowed variance unexplained
//!   (a continuous part of the spectrum): chaos, noise, or a motion the record does not
//!   resolve;
//! - otherwise it has k incommensurate frequencies, k the number of bases some line uses
//!   (the rule is [`verdict`]): k = 1 periodic
//!   (harmonics of ω₀/q), 2, 3, 4 quasi-periodic.
//!
//! A finite record makes every ratio rational within its precision; "incommensurate" here
//! means: not related by integers within the stated bounds at the record's precision.
//!
//! ```
//! use wheelrail_core::analysis::frequency::{FrequencyOptions, FrequencyVerdict, frequency_content};
//! let (dt, n) = (0.1, 20_000);
//! let (w0, w2) = (1.15, 1.15 * (5f64.sqrt() - 1.0) / 2.0);
//! let x: Vec<f64> = (0..n)
//!     .map(|i| {
//!         let t = i as f64 * dt;
//!         (w0 * t).sin() + 0.4 * (w2 * t).cos() + 0.1 * ((w0 - w2) * t).sin()
//!     })
//!     .collect();
//! let c = frequency_content(&x, dt, Some(w0), &FrequencyOptions::default()).unwrap();
//! assert_eq!(c.verdict, FrequencyVerdict::Frequencies { count: 2 });
//! assert!((c.lines[1].omega - w2).abs() < 1e-8);
//! assert_eq!(c.lines[2].label(&c.bases).unwrap(), "ω₀ − ω₂");
//! ```

use crate::error::{ParamError, check_positive};
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Fewest samples [`naff`] accepts: each half of the record needs 32.
pub const MIN_SAMPLES: usize = 64;

/// Options of [`naff`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NaffOptions {
    /// The power p of the Hann^p window (1 … 8; default 1). The frequency error of a
    /// quasi-periodic signal falls like T^−(2p+2); a larger p widens the main lobe to
    /// 2(p+1) bins, so lines closer than that are not resolved.
    pub window_power: u32,
    /// Most lines extracted (default 30).
    pub max_terms: usize,
    /// Extraction stops at the first line weaker than this fraction of the strongest
    /// (default 1e-3, −60 dB).
    pub min_relative_amplitude: f64,
}

impl Default for NaffOptions {
    fn default() -> Self {
        NaffOptions {
            window_power: 1,
            max_terms: 30,
            min_relative_amplitude: 1e-3,
        }
    }
}

impl NaffOptions {
    /// Checks the options: `window_power` in 1 … 8, `max_terms` ≥ 1,
    /// `min_relative_amplitude` in (0, 1).
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(1..=8).contains(&self.window_power) {
            return Err(ParamError::new(
                "window_power",
                f64::from(self.window_power),
                "must lie in 1 … 8",
            ));
        }
        if self.max_terms == 0 {
            return Err(ParamError::new("max_terms", 0.0, "must be >= 1"));
        }
        let a = self.min_relative_amplitude;
        if !(a > 0.0 && a < 1.0) {
            return Err(ParamError::new(
                "min_relative_amplitude",
                a,
                "must lie in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// One line x(t) ≈ A·cos(ν t + φ), t measured from the first sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Angular frequency ν (> 0).
    pub omega: f64,
    /// Amplitude A (≥ 0).
    pub amplitude: f64,
    /// Phase φ in (−π, π].
    pub phase: f64,
}

/// The result of [`naff`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Naff {
    /// The lines in the order found (roughly by decreasing amplitude).
    pub lines: Vec<Line>,
    /// The constant term of the fit.
    pub mean: f64,
    /// The windowed variance left by the fit, as a fraction of the windowed variance of the
    /// signal about its mean (0 when the signal is constant).
    pub residual_fraction: f64,
    /// The record length T = N·dt.
    pub duration: f64,
    /// The FFT bin Δω = 2π/T.
    pub d_omega: f64,
    /// The sample step.
    pub dt: f64,
    /// The windowed standard deviation of the signal about its mean.
    pub std: f64,
}

/// Checks the samples and the step.
fn check_input(samples: &[f64], dt: f64) -> Result<(), ParamError> {
    check_positive("dt", dt)?;
    if samples.len() < MIN_SAMPLES {
        return Err(ParamError::new(
            "samples.len()",
            samples.len() as f64,
            format!("must be >= {MIN_SAMPLES}: too few samples for a frequency analysis"),
        ));
    }
    if let Some((i, &v)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ParamError::new(
            format!("samples[{i}]"),
            v,
            "must be a finite number",
        ));
    }
    Ok(())
}

/// The Hann^p weights over N samples, normalised to sum 1.
fn window(n: usize, p: u32) -> Vec<f64> {
    let w: Vec<f64> = (0..n)
        .map(|i| (1.0 - (2.0 * PI * i as f64 / (n - 1) as f64).cos()).powi(p as i32))
        .collect();
    let s: f64 = w.iter().sum();
    w.into_iter().map(|v| v / s).collect()
}

/// |φ(ν)|² = |Σ χ_n r_n e^{−iν t_n}|², t_n centred. The samples are taken in [`LANES`]
/// interleaved sequences, each turned by the rotation of `LANES` steps, so that the lanes'
/// recurrences run side by side instead of one long dependent chain; the rotations are
/// recomputed exactly at the start of every block of 256 samples so that rounding does not
/// accumulate.
fn power(r: &[f64], w: &[f64], times: &[f64], nu: f64, dt: f64) -> f64 {
    const BLOCK: usize = 256;
    let (ds, dc) = (LANES as f64 * nu * dt).sin_cos();
    let mut re = [0.0; LANES];
    let mut im = [0.0; LANES];
    let n = r.len().min(w.len()).min(times.len());
    let mut start = 0;
    while start < n {
        let end = (start + BLOCK).min(n);
        let mut c = [0.0; LANES];
        let mut s = [0.0; LANES];
        for k in 0..LANES.min(end - start) {
            (s[k], c[k]) = (nu * times[start + k]).sin_cos();
        }
        let mut i = start;
        while i + LANES <= end {
            for k in 0..LANES {
                let y = r[i + k] * w[i + k];
                re[k] += y * c[k];
                im[k] -= y * s[k];
                (c[k], s[k]) = (c[k] * dc - s[k] * ds, s[k] * dc + c[k] * ds);
            }
            i += LANES;
        }
        for k in 0..end - i {
            let y = r[i + k] * w[i + k];
            re[k] += y * c[k];
            im[k] -= y * s[k];
        }
        start = end;
    }
    let (re, im) = (lane_sum(&re), lane_sum(&im));
    re * re + im * im
}

/// Partial sums kept side by side by [`dot`] and [`power`] (a multiple of the vector width,
/// so that the loops vectorise; the order of the additions is fixed, so the results are
/// deterministic).
const LANES: usize = 8;

/// The sum of the lanes, pairwise.
fn lane_sum(acc: &[f64; LANES]) -> f64 {
    let a: [f64; 4] = std::array::from_fn(|k| acc[k] + acc[k + 4]);
    (a[0] + a[2]) + (a[1] + a[3])
}

/// Brent's minimisation of `f` on [a, b] (Brent 1973, ch. 5: golden section with parabolic
/// steps), to the absolute tolerance `xtol`.
fn brent_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, xtol: f64) -> f64 {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let mut x = a + CGOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        let tol1 = xtol + 1e-15 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if xm >= x { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    x
}

/// The rounding floor of a NAFF frequency: |φ|² is a sum of N rounded products of a
/// residual up to `ratio` (≥ 1) times larger than the line, so its relative error is about
/// ε√N·ratio, and a smooth maximum of width Δω is located to Δω·√(ε√N·ratio) (Brent 1973,
/// §5.1: a minimum is found only to the square root of the relative error of the function).
pub fn precision_floor(n: usize, d_omega: f64, ratio: f64) -> f64 {
    d_omega * (f64::EPSILON * (n as f64).sqrt() * ratio.max(1.0)).sqrt()
}

/// χ-weighted inner product, in [`LANES`] partial sums.
fn dot(a: &[f64], b: &[f64], w: &[f64]) -> f64 {
    let n = a.len().min(b.len()).min(w.len());
    let body = n - n % LANES;
    let mut acc = [0.0; LANES];
    for ((x, y), z) in a[..body]
        .chunks_exact(LANES)
        .zip(b[..body].chunks_exact(LANES))
        .zip(w[..body].chunks_exact(LANES))
    {
        for k in 0..LANES {
            acc[k] += x[k] * y[k] * z[k];
        }
    }
    for k in body..n {
        acc[k - body] += a[k] * b[k] * w[k];
    }
    lane_sum(&acc)
}

/// Orthonormalises `u` against `basis` (a second pass where the first cancelled much:
/// "twice is enough", Giraud, Langou & Rozložník 2005) and returns the coefficients ⟨u, e_j⟩ and its remaining norm, `u` normalised in
/// place; `None` when `u` lies in the span to √ε of its norm.
fn orthonormalise(u: &mut [f64], basis: &[Vec<f64>], w: &[f64]) -> Option<Vec<f64>> {
    let norm0 = dot(u, u, w).sqrt();
    let mut r = vec![0.0; basis.len() + 1];
    let mut before = norm0;
    let mut norm = norm0;
    for _ in 0..2 {
        for (j, e) in basis.iter().enumerate() {
            let c = dot(u, e, w);
            r[j] += c;
            for (ui, ei) in u.iter_mut().zip(e) {
                *ui -= c * ei;
            }
        }
        norm = dot(u, u, w).sqrt();
        // A second pass only when the first cancelled much (Kahan–Parlett: a drop by more
        // than 1/√2 may leave a non-orthogonal remainder).
        if norm > before / std::f64::consts::SQRT_2 {
            break;
        }
        before = norm;
    }
    if norm.is_nan() || norm <= f64::EPSILON.sqrt() * norm0 {
        return None;
    }
    for ui in u.iter_mut() {
        *ui /= norm;
    }
    r[basis.len()] = norm;
    Some(r)
}

/// Laskar's NAFF on the real signal `samples` with step `dt`: see the module documentation.
///
/// Errors: `dt` not finite or not > 0; fewer than [`MIN_SAMPLES`] samples; a non-finite
/// sample (named by its index); options out of range ([`NaffOptions::validate`]).
///
/// ```
/// use wheelrail_core::analysis::frequency::{NaffOptions, naff};
/// let dt = 0.05;
/// let x: Vec<f64> = (0..4000).map(|i| 0.7 * (1.234567 * i as f64 * dt + 0.3).cos()).collect();
/// let r = naff(&x, dt, &NaffOptions::default()).unwrap();
/// // T = 200 is 39 bins of the line: the leakage of its negative-frequency image bounds
/// // the error, far below the bin 2π/T = 0.031.
/// assert!((r.lines[0].omega - 1.234567).abs() < 1e-7);
/// assert!((r.lines[0].amplitude - 0.7).abs() < 1e-6);
/// assert!((r.lines[0].phase - 0.3).abs() < 1e-5);
/// ```
pub fn naff(samples: &[f64], dt: f64, opts: &NaffOptions) -> Result<Naff, ParamError> {
    check_input(samples, dt)?;
    opts.validate()?;
    let n = samples.len();
    let duration = n as f64 * dt;
    let d_omega = 2.0 * PI / duration;
    let nyquist = PI / dt;
    let w = window(n, opts.window_power);
    let t_c = 0.5 * (n - 1) as f64 * dt;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt - t_c).collect();

    // The constant is the first basis vector.
    let mut basis: Vec<Vec<f64>> = Vec::new();
    // Column j of the triangle R: the raw vector j = Σ_i R[j][i] e_i.
    let mut tri: Vec<Vec<f64>> = Vec::new();
    let mut one = vec![1.0; n];
    tri.push(orthonormalise(&mut one, &basis, &w).expect("a constant has norm 1"));
    basis.push(one);
    let mut residual = samples.to_vec();
    let c0 = dot(&residual, &basis[0], &w);
    for (r, e) in residual.iter_mut().zip(&basis[0]) {
        *r -= c0 * e;
    }
    let variance = dot(&residual, &residual, &w);
    let scale = samples.iter().fold(0.0f64, |m, v| m.max(v.abs()));

    let mut freqs: Vec<f64> = Vec::new();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut spectrum = fft.make_output_vec();
    let mut strongest = 0.0f64;
    if variance.sqrt() > STEADY_ROUNDING * f64::EPSILON * scale {
        while freqs.len() < opts.max_terms {
            let mut windowed: Vec<f64> = residual.iter().zip(&w).map(|(r, w)| r * w).collect();
            fft.process(&mut windowed, &mut spectrum)
                .expect("buffers have the lengths of the plan");
            let k = (1..spectrum.len())
                .max_by(|&a, &b| spectrum[a].norm_sqr().total_cmp(&spectrum[b].norm_sqr()))
                .unwrap_or(1);
            let lo = ((k as f64 - 1.0) * d_omega).max(0.0);
            let hi = ((k as f64 + 1.0) * d_omega).min(nyquist);
            let xtol = precision_floor(n, d_omega, 1.0);
            let nu = brent_min(|v| -power(&residual, &w, &times, v, dt), lo, hi, xtol);
            let amp = 2.0 * power(&residual, &w, &times, nu, dt).sqrt();
            if amp < opts.min_relative_amplitude * strongest || nu.is_nan() || nu <= 0.0 {
                break;
            }
            strongest = strongest.max(amp);
            let mut added = 0;
            let (sines, cosines): (Vec<f64>, Vec<f64>) =
                times.iter().map(|&t| (nu * t).sin_cos()).unzip();
            for mut u in [cosines, sines] {
                if let Some(r) = orthonormalise(&mut u, &basis, &w) {
                    let c = dot(&residual, &u, &w);
                    for (ri, ui) in residual.iter_mut().zip(&u) {
                        *ri -= c * ui;
                    }
                    tri.push(r);
                    basis.push(u);
                    added += 1;
                } else {
                    // Keep the triangle square: a dependent vector ends the extraction.
                    added = 0;
                    break;
                }
            }
            if added < 2 {
                // The frequency is already in the span (within √ε): nothing new is resolved.
                if added == 1 {
                    tri.pop();
                    basis.pop();
                }
                break;
            }
            freqs.push(nu);
        }
    }

    // Coefficients in the raw basis [1, cos ν₁t, sin ν₁t, …]: R c = g, g_j = ⟨x, e_j⟩.
    let m = basis.len();
    let g: Vec<f64> = basis.iter().map(|e| dot(samples, e, &w)).collect();
    let mut c = vec![0.0; m];
    for j in (0..m).rev() {
        let s: f64 = (j + 1..m).map(|i| tri[i][j] * c[i]).sum();
        c[j] = (g[j] - s) / tri[j][j];
    }
    let lines = freqs
        .iter()
        .enumerate()
        .map(|(k, &nu)| {
            let (a, b) = (c[1 + 2 * k], c[2 + 2 * k]);
            // a cos ν(t − t_c) + b sin ν(t − t_c) = A cos(ν t + φ).
            let amplitude = a.hypot(b);
            let phase = wrap((-b).atan2(a) - nu * t_c);
            Line {
                omega: nu,
                amplitude,
                phase,
            }
        })
        .collect();
    let left = dot(&residual, &residual, &w);
    Ok(Naff {
        lines,
        mean: c[0],
        residual_fraction: if variance > 0.0 { left / variance } else { 0.0 },
        duration,
        d_omega,
        dt,
        std: variance.sqrt(),
    })
}

/// An angle in (−π, π].
fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}

/// Options of [`identify`] (the bounds of the integer-relation search and the verdict).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IdentifyOptions {
    /// M: the largest |coefficient| of a base in a combination, in units of the base itself
    /// (default 10).
    pub max_coefficient: u32,
    /// Most bases (default 4; at most 6, the search costs Π(2M qᵢ + 1) per line).
    pub max_bases: usize,
    /// Largest subharmonic order q of a base (default 32: the 27/27 locking of Fig 12).
    pub max_subharmonic: u32,
    /// The largest chance that a random frequency matches a combination as closely as the
    /// identification requires (default 0.01).
    pub false_match: f64,
    /// Above this fraction of the windowed variance left unexplained by the examined lines,
    /// the motion is broadband (default 0.01).
    pub max_residual_fraction: f64,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        IdentifyOptions {
            max_coefficient: 10,
            max_bases: 4,
            max_subharmonic: 32,
            false_match: 0.01,
            max_residual_fraction: 0.01,
        }
    }
}

impl IdentifyOptions {
    /// Checks the options: `max_coefficient` in 1 … 100, `max_bases` in 1 … 6,
    /// `max_subharmonic` in 1 … 1000, `false_match` and `max_residual_fraction` in (0, 1).
    pub fn validate(&self) -> Result<(), ParamError> {
        let checks = [
            (
                "max_coefficient",
                f64::from(self.max_coefficient),
                1.0,
                100.0,
            ),
            ("max_bases", self.max_bases as f64, 1.0, 6.0),
            (
                "max_subharmonic",
                f64::from(self.max_subharmonic),
                1.0,
                1000.0,
            ),
        ];
        for (name, v, lo, hi) in checks {
            if !(lo..=hi).contains(&v) {
                return Err(ParamError::new(name, v, format!("must lie in {lo} … {hi}")));
            }
        }
        for (name, v) in [
            ("false_match", self.false_match),
            ("max_residual_fraction", self.max_residual_fraction),
        ] {
            if !(v > 0.0 && v < 1.0) {
                return Err(ParamError::new(name, v, "must lie in (0, 1)"));
            }
        }
        Ok(())
    }
}

/// Options of [`frequency_content`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FrequencyOptions {
    /// NAFF.
    pub naff: NaffOptions,
    /// Identification and verdict.
    pub identify: IdentifyOptions,
}

/// A line with its uncertainty, as [`identify`] takes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasuredLine {
    /// The line of the whole record.
    pub line: Line,
    /// Its uncertainty σ (see the module documentation); infinite when unresolved (`"inf"`
    /// in JSON).
    #[serde(with = "crate::error::any_f64")]
    pub sigma: f64,
}

/// Where a base frequency comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "from", rename_all = "kebab-case")]
pub enum BaseSource {
    /// The forcing frequency ω₀, given.
    Forcing,
    /// The line of this index in [`FrequencyContent::lines`].
    Line {
        /// Its index.
        index: usize,
    },
}

/// A base frequency: the effective base e = b/q.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Base {
    /// Where b comes from.
    pub source: BaseSource,
    /// b: ω₀ or the line's frequency.
    pub omega: f64,
    /// The subharmonic order q ≥ 1.
    pub denominator: u32,
    /// The uncertainty of b (0 for the forcing).
    pub sigma: f64,
}

impl Base {
    /// The effective base b/q.
    pub fn effective(&self) -> f64 {
        self.omega / f64::from(self.denominator)
    }
}

/// What the identification made of a line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum LineStatus {
    /// ν ≈ Σ mᵢ eᵢ (a base has its unit vector, scaled by its denominator).
    Combination {
        /// The integers mᵢ, one per base of [`FrequencyContent::bases`].
        m: Vec<i64>,
        /// |ν − Σ mᵢ eᵢ|.
        error: f64,
        /// The tolerance σ_ν + Σ|mᵢ|σ(eᵢ).
        tol: f64,
        /// The false-match chance of this match.
        false_match: f64,
    },
    /// It moves by more than a half-record bin between the halves of the record.
    Unresolved,
    /// No significant combination of at most `max_bases` bases explains it.
    Unidentified,
}

/// A line with its identification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentifiedLine {
    /// Angular frequency ν.
    pub omega: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Phase (x ≈ A cos(ν t + φ), t from the first sample).
    pub phase: f64,
    /// Uncertainty of ν; infinite when unresolved (`"inf"` in JSON).
    #[serde(with = "crate::error::any_f64")]
    pub sigma: f64,
    /// The identification.
    pub status: LineStatus,
}

/// The integer coefficient c = m/q of a base, reduced, printed before its name.
fn coefficient_text(m: i64, q: u32, name: &str) -> String {
    let g = gcd(m.unsigned_abs(), u64::from(q));
    let (num, den) = (m.unsigned_abs() / g, u64::from(q) / g);
    let head = if num == 1 {
        String::new()
    } else {
        num.to_string()
    };
    if den == 1 {
        format!("{head}{name}")
    } else {
        format!("{head}{name}/{den}")
    }
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}

/// The names of the bases: ω₀ for the forcing, then ω₂, ω₃, … (ω₁, ω₂, … without forcing).
pub fn base_names(bases: &[Base]) -> Vec<String> {
    const SUB: [&str; 10] = ["₀", "₁", "₂", "₃", "₄", "₅", "₆", "₇", "₈", "₉"];
    bases
        .iter()
        .enumerate()
        .map(|(i, b)| {
            if b.source == BaseSource::Forcing {
                "ω₀".to_string()
            } else {
                format!("ω{}", SUB[(i + 1).min(9)])
            }
        })
        .collect()
}

impl IdentifiedLine {
    /// The combination as text, e.g. `2ω₀ − ω₂` or `4ω₀/9`, with the names of
    /// [`base_names`]; `None` when the line is not identified.
    pub fn label(&self, bases: &[Base]) -> Option<String> {
        let LineStatus::Combination { m, .. } = &self.status else {
            return None;
        };
        let names = base_names(bases);
        let mut out = String::new();
        for (i, &mi) in m.iter().enumerate() {
            if mi == 0 {
                continue;
            }
            let term = coefficient_text(mi, bases[i].denominator, &names[i]);
            if out.is_empty() {
                out = if mi < 0 { format!("−{term}") } else { term };
            } else {
                out.push_str(if mi < 0 { " − " } else { " + " });
                out.push_str(&term);
            }
        }
        Some(if out.is_empty() { "0".into() } else { out })
    }
}

/// The verdict of the one rule of the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum FrequencyVerdict {
    /// The signal is constant to rounding.
    Steady,
    /// `count` incommensurate frequencies: 1 periodic, 2 or more quasi-periodic.
    Frequencies {
        /// The number of bases.
        count: usize,
    },
    /// No small basis explains the spectrum.
    Broadband {
        /// Which part of the rule decided.
        reason: BroadbandReason,
    },
}

/// Why a spectrum is broadband.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BroadbandReason {
    /// A line moves between the halves of the record by more than a half-record bin.
    UnresolvedLine,
    /// A line is no significant combination of at most `max_bases` bases.
    UnidentifiedLine,
    /// The lines leave more than `max_residual_fraction` of the variance unexplained.
    Residual,
}

impl FrequencyVerdict {
    /// `steady`, `periodic (1 frequency)`, `2 incommensurate frequencies`, …, `broadband`.
    pub fn describe(&self) -> String {
        match self {
            FrequencyVerdict::Steady => "steady (no oscillation)".into(),
            FrequencyVerdict::Frequencies { count: 1 } => "periodic (1 frequency)".into(),
            FrequencyVerdict::Frequencies { count } => {
                format!("{count} incommensurate frequencies")
            }
            FrequencyVerdict::Broadband { reason } => format!(
                "broadband ({})",
                match reason {
                    BroadbandReason::UnresolvedLine => "a line drifts between the record's halves",
                    BroadbandReason::UnidentifiedLine => "a line no small basis explains",
                    BroadbandReason::Residual => "a continuous part beyond the lines",
                }
            ),
        }
    }

    /// The number of incommensurate frequencies, when the verdict gives one.
    pub fn count(&self) -> Option<usize> {
        match self {
            FrequencyVerdict::Frequencies { count } => Some(*count),
            _ => None,
        }
    }
}

/// The measured frequency content of a signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyContent {
    /// The lines examined, by decreasing amplitude.
    pub lines: Vec<IdentifiedLine>,
    /// The bases.
    pub bases: Vec<Base>,
    /// The verdict.
    pub verdict: FrequencyVerdict,
    /// The windowed variance the lines leave, as a fraction of the signal's.
    pub residual_fraction: f64,
    /// The FFT bin Δω = 2π/T of the whole record.
    pub d_omega: f64,
    /// The record length T.
    pub duration: f64,
}

impl FrequencyContent {
    /// The label of each line as the verdict supports it: its combination
    /// ([`IdentifiedLine::label`]) when the motion has a count; for a broadband motion only
    /// the harmonics of the forcing (a base found among broadband lines names nothing);
    /// `None` otherwise.
    pub fn labels(&self) -> Vec<Option<String>> {
        let broadband = matches!(self.verdict, FrequencyVerdict::Broadband { .. });
        self.lines
            .iter()
            .map(|l| match &l.status {
                LineStatus::Combination { m, .. }
                    if broadband
                        && !(self.bases.first().map(|b| b.source) == Some(BaseSource::Forcing)
                            && m.iter().skip(1).all(|&v| v == 0)) =>
                {
                    None
                }
                _ => l.label(&self.bases),
            })
            .collect()
    }
}

/// The best significant combination of `bases` for `nu` (σ `sigma`): (m, error, tol,
/// false-match chance). The coefficient of the first base is obtained by rounding (any
/// harmonic), the others are enumerated within |mᵢ| ≤ M·qᵢ.
fn best_combination(
    nu: f64,
    sigma: f64,
    bases: &[Base],
    opts: &IdentifyOptions,
) -> Option<(Vec<i64>, f64, f64, f64)> {
    if bases.is_empty() {
        return None;
    }
    let m_max = i64::from(opts.max_coefficient);
    let bounds: Vec<i64> = bases
        .iter()
        .map(|b| m_max * i64::from(b.denominator))
        .collect();
    let e: Vec<f64> = bases.iter().map(Base::effective).collect();
    // For each choice of the other coefficients the combinations form a grid of spacing e₀:
    // a random frequency lies within tol of one with chance 2·tol·Π(2Mqᵢ + 1)/e₀.
    let chance_per_tol = 2.0
        * bounds[1..]
            .iter()
            .map(|&m| (2 * m + 1) as f64)
            .product::<f64>()
        / e[0];
    // Every candidate's tolerance is at least σ: when σ alone makes the false-match chance
    // too large, no match can be accepted, whichever is best.
    if (sigma * chance_per_tol).min(1.0) > opts.false_match {
        return None;
    }
    let s: Vec<f64> = bases
        .iter()
        .map(|b| b.sigma / f64::from(b.denominator))
        .collect();
    let k = bases.len();
    let mut best: Option<(f64, f64, Vec<i64>, f64)> = None;
    let mut others = vec![0i64; k];
    for i in 1..k {
        others[i] = -bounds[i];
    }
    let mut m = vec![0i64; k];
    loop {
        let rest: f64 = (1..k).map(|i| others[i] as f64 * e[i]).sum();
        let m0 = ((nu - rest) / e[0]).round() as i64;
        // Σ mᵢeᵢ and Σ|mᵢ|σᵢ summed left to right from m₀, as `Iterator::sum` over m would,
        // without building m for the many candidates that miss.
        let mut value = m0 as f64 * e[0];
        let mut spread = m0.unsigned_abs() as f64 * s[0];
        for i in 1..k {
            value += others[i] as f64 * e[i];
            spread += others[i].unsigned_abs() as f64 * s[i];
        }
        let err = (nu - value).abs();
        let tol = sigma + spread;
        if err <= tol {
            m.copy_from_slice(&others);
            m[0] = m0;
            let order: f64 = m
                .iter()
                .zip(bases)
                .map(|(&mi, b)| mi.unsigned_abs() as f64 / f64::from(b.denominator))
                .sum();
            let better = best.as_ref().is_none_or(|(o, er, _, _)| {
                order < *o - 1e-12 || (order <= *o + 1e-12 && err < *er)
            });
            if better {
                best = Some((order, err, m.clone(), tol));
            }
        }
        // Next vector of the other coefficients.
        let mut i = 1;
        while i < k {
            others[i] += 1;
            if others[i] <= bounds[i] {
                break;
            }
            others[i] = -bounds[i];
            i += 1;
        }
        if i >= k {
            break;
        }
    }
    let (_, err, m, tol) = best?;
    let chance = (tol * chance_per_tol).min(1.0);
    (chance <= opts.false_match).then_some((m, err, tol, chance))
}

/// Identifies `lines` (sorted by decreasing amplitude) as combinations of a minimal set of
/// bases (see the module documentation), with the forcing frequency `forcing` as the first
/// base when given. Returns the bases and each line's status, in the order of `lines`.
pub fn identify(
    lines: &[MeasuredLine],
    forcing: Option<f64>,
    opts: &IdentifyOptions,
) -> Result<(Vec<Base>, Vec<LineStatus>), ParamError> {
    opts.validate()?;
    if let Some(w0) = forcing {
        check_positive("forcing", w0)?;
    }
    let mut bases: Vec<Base> = forcing
        .map(|w0| Base {
            source: BaseSource::Forcing,
            omega: w0,
            denominator: 1,
            sigma: 0.0,
        })
        .into_iter()
        .collect();
    // Per line: None (unresolved / unidentified) or the coefficients on the bases.
    let mut status: Vec<LineStatus> = Vec::with_capacity(lines.len());
    for (index, l) in lines.iter().enumerate() {
        let nu = l.line.omega;
        if !l.sigma.is_finite() {
            status.push(LineStatus::Unresolved);
            continue;
        }
        if let Some((m, error, tol, false_match)) = best_combination(nu, l.sigma, &bases, opts) {
            status.push(LineStatus::Combination {
                m,
                error,
                tol,
                false_match,
            });
            continue;
        }
        if let Some((j, q, found)) = subharmonic(nu, l.sigma, &bases, opts) {
            // e_j becomes e_j/q: earlier coefficients on base j scale by q.
            bases[j].denominator *= q;
            for st in status.iter_mut() {
                if let LineStatus::Combination { m, .. } = st {
                    m[j] *= i64::from(q);
                }
            }
            status.push(found);
            continue;
        }
        if bases.len() < opts.max_bases {
            bases.push(Base {
                source: BaseSource::Line { index },
                omega: nu,
                denominator: 1,
                sigma: l.sigma,
            });
            for st in status.iter_mut() {
                if let LineStatus::Combination { m, .. } = st {
                    m.push(0);
                }
            }
            let mut m = vec![0; bases.len()];
            m[bases.len() - 1] = 1;
            status.push(LineStatus::Combination {
                m,
                error: 0.0,
                tol: l.sigma,
                false_match: 0.0,
            });
        } else {
            status.push(LineStatus::Unidentified);
        }
    }
    Ok((bases, status))
}

/// The smallest refinement that makes `nu` a significant combination: the first base
/// divided by q (2 ≤ q, its whole denominator at most `max_subharmonic`), or, failing
/// that, another base halved once (the doubling of a torus). Returns the base, q and the
/// line's status on the refined bases.
fn subharmonic(
    nu: f64,
    sigma: f64,
    bases: &[Base],
    opts: &IdentifyOptions,
) -> Option<(usize, u32, LineStatus)> {
    let first = (2..=opts.max_subharmonic).map(|q| (0, q));
    let others = (1..bases.len()).map(|j| (j, 2));
    for (j, q) in first.chain(others) {
        let Some(base) = bases.get(j) else { continue };
        if (j == 0 && base.denominator * q > opts.max_subharmonic)
            || (j > 0 && base.denominator > 1)
        {
            continue;
        }
        let mut refined = bases.to_vec();
        refined[j].denominator *= q;
        if let Some((m, error, tol, false_match)) = best_combination(nu, sigma, &refined, opts)
            && m[j] % i64::from(q) != 0
        {
            return Some((
                j,
                q,
                LineStatus::Combination {
                    m,
                    error,
                    tol,
                    false_match,
                },
            ));
        }
    }
    None
}

/// The uncertainty of each line of `whole` from the lines of the two halves (see the module
/// documentation): infinite when a half has no line within a half-record bin.
pub fn uncertainties(whole: &Naff, first: &Naff, second: &Naff) -> Vec<f64> {
    let n = (2.0 * PI / (whole.d_omega * whole.dt)).round() as usize;
    let floor = |amplitude: f64| precision_floor(n, whole.d_omega, 2.0 * whole.std / amplitude);
    let window = first.d_omega;
    let nearest = |half: &Naff, nu: f64| {
        half.lines
            .iter()
            .map(|l| l.omega)
            .min_by(|a, b| (a - nu).abs().total_cmp(&(b - nu).abs()))
            .filter(|v| (v - nu).abs() <= window)
    };
    whole
        .lines
        .iter()
        .map(
            |l| match (nearest(first, l.omega), nearest(second, l.omega)) {
                (Some(a), Some(b)) => (a - b)
                    .abs()
                    .max((a - l.omega).abs())
                    .max((b - l.omega).abs())
                    .max(floor(l.amplitude)),
                _ => f64::INFINITY,
            },
        )
        .collect()
}

/// The multiple of ε·max|xₙ| at or below which the standard deviation of a signal is
/// rounding: the signal is steady.
pub const STEADY_ROUNDING: f64 = 64.0;

/// The one rule of the module documentation: the verdict from whether the signal is
/// `steady`, the status of each examined line and the residual fraction of the variance.
/// The count is the number of bases some line uses.
///
/// ```
/// use wheelrail_core::analysis::frequency::*;
/// let opts = IdentifyOptions::default();
/// let line = |m: Vec<i64>| LineStatus::Combination { m, error: 0.0, tol: 1e-9, false_match: 1e-8 };
/// let lines = [line(vec![1, 0]), line(vec![0, 1]), line(vec![1, -1])];
/// assert_eq!(verdict(false, &lines, 1e-4, &opts), FrequencyVerdict::Frequencies { count: 2 });
/// assert_eq!(
///     verdict(false, &lines, 0.02, &opts),
///     FrequencyVerdict::Broadband { reason: BroadbandReason::Residual }
/// );
/// ```
pub fn verdict(
    steady: bool,
    lines: &[LineStatus],
    residual_fraction: f64,
    opts: &IdentifyOptions,
) -> FrequencyVerdict {
    let bases = lines
        .iter()
        .filter_map(|s| match s {
            LineStatus::Combination { m, .. } => Some(m.len()),
            _ => None,
        })
        .max()
        .unwrap_or(0);
    if steady {
        FrequencyVerdict::Steady
    } else if lines.contains(&LineStatus::Unresolved) {
        FrequencyVerdict::Broadband {
            reason: BroadbandReason::UnresolvedLine,
        }
    } else if lines.contains(&LineStatus::Unidentified) {
        FrequencyVerdict::Broadband {
            reason: BroadbandReason::UnidentifiedLine,
        }
    } else if residual_fraction > opts.max_residual_fraction {
        FrequencyVerdict::Broadband {
            reason: BroadbandReason::Residual,
        }
    } else {
        let used = (0..bases)
            .filter(|&i| {
                lines
                    .iter()
                    .any(|s| matches!(s, LineStatus::Combination { m, .. } if m.get(i).is_some_and(|&v| v != 0)))
            })
            .count();
        FrequencyVerdict::Frequencies { count: used }
    }
}

/// The measured frequency content of the real signal `samples` (step `dt`), with the
/// forcing frequency `forcing` when known: NAFF on the whole record and its halves, the
/// identification, and the verdict, by the rules of the module documentation.
///
/// Errors: fewer than 2 × [`MIN_SAMPLES`] samples (each half is analysed too), as [`naff`]
/// (a non-finite sample, `dt` ≤ 0), options out of range, `forcing` not finite or not > 0.
pub fn frequency_content(
    samples: &[f64],
    dt: f64,
    forcing: Option<f64>,
    opts: &FrequencyOptions,
) -> Result<FrequencyContent, ParamError> {
    if samples.len() < 2 * MIN_SAMPLES {
        return Err(ParamError::new(
            "samples.len()",
            samples.len() as f64,
            format!(
                "must be >= {}: the record and each of its halves need {MIN_SAMPLES} samples for \
                 a frequency analysis",
                2 * MIN_SAMPLES
            ),
        ));
    }
    opts.identify.validate()?;
    if let Some(w0) = forcing {
        check_positive("forcing", w0)?;
    }
    let whole = naff(samples, dt, &opts.naff)?;
    let half = samples.len() / 2;
    // The halves keep every line the whole has, and some weaker ones to match against.
    let half_opts = NaffOptions {
        max_terms: opts.naff.max_terms + opts.naff.max_terms / 2,
        min_relative_amplitude: opts.naff.min_relative_amplitude / 4.0,
        ..opts.naff
    };
    let (first, second) = rayon::join(
        || naff(&samples[..half], dt, &half_opts),
        || naff(&samples[half..2 * half], dt, &half_opts),
    );
    let (first, second) = (first?, second?);
    let sigma = uncertainties(&whole, &first, &second);
    let mut measured: Vec<MeasuredLine> = whole
        .lines
        .iter()
        .zip(&sigma)
        .map(|(&line, &sigma)| MeasuredLine { line, sigma })
        .collect();
    measured.sort_by(|a, b| b.line.amplitude.total_cmp(&a.line.amplitude));
    let scale = samples.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let std =
        (samples.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    let (bases, status) = identify(&measured, forcing, &opts.identify)?;
    let steady = std <= STEADY_ROUNDING * f64::EPSILON * scale || measured.is_empty();
    let verdict = verdict(steady, &status, whole.residual_fraction, &opts.identify);
    let lines = measured
        .iter()
        .zip(status)
        .map(|(m, status)| IdentifiedLine {
            omega: m.line.omega,
            amplitude: m.line.amplitude,
            phase: m.line.phase,
            sigma: m.sigma,
            status,
        })
        .collect();
    // Base sources index the sorted lines, which is the order identify saw.
    Ok(FrequencyContent {
        lines,
        bases,
        verdict,
        residual_fraction: whole.residual_fraction,
        d_omega: whole.d_omega,
        duration: whole.duration,
    })
}
