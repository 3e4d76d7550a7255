//! # wheelrail
//!
//! Nonlinear dynamics of the railway wheel-rail vibro-impact system of Jin, Li & Zhang,
//! "Transition characteristics of the dynamic behavior of a vehicle wheel-rail vibro-impact
//! system": the two-degree-of-freedom wheelset-bogie model with a cubic air spring and a
//! one-sided rail contact, adaptive Runge-Kutta integration that locates every impact on the
//! dense output, Poincaré sections, and the analyses built on them.
//!
//! ```
//! use wheelrail::run::{RunSpec, simulate};
//!
//! // The paper preset at ω = 1.15, a short run.
//! let spec = RunSpec { transient_periods: 50, record_periods: 5, ..RunSpec::default() };
//! let out = simulate(&spec).unwrap();
//! assert!(!out.impacts.is_empty());
//! ```
//!
//! The crate is the middle of three layers: below it, `wheelrail-core` holds everything
//! that does not depend on the model (systems, integrators, events, tangent dynamics, maps,
//! shooting, Floquet, continuation, generic analyses), re-exported here under the same
//! module names; above it, `wheelrail-study` holds the paper study.
//!
//! Below [`run`], the event-locating [`Solver`] integrates any [`PiecewiseSmooth`] system.
//! A ball dropped from height 50 onto a floor with restitution 0.5 hits it at
//! t* = sqrt(100/g) and rebounds at half the impact speed:
//!
//! ```
//! use wheelrail::reference::FreeFall;
//! use wheelrail::{Solver, SolverOptions};
//!
//! let g = 9.8;
//! let ball = FreeFall { g, floor: 0.0, restitution: 0.5, cubic_surface: false };
//! let mut solver = Solver::new(&ball, 0.0, [50.0, 0.0], SolverOptions::default()).unwrap();
//! solver.integrate_to(4.0, &mut ()).unwrap();
//! let t_hit = (100.0 / g).sqrt();
//! let (v0, s) = (0.5 * g * t_hit, 4.0 - t_hit);
//! assert!((solver.state()[0] - (v0 * s - 0.5 * g * s * s)).abs() < 1e-8);
//! assert_eq!(solver.stats().resets, 1);
//! ```

#![warn(missing_docs)]

pub mod analysis;
pub mod journal;
pub mod model;
pub mod options;
pub mod output;
pub mod run;
pub mod stability;
mod tangent_dims;
pub mod vehicle;

pub use wheelrail_core::{error, integrate, reference, section, system, tangent};

pub use error::{IntegrationError, ParamError, Tolerances};
pub use integrate::{Method, Solver, SolverOptions};
pub use model::{ContactLaw, ContactMode, Param, WheelRail, WheelRailParams};
pub use system::PiecewiseSmooth;
