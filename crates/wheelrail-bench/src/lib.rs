//! Benchmark drivers of the wheel-rail toolkit. This crate is a workspace member outside
//! `default-members`, so the README's test command never builds it or criterion.
//!
//! - `cargo bench -p wheelrail-bench --bench integrate`: time per forcing period (criterion);
//! - `cargo bench -p wheelrail-bench --bench sweep`: the 1000-point ω sweep;
//! - `cargo run --release -p wheelrail-bench --bin hotloop -- METHOD PERIODS`: a fixed run
//!   for `valgrind --tool=callgrind` (instruction counts are repeatable on a shared machine);
//! - `cargo run --release -p wheelrail-bench --bin workprecision`: the Rust curves of the
//!   work-precision diagram (see `scripts/work_precision.py`).

use wheelrail::integrate::Stats;
use wheelrail::{
    ContactLaw, Method, Solver, SolverOptions, Tolerances, WheelRail, WheelRailParams,
};

/// Integrates the `paper` preset at ω = 1.15 from rest for `periods` forcing periods with
/// `method` at (`rtol`, `atol` = 1e-12), with no observer, and returns the counters.
pub fn paper_run(method: Method, rtol: f64, periods: u64) -> Stats {
    let p = WheelRailParams::paper();
    let sys = WheelRail::new(p, ContactLaw::OneSided).expect("paper preset is valid");
    let opts = SolverOptions {
        method,
        tol: Tolerances { rtol, atol: 1e-12 },
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&sys, 0.0, [0.0; 4], opts).expect("valid start");
    s.integrate_to(periods as f64 * p.forcing_period(), &mut ())
        .expect("the paper preset integrates");
    s.stats()
}
