//! The stability commands and flags: `orbit`, `continue`, `simulate --lyapunov-spectrum
//! --zero-one`, and the optional stability columns of `sweep`; their outputs against what
//! the library computes, and clear errors for bad input.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn wheelrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn ok(args: &[&str]) -> String {
    let out = wheelrail(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}

fn fails(args: &[&str]) -> String {
    let out = wheelrail(args);
    assert!(!out.status.success(), "expected failure for {args:?}");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!err.contains("panicked"), "panic for {args:?}: {err}");
    err
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "wheelrail-cli-stability-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn orbit_finds_the_stable_1_1_orbit_and_writes_its_multipliers() {
    let dir = temp_dir("orbit");
    let d = dir.to_str().unwrap();
    // DP5 at rtol 1e-9 from rest reaches the 1/1 orbit at ω = 1.15.
    let stdout = ok(&[
        "orbit",
        "--method",
        "dp5",
        "--transient",
        "300",
        "--record",
        "20",
        "--out",
        d,
    ]);
    assert!(stdout.contains("periodic orbit q = 1/1"), "{stdout}");
    assert!(stdout.contains("stable:"), "{stdout}");
    let r = json(&dir.join("orbit.json"));
    assert_eq!(r["q"], "1/1");
    assert!(r["residual"].as_f64().unwrap() < 1e-9);
    let mults = r["floquet"]["multipliers"].as_array().unwrap();
    assert_eq!(mults.len(), 4);
    let moduli: Vec<f64> = mults
        .iter()
        .map(|m| m["modulus"].as_f64().unwrap())
        .collect();
    assert!(moduli.windows(2).all(|w| w[0] >= w[1]), "sorted by modulus");
    assert!(moduli[0] < 1.0 && r["floquet"]["stable"] == true);
    // The product of the multipliers is the Liouville product (det S = 1 at the contact).
    let det = r["floquet"]["determinant"].as_f64().unwrap();
    let liouville = r["liouville"]["product"].as_f64().unwrap();
    assert!(
        ((det - liouville) / det).abs() < 1e-8,
        "{det} vs {liouville}"
    );
    // From the printed state, with the period given, shooting returns to the same orbit.
    let s = r["state"].as_array().unwrap();
    let state = s
        .iter()
        .map(|v| v.as_f64().unwrap().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let again = temp_dir("orbit-again");
    ok(&[
        "orbit",
        "--start-state",
        &state,
        "--period",
        "1",
        "--out",
        again.to_str().unwrap(),
    ]);
    let r2 = json(&again.join("orbit.json"));
    for i in 0..4 {
        let (a, b) = (s[i].as_f64().unwrap(), r2["state"][i].as_f64().unwrap());
        assert!((a - b).abs() < 1e-10, "component {i}: {a} vs {b}");
    }
}

#[test]
fn continue_locates_the_neimark_sacker_points_and_writes_the_branch() {
    let dir = temp_dir("continue");
    let d = dir.to_str().unwrap();
    let stdout = ok(&[
        "continue",
        "--method",
        "dp5",
        "--transient",
        "300",
        "--record",
        "20",
        "--param",
        "omega",
        "--from",
        "1.15",
        "--to",
        "1.08",
        "--out",
        d,
    ]);
    assert!(stdout.contains("Neimark-Sacker"), "{stdout}");
    let branch = std::fs::read_to_string(dir.join("branch.csv")).unwrap();
    let header = branch.lines().next().unwrap();
    assert!(header.starts_with("branch,omega,x1,v1,x2,v2,periods,impacts,stable,unstable,mu1_re"));
    let rows: Vec<Vec<String>> = branch
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert!(rows.len() > 10);
    assert_eq!(rows[0][1], "1.15");
    assert_eq!(
        rows.last().unwrap()[1],
        "1.08",
        "the branch ends on the range's end"
    );
    let bifs = std::fs::read_to_string(dir.join("bifurcations.csv")).unwrap();
    assert!(
        bifs.starts_with("branch,type,omega,uncertainty,bracket,x1,"),
        "{bifs}"
    );
    // Each point's uncertainty (from two map tolerances) is at least its bracket, and is
    // printed with it.
    for l in bifs.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let (u, bracket): (f64, f64) = (f[3].parse().unwrap(), f[4].parse().unwrap());
        assert!(u >= bracket && bracket > 0.0, "{l}");
    }
    assert!(stdout.contains(", bracket "), "{stdout}");
    let ns: Vec<f64> = bifs
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(1) == Some("neimark-sacker"))
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    assert_eq!(ns.len(), 2, "{bifs}");
    assert!(
        (ns[0] - 1.12233).abs() < 1e-4 && (ns[1] - 1.08917).abs() < 1e-4,
        "{ns:?}"
    );
    // Stability flips at each of them.
    let stable: Vec<(f64, bool)> = rows
        .iter()
        .map(|r| (r[1].parse().unwrap(), r[8] == "1"))
        .collect();
    for (w, s) in &stable {
        let inside = *w < ns[0] && *w > ns[1];
        assert_eq!(*s, !inside, "ω = {w}: stable = {s}");
    }
    let r = json(&dir.join("run.json"));
    assert_eq!(r["command"], "continue");
    assert_eq!(r["branches"][0]["end"]["reason"], "bound");
}

#[test]
fn continue_with_a_second_parameter_writes_the_curves() {
    let dir = temp_dir("curves");
    let d = dir.to_str().unwrap();
    let stdout = ok(&[
        "continue",
        "--method",
        "dp5",
        "--transient",
        "300",
        "--record",
        "20",
        "--param",
        "omega",
        "--from",
        "1.15",
        "--to",
        "1.08",
        "--second",
        "mu_k22",
        "--second-from",
        "1091",
        "--second-to",
        "1150",
        "--out",
        d,
    ]);
    assert!(
        stdout.contains("curve 1 (neimark-sacker) in (omega, mu_k22)"),
        "{stdout}"
    );
    // Every curve point in run.json carries the uncertainty of its ω from two map
    // tolerances: positive (at least the corrector's tolerance) and far below the curve's
    // extent.
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    for p in run["curves"][0]["points"].as_array().unwrap() {
        let u = p["uncertainty"].as_f64().unwrap_or(f64::NAN);
        assert!(u > 0.0 && u < 1e-6, "{p}");
    }
    let curves = std::fs::read_to_string(dir.join("curves.csv")).unwrap();
    assert!(curves.starts_with("curve,type,omega,mu_k22,x1,v1,x2,v2,impacts,argument\n"));
    // Along the first curve ω_NS grows with μk22.
    let c1: Vec<(f64, f64)> = curves
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("1,"))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[2].parse().unwrap(), f[3].parse().unwrap())
        })
        .collect();
    assert!(c1.len() > 3);
    assert!(
        c1.last().unwrap().1 > 1140.0 && c1.last().unwrap().0 > c1[0].0,
        "{c1:?}"
    );
}

#[test]
fn continue_and_orbit_refuse_bad_input() {
    let e = fails(&["continue", "--param", "nope", "--from", "1", "--to", "2"]);
    assert!(e.contains("unknown parameter `nope`"), "{e}");
    let e = fails(&[
        "continue", "--param", "omega", "--from", "1.1", "--to", "1.1",
    ]);
    assert!(e.contains("`to`") && e.contains("must differ"), "{e}");
    let e = fails(&[
        "continue", "--param", "zeta", "--from", "-0.1", "--to", "0.1",
    ]);
    assert!(e.contains("zeta") && e.contains(">= 0"), "{e}");
    let e = fails(&[
        "continue",
        "--param",
        "omega",
        "--from",
        "1.15",
        "--to",
        "1.1",
        "--direction",
        "sideways",
    ]);
    assert!(e.contains("sideways"), "{e}");
    let e = fails(&[
        "continue", "--param", "omega", "--from", "1.15", "--to", "1.1", "--second", "zeta",
    ]);
    assert!(e.contains("--second-from"), "{e}");
    let e = fails(&[
        "continue", "--param", "omega", "--from", "1.15", "--to", "1.1", "--step", "1",
    ]);
    assert!(e.contains("`step`"), "{e}");
    let e = fails(&["orbit", "--start-state", "1,2,3"]);
    assert!(e.contains("start-state"), "{e}");
    let e = fails(&["orbit", "--map-rtol", "-1"]);
    assert!(e.contains("rtol"), "{e}");
    let e = fails(&["orbit", "--map-method", "euler"]);
    assert!(e.contains("euler"), "{e}");
}

#[test]
fn simulate_reports_the_spectrum_the_zero_one_test_and_the_class() {
    let dir = temp_dir("spectrum");
    let d = dir.to_str().unwrap();
    let stdout = ok(&[
        "simulate",
        "--set",
        "omega=1.0935",
        "--transient",
        "200",
        "--record",
        "150",
        "--lyapunov",
        "--lyapunov-spectrum",
        // The state-only step control takes the steps of the state alone, as the
        // two-orbit estimate's reference orbit does, so both follow the same trajectory.
        "--spectrum-error-control",
        "state-only",
        "--zero-one",
        "--out",
        d,
    ]);
    assert!(stdout.contains("Lyapunov spectrum"), "{stdout}");
    assert!(stdout.contains("motion: chaotic"), "{stdout}");
    let r = json(&dir.join("run.json"));
    let s = &r["lyapunov_spectrum"];
    let exps: Vec<f64> = s["spectrum"]["exponents"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(exps.len(), 4);
    assert!(exps.windows(2).all(|w| w[0] >= w[1]));
    let (sum, liouville) = (
        s["sum"].as_f64().unwrap(),
        s["liouville_sum"].as_f64().unwrap(),
    );
    assert!((sum - liouville).abs() < 1e-8, "{sum} vs {liouville}");
    // The two estimates of λ1 follow the same trajectory.
    let two_orbit = r["lyapunov"]["estimate"]["exponent"].as_f64().unwrap();
    assert!(
        (exps[0] - two_orbit).abs() < 0.02 * exps[0].abs(),
        "{} vs {two_orbit}",
        exps[0]
    );
    assert_eq!(r["motion_class"]["class"], "chaotic");
    let k = r["zero_one"]["result"]["k"].as_f64().unwrap();
    assert!(k > 0.5, "K = {k}");
    // Too short a record for the 0-1 test is a clear error, before the run (issue 19).
    let e = fails(&["simulate", "--record", "20", "--zero-one", "--out", d]);
    assert!(e.contains("needs `record` >= 100 forcing periods"), "{e}");
}

#[test]
fn sweep_writes_the_class_and_the_stability_columns() {
    let dir = temp_dir("sweep");
    let d = dir.to_str().unwrap();
    ok(&[
        "sweep",
        "--param",
        "omega",
        "--from",
        "1.13",
        "--to",
        "1.10",
        "--points",
        "2",
        "--transient",
        "200",
        "--record",
        "120",
        "--lyapunov-spectrum",
        "--zero-one",
        "--out",
        d,
    ]);
    let summary = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in summary.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let class = f[col("class")];
        let l1: f64 = f[col("lambda1")].parse().unwrap();
        let bound: f64 = f[col("lambda1_bound")].parse().unwrap();
        let k: f64 = f[col("zero_one_k")].parse().unwrap();
        assert!(k.is_finite());
        // The class follows the one rule from these very columns.
        let expected = if f[col("label")] == "periodic" {
            format!("{}/{} periodic", f[col("p")], f[col("n")])
        } else if l1 > bound {
            "chaotic".to_string()
        } else if l1 >= -bound {
            "quasi-periodic".to_string()
        } else {
            "not settled".to_string()
        };
        assert_eq!(class, expected, "{line}");
    }
}

/// `sweep --gate`: every point carries the label that stands and its convergence state, and
/// run.json the gate's counts, which add up to the points.
#[test]
fn sweep_with_the_gate_writes_the_gated_columns_and_counts() {
    let dir = temp_dir("sweep-gate");
    let d = dir.to_str().unwrap();
    ok(&[
        "sweep",
        "--param",
        "omega",
        "--from",
        "1.15",
        "--to",
        "1.149",
        "--points",
        "2",
        "--follow",
        "down",
        "--blocks",
        "1",
        "--transient",
        "300",
        "--record",
        "150",
        "--gate",
        "--out",
        d,
    ]);
    let summary = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in summary.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), header.len(), "{line}");
        // The default DOP853 from rest reaches the stable 2/2 orbit at ω = 1.15 (it coexists
        // with the 1/1) and carries it to 1.149.
        assert_eq!(f[col("gated_label")], "2/2", "{line}");
        assert_eq!(f[col("convergence")], "confirmed", "{line}");
        let m: f64 = f[col("modulus_max")].parse().unwrap();
        assert!(m > 0.0 && m < 1.0, "{line}");
        assert_eq!(f[col("gate_extensions")], "0", "{line}");
    }
    let run = json(&dir.join("run.json"));
    assert_eq!(run["gate"]["points"], 2);
    assert_eq!(run["gate"]["confirmed"], 2);
}

/// `continue --plot --overlay` draws the branch over a sweep of the same parameter; a
/// missing --plot, a sweep of another parameter and a non-state ordinate are refused.
#[test]
fn continue_plots_the_branch_over_a_sweep() {
    let sweep = temp_dir("overlay-sweep");
    let out = temp_dir("overlay-continue");
    let s = sweep.to_str().unwrap();
    let o = out.to_str().unwrap();
    let run = ["--method", "dp5", "--transient", "300", "--record", "20"];
    let mut args = vec![
        "sweep", "--param", "omega", "--from", "1.15", "--to", "1.12", "--points", "4", "--follow",
        "down", "--out", s,
    ];
    args.extend(run);
    ok(&args);
    let base = [
        "continue", "--param", "omega", "--from", "1.15", "--to", "1.12", "--out", o,
    ];
    fn with<'a>(base: &[&'a str], run: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [base, run, extra].concat()
    }
    let stdout = ok(&with(&base, &run, &["--plot", "--overlay", s]));
    assert!(stdout.contains("branch.png"), "{stdout}");
    for f in ["branch.png", "branch.svg"] {
        let len = std::fs::metadata(out.join(f)).unwrap().len();
        assert!(len > 2_000, "{f}: {len} bytes");
    }
    // The SVG holds the Neimark-Sacker mark at ω = 1.1223 and the sweep's legend entry.
    let svg = std::fs::read_to_string(out.join("branch.svg")).unwrap();
    assert!(
        svg.contains("\nNS\n") && svg.contains("\nsweep\n"),
        "no NS mark or legend"
    );

    let e = fails(&with(&base, &run, &["--overlay", s]));
    assert!(e.contains("needs --plot"), "{e}");
    let e = fails(&with(&base, &run, &["--plot", "--ordinate", "phase"]));
    assert!(
        e.contains("`phase`") && e.contains("x1, v1, x2 or v2"),
        "{e}"
    );
    let other = temp_dir("overlay-other");
    std::fs::write(other.join("sweep.csv"), "mu_k22,t,phase,x1,v1,x2,v2\n").unwrap();
    let e = fails(&with(
        &base,
        &run,
        &["--plot", "--overlay", other.to_str().unwrap()],
    ));
    assert!(e.contains("not a sweep over omega"), "{e}");
}

/// `--spectrum-error-control`: the default watches the tangent vectors (`full`), and
/// `state-only` is the cheaper option. Without forcing the model rests at x = 0, where the
/// state alone lets the steps grow to the largest allowed and the tangent vectors go wrong;
/// the full control gives the damped linear system's exponents, each complex pair's real
/// part twice (λ3,4 = −0.0256: the model test `unforced_model_has_the_exponents_of_the_
/// damped_linear_system` computes them from the eigenvalues).
#[test]
#[ignore = "slow tier: cargo test --release -- --ignored (CI runs it)"]
fn simulate_spectrum_error_control_is_full_by_default_and_an_option() {
    let exponents = |r: &Value| -> Vec<f64> {
        r["lyapunov_spectrum"]["spectrum"]["exponents"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let run = |name: &str, extra: &[&str]| -> Value {
        let dir = temp_dir(name);
        let d = dir.to_str().unwrap();
        let mut args = vec![
            "simulate",
            "--set",
            "forcing=0",
            "--initial",
            "0.001,0,0.0005,0",
            "--transient",
            "20",
            "--record",
            "600",
            "--lyapunov-spectrum",
            "--out",
            d,
        ];
        args.extend_from_slice(extra);
        ok(&args);
        json(&dir.join("run.json"))
    };
    let full = run("spectrum-full", &[]);
    assert_eq!(full["lyapunov_spectrum"]["error_control"], "full");
    assert_eq!(full["options"]["spectrum_error_control"], Value::Null);
    let l = exponents(&full);
    assert!(
        (l[2] + 0.0256).abs() < 1e-3 && (l[3] + 0.0256).abs() < 1e-3,
        "{l:?}"
    );
    let state = run(
        "spectrum-state",
        &["--spectrum-error-control", "state-only"],
    );
    assert_eq!(state["lyapunov_spectrum"]["error_control"], "state-only");
    assert_eq!(state["options"]["spectrum_error_control"], "state-only");
    let evals = |r: &Value| r["lyapunov_spectrum"]["spectrum"]["stats"]["rhs_evals"].as_u64();
    assert!(evals(&full).unwrap() > evals(&state).unwrap());
    let e = fails(&[
        "simulate",
        "--lyapunov-spectrum",
        "--spectrum-error-control",
        "state",
    ]);
    assert!(
        e.contains("unknown error control `state`: one of full, state-only"),
        "{e}"
    );
}
