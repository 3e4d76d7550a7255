//! The sweep benchmark: a 1000-point sweep of the `paper` preset over ω ∈ [1.08, 1.15]
//! (independent runs from rest), 500 transient and 100 recorded periods at rtol = 1e-9,
//! with 1 and 2 worker threads, for DP5 and DOP853. One timed run each (a full sweep takes
//! tens of seconds, too long for repeated sampling); the machine's noise is about ±20 %.
//!
//! `cargo bench -p wheelrail-bench --bench sweep`; set WHEELRAIL_BENCH_POINTS to use fewer points.

use std::time::Instant;
use wheelrail::analysis::sweep::{SweepMode, SweepSpec, run_sweep};
use wheelrail::run::RunSpec;
use wheelrail::{Method, Param, SolverOptions, Tolerances};

fn main() {
    let points: usize = std::env::var("WHEELRAIL_BENCH_POINTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    for method in [Method::Dp5, Method::Dop853] {
        let spec = SweepSpec {
            base: RunSpec {
                transient_periods: 500,
                record_periods: 100,
                solver: SolverOptions {
                    method,
                    tol: Tolerances {
                        rtol: 1e-9,
                        atol: 1e-12,
                    },
                    ..SolverOptions::default()
                },
                ..RunSpec::default()
            },
            param: Param::Omega,
            from: 1.08,
            to: 1.15,
            points,
            mode: SweepMode::Independent,
            blocks: 1,
            analyses: Default::default(),
        };
        let mut times = Vec::new();
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let start = Instant::now();
            let r = pool.install(|| run_sweep(&spec, &vec![None; points], &|_| {}));
            let secs = start.elapsed().as_secs_f64();
            assert_eq!(r.len(), points);
            times.push(secs);
            println!(
                "{}: {points}-point sweep, {threads} thread(s): {secs:.2} s ({:.1} µs per forcing period per thread)",
                method.name(),
                secs * threads as f64 / (points as f64 * 600.0) * 1e6
            );
        }
        println!(
            "{}: speed-up 1 → 2 threads: {:.2}",
            method.name(),
            times[0] / times[1]
        );
    }
}
