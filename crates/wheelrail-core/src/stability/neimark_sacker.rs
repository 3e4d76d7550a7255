//! Which root of the Neimark-Sacker test function is a bifurcation.
//!
//! The test function det(M ⊙ M − I) of the bialternate product vanishes wherever two
//! multipliers have the product μi μj = 1 (Govaerts, *Numerical Methods for Bifurcations of
//! Dynamical Equilibria*, 2000, §4.4; Kuznetsov, *Elements of Applied Bifurcation Theory*,
//! §10.2): at a complex pair on the unit circle (a Neimark-Sacker point) and also at a real
//! reciprocal pair (μ, 1/μ), a neutral saddle, which is no bifurcation. The rule: at the
//! located root, the pair whose product lies nearest 1 decides.

use super::floquet::{Floquet, MultiplierKind, REAL_TOL};

/// The argument arg μ in (0, π) of the Neimark-Sacker pair at a root of the test function,
/// or `None` when the root is a neutral saddle.
///
/// Among all pairs (μi, μj), i < j, the one with |μi μj − 1| least is taken: a
/// complex-conjugate pair there is the Neimark-Sacker pair, and its argument is returned;
/// any other pair (a real pair (μ, 1/μ), or two complex multipliers of different pairs) is a
/// neutral saddle.
///
/// ```
/// use wheelrail_core::stability::{floquet_multipliers, neimark_sacker_argument};
/// // A pair on the unit circle at 0.3 rad and a contracting real multiplier: NS.
/// let (c, s) = (0.3f64.cos(), 0.3f64.sin());
/// let ns = floquet_multipliers(&[[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 0.4]]).unwrap();
/// assert!((neimark_sacker_argument(&ns).unwrap() - 0.3).abs() < 1e-12);
/// // A real reciprocal pair (2.5, 0.4) beside a complex pair inside: a neutral saddle.
/// let m = [[2.5, 0.0, 0.0, 0.0], [0.0, 0.4, 0.0, 0.0], [0.0, 0.0, 0.3, -0.2], [0.0, 0.0, 0.2, 0.3]];
/// assert_eq!(neimark_sacker_argument(&floquet_multipliers(&m).unwrap()), None);
/// ```
pub fn neimark_sacker_argument(f: &Floquet) -> Option<f64> {
    let m = &f.multipliers;
    let mut best: Option<(f64, usize, usize)> = None;
    for i in 0..m.len() {
        for j in i + 1..m.len() {
            // (a + bi)(c + di) − 1
            let re = m[i].re * m[j].re - m[i].im * m[j].im - 1.0;
            let im = m[i].re * m[j].im + m[i].im * m[j].re;
            let miss = re.hypot(im);
            if best.is_none_or(|(b, _, _)| miss < b) {
                best = Some((miss, i, j));
            }
        }
    }
    let (_, i, j) = best?;
    // The two members of one pair, as the real Schur form returns them (conjugates to the
    // relative size below which a multiplier counts as real).
    let close = |x: f64, y: f64| (x - y).abs() <= REAL_TOL * m[i].modulus;
    let conjugate = m[i].im != 0.0 && close(m[i].im, -m[j].im) && close(m[i].re, m[j].re);
    match m[i].kind {
        MultiplierKind::ComplexPair { argument } if conjugate => Some(argument),
        _ => None,
    }
}
