//! Analyses of the wheel-rail model: sweeps, two-parameter maps, basins of attraction and
//! the analyses of a finished run, over the generic analyses of the core
//! ([`wheelrail_core::analysis`], re-exported here: periodicity, spectra, Lyapunov
//! exponents, the 0-1 test, the labelling rule, sharding).

pub use wheelrail_core::analysis::*;

pub mod basins;
pub mod map2d;
pub mod run_summary;
pub mod sweep;
