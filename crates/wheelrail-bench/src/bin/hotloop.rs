//! A fixed integration for instruction counting:
//! `valgrind --tool=callgrind target/release/hotloop dp5 200`.

use wheelrail::Method;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = args
        .get(1)
        .map(|m| Method::parse(m).unwrap_or_else(|| panic!("unknown method {m}")))
        .unwrap_or_default();
    let periods: u64 = args.get(2).map_or(200, |p| p.parse().expect("periods"));
    let rtol: f64 = args.get(3).map_or(1e-9, |r| r.parse().expect("rtol"));
    let st = wheelrail_bench::paper_run(method, rtol, periods);
    println!(
        "{} rtol {rtol:e}: {periods} periods, {} accepted, {} rejected, {} f-evals",
        method.name(),
        st.accepted_steps,
        st.rejected_steps,
        st.rhs_evals
    );
}
