use wheelrail::run::{RunSpec, simulate};
use wheelrail::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = Method::parse(&args[1]).unwrap();
    let rtol: f64 = args[2].parse().unwrap();
    let trans: u64 = args[3].parse().unwrap();
    let omega: f64 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(1.15);
    let mut spec = RunSpec::default();
    spec.params.omega = omega;
    spec.solver.method = method;
    spec.solver.tol.rtol = rtol;
    spec.solver.tol.atol = rtol * 1e-3;
    spec.transient_periods = trans;
    spec.record_periods = 50;
    let out = simulate(&spec).unwrap();
    let v: Vec<String> = out
        .impacts
        .iter()
        .rev()
        .take(2)
        .map(|p| format!("{:.10}", p.state[1]))
        .collect();
    println!(
        "{} rtol {rtol:e} trans {trans}: q={} impacts v {:?} steps/period {:.0}",
        method.name(),
        out.periodicity.q(),
        v,
        out.stats.accepted_steps as f64 / (trans + 50) as f64
    );
}
