//! Analyses of trajectories: periodicity q = p/n, spectra, sweeps, two-parameter maps,
//! basins of attraction, and the sharding of their work.

pub mod basins;
pub mod classify;
pub mod frequency;
pub mod lyapunov;
pub mod lyapunov_spectrum;
pub mod map2d;
pub mod periodicity;
pub mod run_summary;
pub mod settling;
pub mod shard;
pub mod spectrum;
pub mod state_spectra;
pub mod sweep;
pub mod zero_one;

pub use classify::{ExponentEvidence, MotionClass, classify};
pub use periodicity::{MotionLabel, Periodicity, PeriodicityOptions, detect_period};
