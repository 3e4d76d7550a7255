//! # wheelrail-core
//!
//! A hybrid-system core that knows nothing of wheels or of any paper: piecewise-smooth
//! systems ([`PiecewiseSmooth`]: modes, a vector field per mode, switching surfaces, resets),
//! adaptive Runge-Kutta integration that locates every crossing on the dense output
//! ([`Solver`]), Poincaré sections, tangent dynamics with saltation matrices, Poincaré maps
//! with their derivatives, shooting, Floquet multipliers, continuation with bifurcation
//! location, Lyapunov exponents and spectra, the 0-1 test, periodicity, spectra, the one
//! labelling rule, and the sharding of work. The wheel-rail model lives in the `wheelrail`
//! crate above it, the paper study in `wheelrail-study`.
//!
//! A ball dropped from height 50 onto a floor with restitution 0.5 hits it at
//! t* = sqrt(100/g) and rebounds at half the impact speed:
//!
//! ```
//! use wheelrail_core::reference::FreeFall;
//! use wheelrail_core::{Solver, SolverOptions};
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
pub mod error;
pub mod integrate;
pub mod reference;
pub mod section;
pub mod stability;
pub mod system;
pub mod tangent;

pub use error::{IntegrationError, ParamError, Tolerances};
pub use integrate::{Method, Solver, SolverOptions};
pub use system::PiecewiseSmooth;
