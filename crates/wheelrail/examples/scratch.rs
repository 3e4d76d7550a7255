use wheelrail::run::{RunSpec, simulate};
use wheelrail::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let omega: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1.15);
    let method = args
        .get(2)
        .map(|s| Method::parse(s).unwrap())
        .unwrap_or(Method::Dp5);
    let trans: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(500);
    let mut spec = RunSpec::default();
    spec.params.omega = omega;
    spec.solver.method = method;
    spec.transient_periods = trans;
    spec.record_periods = 100;
    if let Ok(v) = std::env::var("WR_SAMPLES") {
        spec.solver.interior_samples = v.parse().unwrap();
    }
    let t0 = std::time::Instant::now();
    let out = simulate(&spec).unwrap();
    let el = t0.elapsed().as_secs_f64();
    let per = (trans + 100) as f64;
    println!(
        "elapsed {el:.3}s  {:.2} us/period, stats {:?}",
        el / per * 1e6,
        out.stats
    );
    println!("steps/period {:.1}", out.stats.accepted_steps as f64 / per);
    println!(
        "periodicity {:?} q={}",
        out.periodicity,
        out.periodicity.q()
    );
    println!("contact fraction {}", out.contact_fraction);
    for p in out.strobe.iter().rev().take(4) {
        println!("S {:.12} {:?}", p.t, p.state);
    }
    for p in out.impacts.iter().rev().take(4) {
        println!("{:.12} {:.15} {:?}", p.t, p.phase, p.state);
    }
}
#[allow(dead_code)]
fn dummy() {}
