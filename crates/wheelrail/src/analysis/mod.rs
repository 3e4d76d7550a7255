//! Analyses of the wheel-rail model: sweeps, two-parameter maps, basins of attraction, the
//! analyses of a finished run and the gathering of a point's convergence evidence, over the
//! generic analyses of the core ([`wheelrail_core::analysis`], re-exported here:
//! periodicity, spectra, Lyapunov exponents, the 0-1 test, the labelling rule, the
//! convergence gate's rule, crises, sharding).

pub use wheelrail_core::analysis::*;

pub mod basins;
pub mod gate_run;
pub mod hysteresis;
pub mod map2d;
pub mod run_summary;
pub mod sweep;
