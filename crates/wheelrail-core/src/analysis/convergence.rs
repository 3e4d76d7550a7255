//! The convergence gate: the one rule that decides whether a label read from a finite
//! record stands, from evidence gathered about the record (see
//! `wheelrail::analysis::gate_run` for the gathering on the wheel-rail model).
//!
//! A record of a few hundred forcing periods can sit on a slowly converging transient: near
//! a Neimark-Sacker point the multipliers of a stable orbit lie just inside the unit circle
//! and turn by a near-rational fraction of a revolution per period, so the record repeats
//! approximately over several periods (a false 5/5) or not at all (a false "aperiodic").
//! The gate asks the orbit itself.
//!
//! The rule, stated once. Let `tol` be the periodicity test's absolute tolerance, H the
//! horizon (the cap of the adaptive extension, in forcing periods), and, for the orbit that
//! shooting found from the record's end state, m its minimal period, |μ|max the largest
//! modulus of its multipliers (those of the m-period map), d₀ and d₁ the largest distance
//! (∞-norm, to the nearest of the orbit's m stroboscopic points) of the stroboscopic points of
//! the record's first and last quarter, k the periods between the two quarters' starts.
//! 1. **Reached or converging.** The distance of a transient converging to a stable orbit
//!    decays like |μ|max^(k/m) over k periods. The record *approaches* the orbit when it
//!    shows at least half that decay in logarithm, d₁ <= d₀ · |μ|max^(k/(2m)) (a record that
//!    merely fluctuates about the orbit shows none; a faster mode only adds decay), or when
//!    it already lies within the tolerance, d₁ <= tol. If the orbit is stable
//!    (|μ|max < 1), approached, and d₁ <= B = tol · |μ|max^(−H/m), the motion is that
//!    orbit's: within H more periods its distance falls below the tolerance of the
//!    periodicity test. The state is
//!    **confirmed** when the record's own label is the orbit's p/n, **converging** otherwise
//!    (a false 5/5 or a false "aperiodic" next to a 1/1 focus). If the orbit is stable and
//!    approached but d₁ > B, the record is **approaching** it too slowly to be labelled
//!    within the horizon: not settled.
//! 2. **Unconfirmed.** A periodic record label p/n that rule 1 does not decide does not
//!    stand: it is **not settled**, with the reason (no orbit found, the orbit is unstable,
//!    or the record does not approach it).
//! 3. **Stationary or not.** An aperiodic record beside a stable orbit that it does not
//!    approach (a chaotic transient can end on it) is **not settled** until the transient
//!    reaches the cap; from there on, and without such an orbit, it needs a stationary spread: the standard
//!    deviations s₁, s₂ of each coordinate over the two halves of the record (h points each,
//!    at least [`MIN_HALF_POINTS`]) must agree within
//!    max(3 · sqrt((s₁² + s₂²) / (2(h − 1))), tol): the standard error of a sample standard
//!    deviation is s / sqrt(2(h − 1)) (normal approximation), and 3 is the same 3σ as
//!    [`crate::analysis::classify()`]'s bound; a difference below `tol` is not measurable. A
//!    spread that drifts is **not settled**, as is a record too short to test.
//! 4. **Torus, chaos or slow convergence.** A stationary aperiodic record is classed by the
//!    two leading Lyapunov exponents λ1, λ2 with their bounds ε1, ε2
//!    ([`ExponentEvidence::bound`], the bound of [`crate::analysis::classify()`]): λ1 > ε1
//!    **chaotic**; λ1 < −ε1 **not settled** (contracting: a converging orbit that shooting
//!    did not find); |λ1| <= ε1 and λ2 < −ε2 a **2-torus**; |λ1| <= ε1 and λ2 >= −ε2 a
//!    torus whose dimension the record does not resolve (**λ2 ≈ 0**: a 3-torus, or a 2-torus
//!    so close to its birth that its contraction is below the bound). Without exponents it
//!    stays **aperiodic, stationary**.
//!
//! A verdict that is not settled is what the adaptive extension acts on: the gathering
//! doubles the transient and asks again, up to the cap.

use crate::analysis::classify::{ExponentEvidence, MotionClass};
use crate::analysis::{MotionLabel, Periodicity};
use serde::{Deserialize, Serialize};

/// The fewest points per half of the record for the stationarity test: with h points, a
/// spread that vanishes in the second half (s₂ = 0) is told from a stationary one only
/// when s₁ > 3 s₁ / sqrt(2(h − 1)), that is h > 5.5.
pub const MIN_HALF_POINTS: usize = 6;

/// Standard errors within which the two halves' spreads must agree (the 3σ of
/// [`crate::analysis::classify()`]).
pub const SPREAD_SIGMAS: f64 = 3.0;

/// What shooting from the record's end state found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitCheck {
    /// Impacts per period of the orbit (over its minimal period).
    pub p: usize,
    /// The orbit's minimal period, in forcing periods.
    pub n: usize,
    /// |μ|max of the n-period map.
    pub modulus: f64,
    /// Largest distance (∞-norm) of the record's first-quarter stroboscopic points to the
    /// nearest point of the orbit.
    pub distance_start: f64,
    /// The same for the last quarter.
    pub distance_end: f64,
    /// Forcing periods between the starts of the first and the last quarter (k).
    pub separation: u64,
}

impl OrbitCheck {
    /// Whether every multiplier lies inside the unit circle.
    pub fn stable(&self) -> bool {
        self.modulus < 1.0
    }

    /// Whether the record approaches the orbit (rule 1): d₁ <= tol, or
    /// d₁ <= d₀ · |μ|max^(k/(2n)).
    pub fn approached(&self, tol: f64) -> bool {
        self.distance_end <= tol
            || self.distance_end
                <= self.distance_start
                    * self
                        .modulus
                        .powf(self.separation as f64 / (2.0 * self.n as f64))
    }

    /// The bound B = tol · |μ|max^(−horizon/n) on the end distance of rule 1: the distance
    /// from which a converging orbit reaches `tol` within `horizon` forcing periods
    /// (infinite for |μ|max = 0, `tol` for |μ|max >= 1).
    pub fn reach_bound(&self, tol: f64, horizon: u64) -> f64 {
        if !self.stable() {
            return tol;
        }
        tol * (-(horizon as f64) / self.n as f64 * self.modulus.ln()).exp()
    }
}

/// The spread of the record's stroboscopic points over its two halves (one number per state
/// coordinate, for a system of any size).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpreadCheck {
    /// Standard deviation of each coordinate over the first half.
    pub first: Vec<f64>,
    /// The same over the second half.
    pub second: Vec<f64>,
    /// Points in each half.
    pub half_points: usize,
}

impl SpreadCheck {
    /// The spreads of `points` (in time order) over their two halves; an odd middle point
    /// is left out.
    ///
    /// ```
    /// use wheelrail_core::analysis::convergence::SpreadCheck;
    /// let pts: Vec<[f64; 4]> = (0..20).map(|k| [(k % 2) as f64, 0.0, 0.0, 0.0]).collect();
    /// let s = SpreadCheck::of(&pts);
    /// assert_eq!(s.half_points, 10);
    /// assert_eq!(s.first[0], s.second[0]);
    /// assert!(s.stationary(1e-6));
    /// ```
    pub fn of<const N: usize>(points: &[[f64; N]]) -> SpreadCheck {
        let h = points.len() / 2;
        let std = |pts: &[[f64; N]]| -> Vec<f64> {
            (0..N)
                .map(|j| {
                    if pts.len() < 2 {
                        return f64::NAN;
                    }
                    let mean = pts.iter().map(|p| p[j]).sum::<f64>() / pts.len() as f64;
                    let var = pts.iter().map(|p| (p[j] - mean).powi(2)).sum::<f64>()
                        / (pts.len() - 1) as f64;
                    var.sqrt()
                })
                .collect()
        };
        SpreadCheck {
            first: std(&points[..h]),
            second: std(&points[points.len() - h..]),
            half_points: h,
        }
    }

    /// The bound of rule 3 for coordinate `j`: max(3 sqrt((s₁² + s₂²)/(2(h − 1))), tol).
    pub fn bound(&self, j: usize, tol: f64) -> f64 {
        let (a, b) = (self.first[j], self.second[j]);
        let h = self.half_points as f64;
        (SPREAD_SIGMAS * ((a * a + b * b) / (2.0 * (h - 1.0))).sqrt()).max(tol)
    }

    /// Rule 3: every coordinate's spreads agree within [`SpreadCheck::bound`] (false for a
    /// record below [`MIN_HALF_POINTS`] per half or with a non-finite spread).
    pub fn stationary(&self, tol: f64) -> bool {
        self.half_points >= MIN_HALF_POINTS
            && self.first.len() == self.second.len()
            && (0..self.first.len())
                .all(|j| (self.first[j] - self.second[j]).abs() <= self.bound(j, tol))
    }
}

/// Everything the gate decides on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GateEvidence {
    /// The record's periodicity test (its label and its absolute tolerance).
    pub periodicity: Periodicity,
    /// The orbit shooting found from the record's end, if it converged.
    pub orbit: Option<OrbitCheck>,
    /// Why shooting found no orbit, if it did not.
    pub shooting_error: Option<String>,
    /// The spread of the record's stroboscopic points over its halves.
    pub spread: SpreadCheck,
    /// λ1 and λ2 with their evidence, when computed.
    pub exponents: Option<[ExponentEvidence; 2]>,
    /// The horizon H of rule 1, in forcing periods (the cap of the extension).
    pub horizon: u64,
    /// Whether the record's transient has reached the cap (rule 3).
    #[serde(default)]
    pub at_cap: bool,
}

/// Why a periodic record label did not stand.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum Unconfirmed {
    /// Shooting from the end state did not converge.
    NoOrbit,
    /// The orbit found is unstable.
    Unstable {
        /// Its |μ|max.
        modulus: f64,
    },
    /// The orbit is stable, but the record does not show the decay towards it that the
    /// multipliers predict.
    NotApproaching {
        /// Its q's p.
        p: usize,
        /// Its minimal period.
        n: usize,
        /// d₀.
        distance_start: f64,
        /// d₁.
        distance_end: f64,
    },
}

/// The gate's verdict on a record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "kebab-case")]
pub enum GateVerdict {
    /// The record's p/n, confirmed by a stable orbit of minimal period n (rule 1).
    Confirmed {
        /// Impacts per period.
        p: usize,
        /// Minimal period.
        n: usize,
        /// |μ|max.
        modulus: f64,
    },
    /// A transient converging to a stable orbit whose p/n the record did not show (rule 1).
    Converging {
        /// Impacts per period of the orbit.
        p: usize,
        /// Its minimal period.
        n: usize,
        /// |μ|max.
        modulus: f64,
        /// d₁, the record's end distance to the orbit.
        distance: f64,
    },
    /// A record approaching a stable orbit, but from beyond the bound B (rule 1): not
    /// settled.
    Approaching {
        /// Impacts per period of the orbit.
        p: usize,
        /// Its minimal period.
        n: usize,
        /// |μ|max.
        modulus: f64,
        /// d₁.
        distance: f64,
        /// B.
        bound: f64,
    },
    /// A periodic record label that shooting did not confirm (rule 2).
    Unconfirmed {
        /// The record's p.
        p: usize,
        /// The record's n.
        n: usize,
        /// Why.
        why: Unconfirmed,
    },
    /// An aperiodic record beside a stable orbit it does not approach, before the cap
    /// (rule 3).
    BesideStable {
        /// Impacts per period of the orbit.
        p: usize,
        /// Its minimal period.
        n: usize,
        /// |μ|max.
        modulus: f64,
    },
    /// An aperiodic record whose spread drifts between its halves (rule 3).
    Drifting,
    /// An aperiodic record with fewer than [`MIN_HALF_POINTS`] points per half (rule 3).
    TooShort,
    /// Stationary and aperiodic, λ1 < −ε1: contracting towards an orbit shooting did not
    /// find (rule 4).
    Contracting,
    /// Stationary, λ1 > ε1 (rule 4).
    Chaotic,
    /// Stationary, λ1 ≈ 0, λ2 < −ε2: a 2-torus (rule 4).
    Torus2,
    /// Stationary, λ1 ≈ 0, λ2 ≈ 0: a torus whose dimension is not resolved (rule 4).
    TorusUnresolved,
    /// Stationary and aperiodic, no exponents computed (rule 4).
    Stationary,
}

impl GateVerdict {
    /// The label that stands: periodic p/n for rule 1, chaotic or quasi-periodic for rule 4,
    /// unclassified for a stationary record without exponents, not settled otherwise.
    pub fn class(&self) -> MotionClass {
        match *self {
            GateVerdict::Confirmed { p, n, .. } | GateVerdict::Converging { p, n, .. } => {
                MotionClass::Periodic { p, n }
            }
            GateVerdict::Chaotic => MotionClass::Chaotic,
            GateVerdict::Torus2 | GateVerdict::TorusUnresolved => MotionClass::QuasiPeriodic,
            GateVerdict::Stationary => MotionClass::Unclassified,
            GateVerdict::Unconfirmed { .. }
            | GateVerdict::Approaching { .. }
            | GateVerdict::BesideStable { .. }
            | GateVerdict::Drifting
            | GateVerdict::TooShort
            | GateVerdict::Contracting => MotionClass::NotSettled,
        }
    }

    /// The convergence state: `confirmed`, `converging`, `approaching`,
    /// `beside a stable orbit`, `unconfirmed`, `drifting`,
    /// `too short`, `contracting` or `stationary` (for chaos and tori as well).
    pub fn state(&self) -> &'static str {
        match self {
            GateVerdict::Confirmed { .. } => "confirmed",
            GateVerdict::Converging { .. } => "converging",
            GateVerdict::Approaching { .. } => "approaching",
            GateVerdict::BesideStable { .. } => "beside a stable orbit",
            GateVerdict::Unconfirmed { .. } => "unconfirmed",
            GateVerdict::Drifting => "drifting",
            GateVerdict::TooShort => "too short",
            GateVerdict::Contracting => "contracting",
            GateVerdict::Chaotic
            | GateVerdict::Torus2
            | GateVerdict::TorusUnresolved
            | GateVerdict::Stationary => "stationary",
        }
    }

    /// The short label: `p/n`, `chaotic`, `2-torus`, `torus (λ2 ≈ 0)`, `aperiodic` or
    /// `not settled`.
    pub fn label(&self) -> String {
        match self {
            GateVerdict::Confirmed { p, n, .. } | GateVerdict::Converging { p, n, .. } => {
                format!("{p}/{n}")
            }
            GateVerdict::Chaotic => "chaotic".into(),
            GateVerdict::Torus2 => "2-torus".into(),
            GateVerdict::TorusUnresolved => "torus (λ2 ≈ 0)".into(),
            GateVerdict::Stationary => "aperiodic".into(),
            _ => "not settled".into(),
        }
    }

    /// |μ|max of the orbit rule 1 found, when it found one.
    pub fn modulus(&self) -> Option<f64> {
        match *self {
            GateVerdict::Confirmed { modulus, .. }
            | GateVerdict::Converging { modulus, .. }
            | GateVerdict::Approaching { modulus, .. }
            | GateVerdict::BesideStable { modulus, .. } => Some(modulus),
            GateVerdict::Unconfirmed {
                why: Unconfirmed::Unstable { modulus },
                ..
            } => Some(modulus),
            _ => None,
        }
    }

    /// One line: label, state and |μ|max, e.g. `1/1, converging, |μ|max = 0.998`.
    ///
    /// ```
    /// use wheelrail_core::analysis::convergence::GateVerdict;
    /// let v = GateVerdict::Converging { p: 1, n: 1, modulus: 0.99812, distance: 3e-5 };
    /// assert_eq!(v.describe(), "1/1, converging, |μ|max = 0.998");
    /// ```
    pub fn describe(&self) -> String {
        let mut s = format!("{}, {}", self.label(), self.state());
        match self {
            GateVerdict::Unconfirmed { p, n, why } => {
                s = format!("not settled, unconfirmed {p}/{n}");
                match why {
                    Unconfirmed::NoOrbit => s.push_str(" (shooting did not converge)"),
                    Unconfirmed::Unstable { .. } => s.push_str(" (the orbit is unstable)"),
                    Unconfirmed::NotApproaching { p, n, .. } => s.push_str(&format!(
                        " (the record does not approach the stable {p}/{n})"
                    )),
                }
            }
            GateVerdict::Approaching {
                p,
                n,
                distance,
                bound,
                ..
            } => {
                s = format!(
                    "not settled, approaching {p}/{n} from {distance:.2e} (beyond the bound \
                     {bound:.2e})"
                );
            }
            GateVerdict::BesideStable { p, n, .. } => {
                s = format!("not settled, beside a stable {p}/{n} it does not approach");
            }
            _ => {}
        }
        if let Some(m) = self.modulus() {
            s.push_str(&format!(", |μ|max = {m:.3}"));
        }
        s
    }

    /// Whether the verdict stands without extending the transient: every verdict but those
    /// that are not settled.
    pub fn settled(&self) -> bool {
        self.class() != MotionClass::NotSettled
    }
}

/// The rule of this module, applied to `e`.
///
/// ```
/// use wheelrail_core::analysis::convergence::*;
/// use wheelrail_core::analysis::{MotionLabel, Periodicity};
/// // A record labelled 5/5 that lies 2e-6 from a stable 1/1 orbit with |μ|max = 0.998:
/// // after 3000 more periods the distance is 2e-6 · 0.998^3000 ≈ 5e-9, below the tolerance.
/// let periodicity = Periodicity { p: 5, n: 5, label: MotionLabel::Periodic,
///     impacts_per_period: 1.0, mismatch: Some(8e-7), tol_abs: 1e-6, points: 151 };
/// let orbit = OrbitCheck { p: 1, n: 1, modulus: 0.998, distance_start: 3e-6, distance_end: 2e-6, separation: 112 };
/// let spread = SpreadCheck { first: vec![1e-6; 4], second: vec![1e-6; 4], half_points: 75 };
/// let e = GateEvidence { periodicity, orbit: Some(orbit), shooting_error: None, spread,
///     exponents: None, horizon: 3000, at_cap: false };
/// assert_eq!(gate(&e).describe(), "1/1, converging, |μ|max = 0.998");
/// ```
pub fn gate(e: &GateEvidence) -> GateVerdict {
    let tol = e.periodicity.tol_abs;
    let record = (e.periodicity.label == MotionLabel::Periodic)
        .then_some((e.periodicity.p, e.periodicity.n));
    // Rule 1.
    let mut why = Unconfirmed::NoOrbit;
    if let Some(o) = e.orbit {
        let bound = o.reach_bound(tol, e.horizon);
        if !o.stable() {
            why = Unconfirmed::Unstable { modulus: o.modulus };
        } else if !o.approached(tol) {
            why = Unconfirmed::NotApproaching {
                p: o.p,
                n: o.n,
                distance_start: o.distance_start,
                distance_end: o.distance_end,
            };
        } else if o.distance_end > bound {
            return GateVerdict::Approaching {
                p: o.p,
                n: o.n,
                modulus: o.modulus,
                distance: o.distance_end,
                bound,
            };
        } else {
            return if record == Some((o.p, o.n)) {
                GateVerdict::Confirmed {
                    p: o.p,
                    n: o.n,
                    modulus: o.modulus,
                }
            } else {
                GateVerdict::Converging {
                    p: o.p,
                    n: o.n,
                    modulus: o.modulus,
                    distance: o.distance_end,
                }
            };
        }
    }
    // Rule 2.
    if let Some((p, n)) = record {
        return GateVerdict::Unconfirmed { p, n, why };
    }
    // Rule 3.
    if let Some(o) = e.orbit
        && o.stable()
        && !e.at_cap
    {
        return GateVerdict::BesideStable {
            p: o.p,
            n: o.n,
            modulus: o.modulus,
        };
    }
    if e.spread.half_points < MIN_HALF_POINTS {
        return GateVerdict::TooShort;
    }
    if !e.spread.stationary(tol) {
        return GateVerdict::Drifting;
    }
    // Rule 4.
    let Some([l1, l2]) = e.exponents else {
        return GateVerdict::Stationary;
    };
    let (b1, b2) = (l1.bound(), l2.bound());
    if !(l1.exponent.is_finite() && b1.is_finite() && l2.exponent.is_finite() && b2.is_finite()) {
        return GateVerdict::Stationary;
    }
    if l1.exponent > b1 {
        GateVerdict::Chaotic
    } else if l1.exponent < -b1 {
        GateVerdict::Contracting
    } else if l2.exponent < -b2 {
        GateVerdict::Torus2
    } else {
        GateVerdict::TorusUnresolved
    }
}

/// Near-miss counts of a set of gated points: how many record labels the gate changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct GateCounts {
    /// Points gated.
    pub points: usize,
    /// Periodic labels confirmed.
    pub confirmed: usize,
    /// Records relabelled as converging to a stable orbit (the near misses of a short
    /// transient).
    pub converging: usize,
    /// Periodic record labels that did not stand.
    pub unconfirmed: usize,
    /// Records approaching a stable orbit from beyond the bound.
    pub approaching: usize,
    /// Aperiodic records that are not settled (beside a stable orbit, drifting, too short,
    /// contracting).
    pub not_settled: usize,
    /// Stationary aperiodic records (chaos, tori, unclassified).
    pub stationary: usize,
}

impl GateCounts {
    /// Counts the verdicts.
    ///
    /// ```
    /// use wheelrail_core::analysis::convergence::{GateCounts, GateVerdict};
    /// let v = [GateVerdict::Converging { p: 1, n: 1, modulus: 0.99, distance: 1e-5 },
    ///          GateVerdict::Confirmed { p: 2, n: 2, modulus: 0.5 }, GateVerdict::Drifting];
    /// let c = GateCounts::of(&v);
    /// assert_eq!((c.points, c.converging, c.confirmed, c.not_settled), (3, 1, 1, 1));
    /// ```
    pub fn of<'a>(verdicts: impl IntoIterator<Item = &'a GateVerdict>) -> GateCounts {
        let mut c = GateCounts::default();
        for v in verdicts {
            c.points += 1;
            match v {
                GateVerdict::Confirmed { .. } => c.confirmed += 1,
                GateVerdict::Converging { .. } => c.converging += 1,
                GateVerdict::Unconfirmed { .. } => c.unconfirmed += 1,
                GateVerdict::Approaching { .. } => c.approaching += 1,
                GateVerdict::BesideStable { .. }
                | GateVerdict::Drifting
                | GateVerdict::TooShort
                | GateVerdict::Contracting => c.not_settled += 1,
                GateVerdict::Chaotic
                | GateVerdict::Torus2
                | GateVerdict::TorusUnresolved
                | GateVerdict::Stationary => c.stationary += 1,
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-6;
    const H: u64 = 3000;
    /// Just above and just below a threshold.
    const UP: f64 = 1.0 + 1e-9;
    const DOWN: f64 = 1.0 - 1e-9;

    fn record(p: usize, n: usize) -> Periodicity {
        Periodicity {
            p,
            n,
            label: if n > 0 {
                MotionLabel::Periodic
            } else {
                MotionLabel::Aperiodic
            },
            impacts_per_period: 1.0,
            mismatch: Some(5e-7),
            tol_abs: TOL,
            points: 151,
        }
    }

    fn orbit(p: usize, n: usize, modulus: f64, d0: f64, d1: f64) -> OrbitCheck {
        OrbitCheck {
            p,
            n,
            modulus,
            distance_start: d0,
            distance_end: d1,
            separation: 112,
        }
    }

    fn steady() -> SpreadCheck {
        SpreadCheck {
            first: vec![0.1, 0.2, 0.05, 0.01],
            second: vec![0.1, 0.2, 0.05, 0.01],
            half_points: 75,
        }
    }

    fn evidence(rec: Periodicity, o: Option<OrbitCheck>) -> GateEvidence {
        GateEvidence {
            periodicity: rec,
            orbit: o,
            shooting_error: None,
            spread: steady(),
            exponents: None,
            horizon: H,
            at_cap: false,
        }
    }

    fn exponent(value: f64, bound: f64) -> ExponentEvidence {
        // bound() = max(3σ, drift): set σ = bound/3 and no drift.
        ExponentEvidence {
            exponent: value,
            standard_error: bound / 3.0,
            drift: 0.0,
            time: 1000.0,
        }
    }

    fn with_exponents(l1: f64, l2: f64) -> GateVerdict {
        let mut e = evidence(record(0, 0), None);
        e.exponents = Some([exponent(l1, 0.01), exponent(l2, 0.02)]);
        gate(&e)
    }

    #[test]
    fn reach_bound_is_tol_over_mu_to_the_horizon() {
        let o = orbit(1, 1, 0.998, 1e-5, 1e-6);
        assert!((o.reach_bound(TOL, H) / (TOL * 0.998f64.powf(-3000.0)) - 1.0).abs() < 1e-12);
        // Per forcing period: a 2-period orbit's |μ| applies over two periods.
        let o2 = orbit(2, 2, 0.998, 1e-5, 1e-6);
        assert!((o2.reach_bound(TOL, H) / (TOL * 0.998f64.powf(-1500.0)) - 1.0).abs() < 1e-12);
        assert_eq!(orbit(1, 1, 1.2, 1.0, 1.0).reach_bound(TOL, H), TOL);
    }

    #[test]
    fn a_confirmed_label_needs_the_same_q_and_a_stable_orbit() {
        let o = orbit(2, 2, 0.6, 1e-9, 1e-10);
        assert_eq!(
            gate(&evidence(record(2, 2), Some(o))),
            GateVerdict::Confirmed {
                p: 2,
                n: 2,
                modulus: 0.6
            }
        );
        // Stable: |μ|max just below 1; just above, the label does not stand.
        let near = orbit(1, 1, DOWN, 1e-9, 1e-10);
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(near))),
            GateVerdict::Confirmed { .. }
        ));
        let over = orbit(1, 1, UP, 1e-9, 1e-10);
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(over))),
            GateVerdict::Unconfirmed {
                why: Unconfirmed::Unstable { .. },
                ..
            }
        ));
        // No orbit at all.
        assert_eq!(
            gate(&evidence(record(1, 1), None)),
            GateVerdict::Unconfirmed {
                p: 1,
                n: 1,
                why: Unconfirmed::NoOrbit
            }
        );
    }

    #[test]
    fn a_false_5_of_5_or_aperiodic_next_to_a_stable_1_of_1_is_converging() {
        let o = orbit(1, 1, 0.98, 3e-6, 4e-7);
        for rec in [record(5, 5), record(0, 0)] {
            assert_eq!(
                gate(&evidence(rec, Some(o))),
                GateVerdict::Converging {
                    p: 1,
                    n: 1,
                    modulus: 0.98,
                    distance: 4e-7
                }
            );
        }
        assert_eq!(
            gate(&evidence(record(5, 5), Some(o))).describe(),
            "1/1, converging, |μ|max = 0.980"
        );
    }

    #[test]
    fn the_end_distance_bound_decides_converging_against_approaching() {
        let mu = 0.999;
        let b = orbit(1, 1, mu, 1.0, 1.0).reach_bound(TOL, H);
        let inside = orbit(1, 1, mu, 1e-3, b * DOWN);
        let outside = orbit(1, 1, mu, 1e-3, b * UP);
        assert!(matches!(
            gate(&evidence(record(0, 0), Some(inside))),
            GateVerdict::Converging { .. }
        ));
        let v = gate(&evidence(record(0, 0), Some(outside)));
        assert!(matches!(v, GateVerdict::Approaching { .. }), "{v:?}");
        assert!(!v.settled());
        // The horizon enters the bound: a shorter horizon turns `inside` into approaching.
        let mut e = evidence(record(0, 0), Some(inside));
        e.horizon = H - 10;
        assert!(matches!(gate(&e), GateVerdict::Approaching { .. }));
    }

    #[test]
    fn approaching_needs_half_the_predicted_decay_or_the_tolerance() {
        let mu: f64 = 0.99;
        let d0 = 1e-4;
        // Half the decay over k = 112 periods: d0 · μ^56.
        let edge = d0 * mu.powf(56.0);
        let shown = orbit(1, 1, mu, d0, edge * DOWN);
        let not_shown = orbit(1, 1, mu, d0, edge * UP);
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(shown))),
            GateVerdict::Confirmed { .. }
        ));
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(not_shown))),
            GateVerdict::Unconfirmed {
                why: Unconfirmed::NotApproaching { .. },
                ..
            }
        ));
        // An aperiodic record that does not approach a stable orbit waits for the cap, then
        // goes on to the spread test.
        let mut e = evidence(record(0, 0), Some(not_shown));
        assert!(matches!(
            gate(&e),
            GateVerdict::BesideStable { p: 1, n: 1, .. }
        ));
        assert!(!gate(&e).settled());
        e.at_cap = true;
        assert_eq!(gate(&e), GateVerdict::Stationary);
        // Within the tolerance the decay is not asked for (a record at the round-off floor).
        let at_floor = orbit(1, 1, 0.5, 1e-12, TOL * DOWN);
        let above_floor = orbit(1, 1, 0.5, 1e-12, TOL * UP);
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(at_floor))),
            GateVerdict::Confirmed { .. }
        ));
        assert!(matches!(
            gate(&evidence(record(1, 1), Some(above_floor))),
            GateVerdict::Unconfirmed { .. }
        ));
    }

    #[test]
    fn an_unstable_orbit_leaves_an_aperiodic_record_to_the_spread() {
        let o = orbit(1, 1, 1.01, 1e-3, 1e-4);
        assert_eq!(
            gate(&evidence(record(0, 0), Some(o))),
            GateVerdict::Stationary
        );
    }

    #[test]
    fn spread_test_thresholds() {
        // s1 = 0.1 over h = 51 points: the bound is 3 sqrt((s1² + s2²)/100).
        let h = 51;
        let bound_at = |s2: f64| 3.0 * ((0.01 + s2 * s2) / 100.0f64).sqrt();
        // Solve s2 = 0.1 − bound(s2) by fixed point.
        let mut s2 = 0.05;
        for _ in 0..200 {
            s2 = 0.1 - bound_at(s2);
        }
        let make = |second: f64| SpreadCheck {
            first: vec![0.1, 0.0, 0.0, 0.0],
            second: vec![second, 0.0, 0.0, 0.0],
            half_points: h,
        };
        assert!(make(s2 * UP).stationary(TOL));
        assert!(!make(s2 * (1.0 - 1e-6)).stationary(TOL));
        // The floor: a difference at the tolerance is not measurable.
        let tiny = |d: f64| SpreadCheck {
            first: vec![0.0; 4],
            second: vec![d, 0.0, 0.0, 0.0],
            half_points: h,
        };
        assert!(tiny(TOL * DOWN).stationary(TOL));
        assert!(!tiny(TOL * 1.5).stationary(TOL));
        // Non-finite spreads are never stationary.
        assert!(!tiny(f64::NAN).stationary(TOL));
    }

    #[test]
    fn drifting_and_too_short_records_are_not_settled() {
        let mut e = evidence(record(0, 0), None);
        e.spread.second = vec![0.05, 0.2, 0.05, 0.01];
        assert_eq!(gate(&e), GateVerdict::Drifting);
        assert!(!gate(&e).settled());
        let mut e = evidence(record(0, 0), None);
        e.spread.half_points = MIN_HALF_POINTS - 1;
        assert_eq!(gate(&e), GateVerdict::TooShort);
        e.spread.half_points = MIN_HALF_POINTS;
        assert_eq!(gate(&e), GateVerdict::Stationary);
    }

    #[test]
    fn min_half_points_is_where_a_vanishing_spread_becomes_detectable() {
        let vanish = |h: usize| SpreadCheck {
            first: vec![1.0, 0.0, 0.0, 0.0],
            second: vec![0.0; 4],
            half_points: h,
        };
        // The bound alone: at h = MIN_HALF_POINTS a vanishing spread exceeds it, below not.
        assert!(vanish(MIN_HALF_POINTS).bound(0, 0.0) < 1.0);
        assert!(vanish(MIN_HALF_POINTS - 1).bound(0, 0.0) > 1.0);
    }

    #[test]
    fn exponents_decide_chaos_tori_and_contraction_at_their_bounds() {
        let (e1, e2) = (0.01, 0.02);
        assert_eq!(with_exponents(e1 * UP, -1.0), GateVerdict::Chaotic);
        assert_eq!(with_exponents(e1 * DOWN, -1.0), GateVerdict::Torus2);
        assert_eq!(with_exponents(-e1 * DOWN, -1.0), GateVerdict::Torus2);
        assert_eq!(with_exponents(-e1 * UP, -1.0), GateVerdict::Contracting);
        assert_eq!(with_exponents(0.0, -e2 * UP), GateVerdict::Torus2);
        assert_eq!(
            with_exponents(0.0, -e2 * DOWN),
            GateVerdict::TorusUnresolved
        );
        assert_eq!(with_exponents(f64::NAN, -1.0), GateVerdict::Stationary);
        assert_eq!(with_exponents(0.5, -1.0).class(), MotionClass::Chaotic);
        assert_eq!(
            with_exponents(0.0, -1.0).class(),
            MotionClass::QuasiPeriodic
        );
        assert_eq!(with_exponents(-0.5, -1.0).class(), MotionClass::NotSettled);
    }

    #[test]
    fn spread_of_points_is_the_sample_standard_deviation_of_each_half() {
        // Halves [0, 2] and [10, 14]: standard deviations sqrt(2) and sqrt(8).
        let pts = [
            [0.0; 4],
            [2.0, 0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0, 0.0],
            [14.0, 0.0, 0.0, 0.0],
        ];
        let s = SpreadCheck::of(&pts);
        assert_eq!(s.half_points, 2);
        assert!((s.first[0] - 2f64.sqrt()).abs() < 1e-15);
        assert!((s.second[0] - 8f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn counts_and_states() {
        let v = [
            GateVerdict::Confirmed {
                p: 1,
                n: 1,
                modulus: 0.5,
            },
            GateVerdict::Approaching {
                p: 1,
                n: 1,
                modulus: 0.999,
                distance: 1e-4,
                bound: 1e-5,
            },
            GateVerdict::Unconfirmed {
                p: 3,
                n: 3,
                why: Unconfirmed::NoOrbit,
            },
            GateVerdict::TooShort,
            GateVerdict::Torus2,
        ];
        let c = GateCounts::of(&v);
        assert_eq!(
            (
                c.points,
                c.confirmed,
                c.approaching,
                c.unconfirmed,
                c.not_settled,
                c.stationary
            ),
            (5, 1, 1, 1, 1, 1)
        );
        assert_eq!(v[1].state(), "approaching");
        assert_eq!(v[2].class(), MotionClass::NotSettled);
        assert_eq!(
            v[2].describe(),
            "not settled, unconfirmed 3/3 (shooting did not converge)"
        );
    }
}
