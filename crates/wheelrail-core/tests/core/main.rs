//! The integration tests of the hybrid-system core, on the reference systems.
//! (One binary with a module per topic: each file in `tests/` would be a binary of its own,
//! linked against the whole library.)

mod analysis_spectrum;
mod bouncing_ball;
mod classify;
mod common;
mod continuation;
mod continuation_watch;
mod convergence;
mod crisis;
mod events;
mod frequency;
mod impact_oscillator;
mod located_uncertainty;
mod lyapunov;
mod lyapunov_spectrum;
mod param_sweep;
mod partial;
mod periodicity_reference;
mod periodicity_synthetic;
mod rosenbrock;
mod tableau;
mod thresholds;
