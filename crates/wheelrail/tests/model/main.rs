//! The integration tests of the wheel-rail model, its runs, sweeps, maps and basins.
//! (One binary with a module per topic: each file in `tests/` would be a binary of its own,
//! linked against the whole library.)

mod basins;
mod cancellable;
mod common;
mod convergence_gate;
mod feasibility;
mod grazing;
mod hertz;
mod impacts;
mod lyapunov_spectrum;
mod map2d;
mod map2d_gate;
mod partial;
mod rodas;
mod saltation_visible;
mod settle;
mod state_map;
mod sweep;
mod tangent;
mod trajectory;
mod vehicle;
mod wheel_rail;
mod wheel_rail_bifurcations;
