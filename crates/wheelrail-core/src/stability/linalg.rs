//! Small dense linear algebra on fixed-size arrays, through nalgebra: solves, null vectors,
//! eigenvalues, and the bialternate product.

use super::StabilityError;
use nalgebra::{DMatrix, DVector};

/// A row-major dynamic matrix from nested rows.
pub(crate) fn dmatrix<const C: usize>(rows: &[[f64; C]]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), C, |i, j| rows[i][j])
}

/// Solves `a x = b` by LU with partial pivoting; fails when `a` is singular to working
/// precision (a pivot below `1e-14` times the largest entry).
pub(crate) fn solve(
    a: DMatrix<f64>,
    b: &[f64],
    what: &'static str,
) -> Result<Vec<f64>, StabilityError> {
    let scale = a.amax().max(f64::MIN_POSITIVE);
    let lu = a.lu();
    let u = lu.u();
    let smallest = (0..u.nrows())
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if smallest.is_nan() || smallest <= 1e-14 * scale {
        return Err(StabilityError::Singular {
            what,
            pivot: smallest / scale,
        });
    }
    let x = lu
        .solve(&DVector::from_column_slice(b))
        .ok_or(StabilityError::Singular { what, pivot: 0.0 })?;
    Ok(x.iter().copied().collect())
}

/// The unit vector spanning the (numerical) null space of `a` (rows <= columns): the right
/// singular vector of the smallest singular value.
pub(crate) fn null_vector(a: &DMatrix<f64>) -> Vec<f64> {
    // Pad to a square matrix so that the SVD returns a full set of right singular vectors.
    let n = a.ncols();
    let mut sq = DMatrix::zeros(n, n);
    sq.view_mut((0, 0), (a.nrows(), n)).copy_from(a);
    let svd = sq.svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let (k, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .expect("non-empty");
    v_t.row(k).iter().copied().collect()
}

/// Eigenvalues of a square matrix as (re, im) pairs, by the real Schur form with an
/// iteration cap (plain Schur can loop forever on some matrices; see `crates.md`).
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<(f64, f64)>, StabilityError> {
    if a.iter().any(|v| !v.is_finite()) {
        return Err(StabilityError::NonFiniteMatrix);
    }
    let schur = a
        .clone()
        .try_schur(1e-15, 10_000)
        .ok_or(StabilityError::EigenvaluesFailed)?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect())
}

/// The bialternate product `A ⊙ A` of an n×n matrix (size n(n−1)/2): its eigenvalues are
/// the products `μ_i μ_j`, i < j, of the eigenvalues of `A` (Govaerts, *Numerical Methods
/// for Bifurcations of Dynamical Equilibria*, 2000, §4.4.4). `det(A ⊙ A − I)` vanishes where
/// a complex pair crosses the unit circle.
pub(crate) fn bialternate_square(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let pairs: Vec<(usize, usize)> = (0..n).flat_map(|p| (0..p).map(move |q| (p, q))).collect();
    DMatrix::from_fn(pairs.len(), pairs.len(), |i, j| {
        let (p, q) = pairs[i];
        let (r, s) = pairs[j];
        a[(p, r)] * a[(q, s)] - a[(p, s)] * a[(q, r)]
    })
}

/// Determinant of `a − λ I`.
pub(crate) fn det_shifted(a: &DMatrix<f64>, lambda: f64) -> f64 {
    let n = a.nrows();
    (a - DMatrix::identity(n, n) * lambda).determinant()
}
