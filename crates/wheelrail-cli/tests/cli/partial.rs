//! A `simulate` that fails writes what it integrated, marked partial, and exits non-zero
//! (the library's `run::simulate_partial`; scipy's `solve_ivp` returns the partial solution
//! with status −1).

use serde_json::Value;
use std::process::Command;

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "wheelrail-cli-partial-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn simulate(dir: &std::path::Path, max_steps: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args([
            "simulate",
            "--transient",
            "5",
            "--record",
            "40",
            "--max-steps",
            max_steps,
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .expect("the binary runs")
}

#[test]
fn a_failed_simulate_writes_the_partial_series_marked_partial_and_exits_non_zero() {
    let full_dir = temp_dir("full");
    assert!(simulate(&full_dir, "100000000").status.success());
    let dir = temp_dir("failed");
    let out = simulate(&dir, "2000");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("\"partial\": true"), "{stderr}");
    assert!(
        stderr.contains("maximum step count 2000 exceeded"),
        "{stderr}"
    );
    let record: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["partial"], true);
    assert_eq!(record["error"]["error"]["kind"], "max-steps");
    let stopped = record["final_time"].as_f64().unwrap();
    assert_eq!(record["error"]["error"]["t"].as_f64().unwrap(), stopped);
    // The partial time series is the full run's, line for line, up to where it stopped.
    let partial = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let full = std::fs::read_to_string(full_dir.join("timeseries.csv")).unwrap();
    let (p, f): (Vec<&str>, Vec<&str>) = (partial.lines().collect(), full.lines().collect());
    assert!(
        p.len() > 2 && p.len() < f.len(),
        "{} of {} lines",
        p.len(),
        f.len()
    );
    assert_eq!(p[..], f[..p.len()]);
    let last_t: f64 = p
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_t <= stopped);
    for file in ["impacts.csv", "section.csv"] {
        let part = std::fs::read_to_string(dir.join(file)).unwrap();
        let whole = std::fs::read_to_string(full_dir.join(file)).unwrap();
        assert!(
            whole.starts_with(&part),
            "{file} is not a prefix of the full run's"
        );
    }
}
