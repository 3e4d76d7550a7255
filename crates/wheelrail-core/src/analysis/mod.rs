//! Analyses of trajectories that hold for any system: periodicity q = p/n, spectra,
//! Lyapunov exponents and spectra, the 0-1 test, the one labelling rule, the convergence gate of a label, crises by their definition, settling, and the
//! sharding of work into units.

pub mod attractors;
pub mod classify;
pub mod convergence;
pub mod crisis;
pub mod frequency;
pub mod gate_evidence;
pub mod lyapunov;
pub mod lyapunov_spectrum;
pub mod param_map;
pub mod param_sweep;
pub mod periodicity;
pub mod pool;
pub mod settling;
pub mod shard;
pub mod spectrum;
pub mod state_spectra;
pub mod zero_one;

pub use classify::{ExponentEvidence, MotionClass, classify};
pub use periodicity::{MotionLabel, Periodicity, PeriodicityOptions, detect_period};
