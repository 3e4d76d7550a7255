//! Analyses of trajectories: periodicity q = p/n, spectra, sweeps.

pub mod periodicity;
pub mod spectrum;

pub use periodicity::{MotionLabel, Periodicity, PeriodicityOptions, detect_period};
