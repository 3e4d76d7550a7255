//! The 0-1 test for chaos (Gottwald & Melbourne 2004, Proc. R. Soc. A 460; the correlation
//! method of Gottwald & Melbourne 2009, SIAM J. Appl. Dyn. Syst. 8): K ≈ 0 for regular
//! motion, K ≈ 1 for chaos, from a scalar observable sampled at equal intervals (for a
//! forced system, once per forcing period).
//!
//! For each frequency c, drawn at random from (π/5, 4π/5), the translation variables
//! `p(n) = Σ_{j<n} φ(j) cos(jc)`, `q(n) = Σ_{j<n} φ(j) sin(jc)` give the mean square
//! displacement `M(n)`, corrected for its oscillatory part:
//! `D(n) = M(n) − (Eφ)² (1 − cos nc)/(1 − cos c)`. `K_c` is the correlation of `D(n)` with
//! `n` for `n <= N/10`, and K is the median of `K_c` over the frequencies.

use crate::error::ParamError;
use serde::{Deserialize, Serialize};

/// Options of the test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZeroOneOptions {
    /// Number of random frequencies c (Gottwald & Melbourne use 100).
    pub frequencies: usize,
    /// Seed of the frequency draw (the test is deterministic for a given seed).
    pub seed: u64,
}

impl Default for ZeroOneOptions {
    fn default() -> Self {
        ZeroOneOptions {
            frequencies: 100,
            seed: 0x5eed_0001,
        }
    }
}

/// The result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZeroOne {
    /// The median of `K_c`.
    pub k: f64,
    /// The smallest and largest `K_c`.
    pub k_range: (f64, f64),
    /// Samples used.
    pub samples: usize,
}

/// The splitmix64 generator (Steele, Lea & Flood 2014): small, and good enough to draw the
/// frequencies.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// The fewest samples the test accepts: with fewer, its correlation K is noise.
pub const MIN_SAMPLES: usize = 100;

/// The 0-1 test on the series `phi`.
///
/// ```
/// use wheelrail_core::analysis::zero_one::{ZeroOneOptions, zero_one_test};
/// // A period-2 sequence is regular: K ≈ 0.
/// let phi: Vec<f64> = (0..2000).map(|j| if j % 2 == 0 { 0.3 } else { 0.8 }).collect();
/// let r = zero_one_test(&phi, &ZeroOneOptions::default()).unwrap();
/// assert!(r.k.abs() < 0.1);
/// ```
pub fn zero_one_test(phi: &[f64], opts: &ZeroOneOptions) -> Result<ZeroOne, ParamError> {
    let len = phi.len();
    if len < MIN_SAMPLES {
        return Err(ParamError::new(
            "samples",
            len as f64,
            "the 0-1 test needs at least 100 samples",
        ));
    }
    if let Some(v) = phi.iter().find(|v| !v.is_finite()) {
        return Err(ParamError::new("sample", *v, "must be finite"));
    }
    if opts.frequencies == 0 {
        return Err(ParamError::new("frequencies", 0.0, "must be >= 1"));
    }
    let n_cut = len / 10;
    let mean = phi.iter().sum::<f64>() / len as f64;
    let ns: Vec<f64> = (1..=n_cut).map(|n| n as f64).collect();
    let mut rng = opts.seed;
    let mut ks = Vec::with_capacity(opts.frequencies);
    for _ in 0..opts.frequencies {
        let u = (splitmix(&mut rng) >> 11) as f64 / (1u64 << 53) as f64;
        let c = std::f64::consts::PI * (0.2 + 0.6 * u);
        // Translation variables p, q at j = 0..len.
        let (mut p, mut q) = (vec![0.0; len + 1], vec![0.0; len + 1]);
        for j in 0..len {
            let a = (j + 1) as f64 * c;
            p[j + 1] = p[j] + phi[j] * a.cos();
            q[j + 1] = q[j] + phi[j] * a.sin();
        }
        let d: Vec<f64> = (1..=n_cut)
            .map(|n| {
                let m = (0..len - n)
                    .map(|j| (p[j + n] - p[j]).powi(2) + (q[j + n] - q[j]).powi(2))
                    .sum::<f64>()
                    / (len - n) as f64;
                m - mean * mean * (1.0 - (n as f64 * c).cos()) / (1.0 - c.cos())
            })
            .collect();
        ks.push(correlation(&ns, &d));
    }
    ks.sort_by(f64::total_cmp);
    let k = if ks.len() % 2 == 1 {
        ks[ks.len() / 2]
    } else {
        0.5 * (ks[ks.len() / 2 - 1] + ks[ks.len() / 2])
    };
    Ok(ZeroOne {
        k,
        k_range: (ks[0], ks[ks.len() - 1]),
        samples: len,
    })
}
