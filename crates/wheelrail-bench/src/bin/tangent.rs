//! The cost of the tangent dynamics against the state alone (issue 8: "the monodromy of a
//! 1/1 orbit in at most four times the time of the state alone").
//!
//! On the stable 1/1 orbit of the `paper` preset at ω = 1.15 (refined by shooting from the
//! end of a DP5 run from rest), it times one forcing period three ways with the same method
//! and tolerances:
//! - `state`: the state alone, `Solver::integrate_to` over one period;
//! - `map`: `stability::stroboscopic_map` over one period (state + 4×4 fundamental matrix);
//! - `map-param`: the same with the sensitivity column for ω (`∂P/∂ω`).
//!
//! `cargo run --release -p wheelrail-bench --bin tangent` prints the best CPU time per
//! period of each (thread CPU time, best of 7 batches, the three interleaved within each
//! batch), the ratios and the steps, for the stability options (DOP853, rtol 1e-11) and the run default (DOP853,
//! rtol 1e-9). `tangent KIND CALLS [stability|default]` runs one kind CALLS times with
//! those options for `valgrind --tool=callgrind` (instruction counts are repeatable on a
//! shared machine; subtract a run with CALLS = 0 for the set-up).

use std::hint::black_box;
use wheelrail::run::RunSpec;
use wheelrail::stability::{
    MapOptions, NewtonOptions, orbit_from_run, stability_map_options, stroboscopic_map,
};
use wheelrail::{ContactLaw, Method, Param, Solver, WheelRail, WheelRailParams};

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    State,
    Map,
    MapParam,
}

impl Kind {
    const ALL: [Kind; 3] = [Kind::State, Kind::Map, Kind::MapParam];
    fn name(self) -> &'static str {
        match self {
            Kind::State => "state",
            Kind::Map => "map",
            Kind::MapParam => "map-param",
        }
    }
}

/// One forcing period from `x` (phase τ, t = 0); returns the accepted steps.
fn one_period(sys: &WheelRail, x: [f64; 4], kind: Kind, opts: &MapOptions) -> u64 {
    let p = sys.params();
    match kind {
        Kind::State => {
            let mut s = Solver::new(sys, 0.0, x, opts.solver).expect("valid start");
            s.integrate_to(p.forcing_period(), &mut ())
                .expect("the orbit integrates");
            s.stats().accepted_steps
        }
        Kind::Map | Kind::MapParam => {
            let param = (kind == Kind::MapParam).then_some(Param::Omega);
            let img = stroboscopic_map(sys, x, p.tau, 1, param, opts).expect("the map");
            img.stats.accepted_steps
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut spec = RunSpec {
        transient_periods: 300,
        record_periods: 20,
        ..RunSpec::default()
    };
    // DP5 from rest reaches the 1/1 orbit at ω = 1.15 (DOP853 the coexisting 2/2).
    spec.solver.method = Method::Dp5;
    let (orbit, _) = orbit_from_run(
        &spec,
        Some(1),
        &NewtonOptions::default(),
        &stability_map_options(),
    )
    .expect("the 1/1 orbit");
    assert_eq!(orbit.q(), "1/1");
    let x = orbit.state;
    let sys = WheelRail::new(WheelRailParams::paper(), ContactLaw::OneSided).unwrap();
    let stability = stability_map_options();
    let mut run_default = stability;
    run_default.solver = spec.solver;
    run_default.solver.method = Method::Dop853;

    if let Some(kind) = args.get(1) {
        let kind = Kind::ALL
            .into_iter()
            .find(|k| k.name() == kind)
            .unwrap_or_else(|| panic!("unknown kind {kind}: state, map or map-param"));
        let calls: usize = args.get(2).map_or(200, |c| c.parse().expect("calls"));
        let opts = match args.get(3).map(String::as_str) {
            None | Some("stability") => stability,
            Some("default") => run_default,
            Some(o) => panic!("unknown options {o}: stability or default"),
        };
        let steps: u64 = (0..calls)
            .map(|_| one_period(&sys, black_box(x), kind, &opts))
            .sum();
        println!("{} x {calls}: {steps} accepted steps", kind.name());
        return;
    }

    println!(
        "1/1 orbit of the paper preset at ω = 1.15, x* = {x:?}; |μ|max = {:.4}",
        orbit.floquet.leading().modulus
    );
    for (label, opts) in [
        ("stability options: dop853 rtol 1e-11 atol 1e-14", stability),
        ("run default: dop853 rtol 1e-9 atol 1e-12", run_default),
    ] {
        let calls = 200;
        let mut best = [f64::INFINITY; 3];
        let mut steps = [0u64; 3];
        for _ in 0..7 {
            for (i, kind) in Kind::ALL.into_iter().enumerate() {
                let start = wheelrail_bench::thread_cpu_seconds();
                let mut n = 0;
                for _ in 0..calls {
                    n += one_period(&sys, black_box(x), kind, &opts);
                }
                let cpu = wheelrail_bench::thread_cpu_seconds() - start;
                best[i] = best[i].min(cpu / calls as f64);
                steps[i] = n / calls as u64;
            }
        }
        println!("{label}:");
        for (i, kind) in Kind::ALL.into_iter().enumerate() {
            println!(
                "  {:>9}: {:7.2} µs CPU per period, {:4} accepted steps, {:.2}× the state",
                kind.name(),
                best[i] * 1e6,
                steps[i],
                best[i] / best[0]
            );
        }
    }
}
