//! The pseudo-arclength predictor-corrector shared by the one- and two-parameter
//! continuations (Keller 1977; Allgower & Georg, *Introduction to Numerical Continuation
//! Methods*, 1990, ch. 2 and §6.1).
//!
//! A curve is the solution set of `G(z) = 0`, `G: R^(k+1) → R^k`. From a point `z` with
//! unit tangent `v` (the null vector of `DG`, oriented along the previous one) the predictor
//! is `z + h v`; the corrector solves `G(z) = 0`, `v · (z − z_pred) = 0` by Newton's method.
//! A step is accepted only when the corrector converged, stayed within
//! [`MAX_CORRECTOR_DISTANCE`] h of the predictor, and the tangent turned by less than
//! `acos(`[`MIN_TANGENT_COSINE`]`)`; otherwise it is halved. Easy corrections grow the step.

use super::StabilityError;
use super::linalg::{null_vector, solve};
use super::orbit::NewtonOptions;
use nalgebra::DMatrix;

/// Largest distance of the corrected point from the predictor, relative to the step.
pub(crate) const MAX_CORRECTOR_DISTANCE: f64 = 0.3;

/// Smallest cosine of the angle between consecutive unit tangents (about 25°).
pub(crate) const MIN_TANGENT_COSINE: f64 = 0.9;

/// A point with `G` and `DG` evaluated at it.
pub(crate) struct Evaluated<P> {
    /// The unknowns (scaled).
    pub z: Vec<f64>,
    /// `G(z)`.
    pub residual: Vec<f64>,
    /// `DG(z)`, k × (k + 1).
    pub jacobian: DMatrix<f64>,
    /// Whatever else the curve computed there.
    pub point: P,
}

/// The equations of a curve.
pub(crate) trait Equations {
    /// What an evaluation yields besides `G` and `DG`.
    type Point;
    /// Evaluates at `z`, or fails (an integration error, a parameter out of range).
    fn evaluate(&self, z: &[f64]) -> Result<Evaluated<Self::Point>, StabilityError>;
    /// Whether `G(z)` is small enough.
    fn converged(&self, e: &Evaluated<Self::Point>) -> bool;
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn unit(v: Vec<f64>) -> Vec<f64> {
    let n = dot(&v, &v).sqrt();
    v.into_iter().map(|x| x / n).collect()
}

pub(crate) fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The unit tangent at `e`, oriented along `previous`: the solution of the bordered system
/// `[DG; previousᵀ] t = e_last`, or the smallest right singular vector of `DG` when that is
/// singular.
pub(crate) fn tangent<P>(e: &Evaluated<P>, previous: &[f64]) -> Vec<f64> {
    let (k, n) = (e.jacobian.nrows(), e.jacobian.ncols());
    let mut bordered = DMatrix::zeros(n, n);
    bordered.view_mut((0, 0), (k, n)).copy_from(&e.jacobian);
    for j in 0..n {
        bordered[(k, j)] = previous[j];
    }
    let mut rhs = vec![0.0; n];
    rhs[k] = 1.0;
    let t = match solve(bordered, &rhs, "tangent") {
        Ok(t) => unit(t),
        Err(_) => unit(null_vector(&e.jacobian)),
    };
    if dot(&t, previous) < 0.0 {
        t.into_iter().map(|x| -x).collect()
    } else {
        t
    }
}

/// Keller's corrector from `z_pred` with the constraint `v · (z − z_pred) = 0`. Returns the
/// corrected point and the Newton iterations it took.
pub(crate) fn correct<E: Equations>(
    eq: &E,
    z_pred: &[f64],
    v: &[f64],
    newton: &NewtonOptions,
) -> Result<(Evaluated<E::Point>, usize), StabilityError> {
    let n = z_pred.len();
    let mut z = z_pred.to_vec();
    let mut last = f64::INFINITY;
    for iteration in 0..=newton.max_iterations {
        let e = eq.evaluate(&z)?;
        if eq.converged(&e) {
            return Ok((e, iteration));
        }
        let norm = inf_norm(&e.residual);
        if iteration == newton.max_iterations || (iteration >= 2 && norm > last) {
            return Err(StabilityError::NotConverged {
                iterations: iteration,
                residual: norm,
                tolerance: newton.tol,
                hint: "the corrector diverged; the step is halved",
            });
        }
        last = norm;
        let k = e.jacobian.nrows();
        let mut jac = DMatrix::zeros(n, n);
        jac.view_mut((0, 0), (k, n)).copy_from(&e.jacobian);
        for j in 0..n {
            jac[(k, j)] = v[j];
        }
        let mut rhs: Vec<f64> = e.residual.iter().map(|x| -x).collect();
        rhs.push(-(0..n).map(|j| v[j] * (z[j] - z_pred[j])).sum::<f64>());
        let delta = solve(jac, &rhs, "corrector Jacobian")?;
        for j in 0..n {
            z[j] += delta[j];
        }
    }
    unreachable!("the loop returns")
}

/// Step sizes of a trace.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Steps {
    pub first: f64,
    pub min: f64,
    pub max: f64,
}

/// What the caller decides after each accepted step.
pub(crate) enum Next<P> {
    /// Go on from the new point.
    Continue,
    /// Stop here (the curve left its domain); the caller has recorded what it needed.
    Stop(P),
}

/// Traces a curve from `start` along `v0` until `on_step` stops it, a step falls below the
/// smallest, or `max_steps` steps were taken. `on_step(previous, v_previous, next, v_next,
/// h, iterations)` sees every accepted step.
pub(crate) fn trace<E: Equations, R>(
    eq: &E,
    start: Evaluated<E::Point>,
    v0: Vec<f64>,
    steps: Steps,
    newton: &NewtonOptions,
    max_steps: usize,
    mut on_step: impl FnMut(&Evaluated<E::Point>, &[f64], &Evaluated<E::Point>, &[f64], f64) -> Next<R>,
) -> Result<Option<R>, (f64, StabilityError)> {
    let mut current = start;
    let mut v = v0;
    let mut h = steps.first;
    for _ in 0..max_steps {
        let z_pred: Vec<f64> = current.z.iter().zip(&v).map(|(a, b)| a + h * b).collect();
        let corrected = correct(eq, &z_pred, &v, newton).and_then(|(next, iterations)| {
            let v_next = tangent(&next, &v);
            let moved = next
                .z
                .iter()
                .zip(&z_pred)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            let sharp = moved > MAX_CORRECTOR_DISTANCE * h || dot(&v, &v_next) < MIN_TANGENT_COSINE;
            // At the smallest step a sharp turn is accepted: the curve has a corner there
            // (a grazing of a rigid impact has a square-root singularity).
            if sharp && h > steps.min {
                Err(StabilityError::NotConverged {
                    iterations,
                    residual: moved / h,
                    tolerance: MAX_CORRECTOR_DISTANCE,
                    hint: "the corrector moved far or the tangent turned sharply",
                })
            } else {
                Ok((next, v_next, iterations))
            }
        });
        match corrected {
            Ok((next, v_next, iterations)) => {
                let used = h;
                // A few corrector iterations is the aim (Allgower & Georg 1990, §6.1).
                let factor = match iterations {
                    0..=2 => 1.5,
                    3 => 1.2,
                    4 => 1.0,
                    _ => 0.7,
                };
                h = (h * factor).clamp(steps.min, steps.max);
                if let Next::Stop(r) = on_step(&current, &v, &next, &v_next, used) {
                    return Ok(Some(r));
                }
                current = next;
                v = v_next;
            }
            Err(err) => {
                if h <= steps.min {
                    return Err((h, err));
                }
                h = (0.5 * h).max(steps.min);
            }
        }
    }
    Ok(None)
}
