//! Stability of periodic motions: the Poincaré-map primitive with its derivatives, periodic
//! orbits by shooting, Floquet multipliers, and continuation of periodic orbits with the
//! detection and location of their bifurcations.
//!
//! Everything here is built on the tangent dynamics of [`crate::tangent`], so the
//! saltation matrices of the switches and resets enter every derivative. The methods, their
//! validation and what they find for the paper's parameter set are described in
//! `docs/stability.md`.
//!
//! A worked example: the paper preset's 1/1 orbit at ω = 1.15, its multipliers, and the
//! Neimark-Sacker bifurcation where it loses stability as ω decreases.
//!
//! ```
//! use wheelrail::run::RunSpec;
//! use wheelrail::stability::*;
//! use wheelrail::{Method, Param, WheelRail};
//!
//! // 1. The end of a run from rest (DP5 at rtol 1e-9 reaches the 1/1 orbit), refined by
//! //    Newton's method on the stroboscopic map.
//! let mut spec = RunSpec { transient_periods: 300, record_periods: 20, ..RunSpec::default() };
//! spec.solver.method = Method::Dp5;
//! let map = stability_map_options();
//! let (orbit, _run) = orbit_from_run(&spec, None, &NewtonOptions::default(), &map).unwrap();
//! assert_eq!(orbit.q(), "1/1");
//! assert!(orbit.residual < 1e-10);
//!
//! // 2. Its Floquet multipliers: two complex pairs inside the unit circle, the leading one
//! //    at |μ| = 0.9403 with argument 2.2495 rad.
//! let lead = orbit.floquet.leading();
//! assert!(orbit.floquet.is_stable());
//! assert!((lead.modulus - 0.940331).abs() < 1e-5);
//! assert!(matches!(lead.kind, MultiplierKind::ComplexPair { argument } if (argument - 2.24953).abs() < 1e-4));
//!
//! // 3. Continue it down in ω: the first bifurcation is a Neimark-Sacker point at
//! //    ω = 1.1223270, where the pair crosses the unit circle at arg μ = ±2.4707.
//! let sys = WheelRail::new(spec.params, spec.contact).unwrap();
//! let branch_spec = BranchSpec { param: Param::Omega, from: 1.15, to: 1.08, phase: 0.0, periods: 1 };
//! let branch = continue_orbit(&sys, orbit.state, &branch_spec, &ContinuationOptions::default(), &map).unwrap();
//! let first = &branch.bifurcations[0];
//! let BifurcationKind::NeimarkSacker { argument, .. } = first.kind else { panic!("{:?}", first.kind) };
//! assert!((first.param - 1.1223270).abs() < 1e-6 && (argument - 2.4707).abs() < 1e-3);
//! // Stable before it, unstable after.
//! let (i, j) = first.between;
//! assert!(branch.points[i].stable() && !branch.points[j].stable());
//! ```

mod arclength;
mod continuation;
mod floquet;
mod from_run;
mod linalg;
mod map;
mod orbit;
mod two_param;

pub use continuation::{
    Bifurcation, BifurcationKind, Branch, BranchEnd, BranchPoint, BranchSpec, ContinuationOptions,
    Direction, TestFunctions, continue_orbit, switch_at_period_doubling,
};
pub use floquet::{Floquet, Multiplier, MultiplierKind, REAL_TOL, floquet_multipliers};
pub use from_run::{orbit_from_run, stability_map_options};
pub use map::{
    ImpactPoint, ImpactSection, MapImage, MapOptions, eliminated_component, impact_coords,
    impact_map, stroboscopic_map,
};
pub use orbit::{NewtonOptions, PeriodicOrbit, find_orbit};
pub use two_param::{BifurcationCurve, CurveKind, CurvePoint, CurveSpec, continue_bifurcation};

use crate::error::{IntegrationError, ParamError};

/// Why a stability computation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// The integration of the tangent dynamics failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// An input broke a rule.
    #[error(transparent)]
    Invalid(#[from] ParamError),
    /// The impact map's next section crossing did not come.
    #[error(
        "the section was crossed {reached} times in {periods} forcing periods, but {wanted} \
         crossings were asked for"
    )]
    SectionNotReached {
        /// The time allowed, in forcing periods.
        periods: f64,
        /// Crossings reached.
        reached: usize,
        /// Crossings wanted.
        wanted: usize,
    },
    /// The start of an impact map does not cross the section.
    #[error("the start point is not a crossing of the section: {reason}")]
    NotOnSection {
        /// Why.
        reason: String,
    },
    /// A linear system was singular.
    #[error("singular {what} (relative pivot {pivot:e})")]
    Singular {
        /// Which system.
        what: &'static str,
        /// The smallest pivot relative to the largest entry.
        pivot: f64,
    },
    /// A matrix held a non-finite entry.
    #[error("the monodromy matrix has a non-finite entry")]
    NonFiniteMatrix,
    /// The eigenvalue iteration did not converge.
    #[error("the eigenvalue iteration did not converge")]
    EigenvaluesFailed,
    /// Newton's method did not converge.
    #[error(
        "Newton's method did not converge in {iterations} iterations: residual {residual:e} \
         (tolerance {tolerance:e}); {hint}"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// What to try.
        hint: &'static str,
    },
}
