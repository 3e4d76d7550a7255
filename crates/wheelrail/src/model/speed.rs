//! Vehicle speed ↔ dimensionless forcing frequency ω.
//!
//! The paper's own numbers (§5 and the conclusions) pair speeds with ω values that no
//! reading of Eq 9 reproduces (`model.md`). Three mappings are offered, each labelled:
//!
//! - [`SpeedMapping::PaperEmpirical`]: v = a·ω, with `a` the least-squares slope through
//!   the origin of the printed (v, ω) pairs in [`PAPER_SPEED_PAIRS`];
//! - [`SpeedMapping::Eq9Printed`]: Ω = v/100 (v in km/h, §4) and ω = Ω·sqrt(K1/M1) exactly
//!   as Eq 9 prints it;
//! - [`SpeedMapping::Eq9Consistent`]: Ω = v/100 and the dimensionally consistent
//!   ω = Ω·sqrt(M1/K1) (dimensionless time t = T·sqrt(K1/M1)).

use crate::error::{ParamError, check_positive};
use serde::Serialize;

/// The (speed in km/h, ω) pairs the paper prints: §5 "246–263 km/h ↔ [1.08, 1.15]", the
/// conclusions' "ω ∈ [1.1382, 1.15] (v = 259–263 km/h)", "[1.0972, 1.1245] (250–256)" and
/// "ω = 1.0945 (v = 249.4 km/h)".
pub const PAPER_SPEED_PAIRS: [(f64, f64); 6] = [
    (246.0, 1.08),
    (263.0, 1.15),
    (259.0, 1.1382),
    (250.0, 1.0972),
    (256.0, 1.1245),
    (249.4, 1.0945),
];

/// The least-squares slope `a` of v = a·ω through the origin over [`PAPER_SPEED_PAIRS`],
/// and the largest residual in km/h.
///
/// ```
/// let (a, worst) = wheelrail::model::speed::empirical_fit();
/// assert!((a - 228.0).abs() < 1.0);
/// assert!(worst < 1.5);
/// ```
pub fn empirical_fit() -> (f64, f64) {
    let (mut num, mut den) = (0.0, 0.0);
    for (v, w) in PAPER_SPEED_PAIRS {
        num += v * w;
        den += w * w;
    }
    let a = num / den;
    let worst = PAPER_SPEED_PAIRS
        .iter()
        .map(|(v, w)| (v - a * w).abs())
        .fold(0.0, f64::max);
    (a, worst)
}

/// Which speed ↔ ω mapping to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedMapping {
    /// v = a·ω fitted to the paper's printed pairs (the default; matches §5).
    #[default]
    PaperEmpirical,
    /// Ω = v/100, ω = Ω·sqrt(K1/M1), as Eq 9 prints it.
    Eq9Printed,
    /// Ω = v/100, ω = Ω·sqrt(M1/K1), the dimensionally consistent form.
    Eq9Consistent,
}

impl SpeedMapping {
    /// Every mapping.
    pub const ALL: [SpeedMapping; 3] = [
        SpeedMapping::PaperEmpirical,
        SpeedMapping::Eq9Printed,
        SpeedMapping::Eq9Consistent,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SpeedMapping::PaperEmpirical => "empirical",
            SpeedMapping::Eq9Printed => "eq9-printed",
            SpeedMapping::Eq9Consistent => "eq9-consistent",
        }
    }

    /// A one-line statement of the mapping.
    pub fn label(self) -> String {
        match self {
            SpeedMapping::PaperEmpirical => format!(
                "paper's empirical mapping: v [km/h] = {:.3}·ω (least squares through the \
                 origin over the {} printed (v, ω) pairs)",
                empirical_fit().0,
                PAPER_SPEED_PAIRS.len()
            ),
            SpeedMapping::Eq9Printed => {
                "Eq 9 as printed: Ω = v/100 (v in km/h), ω = Ω·sqrt(K1/M1)".to_string()
            }
            SpeedMapping::Eq9Consistent => {
                "Eq 9 made dimensionally consistent: Ω = v/100 (v in km/h), ω = Ω·sqrt(M1/K1)"
                    .to_string()
            }
        }
    }

    /// Parses a mapping name.
    pub fn parse(name: &str) -> Result<SpeedMapping, super::params::UnknownName> {
        SpeedMapping::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| super::params::UnknownName {
                kind: "speed mapping",
                name: name.to_string(),
                known: SpeedMapping::ALL
                    .iter()
                    .map(|m| m.name().to_string())
                    .collect(),
            })
    }

    /// ω for a speed in km/h; `m1` (kg) and `k1` (N/m) are used by the Eq 9 mappings.
    ///
    /// ```
    /// use wheelrail::model::speed::SpeedMapping;
    /// let w = SpeedMapping::PaperEmpirical.omega_from_speed(263.0, 950.0, 2.4e6).unwrap();
    /// assert!((w - 1.15).abs() < 0.01);
    /// ```
    pub fn omega_from_speed(self, speed_kmh: f64, m1: f64, k1: f64) -> Result<f64, ParamError> {
        check_positive("speed", speed_kmh)?;
        check_positive("m1", m1)?;
        check_positive("k1", k1)?;
        Ok(match self {
            SpeedMapping::PaperEmpirical => speed_kmh / empirical_fit().0,
            SpeedMapping::Eq9Printed => speed_kmh / 100.0 * (k1 / m1).sqrt(),
            SpeedMapping::Eq9Consistent => speed_kmh / 100.0 * (m1 / k1).sqrt(),
        })
    }

    /// Speed in km/h for a given ω (the inverse of [`Self::omega_from_speed`]).
    pub fn speed_from_omega(self, omega: f64, m1: f64, k1: f64) -> Result<f64, ParamError> {
        check_positive("omega", omega)?;
        check_positive("m1", m1)?;
        check_positive("k1", k1)?;
        Ok(match self {
            SpeedMapping::PaperEmpirical => omega * empirical_fit().0,
            SpeedMapping::Eq9Printed => 100.0 * omega / (k1 / m1).sqrt(),
            SpeedMapping::Eq9Consistent => 100.0 * omega / (m1 / k1).sqrt(),
        })
    }
}
