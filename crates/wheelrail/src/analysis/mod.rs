//! Analyses of trajectories: periodicity q = p/n, spectra, sweeps.

pub mod classify;
pub mod lyapunov;
pub mod lyapunov_spectrum;
pub mod periodicity;
pub mod run_summary;
pub mod settling;
pub mod spectrum;
pub mod state_spectra;
pub mod sweep;
pub mod zero_one;

pub use classify::{ExponentEvidence, MotionClass, classify};
pub use periodicity::{MotionLabel, Periodicity, PeriodicityOptions, detect_period};
