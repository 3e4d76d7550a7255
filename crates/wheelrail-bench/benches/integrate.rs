//! The core benchmark: the `paper` preset at ω = 1.15, integrated for 2000 forcing periods
//! at rtol = 1e-9 (atol = 1e-12) from rest, on one core.
//!
//! Run with `cargo bench -p wheelrail-bench --bench integrate`. Criterion reports the time per
//! 2000-period run and the throughput in periods per second; the steps per period are
//! printed before the measurements. BENCHMARKS.md records the figures.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use wheelrail::Method;

const PERIODS: u64 = 2000;

fn run(method: Method) -> wheelrail::integrate::Stats {
    wheelrail_bench::paper_run(method, 1e-9, PERIODS)
}

fn bench(c: &mut Criterion) {
    for method in Method::ALL {
        let st = run(method);
        eprintln!(
            "{}: {:.1} accepted steps/period, {:.1} rejected/period, {:.0} f-evals/period",
            method.name(),
            st.accepted_steps as f64 / PERIODS as f64,
            st.rejected_steps as f64 / PERIODS as f64,
            st.rhs_evals as f64 / PERIODS as f64
        );
    }
    let mut g = c.benchmark_group("paper_omega_1.15_2000_periods_rtol_1e-9");
    g.sample_size(10);
    g.throughput(Throughput::Elements(PERIODS));
    for method in Method::ALL {
        g.bench_function(method.name(), |b| b.iter(|| black_box(run(method))));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
