//! Analyses of trajectories: periodicity q = p/n, spectra, sweeps.

pub mod classify;
pub mod lyapunov;
pub mod periodicity;
pub mod spectrum;
pub mod state_spectra;
pub mod sweep;

pub use classify::{ExponentEvidence, MotionClass, classify};
pub use periodicity::{MotionLabel, Periodicity, PeriodicityOptions, detect_period};
