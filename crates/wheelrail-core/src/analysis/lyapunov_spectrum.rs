//! The full Lyapunov spectrum of a (piecewise-smooth) flow from its tangent dynamics, with
//! the saltation matrices applied at every switch and reset.
//!
//! The fundamental matrix is integrated with the state ([`crate::tangent`]); after every
//! interval Δ its columns are re-orthonormalised by Gram-Schmidt (`Φ = Q R`), `ln R_ii`
//! accumulates into exponent `i`, and the integration goes on from `Q` (Benettin, Galgani,
//! Giorgilli & Strelcyn 1980; Shimada & Nagashima 1979). At a switch or reset the columns
//! jump by the saltation matrix (Müller 1995), so the spectrum is that of the non-smooth
//! flow.
//!
//! A check comes with it: the exponents sum to the time average of `tr ∂f/∂y` plus the mean
//! `ln |det S|` per unit time (Liouville's formula with jumps), both computed along the same
//! run by [`crate::tangent::TangentRecorder`].
//!
//! The step control watches the tangent columns too by default
//! ([`SpectrumOptions::new`], [`SPECTRUM_ERROR_CONTROL`]): when a trajectory settles on an
//! attractor the state alone allows long steps, and a strongly contracting tangent
//! direction integrated with them is wrong (Lorenz at ρ = 20 gave λ3 = −1.51 for −13.357
//! with [`TangentErrorControl::StateOnly`]). The exponents come from the tangent vectors,
//! so their accuracy is what the tolerance must control.

use crate::analysis::classify::ExponentEvidence;
use crate::error::{IntegrationError, ParamError, check_positive};
use crate::integrate::{Solver, SolverOptions, Stats};
use crate::tangent::{
    TangentDim, TangentErrorControl, TangentOptions, TangentRecorder, TangentSystem, fundamental,
};

/// The spectrum's default error control: every component of the tangent state, the
/// fundamental-matrix columns included (see the module's notes).
pub const SPECTRUM_ERROR_CONTROL: TangentErrorControl = TangentErrorControl::Full;
use serde::{Deserialize, Serialize};

/// Options of [`lyapunov_spectrum`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectrumOptions {
    /// Re-orthonormalisation interval Δ (for a forced system, its period is natural).
    pub interval: f64,
    /// Intervals averaged.
    pub intervals: u64,
    /// Intervals run first so that the tangent vectors align with the Lyapunov directions.
    pub settle_intervals: u64,
    /// The tangent dynamics.
    pub tangent: TangentOptions,
}

impl SpectrumOptions {
    /// Options with the spectrum's defaults: the tangent dynamics of
    /// [`TangentOptions::default`] with the step control of [`SPECTRUM_ERROR_CONTROL`].
    ///
    /// ```
    /// use wheelrail_core::analysis::lyapunov_spectrum::SpectrumOptions;
    /// use wheelrail_core::tangent::TangentErrorControl;
    /// let o = SpectrumOptions::new(1.0, 400, 10);
    /// assert_eq!(o.tangent.error_control, TangentErrorControl::Full);
    /// ```
    pub fn new(interval: f64, intervals: u64, settle_intervals: u64) -> SpectrumOptions {
        SpectrumOptions {
            interval,
            intervals,
            settle_intervals,
            tangent: TangentOptions {
                error_control: SPECTRUM_ERROR_CONTROL,
                ..TangentOptions::default()
            },
        }
    }

    /// Checks the options.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("interval", self.interval)?;
        if self.intervals < 2 {
            return Err(ParamError::new(
                "intervals",
                self.intervals as f64,
                "must be >= 2",
            ));
        }
        self.tangent.validate()
    }
}

/// The spectrum and its evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovSpectrum {
    /// The exponents, largest first (per unit time).
    pub exponents: Vec<f64>,
    /// The error evidence of each exponent (same order), for
    /// [`crate::analysis::classify()`].
    pub evidence: Vec<ExponentEvidence>,
    /// The time averaged over.
    pub time: f64,
    /// Time average of `tr ∂f/∂y` over the averaged window.
    pub trace_average: f64,
    /// `Σ ln |det S|` per unit time over the averaged window.
    pub saltation_rate: f64,
    /// Crossings (switches, resets, records) of the system's surfaces in the window.
    pub crossings: usize,
    /// The solver's work over the whole run, settling included: the cost of the error
    /// control chosen.
    #[serde(default)]
    pub stats: Stats,
}

impl LyapunovSpectrum {
    /// The sum of the exponents.
    pub fn sum(&self) -> f64 {
        self.exponents.iter().sum()
    }

    /// What Liouville's formula says the sum must be: `trace_average + saltation_rate`.
    pub fn liouville_sum(&self) -> f64 {
        self.trace_average + self.saltation_rate
    }

    /// The Kaplan-Yorke dimension `j + (λ1 + … + λj)/|λ(j+1)|`, j the largest index with a
    /// non-negative partial sum (Kaplan & Yorke 1979); 0 when λ1 < 0, the dimension of the
    /// state space when every partial sum is non-negative.
    pub fn kaplan_yorke_dimension(&self) -> f64 {
        let mut partial = 0.0;
        for (j, l) in self.exponents.iter().enumerate() {
            if partial + l < 0.0 {
                return if j == 0 {
                    0.0
                } else {
                    j as f64 + partial / l.abs()
                };
            }
            partial += l;
        }
        self.exponents.len() as f64
    }
}

/// Orthonormalises the columns of `a` in place by modified Gram-Schmidt, applied twice for
/// orthogonality to working precision (Giraud, Langou & Rozložník 2005); returns the
/// diagonal of R.
fn orthonormalise<const N: usize>(a: &mut [[f64; N]; N]) -> [f64; N] {
    let mut diag = [1.0; N];
    for pass in 0..2 {
        for c in 0..N {
            for prev in 0..c {
                let proj: f64 = (0..N).map(|i| a[i][c] * a[i][prev]).sum();
                for row in a.iter_mut() {
                    row[c] -= proj * row[prev];
                }
            }
            let norm: f64 = (0..N).map(|i| a[i][c] * a[i][c]).sum::<f64>().sqrt();
            for row in a.iter_mut() {
                row[c] /= norm;
            }
            if pass == 0 {
                diag[c] = norm;
            } else {
                diag[c] *= norm;
            }
        }
    }
    diag
}

/// The Lyapunov spectrum of the orbit of `sys` from `(t0, y0)`.
///
/// ```
/// use wheelrail_core::analysis::lyapunov_spectrum::{SpectrumOptions, lyapunov_spectrum};
/// use wheelrail_core::reference::ImpactOscillator;
/// use wheelrail_core::SolverOptions;
/// // A damped linear oscillator that never reaches its stop: both exponents are −c/2.
/// let sys = ImpactOscillator { c: 0.2, k: 1.0, amplitude: 0.1, omega: 0.7, stop: 100.0, restitution: 0.8 };
/// let opts = SpectrumOptions::new(1.0, 400, 10);
/// let s = lyapunov_spectrum(&sys, 0.0, [0.0, 0.0], SolverOptions::default(), &opts).unwrap();
/// assert!((s.exponents[0] + 0.1).abs() < 5e-3 && (s.exponents[1] + 0.1).abs() < 5e-3);
/// assert!((s.sum() + 0.2).abs() < 1e-8);
/// ```
pub fn lyapunov_spectrum<S: TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    y0: [f64; N],
    solver: SolverOptions,
    opts: &SpectrumOptions,
) -> Result<LyapunovSpectrum, IntegrationError> {
    opts.validate()?;
    let tangent = TangentSystem::new(sys, opts.tangent)?;
    let mut run = Solver::new(&tangent, t0, tangent.start(y0), solver)?;
    let mut settle = TangentRecorder::new(sys, opts.tangent.grazing_tol);
    let mut window = TangentRecorder::new(sys, opts.tangent.grazing_tol);
    let mut growths: Vec<Vec<f64>> = vec![Vec::with_capacity(opts.intervals as usize); N];
    let total = opts.settle_intervals + opts.intervals;
    for k in 1..=total {
        let t_next = t0 + k as f64 * opts.interval;
        if k <= opts.settle_intervals {
            run.integrate_to(t_next, &mut settle)?;
        } else {
            run.integrate_to(t_next, &mut window)?;
        }
        let z = run.state();
        let mut q: [[f64; N]; N] = fundamental(&z);
        let diag = orthonormalise(&mut q);
        if diag.iter().any(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(IntegrationError::NonFinite {
                t: t_next,
                state: z.to_vec(),
                tol: solver.tol,
            });
        }
        if k > opts.settle_intervals {
            for (g, d) in growths.iter_mut().zip(diag) {
                g.push(d.ln());
            }
        }
        let y: [f64; N] = crate::tangent::state(&z);
        run.replace_state(crate::tangent::pack(&y, &q, &[0.0; N]))?;
    }
    let time = opts.intervals as f64 * opts.interval;
    let evidence: Vec<ExponentEvidence> = growths
        .iter()
        .map(|g| ExponentEvidence::from_growths(g, opts.interval))
        .collect();
    Ok(LyapunovSpectrum {
        exponents: evidence.iter().map(|e| e.exponent).collect(),
        evidence,
        time,
        trace_average: window.trace_integral / time,
        saltation_rate: window.log_det_saltation / time,
        crossings: window.crossings.len(),
        stats: run.stats(),
    })
}
