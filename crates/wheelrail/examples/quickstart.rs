//! The library in a few lines: the `paper` preset at ω = 1.15, its impacts and q = p/n,
//! and the largest Lyapunov exponent. `cargo run --release -p wheelrail --example quickstart`
use wheelrail::analysis::lyapunov::{LyapunovOptions, largest_exponent};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::{ContactLaw, WheelRail};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = RunSpec {
        transient_periods: 300,
        record_periods: 50,
        ..RunSpec::default()
    };
    let out = simulate(&spec)?;
    println!(
        "ω = {}: q = {}, {} impacts recorded, last impact velocity {:.10}",
        spec.params.omega,
        out.periodicity.q(),
        out.impacts.len(),
        out.impacts.last().map_or(f64::NAN, |p| p.state[1])
    );
    let sys = WheelRail::new(spec.params, ContactLaw::OneSided)?;
    let opts = LyapunovOptions {
        d0: 1e-6,
        interval: out.period,
        intervals: 100,
        settle_intervals: 10,
    };
    let est = largest_exponent(&sys, 0.0, out.final_state, spec.solver, opts)?;
    println!("largest Lyapunov exponent λ1 = {:.4}", est.exponent);
    Ok(())
}
