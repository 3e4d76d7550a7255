//! Grazing as a discontinuity-induced bifurcation: the rule that tells a smooth
//! bifurcation's sign change from the multiplier jump at a grazing.
//!
//! Where an orbit grazes a switching surface its impact count changes and its monodromy
//! matrix jumps (a new crossing brings in a saltation matrix), so its multipliers leap from
//! one set to another without passing through ±1 or the unit circle on the way (di Bernardo,
//! Budd, Champneys & Kowalczyk, *Piecewise-smooth Dynamical Systems*, 2008, ch. 8; Nordmark
//! 1991). The smooth test functions det(DPⁿ ∓ I) and det(DPⁿ ⊙ DPⁿ − I) then change sign
//! across the grazing, and a locator that follows the sign change converges onto the
//! grazing value: the fault this module's rule removes (a "period doubling" at ω = 1.15 and
//! a "fold" at ω = 0.8 within 1e-11 of the grazing of the wheel-rail model).
//!
//! **The rule, stated once ([`sign_change_cause`]):** between two branch points `a` and
//! `b`, a smooth test function that changes sign is a smooth bifurcation unless the step
//! holds a change of the impact count, located to a bracket `[g⁻, g⁺]` (the last corrected
//! point with the count of `a`, the first with another), and the test function keeps its
//! sign on `[a, g⁻]` and on `[g⁺, b]`: then its only sign change is across the grazing's
//! bracket, the multipliers jumped there, and the point is the grazing (reported once, with
//! the multipliers on either side, [`MultiplierJump`]), never a fold, a period doubling or
//! a Neimark-Sacker point. And a smooth sign change that its locator places where the orbit
//! touches the surface (the extremum of the surface function nearest zero within
//! [`GRAZING_TOUCH`], [`touches_surface`]) is the grazing's too: with a compliant contact the
//! multipliers do not jump in one step but change with an unbounded slope just past the
//! grazing (the contact time grows like the square root of the penetration; Kundu, Banerjee,
//! Ing, Pavlovskaia & Wiercigroch, Physica D 2012), so a test function can finish its change
//! a few 1e-11 past the grazing's bracket (the wheel-rail model at ω = 0.8: a
//! "Neimark-Sacker point" 3e-11 past the grazing, at a penetration of about 1e-10).

use super::floquet::Floquet;
use serde::{Deserialize, Serialize};

/// Distance to the impact surface within which an orbit touches it: a branch that stops
/// there ends at a grazing, and a smooth test function's sign change located there is the
/// grazing's ([`touches_surface`]).
pub const GRAZING_TOUCH: f64 = 1e-6;

/// Whether an orbit whose surface-function extremum nearest zero is `distance` touches the
/// surface (`|distance| <= GRAZING_TOUCH`); `None` (no extremum) never does.
///
/// ```
/// use wheelrail_core::stability::{GRAZING_TOUCH, touches_surface};
/// assert!(touches_surface(Some(-0.5 * GRAZING_TOUCH)));
/// assert!(!touches_surface(Some(2.0 * GRAZING_TOUCH)) && !touches_surface(None));
/// ```
pub fn touches_surface(distance: Option<f64>) -> bool {
    distance.is_some_and(|d| d.abs() <= GRAZING_TOUCH)
}

/// The multipliers on either side of a grazing, where they jump instead of crossing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiplierJump {
    /// At the last located point with the impact count of the earlier branch point.
    pub before: Floquet,
    /// At the first located point with the other count.
    pub after: Floquet,
}

/// What a smooth test function's values between two branch points say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SignChangeCause {
    /// No sign change between the branch points.
    NoChange,
    /// A sign change of a smooth bifurcation (within a stretch of constant impact count).
    Smooth,
    /// A sign change only across a grazing's bracket: the multipliers' jump.
    Grazing,
}

/// The rule of the module's notes: the cause of a test function's sign change from its
/// values at the branch points `a` and `b` and, when the impact count changes between them,
/// at the ends `(g⁻, g⁺)` of the located bracket of that change. Two values differ in sign
/// when the product of their `signum`s is negative, as the detector's other tests read
/// them (so a NaN never makes a sign change).
///
/// ```
/// use wheelrail_core::stability::{SignChangeCause, sign_change_cause};
/// // det(DP + I) jumps from + to − across the grazing and nowhere else: the grazing's jump.
/// assert_eq!(sign_change_cause(0.5, Some((0.4, -3.0)), -2.0), SignChangeCause::Grazing);
/// // It changes sign before the grazing: a period doubling of its own.
/// assert_eq!(sign_change_cause(0.5, Some((-0.1, -3.0)), -2.0), SignChangeCause::Smooth);
/// // No grazing in the step.
/// assert_eq!(sign_change_cause(0.5, None, -2.0), SignChangeCause::Smooth);
/// ```
pub fn sign_change_cause(a: f64, grazing: Option<(f64, f64)>, b: f64) -> SignChangeCause {
    let differ = |x: f64, y: f64| x.signum() * y.signum() < 0.0;
    if !differ(a, b) {
        return SignChangeCause::NoChange;
    }
    match grazing {
        Some((before, after)) if !differ(a, before) && !differ(after, b) => {
            SignChangeCause::Grazing
        }
        _ => SignChangeCause::Smooth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every outcome of the rule, and each boundary of its sign test (a value just above and
    /// just below zero at each of the four places).
    #[test]
    fn touching_is_within_the_touch_distance_either_side() {
        let (above, below) = (GRAZING_TOUCH * (1.0 + 1e-12), GRAZING_TOUCH * (1.0 - 1e-12));
        assert!(touches_surface(Some(below)) && touches_surface(Some(-below)));
        assert!(touches_surface(Some(GRAZING_TOUCH)) && touches_surface(Some(0.0)));
        assert!(!touches_surface(Some(above)) && !touches_surface(Some(-above)));
        assert!(!touches_surface(Some(f64::NAN)) && !touches_surface(None));
    }

    #[test]
    fn every_outcome_of_the_rule() {
        use SignChangeCause::{Grazing, NoChange, Smooth};
        let e = 1e-300;
        // No sign change: whatever the grazing bracket says.
        assert_eq!(sign_change_cause(1.0, None, 2.0), NoChange);
        assert_eq!(sign_change_cause(1.0, Some((-1.0, -1.0)), 2.0), NoChange);
        assert_eq!(sign_change_cause(-e, Some((1.0, -1.0)), -2.0), NoChange);
        // A change without a grazing in the step: smooth.
        assert_eq!(sign_change_cause(e, None, -e), Smooth);
        assert_eq!(sign_change_cause(-e, None, e), Smooth);
        // Across the grazing bracket only: the jump.
        assert_eq!(sign_change_cause(1.0, Some((e, -e)), -1.0), Grazing);
        assert_eq!(sign_change_cause(-1.0, Some((-e, e)), 1.0), Grazing);
        // The sign already changed before the grazing (g⁻ on b's side): smooth.
        assert_eq!(sign_change_cause(1.0, Some((-e, -1.0)), -1.0), Smooth);
        // It changes after the grazing (g⁺ on a's side): smooth.
        assert_eq!(sign_change_cause(1.0, Some((1.0, e)), -1.0), Smooth);
        // Three changes (before, across and after): a smooth one exists.
        assert_eq!(sign_change_cause(1.0, Some((-1.0, 1.0)), -1.0), Smooth);
        // A NaN is no sign change.
        assert_eq!(sign_change_cause(f64::NAN, None, -1.0), NoChange);
    }
}
