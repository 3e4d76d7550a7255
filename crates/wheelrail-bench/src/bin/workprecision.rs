//! The Rust curves of the work-precision diagram (`scripts/work_precision.py` runs this and
//! the peers, and draws the diagram).
//!
//! Problem: the `paper` preset at ω = 1.15, one-sided contact, started at an impact near
//! its stable 1/1 orbit; integrated for `PERIODS` forcing periods, then to the next impact
//! (rising crossing of x1 = b). The result is that impact-section point (t, x1', x2, x2').
//! Tolerances: rtol, atol = rtol · 1e-3.
//!
//! Usage: `workprecision [--periods 20] [--min-time 0.3]`; prints one JSON object per line:
//! method, rtol, CPU seconds per run (thread CPU time, best of 3 batches), steps, f-evals
//! and the point. With
//! `--tableaux` it prints the DP5 and DOP853 tableaux instead (for the numba peers, so that
//! both sides use the same coefficients; DOP853 with its dense-output stages and
//! coefficients, for `scripts/numba_dop853_peer.py`).

use wheelrail::integrate::tableau::{
    DOP853, DOP853_DENSE, DOP853_E3, DOP853_E5, DOP853_EXTRA_A, DOP853_EXTRA_C, DP5, DP5_ERROR,
};
use wheelrail::integrate::{ActionKind, Crossing, Flow, Observer};
use wheelrail::model::ContactMode;
use wheelrail::system::CrossingDirection;
use wheelrail::{
    ContactLaw, Method, Solver, SolverOptions, Tolerances, WheelRail, WheelRailParams,
};

/// The start: an impact near the 1/1 orbit (phase 1.588), as in the wheel-rail tests.
pub const START_PHASE: f64 = 1.588;
/// The start state.
pub const START: [f64; 4] = [0.55, 1.19, 0.127, 0.0036];

struct FirstImpact(Option<(f64, [f64; 4])>);

impl Observer<4, ContactMode> for FirstImpact {
    fn on_crossing(&mut self, c: &Crossing<4, ContactMode>) -> Flow {
        if c.direction == CrossingDirection::Rising && c.action == ActionKind::Switch {
            self.0 = Some((c.t, c.state_before));
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

fn run(
    sys: &WheelRail,
    method: Method,
    rtol: f64,
    atol: f64,
    periods: u32,
) -> (f64, [f64; 4], u64, u64) {
    let p = sys.params();
    let t0 = START_PHASE / p.omega;
    let opts = SolverOptions {
        method,
        tol: Tolerances { rtol, atol },
        ..SolverOptions::default()
    };
    let mut s = Solver::new(sys, t0, START, opts).expect("valid start");
    let tp = t0 + periods as f64 * p.forcing_period();
    s.integrate_to(tp, &mut ()).expect("integrates");
    let mut hit = FirstImpact(None);
    s.integrate_to(tp + 2.0 * p.forcing_period(), &mut hit)
        .expect("integrates");
    let (t, y) = hit.0.expect("an impact within two periods");
    let st = s.stats();
    (t, y, st.accepted_steps + st.rejected_steps, st.rhs_evals)
}

fn tableaux() {
    let rows = |a: &[[f64; 12]]| a.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let dp5_a: Vec<Vec<f64>> = DP5.a.iter().map(|r| r.to_vec()).collect();
    let v = serde_json::json!({
        "dp5": {"c": DP5.c, "a": dp5_a, "b": DP5.b, "e": DP5_ERROR},
        "dop853": {"c": DOP853.c, "a": rows(&DOP853.a), "b": DOP853.b, "e5": DOP853_E5, "e3": DOP853_E3,
            "extra_c": DOP853_EXTRA_C,
            "extra_a": DOP853_EXTRA_A.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
            "dense": DOP853_DENSE.iter().map(|r| r.to_vec()).collect::<Vec<_>>()},
    });
    println!("{v}");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--tableaux") {
        tableaux();
        return;
    }
    let get = |name: &str, default: f64| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .map_or(default, |v| v.parse().expect("a number"))
    };
    let periods = get("--periods", 20.0) as u32;
    let min_time = get("--min-time", 0.3);
    let sys = WheelRail::new(WheelRailParams::paper(), ContactLaw::OneSided).expect("paper");
    // The reference: DOP853 at rtol 1e-13.
    let (t, y, _, _) = run(&sys, Method::Dop853, 1e-13, 1e-16, periods);
    println!(
        "{}",
        serde_json::json!({"reference": true, "method": "dop853", "rtol": 1e-13, "point": [t, y[1], y[2], y[3]]})
    );
    let methods = [
        Method::Dp5,
        Method::Tsit5,
        Method::Vern6,
        Method::Dop853,
        Method::Rk4,
    ];
    for method in methods {
        for e in 6..=12 {
            let rtol = 10f64.powi(-e);
            let atol = rtol * 1e-3;
            let (t, y, attempts, evals) = run(&sys, method, rtol, atol, periods);
            // Repeat until a batch takes min_time / 3; best of three batches.
            let mut reps = 1u32;
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                loop {
                    let start = wheelrail_bench::thread_cpu_seconds();
                    for _ in 0..reps {
                        std::hint::black_box(run(&sys, method, rtol, atol, periods));
                    }
                    let dt = wheelrail_bench::thread_cpu_seconds() - start;
                    if dt < min_time / 3.0 {
                        reps *= 2;
                        continue;
                    }
                    best = best.min(dt / reps as f64);
                    break;
                }
            }
            println!(
                "{}",
                serde_json::json!({"impl": "wheelrail", "method": method.name(), "rtol": rtol, "seconds": best,
                    "periods": periods, "attempts": attempts, "rhs_evals": evals, "point": [t, y[1], y[2], y[3]]})
            );
        }
    }
}
