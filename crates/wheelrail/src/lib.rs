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

pub mod analysis;
pub mod error;
pub mod integrate;
pub mod model;
pub mod reference;
pub mod run;
pub mod section;
pub mod study;
pub mod system;

pub use error::{IntegrationError, ParamError, Tolerances};
pub use integrate::{Method, Solver, SolverOptions};
pub use model::{ContactLaw, ContactMode, Param, WheelRail, WheelRailParams};
pub use system::PiecewiseSmooth;
