//! Whether the points of a sweep look unsettled: the evidence that its transient was too
//! short.
//!
//! This system has long transients, chaotic ones among them: over ω in [1.08, 1.15] with
//! the `paper` preset, 1 of 71 points is periodic after a transient of 200 forcing periods,
//! 29 after 500 and 42 after 2000. Within one run a chaotic transient cannot be told from
//! chaos, so the evidence is the share of aperiodic points. The rule, stated once in
//! [`SettlingEvidence::looks_unsettled`]: more than half of the points that ran are
//! aperiodic. It is a hint to rerun with a longer transient and compare, not a verdict on
//! the motion; the near misses (closest return within [`NEAR_MISS_FACTOR`] times the
//! tolerance, a transient still decaying) are counted for the message.

use crate::analysis::{MotionLabel, Periodicity};
use serde::Serialize;

/// An aperiodic point is a near miss when its closest stroboscopic return is within this
/// factor of the tolerance: a transient decaying like exp(−σt) needs only about ln(1e3)/σ
/// more time to reach the tolerance.
pub const NEAR_MISS_FACTOR: f64 = 1e3;

/// Counts over the points of a sweep that ran (failed points are left out).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct SettlingEvidence {
    /// Points that ran.
    pub points: usize,
    /// Of those, aperiodic.
    pub aperiodic: usize,
    /// Of the aperiodic ones, near misses.
    pub near_misses: usize,
}

impl SettlingEvidence {
    /// Collects the counts from the points' periodicity results.
    ///
    /// ```
    /// use wheelrail_core::analysis::settling::SettlingEvidence;
    /// use wheelrail_core::analysis::{MotionLabel, Periodicity};
    /// let miss = |m: f64| Periodicity {
    ///     p: 0, n: 0, label: MotionLabel::Aperiodic, impacts_per_period: 1.0,
    ///     mismatch: Some(m), tol_abs: 1e-6, points: 101,
    /// };
    /// // Four aperiodic points, three of them narrowly: an unsettled sweep.
    /// let e = SettlingEvidence::of(&[miss(3e-6), miss(2e-5), miss(1e-4), miss(0.2)]);
    /// assert_eq!((e.points, e.aperiodic, e.near_misses), (4, 4, 3));
    /// assert!(e.looks_unsettled());
    /// ```
    pub fn of<'a>(results: impl IntoIterator<Item = &'a Periodicity>) -> SettlingEvidence {
        let mut e = SettlingEvidence::default();
        for p in results {
            e.points += 1;
            if p.label == MotionLabel::Aperiodic {
                e.aperiodic += 1;
                if p.mismatch
                    .is_some_and(|m| m <= NEAR_MISS_FACTOR * p.tol_abs)
                {
                    e.near_misses += 1;
                }
            }
        }
        e
    }

    /// The rule: more than half of the points that ran are aperiodic.
    pub fn looks_unsettled(&self) -> bool {
        2 * self.aperiodic > self.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(label: MotionLabel, mismatch: Option<f64>) -> Periodicity {
        Periodicity {
            p: 1,
            n: 1,
            label,
            impacts_per_period: 1.0,
            mismatch,
            tol_abs: 1e-6,
            points: 101,
        }
    }

    fn evidence(periodic: usize, near: usize, far: usize, unknown: usize) -> SettlingEvidence {
        let mut v = Vec::new();
        v.extend((0..periodic).map(|_| point(MotionLabel::Periodic, Some(1e-9))));
        v.extend((0..near).map(|_| point(MotionLabel::Aperiodic, Some(5e-5))));
        v.extend((0..far).map(|_| point(MotionLabel::Aperiodic, Some(0.3))));
        v.extend((0..unknown).map(|_| point(MotionLabel::Aperiodic, None)));
        SettlingEvidence::of(&v)
    }

    #[test]
    fn mostly_aperiodic_looks_unsettled() {
        // The issue's case: 70 of 71 points aperiodic.
        assert!(evidence(1, 70, 0, 0).looks_unsettled());
        // Narrow or wide misses alike: a chaotic transient misses widely.
        assert!(evidence(1, 1, 60, 0).looks_unsettled());
        // A record too short to try any n is aperiodic too.
        assert!(evidence(0, 0, 0, 9).looks_unsettled());
    }

    #[test]
    fn half_or_fewer_aperiodic_does_not() {
        assert!(!evidence(40, 31, 0, 0).looks_unsettled());
        assert!(!evidence(5, 3, 2, 0).looks_unsettled());
        assert!(!evidence(6, 0, 0, 0).looks_unsettled());
        assert!(!SettlingEvidence::default().looks_unsettled());
    }

    #[test]
    fn the_boundary_is_the_near_miss_factor() {
        let at = point(MotionLabel::Aperiodic, Some(NEAR_MISS_FACTOR * 1e-6));
        let above = point(MotionLabel::Aperiodic, Some(NEAR_MISS_FACTOR * 1.01e-6));
        assert_eq!(SettlingEvidence::of(&[at]).near_misses, 1);
        assert_eq!(SettlingEvidence::of(&[above]).near_misses, 0);
        assert_eq!(SettlingEvidence::of(&[]), SettlingEvidence::default());
    }
}
