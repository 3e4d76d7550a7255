//! The one rule that labels a motion: periodic with q = p/n, quasi-periodic, chaotic, or
//! not settled, from the periodicity test and the largest Lyapunov exponent with an error
//! bound derived from the estimate itself.
//!
//! The rule, stated once:
//! 1. If the stroboscopic points repeat (see [`crate::analysis::detect_period`]), the motion
//!    is **periodic** with its q = p/n.
//! 2. Otherwise the largest exponent λ1 decides, against its bound ε (see
//!    [`ExponentEvidence::bound`]):
//!    - λ1 > ε: **chaotic**;
//!    - |λ1| <= ε: **quasi-periodic** (a zero exponent within the resolution of the run);
//!    - λ1 < −ε: **not settled**: the motion contracts, so it is a periodic orbit that the
//!      run has not reached yet, or one whose period exceeds the largest n tried.
//! 3. An aperiodic motion without an exponent is **unclassified**.
//!
//! The bound ε = max(3 σ, |λ1(second half) − λ1(first half)|), where σ is the standard error
//! of the mean over [`EVIDENCE_BLOCKS`] equal blocks of the averaging time. The first term is
//! the statistical spread of a chaotic estimate (Benettin et al. 1980 note the 1/sqrt(t)
//! convergence); the second is the drift of a zero exponent, whose finite-time estimate
//! decays like ln(t)/t for a sheared torus, so the two halves disagree by about the estimate
//! itself.

use crate::analysis::{MotionLabel, Periodicity};
use serde::{Deserialize, Serialize};

/// Number of blocks over which the standard error of an exponent is estimated.
pub const EVIDENCE_BLOCKS: usize = 8;

/// A finite-time Lyapunov exponent with the evidence for its error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExponentEvidence {
    /// The estimate over the whole averaging time (per unit time).
    pub exponent: f64,
    /// Standard error of the mean over [`EVIDENCE_BLOCKS`] blocks.
    pub standard_error: f64,
    /// |estimate over the second half − estimate over the first half|.
    pub drift: f64,
    /// The averaging time.
    pub time: f64,
}

impl ExponentEvidence {
    /// Builds the evidence from the log growth of each renormalisation interval, all of
    /// length `interval`. Needs at least two intervals; blocks hold whole intervals, and
    /// any remainder joins the last block.
    ///
    /// ```
    /// use wheelrail_core::analysis::classify::ExponentEvidence;
    /// // Growth ln 2 in every interval of length 1: λ = ln 2, no spread, no drift.
    /// let e = ExponentEvidence::from_growths(&[std::f64::consts::LN_2; 16], 1.0);
    /// assert!((e.exponent - std::f64::consts::LN_2).abs() < 1e-15);
    /// assert!(e.standard_error < 1e-15 && e.drift < 1e-15);
    /// ```
    pub fn from_growths(growths: &[f64], interval: f64) -> ExponentEvidence {
        let k = growths.len();
        let rate = |g: &[f64]| g.iter().sum::<f64>() / (g.len() as f64 * interval);
        let exponent = if k > 0 { rate(growths) } else { f64::NAN };
        let half = k / 2;
        let drift = if half > 0 {
            (rate(&growths[half..]) - rate(&growths[..half])).abs()
        } else {
            f64::NAN
        };
        let blocks = EVIDENCE_BLOCKS.min(k);
        let standard_error = if blocks >= 2 {
            let size = k / blocks;
            let means: Vec<f64> = (0..blocks)
                .map(|b| {
                    let end = if b + 1 == blocks { k } else { (b + 1) * size };
                    rate(&growths[b * size..end])
                })
                .collect();
            let mean = means.iter().sum::<f64>() / blocks as f64;
            let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
            (var / blocks as f64).sqrt()
        } else {
            f64::NAN
        };
        ExponentEvidence {
            exponent,
            standard_error,
            drift,
            time: k as f64 * interval,
        }
    }

    /// The bound ε = max(3σ, drift) that separates a zero exponent from a non-zero one.
    pub fn bound(&self) -> f64 {
        (3.0 * self.standard_error).max(self.drift)
    }
}

/// The label of a motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "class", rename_all = "kebab-case")]
pub enum MotionClass {
    /// Periodic with p impacts in n forcing periods.
    Periodic {
        /// Impacts per period of the motion.
        p: usize,
        /// Forcing periods per period of the motion.
        n: usize,
    },
    /// Aperiodic with λ1 within its bound of zero.
    QuasiPeriodic,
    /// Aperiodic with λ1 above its bound.
    Chaotic,
    /// Aperiodic but contracting (λ1 below minus its bound): not yet on its attractor.
    NotSettled,
    /// Aperiodic, and no exponent was computed.
    Unclassified,
}

impl MotionClass {
    /// `p/n periodic`, `quasi-periodic`, `chaotic`, `not settled` or `unclassified`.
    pub fn name(&self) -> String {
        match self {
            MotionClass::Periodic { p, n } => format!("{p}/{n} periodic"),
            MotionClass::QuasiPeriodic => "quasi-periodic".into(),
            MotionClass::Chaotic => "chaotic".into(),
            MotionClass::NotSettled => "not settled".into(),
            MotionClass::Unclassified => "unclassified".into(),
        }
    }

    /// Whether the motion is periodic.
    pub fn is_periodic(&self) -> bool {
        matches!(self, MotionClass::Periodic { .. })
    }
}

/// Labels a motion by the rule of this module.
///
/// ```
/// use wheelrail_core::analysis::classify::{ExponentEvidence, MotionClass, classify};
/// use wheelrail_core::analysis::{detect_period, PeriodicityOptions};
/// // An aperiodic record (a ramp never repeats) with λ1 = 0.07 ± 0.002: chaotic.
/// let strobe: Vec<[f64; 1]> = (0..40).map(|k| [k as f64]).collect();
/// let per = detect_period(&strobe, 0.0, 1.0, &[], PeriodicityOptions::default());
/// let lambda = ExponentEvidence { exponent: 0.07, standard_error: 0.002, drift: 0.003, time: 500.0 };
/// assert_eq!(classify(&per, Some(&lambda)), MotionClass::Chaotic);
/// ```
pub fn classify(periodicity: &Periodicity, lambda1: Option<&ExponentEvidence>) -> MotionClass {
    if periodicity.label == MotionLabel::Periodic {
        return MotionClass::Periodic {
            p: periodicity.p,
            n: periodicity.n,
        };
    }
    let Some(l) = lambda1 else {
        return MotionClass::Unclassified;
    };
    let bound = l.bound();
    if !l.exponent.is_finite() || !bound.is_finite() {
        MotionClass::Unclassified
    } else if l.exponent > bound {
        MotionClass::Chaotic
    } else if l.exponent >= -bound {
        MotionClass::QuasiPeriodic
    } else {
        MotionClass::NotSettled
    }
}
