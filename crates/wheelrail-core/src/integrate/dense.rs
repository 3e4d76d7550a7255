//! Dense output: a polynomial in θ = (t − t0)/h over one accepted step.

/// Highest number of coefficients any method needs (DOP853: degree 7).
pub(crate) const MAX_COEFFS: usize = 8;

/// A vector polynomial over one step of size `h`, kept in the nested form
/// of Hairer's `contd5`/`contd8`,
/// `r0 + θ(r1 + (1−θ)(r2 + θ(r3 + (1−θ)(…))))` (`alternating`), or in Horner form
/// `r0 + θ(r1 + θ(r2 + …))` (monomial coefficients).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Polynomial<const N: usize> {
    pub h: f64,
    pub len: usize,
    pub alternating: bool,
    pub r: [[f64; N]; MAX_COEFFS],
}

impl<const N: usize> Polynomial<N> {
    /// The factor multiplying the tail after coefficient `k`, and its θ-derivative.
    #[inline]
    fn factor(&self, k: usize, th: f64) -> (f64, f64) {
        if self.alternating && k % 2 == 1 {
            (1.0 - th, -1.0)
        } else {
            (th, 1.0)
        }
    }

    /// Value at θ.
    #[inline]
    pub fn state_theta(&self, th: f64) -> [f64; N] {
        let mut q = self.r[self.len - 1];
        for k in (0..self.len - 1).rev() {
            let (f, _) = self.factor(k, th);
            for i in 0..N {
                q[i] = self.r[k][i] + f * q[i];
            }
        }
        q
    }

    /// Value and θ-derivative at θ.
    #[inline]
    pub fn state_and_slope_theta(&self, th: f64) -> ([f64; N], [f64; N]) {
        let mut q = self.r[self.len - 1];
        let mut dq = [0.0; N];
        for k in (0..self.len - 1).rev() {
            let (f, df) = self.factor(k, th);
            for i in 0..N {
                dq[i] = df * q[i] + f * dq[i];
                q[i] = self.r[k][i] + f * q[i];
            }
        }
        (q, dq)
    }

    /// Time derivative at θ.
    #[inline]
    pub fn rate_theta(&self, th: f64) -> [f64; N] {
        let (_, mut d) = self.state_and_slope_theta(th);
        for v in d.iter_mut() {
            *v /= self.h;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_form_and_its_derivative() {
        // r0 + θ(r1 + (1−θ)(r2 + θ r3)) at θ = 0.3 with scalar coefficients.
        let mut r = [[0.0]; MAX_COEFFS];
        r[..4].copy_from_slice(&[[1.5], [-2.0], [0.25], [3.0]]);
        let p = Polynomial::<1> {
            h: 2.0,
            len: 4,
            alternating: true,
            r,
        };
        let th: f64 = 0.3;
        let nested = 1.5 + th * (-2.0 + (1.0 - th) * (0.25 + th * 3.0));
        assert!((p.state_theta(th)[0] - nested).abs() < 1e-15);
        let e = 1e-6;
        let fd = (p.state_theta(th + e)[0] - p.state_theta(th - e)[0]) / (2.0 * e);
        assert!((p.rate_theta(th)[0] * 2.0 - fd).abs() < 1e-8);
    }
}
