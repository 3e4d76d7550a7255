//! The largest Lyapunov exponent of a (piecewise-smooth) flow by the two-orbit method.
//!
//! A reference orbit and a companion started `d0` away are integrated side by side; after
//! every interval Δ the separation d is measured, ln(d/d0) accumulated, and the companion
//! pulled back to distance d0 along the separation (Benettin, Galgani & Strelcyn 1976; the
//! renormalised two-trajectory form of Wolf et al. 1985). Because both orbits are integrated
//! by the full event-locating solver, switchings and resets act on the separation exactly as
//! they act on the flow, which is what the saltation matrices of the variational method
//! would encode (Müller 1995). The companion restarts each interval from its renormalised
//! state in the mode the system assigns there.
//!
//! The estimate converges like 1/sqrt(time) for chaotic motion; `d0` must be large against
//! the integration error (about rtol) and small against the attractor.

use crate::analysis::classify::ExponentEvidence;
use crate::error::{IntegrationError, ParamError, check_positive};
use crate::integrate::{Solver, SolverOptions};
use crate::system::PiecewiseSmooth;
use serde::Serialize;

/// Options of [`largest_exponent`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LyapunovOptions {
    /// Initial and renormalised separation (Euclidean norm of the state difference).
    pub d0: f64,
    /// Renormalisation interval Δ.
    pub interval: f64,
    /// Number of intervals averaged.
    pub intervals: u64,
    /// Intervals run first to let the separation align with the most unstable direction.
    pub settle_intervals: u64,
}

/// The estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LyapunovEstimate {
    /// λ1 over all intervals (per unit time).
    pub exponent: f64,
    /// λ1 over the first half of the intervals, to judge convergence.
    pub first_half: f64,
    /// λ1 over the second half.
    pub second_half: f64,
    /// Time averaged over.
    pub time: f64,
    /// The estimate with its error evidence, for [`crate::analysis::classify()`].
    pub evidence: ExponentEvidence,
}

/// Default separation d0 of the two orbits: large against an integration error of rtol =
/// 1e-9, small against the attractor.
pub const DEFAULT_D0: f64 = 1e-6;

/// Default number of intervals run before averaging starts.
pub const DEFAULT_SETTLE_INTERVALS: u64 = 20;

impl LyapunovOptions {
    /// Renormalised once per `period` over `intervals` intervals (at least 2), with
    /// [`DEFAULT_D0`] and [`DEFAULT_SETTLE_INTERVALS`]: the options of `wheelrail simulate
    /// --lyapunov` and of the paper study.
    ///
    /// ```
    /// use wheelrail_core::analysis::lyapunov::LyapunovOptions;
    /// let o = LyapunovOptions::every_period(5.0, 300);
    /// assert_eq!((o.interval, o.intervals, o.d0), (5.0, 300, 1e-6));
    /// ```
    pub fn every_period(period: f64, intervals: u64) -> LyapunovOptions {
        LyapunovOptions {
            d0: DEFAULT_D0,
            interval: period,
            intervals: intervals.max(2),
            settle_intervals: DEFAULT_SETTLE_INTERVALS,
        }
    }

    /// Checks the options.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("d0", self.d0)?;
        check_positive("interval", self.interval)?;
        if self.intervals < 2 {
            return Err(ParamError::new(
                "intervals",
                self.intervals as f64,
                "must be >= 2",
            ));
        }
        Ok(())
    }
}

fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Estimates the largest Lyapunov exponent of the orbit of `sys` from `(t0, y0)`.
///
/// ```
/// use wheelrail_core::analysis::lyapunov::{LyapunovOptions, largest_exponent};
/// use wheelrail_core::reference::ImpactOscillator;
/// use wheelrail_core::SolverOptions;
/// // A damped linear oscillator (the stop is never reached): λ1 = −c/2.
/// let sys = ImpactOscillator { c: 0.1, k: 1.0, amplitude: 0.1, omega: 0.7, stop: 100.0, restitution: 0.8 };
/// let opts = LyapunovOptions { d0: 1e-6, interval: 1.0, intervals: 400, settle_intervals: 20 };
/// let est = largest_exponent(&sys, 0.0, [0.0, 0.0], SolverOptions::default(), opts).unwrap();
/// assert!((est.exponent + 0.05).abs() < 2e-3);
/// ```
pub fn largest_exponent<S: PiecewiseSmooth<N>, const N: usize>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    solver: SolverOptions,
    opts: LyapunovOptions,
) -> Result<LyapunovEstimate, IntegrationError> {
    opts.validate()?;
    let mut a = Solver::new(sys, t0, y0, solver)?;
    // Start the companion along the diagonal.
    let mut yb = y0;
    let s = opts.d0 / (N as f64).sqrt();
    for v in yb.iter_mut() {
        *v += s;
    }
    let total = opts.settle_intervals + opts.intervals;
    let half = opts.settle_intervals + opts.intervals / 2;
    let (mut sum1, mut sum2) = (0.0, 0.0);
    let mut growths = Vec::with_capacity(opts.intervals as usize);
    for k in 1..=total {
        let t_prev = t0 + (k - 1) as f64 * opts.interval;
        let t_next = t0 + k as f64 * opts.interval;
        a.integrate_to(t_next, &mut ())?;
        let mut b = Solver::new(sys, t_prev, yb, solver)?;
        b.integrate_to(t_next, &mut ())?;
        let ya = a.state();
        let ybn = b.state();
        let d = distance(&ya, &ybn);
        // A zero, NaN or infinite separation means the companion orbit was lost.
        if d.is_nan() || d <= 0.0 || d.is_infinite() {
            return Err(IntegrationError::NonFinite {
                t: t_next,
                state: ybn.to_vec(),
                tol: solver.tol,
            });
        }
        let growth = (d / opts.d0).ln();
        if k > opts.settle_intervals {
            growths.push(growth);
            if k <= half {
                sum1 += growth;
            } else {
                sum2 += growth;
            }
        }
        for i in 0..N {
            yb[i] = ya[i] + opts.d0 * (ybn[i] - ya[i]) / d;
        }
    }
    let n1 = (half - opts.settle_intervals) as f64;
    let n2 = (total - half) as f64;
    let dt = opts.interval;
    Ok(LyapunovEstimate {
        exponent: (sum1 + sum2) / ((n1 + n2) * dt),
        first_half: sum1 / (n1 * dt),
        second_half: sum2 / (n2 * dt),
        time: (n1 + n2) * dt,
        evidence: ExponentEvidence::from_growths(&growths, dt),
    })
}
