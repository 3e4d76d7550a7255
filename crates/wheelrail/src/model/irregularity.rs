//! The weld-joint irregularity of paper Eq 1, as a function of position along the rail.
//!
//! Eq 1 is printed with `t` standing both for time and (through `v t`) for distance; read
//! with s = v t in metres over a joint of length L = 1 m it is a three-piece cosine profile:
//!
//! - s ∈ [0, (L−λ)/2] and [(L+λ)/2, L]: the long wave ½δ1 (1 − cos 2πs/L);
//! - s ∈ [(L−λ)/2, (L+λ)/2]: the short wave ½δ2 [1 − cos 2π(s − (L−λ)/2)/λ] on top of the
//!   long wave's value at the start of the piece, ½δ1 [1 − cos π(L−λ)/L].
//!
//! The profile is continuous. It is zero outside [0, L].

use crate::error::{ParamError, check_positive};
use serde::{Deserialize, Serialize};

/// The joint shapes the paper names (§2, Fig 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum JointShape {
    /// The rail top rises by the Eq 1 profile (a weld hump; Fig 2).
    #[default]
    Convex,
    /// The rail top dips by the Eq 1 profile.
    Concave,
    /// A harmonic short wave over the whole joint on top of the convex long wave: the long
    /// wave ½δ1 (1 − cos 2πs/L) plus ½δ2 (1 − cos 2πns/L), with n = round(L/λ) ≥ 1 so that
    /// the short wave closes at both ends of the joint (its wavelength is L/n ≈ λ).
    Harmonic,
}

impl JointShape {
    /// Every shape.
    pub const ALL: [JointShape; 3] = [
        JointShape::Convex,
        JointShape::Concave,
        JointShape::Harmonic,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            JointShape::Convex => "convex",
            JointShape::Concave => "concave",
            JointShape::Harmonic => "harmonic",
        }
    }

    /// Parses a shape name.
    pub fn parse(name: &str) -> Result<JointShape, super::params::UnknownName> {
        JointShape::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| super::params::UnknownName {
                kind: "joint shape",
                name: name.to_string(),
                known: JointShape::ALL
                    .iter()
                    .map(|s| s.name().to_string())
                    .collect(),
            })
    }
}

/// A weld-joint profile.
///
/// ```
/// use wheelrail::model::{JointProfile, JointShape};
/// let j = JointProfile::paper(JointShape::Convex);
/// // The peak sits at mid-joint: long wave δ1 plus short wave δ2 on the long wave's level.
/// let peak = j.elevation_mm(0.5);
/// let level = 0.5 * 0.3 * (1.0 - (std::f64::consts::PI * 0.9).cos());
/// assert!((peak - (level + 0.2)).abs() < 1e-12);
/// assert_eq!(j.elevation_mm(-0.1), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointProfile {
    /// Shape.
    pub shape: JointShape,
    /// δ1, long-wave depth (mm).
    pub delta1_mm: f64,
    /// δ2, short-wave depth (mm).
    pub delta2_mm: f64,
    /// λ, short-wave wavelength (m).
    pub lambda_m: f64,
    /// L, joint length (m); Eq 1 uses 1 m.
    pub length_m: f64,
}

impl JointProfile {
    /// The paper's values: δ1 = 0.3 mm, δ2 = 0.2 mm (so that p2 = 0.4, §5), λ = 0.1 m (§2:
    /// "a wavelength of about 0.1 m"), L = 1 m.
    pub fn paper(shape: JointShape) -> Self {
        JointProfile {
            shape,
            delta1_mm: 0.3,
            delta2_mm: 0.2,
            lambda_m: 0.1,
            length_m: 1.0,
        }
    }

    /// Checks the rules: depths >= 0, 0 < λ < L.
    pub fn validate(&self) -> Result<(), ParamError> {
        crate::error::check_non_negative("delta1", self.delta1_mm)?;
        crate::error::check_non_negative("delta2", self.delta2_mm)?;
        check_positive("length", self.length_m)?;
        check_positive("lambda", self.lambda_m)?;
        if self.lambda_m >= self.length_m {
            return Err(ParamError::new(
                "lambda",
                self.lambda_m,
                format!("must be shorter than the joint length {} m", self.length_m),
            ));
        }
        Ok(())
    }

    /// Rail-top elevation (mm, upward positive) at position `s` (m) along the joint.
    pub fn elevation_mm(&self, s: f64) -> f64 {
        let l = self.length_m;
        if !(0.0..=l).contains(&s) {
            return 0.0;
        }
        let tau = 2.0 * std::f64::consts::PI;
        let long = |s: f64| 0.5 * self.delta1_mm * (1.0 - (tau * s / l).cos());
        match self.shape {
            JointShape::Convex | JointShape::Concave => {
                let a = 0.5 * (l - self.lambda_m);
                let b = 0.5 * (l + self.lambda_m);
                let x = if s <= a || s >= b {
                    long(s)
                } else {
                    0.5 * self.delta2_mm * (1.0 - (tau * (s - a) / self.lambda_m).cos()) + long(a)
                };
                if self.shape == JointShape::Convex {
                    x
                } else {
                    -x
                }
            }
            JointShape::Harmonic => {
                let n = (l / self.lambda_m).round().max(1.0);
                long(s) + 0.5 * self.delta2_mm * (1.0 - (tau * n * s / l).cos())
            }
        }
    }

    /// Elevation (mm) seen at time `t` (s) by a wheel entering the joint at t = 0 with speed
    /// `speed_kmh`.
    pub fn elevation_at_time_mm(&self, t: f64, speed_kmh: f64) -> f64 {
        self.elevation_mm(t * speed_kmh / 3.6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_are_continuous_and_close_at_the_ends() {
        for shape in JointShape::ALL {
            let j = JointProfile::paper(shape);
            assert!(j.elevation_mm(0.0).abs() < 1e-15);
            assert!(j.elevation_mm(1.0).abs() < 1e-12);
            // Continuity: no jump bigger than the slope allows on a fine grid.
            let n = 100_000;
            let mut prev = j.elevation_mm(0.0);
            for i in 1..=n {
                let x = j.elevation_mm(i as f64 / n as f64);
                assert!((x - prev).abs() < 1e-3, "{shape:?} jumps at {i}");
                prev = x;
            }
        }
    }

    #[test]
    fn concave_mirrors_convex() {
        let a = JointProfile::paper(JointShape::Convex);
        let b = JointProfile::paper(JointShape::Concave);
        for i in 0..=100 {
            let s = i as f64 / 100.0;
            assert_eq!(a.elevation_mm(s), -b.elevation_mm(s));
        }
    }

    #[test]
    fn rejects_wavelength_longer_than_joint() {
        let mut j = JointProfile::paper(JointShape::Convex);
        j.lambda_m = 2.0;
        assert_eq!(j.validate().unwrap_err().name, "lambda");
    }
}
