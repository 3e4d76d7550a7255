//! Classification of periodic motion q = p/n: p impacts in n forcing periods (the notation
//! of the paper's ref. \[41\], Luo & Xie).
//!
//! The period n is read off the stroboscopic section, once per forcing period: the motion
//! is n-periodic when every stroboscopic point returns to within the tolerance after n
//! periods, across the whole recorded window. The impact count p is then counted in every
//! window of n consecutive periods (sliding by one period), and must be the same in all of
//! them: an n-periodic motion has the same impacts in any n periods. Non-finite states never
//! match.

use serde::Serialize;

/// Options of the detection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct PeriodicityOptions {
    /// Relative tolerance: points match when they differ by at most `tol` times the largest
    /// state magnitude on the section (∞-norm), floored at `tol` itself.
    pub tol: f64,
    /// Largest period n tried.
    pub n_max: usize,
}

impl Default for PeriodicityOptions {
    fn default() -> Self {
        PeriodicityOptions {
            tol: 1e-6,
            n_max: 64,
        }
    }
}

/// Whether a periodic orbit was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MotionLabel {
    /// n-periodic within the tolerance.
    Periodic,
    /// No period up to `n_max`: quasi-periodic, chaotic, or not yet settled.
    Aperiodic,
}

impl MotionLabel {
    /// `periodic` or `aperiodic`.
    pub fn name(self) -> &'static str {
        match self {
            MotionLabel::Periodic => "periodic",
            MotionLabel::Aperiodic => "aperiodic",
        }
    }
}

/// The result of the detection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct Periodicity {
    /// Impacts per period of the motion (0 when aperiodic).
    pub p: usize,
    /// Forcing periods per period of the motion (0 when aperiodic).
    pub n: usize,
    /// The label.
    pub label: MotionLabel,
    /// Impacts per forcing period over the whole window.
    pub impacts_per_period: f64,
    /// For the detected n, the largest mismatch |S_{k+n} − S_k|∞ over the window; for an
    /// aperiodic motion, the smallest such mismatch over all n tried; `None` when the
    /// record was too short to try any n.
    pub mismatch: Option<f64>,
    /// The absolute tolerance it was compared with.
    pub tol_abs: f64,
    /// Stroboscopic points used.
    pub points: usize,
}

impl Periodicity {
    /// "p/n" or "aperiodic".
    pub fn q(&self) -> String {
        match self.label {
            MotionLabel::Periodic => format!("{}/{}", self.p, self.n),
            MotionLabel::Aperiodic => "aperiodic".to_string(),
        }
    }
}

/// Detects q = p/n from stroboscopic states `strobe` (one per forcing period, consecutive,
/// starting at time `strobe_t0`) and the impact times in the same window.
///
/// ```
/// use wheelrail_core::analysis::{detect_period, PeriodicityOptions};
/// // A 2-periodic stroboscopic sequence with one impact per period.
/// let strobe: Vec<[f64; 2]> = (0..20).map(|k| if k % 2 == 0 { [1.0, 0.0] } else { [0.5, 0.1] }).collect();
/// let impacts: Vec<f64> = (0..19).map(|k| k as f64 + 0.3).collect();
/// let p = detect_period(&strobe, 0.0, 1.0, &impacts, PeriodicityOptions::default());
/// assert_eq!((p.p, p.n), (2, 2));
/// ```
pub fn detect_period<const N: usize>(
    strobe: &[[f64; N]],
    strobe_t0: f64,
    period: f64,
    impact_times: &[f64],
    opts: PeriodicityOptions,
) -> Periodicity {
    let k = strobe.len();
    let periods = k.saturating_sub(1);
    let t_end = strobe_t0 + periods as f64 * period;
    let in_window = |t: f64| t >= strobe_t0 && t < t_end;
    let total_impacts = impact_times.iter().filter(|&&t| in_window(t)).count();
    let impacts_per_period = if periods > 0 {
        total_impacts as f64 / periods as f64
    } else {
        0.0
    };
    let scale = strobe
        .iter()
        .flat_map(|s| s.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0);
    let tol_abs = opts.tol * scale;
    let mut best_mismatch = f64::INFINITY;
    let aperiodic = |mismatch: f64| Periodicity {
        p: 0,
        n: 0,
        label: MotionLabel::Aperiodic,
        impacts_per_period,
        mismatch: mismatch.is_finite().then_some(mismatch),
        tol_abs,
        points: k,
    };
    for n in 1..=opts.n_max {
        // Every point must be compared at least once.
        if k < 2 * n {
            break;
        }
        let mismatch = (0..k - n)
            .map(|i| {
                strobe[i]
                    .iter()
                    .zip(&strobe[i + n])
                    // NaN compares as an infinite mismatch, never as a match.
                    .map(|(a, b)| {
                        let d = (a - b).abs();
                        if d.is_nan() { f64::INFINITY } else { d }
                    })
                    .fold(0.0f64, f64::max)
            })
            .fold(0.0f64, f64::max);
        best_mismatch = best_mismatch.min(mismatch);
        if mismatch > tol_abs {
            continue;
        }
        // Impacts in every window of n consecutive periods must agree.
        let counts: Vec<usize> = (0..=periods - n)
            .map(|j| {
                let a = strobe_t0 + j as f64 * period;
                let b = a + n as f64 * period;
                impact_times.iter().filter(|&&t| t >= a && t < b).count()
            })
            .collect();
        if counts.windows(2).all(|w| w[0] == w[1]) {
            return Periodicity {
                p: counts.first().copied().unwrap_or(0),
                n,
                label: MotionLabel::Periodic,
                impacts_per_period,
                mismatch: Some(mismatch),
                tol_abs,
                points: k,
            };
        }
    }
    aperiodic(best_mismatch)
}
