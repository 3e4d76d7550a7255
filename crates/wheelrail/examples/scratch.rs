use wheelrail::analysis::lyapunov::{LyapunovOptions, largest_exponent};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let omega: f64 = args[1].parse().unwrap();
    let mut spec = RunSpec::default();
    spec.params.omega = omega;
    if let Some(m) = args.get(2) {
        spec.params.mu_k22 = m.parse().unwrap();
    }
    if let Some(z) = args.get(3) {
        spec.params.zeta = z.parse().unwrap();
    }
    spec.solver.method = Method::Dop853;
    spec.transient_periods = 400;
    spec.record_periods = 10;
    let out = simulate(&spec).unwrap();
    let sys = WheelRail::new(spec.params, ContactLaw::OneSided).unwrap();
    for d0 in [1e-8, 1e-7, 1e-6] {
        let opts = LyapunovOptions {
            d0,
            interval: spec.params.forcing_period(),
            intervals: 400,
            settle_intervals: 20,
        };
        let est = largest_exponent(&sys, 0.0, out.final_state, spec.solver, opts).unwrap();
        println!("omega {omega} q {} d0 {d0:e}: {est:?}", out.periodicity.q());
    }
}
