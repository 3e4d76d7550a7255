//! The engine's side of the numba DOP853 peer (`scripts/numba_dop853_peer.py`).
//!
//! The `paper` preset, one-sided contact, from rest at t = 0, DOP853 by default:
//! - `sections run OMEGA PERIODS RTOL ATOL [KEEP]`: integrates `PERIODS` forcing periods and
//!   prints one JSON object with the thread CPU time of the integration alone (the process
//!   start and the set-up left out), the step counters, and the last `KEEP` (default all)
//!   impact-section points `[t, x1', x2, x2']` (rising crossings of x1 = b);
//! - `sections sweep POINTS THREADS TRANSIENT RECORD RTOL ATOL`: the independent ω sweep of
//!   ω ∈ [1.08, 1.15] from rest, `TRANSIENT` periods then `RECORD` periods that collect the
//!   impacts, on a rayon pool of `THREADS`: the integration alone, without the periodicity
//!   test, spectra and output of `wheelrail sweep`. Prints the wall and process CPU time
//!   and the total of the impacts' x1' (a checksum against the peer).

use rayon::prelude::*;
use wheelrail::integrate::{ActionKind, Crossing, Flow, Observer};
use wheelrail::model::ContactMode;
use wheelrail::system::{CrossingDirection, Forced};
use wheelrail::{
    ContactLaw, Method, Param, Solver, SolverOptions, Tolerances, WheelRail, WheelRailParams,
};

/// Collects the impact-section points (rising switches into contact).
struct Impacts(Vec<[f64; 4]>);

impl Observer<4, ContactMode> for Impacts {
    fn on_crossing(&mut self, c: &Crossing<4, ContactMode>) -> Flow {
        if c.direction == CrossingDirection::Rising && c.action == ActionKind::Switch {
            let y = c.state_before;
            self.0.push([c.t, y[1], y[2], y[3]]);
        }
        Flow::Continue
    }
}

fn system(omega: f64) -> WheelRail {
    let sys = WheelRail::new(WheelRailParams::paper(), ContactLaw::OneSided).expect("paper");
    sys.with_param(Param::Omega, omega).expect("a valid omega")
}

fn options(method: Method, rtol: f64, atol: f64) -> SolverOptions {
    SolverOptions {
        method,
        tol: Tolerances { rtol, atol },
        ..SolverOptions::default()
    }
}

/// From rest: `transient` periods unobserved, then `record` periods collecting impacts.
fn point(sys: &WheelRail, opts: SolverOptions, transient: u64, record: u64) -> Impacts {
    let period = sys.params().forcing_period();
    let mut s = Solver::new(sys, 0.0, [0.0; 4], opts).expect("valid start");
    s.integrate_to(transient as f64 * period, &mut ())
        .expect("the paper preset integrates");
    let mut imp = Impacts(Vec::with_capacity(4 * record as usize + 4));
    s.integrate_to((transient + record) as f64 * period, &mut imp)
        .expect("the paper preset integrates");
    imp
}

fn num<T: std::str::FromStr>(args: &[String], i: usize, name: &str) -> T {
    args.get(i)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("argument {i} ({name}) missing or not a number"))
}

fn run(args: &[String]) {
    let omega: f64 = num(args, 2, "omega");
    let periods: u64 = num(args, 3, "periods");
    let rtol: f64 = num(args, 4, "rtol");
    let atol: f64 = num(args, 5, "atol");
    let keep: usize = args.get(6).map_or(usize::MAX, |v| v.parse().expect("keep"));
    let method = std::env::var("SECTIONS_METHOD")
        .ok()
        .map_or(Method::Dop853, |m| Method::parse(&m).expect("a method"));
    let sys = system(omega);
    let opts = options(method, rtol, atol);
    let period = sys.params().forcing_period();
    let mut s = Solver::new(&sys, 0.0, [0.0; 4], opts).expect("valid start");
    let mut imp = Impacts(Vec::with_capacity(4 * periods as usize + 4));
    let start = wheelrail_bench::thread_cpu_seconds();
    // SECTIONS_T_END overrides the end time (to compare with the peer at any time).
    let t_end = std::env::var("SECTIONS_T_END")
        .ok()
        .map_or(periods as f64 * period, |v| {
            v.parse().expect("SECTIONS_T_END")
        });
    s.integrate_to(t_end, &mut imp)
        .expect("the paper preset integrates");
    let cpu = wheelrail_bench::thread_cpu_seconds() - start;
    let st = s.stats();
    let first = imp.0.len().saturating_sub(keep);
    println!(
        "{}",
        serde_json::json!({"impl": "wheelrail", "method": method.name(), "omega": omega,
            "periods": periods, "rtol": rtol, "atol": atol, "cpu_s": cpu,
            "accepted": st.accepted_steps, "rejected": st.rejected_steps,
            "rhs_evals": st.rhs_evals, "impacts_total": imp.0.len(),
            "state": s.state(), "impacts": &imp.0[first..]})
    );
}

fn sweep(args: &[String]) {
    let points: usize = num(args, 2, "points");
    let threads: usize = num(args, 3, "threads");
    let transient: u64 = num(args, 4, "transient");
    let record: u64 = num(args, 5, "record");
    let rtol: f64 = num(args, 6, "rtol");
    let atol: f64 = num(args, 7, "atol");
    let opts = options(Method::Dop853, rtol, atol);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let wall = std::time::Instant::now();
    let cpu0 = process_cpu_seconds();
    let sums: Vec<(usize, f64)> = pool.install(|| {
        (0..points)
            .into_par_iter()
            .map(|i| {
                let omega = 1.08 + 0.07 * i as f64 / (points - 1).max(1) as f64;
                let imp = point(&system(omega), opts, transient, record);
                (imp.0.len(), imp.0.iter().map(|p| p[1]).sum::<f64>())
            })
            .collect()
    });
    let wall = wall.elapsed().as_secs_f64();
    let cpu = process_cpu_seconds() - cpu0;
    let impacts: usize = sums.iter().map(|s| s.0).sum();
    let checksum: f64 = sums.iter().map(|s| s.1).sum();
    println!(
        "{}",
        serde_json::json!({"impl": "wheelrail", "points": points, "threads": threads,
            "transient": transient, "record": record, "wall_s": wall, "cpu_s": cpu,
            "impacts": impacts, "checksum_v1": checksum})
    );
}

/// CPU time of the whole process (all threads), `CLOCK_PROCESS_CPUTIME_ID`.
fn process_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("run") => run(&args),
        Some("sweep") => sweep(&args),
        _ => {
            eprintln!(
                "usage: sections run OMEGA PERIODS RTOL ATOL [KEEP] | \
                 sections sweep POINTS THREADS TRANSIENT RECORD RTOL ATOL"
            );
            std::process::exit(2);
        }
    }
}
