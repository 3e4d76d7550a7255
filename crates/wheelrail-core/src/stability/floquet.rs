//! Floquet multipliers: the eigenvalues of the monodromy matrix of a periodic orbit (the
//! Jacobian of its return map), sorted by modulus, with the type of each.

use super::StabilityError;
use super::linalg::{dmatrix, eigenvalues};
use serde::{Deserialize, Serialize};

/// Relative size of an imaginary part below which a multiplier counts as real. The real
/// Schur form returns exact zeros for real eigenvalues; this guards against 2×2 blocks of a
/// nearly repeated real pair.
pub const REAL_TOL: f64 = 1e-12;

/// The type of a multiplier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum MultiplierKind {
    /// Real and positive: through +1 it is a fold (saddle-node) or a branch point.
    RealPositive,
    /// Real and negative: through −1 it is a period doubling.
    RealNegative,
    /// One of a complex pair: through the unit circle it is a Neimark-Sacker bifurcation.
    ComplexPair {
        /// |arg μ| in (0, π): the rotation angle per period of the orbit.
        argument: f64,
    },
}

/// One Floquet multiplier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// Modulus |μ|.
    pub modulus: f64,
    /// Type.
    pub kind: MultiplierKind,
}

/// The multipliers of a periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Floquet {
    /// All multipliers, largest modulus first (a complex pair: positive imaginary part first).
    pub multipliers: Vec<Multiplier>,
    /// Multipliers outside the unit circle.
    pub unstable: usize,
    /// Real multipliers above +1.
    pub real_above_one: usize,
    /// Real multipliers below −1.
    pub real_below_minus_one: usize,
    /// Complex multipliers outside the unit circle (twice the number of pairs).
    pub complex_outside: usize,
    /// det of the monodromy matrix (the product of the multipliers).
    pub determinant: f64,
}

impl Floquet {
    /// Whether every multiplier lies inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.unstable == 0
    }

    /// The multiplier of largest modulus.
    pub fn leading(&self) -> &Multiplier {
        &self.multipliers[0]
    }

    /// One line: the multipliers as `re±im i (|μ|)`, largest first.
    pub fn describe(&self) -> String {
        self.multipliers
            .iter()
            .map(|m| match m.kind {
                MultiplierKind::ComplexPair { argument } => format!(
                    "{:.6}{:+.6}i (|μ| = {:.6}, arg = {:.4})",
                    m.re, m.im, m.modulus, argument
                ),
                _ => format!("{:.6}", m.re),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The Floquet multipliers of a monodromy matrix (row-major).
///
/// ```
/// use wheelrail_core::stability::floquet_multipliers;
/// // A rotation by 0.3 rad scaled by 0.9 and a real multiplier −2.
/// let (c, s) = (0.9 * 0.3f64.cos(), 0.9 * 0.3f64.sin());
/// let f = floquet_multipliers(&[[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, -2.0]]).unwrap();
/// assert_eq!(f.unstable, 1);
/// assert_eq!(f.real_below_minus_one, 1);
/// assert!((f.multipliers[1].modulus - 0.9).abs() < 1e-12);
/// ```
pub fn floquet_multipliers<const N: usize>(
    monodromy: &[[f64; N]; N],
) -> Result<Floquet, StabilityError> {
    let a = dmatrix(monodromy);
    let mut multipliers: Vec<Multiplier> = eigenvalues(&a)?
        .into_iter()
        .map(|(re, im)| {
            let modulus = re.hypot(im);
            let real = im.abs() <= REAL_TOL * modulus.max(f64::MIN_POSITIVE);
            let kind = if real {
                if re >= 0.0 {
                    MultiplierKind::RealPositive
                } else {
                    MultiplierKind::RealNegative
                }
            } else {
                MultiplierKind::ComplexPair {
                    argument: im.atan2(re).abs(),
                }
            };
            let im = if real { 0.0 } else { im };
            Multiplier {
                re,
                im,
                modulus,
                kind,
            }
        })
        .collect();
    multipliers.sort_by(|a, b| b.modulus.total_cmp(&a.modulus).then(b.im.total_cmp(&a.im)));
    let count = |pred: &dyn Fn(&Multiplier) -> bool| multipliers.iter().filter(|m| pred(m)).count();
    Ok(Floquet {
        unstable: count(&|m| m.modulus > 1.0),
        real_above_one: count(&|m| m.kind == MultiplierKind::RealPositive && m.re > 1.0),
        real_below_minus_one: count(&|m| m.kind == MultiplierKind::RealNegative && m.re < -1.0),
        complex_outside: count(&|m| {
            matches!(m.kind, MultiplierKind::ComplexPair { .. }) && m.modulus > 1.0
        }),
        determinant: a.determinant(),
        multipliers,
    })
}
