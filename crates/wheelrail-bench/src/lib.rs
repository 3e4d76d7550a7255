//! Benchmark drivers of the wheel-rail toolkit. This crate is a workspace member outside
//! `default-members`, so the README's test command never builds it or criterion.
//!
//! - `cargo bench -p wheelrail-bench --bench integrate`: time per forcing period (criterion);
//! - `cargo bench -p wheelrail-bench --bench sweep`: the 1000-point ω sweep;
//! - `cargo run --release -p wheelrail-bench --bin hotloop -- METHOD PERIODS`: a fixed run
//!   for `valgrind --tool=callgrind` (instruction counts are repeatable on a shared machine);
//! - `cargo run --release -p wheelrail-bench --bin workprecision`: the Rust curves of the
//!   work-precision diagram (see `scripts/work_precision.py`);
//! - `cargo run --release -p wheelrail-bench --bin tangent`: the tangent dynamics (one
//!   period of the monodromy matrix) against the state alone;
//! - `cargo run --release -p wheelrail-bench --bin sections`: the engine's side of the
//!   numba DOP853 peer (`scripts/numba_dop853_peer.py`): impact-section points, counters and
//!   CPU time of a long run, and the integration-only ω sweep.

use wheelrail::integrate::Stats;

/// CPU time of the calling thread in seconds (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`).
/// On a machine shared with other jobs it leaves out the time the thread waited for a
/// core, which wall time counts; the benchmarks time with it and say so.
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}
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
