//! `sweep`, `plot` and `reproduce` from the command line.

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
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "wheelrail-sweep-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const SMALL: [&str; 8] = [
    "--transient",
    "10",
    "--record",
    "6",
    "--param",
    "omega",
    "--from",
    "1.15",
];

#[test]
fn sweep_writes_its_files() {
    let dir = temp_dir("files");
    let d = dir.to_str().unwrap();
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--to", "1.12", "--points", "4", "--out", d, "--plot"]);
    let stdout = ok(&args);
    assert!(stdout.contains("omega sweep"), "{stdout}");
    let sweep = read(&dir.join("sweep.csv"));
    assert!(sweep.starts_with("omega,t,phase,x1,v1,x2,v2\n"));
    let summary = read(&dir.join("summary.csv"));
    assert!(summary.starts_with("omega,impacts_per_period,p,n,label,"));
    assert_eq!(summary.lines().count(), 5);
    let first: Vec<&str> = summary.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(first[0], "1.15");
    assert!(["periodic", "aperiodic"].contains(&first[4]), "{first:?}");
    let run: serde_json::Value = serde_json::from_str(&read(&dir.join("run.json"))).unwrap();
    assert_eq!(run["sweep"]["points"], 4);
    assert!(dir.join("bifurcation.png").exists() && dir.join("bifurcation.svg").exists());
    assert!(dir.join("points").join("000003.json").exists());
}

/// A killed sweep leaves some journalled points and no result files; `--resume` computes
/// the rest and gives the same files as an uninterrupted run.
#[test]
fn resume_gives_the_uninterrupted_result() {
    for follow in [None, Some("down")] {
        let a = temp_dir(&format!("full-{follow:?}"));
        let b = temp_dir(&format!("resumed-{follow:?}"));
        let run = |dir: &Path, resume: bool| {
            let mut args = vec!["sweep"];
            args.extend(SMALL);
            args.extend([
                "--to",
                "1.12",
                "--points",
                "5",
                "--blocks",
                "2",
                "--out",
                dir.to_str().unwrap(),
            ]);
            if let Some(f) = follow {
                args.extend(["--follow", f]);
            }
            if resume {
                args.push("--resume");
            }
            ok(&args)
        };
        run(&a, false);
        run(&b, false);
        // Simulate the kill: drop the result files and two journalled points.
        for f in ["sweep.csv", "summary.csv", "run.json"] {
            std::fs::remove_file(b.join(f)).unwrap();
        }
        std::fs::remove_file(b.join("points").join("000001.json")).unwrap();
        std::fs::remove_file(b.join("points").join("000004.json")).unwrap();
        run(&b, true);
        for f in ["sweep.csv", "summary.csv"] {
            assert_eq!(
                read(&a.join(f)),
                read(&b.join(f)),
                "{f} with follow {follow:?}"
            );
        }
    }
}

/// A journal of an older format (whose failed points held plain text) is refused.
#[test]
fn resume_refuses_an_older_journal_format() {
    let dir = temp_dir("format");
    let d = dir.to_str().unwrap();
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--to", "1.12", "--points", "3", "--out", d]);
    ok(&args);
    let spec = dir.join("points").join("spec.json");
    let text = read(&spec).replace("\"journal_format\": 2", "\"journal_format\": 1");
    assert!(text.contains("\"journal_format\": 1"), "{text}");
    std::fs::write(&spec, text).unwrap();
    args.push("--resume");
    let err = fails(&args);
    assert!(err.contains("different sweep specification"), "{err}");
}

/// Failed points are journalled with their typed error and resumed as such.
#[test]
fn resume_keeps_failed_points() {
    let a = temp_dir("failed-a");
    let b = temp_dir("failed-b");
    let run = |dir: &Path, resume: bool| {
        let mut args = vec!["sweep"];
        args.extend(SMALL);
        args.extend([
            "--to",
            "1.12",
            "--points",
            "4",
            "--max-steps",
            "300",
            "--out",
            dir.to_str().unwrap(),
        ]);
        if resume {
            args.push("--resume");
        }
        ok(&args)
    };
    run(&a, false);
    run(&b, false);
    let summary = read(&a.join("summary.csv"));
    assert!(summary.contains(",failed,"), "{summary}");
    let point = read(&b.join("points").join("000000.json"));
    assert!(point.contains("\"kind\":\"max-steps\""), "{point}");
    std::fs::remove_file(b.join("summary.csv")).unwrap();
    std::fs::remove_file(b.join("points").join("000002.json")).unwrap();
    run(&b, true);
    assert_eq!(read(&a.join("summary.csv")), read(&b.join("summary.csv")));
    let record: serde_json::Value = serde_json::from_str(&read(&b.join("run.json"))).unwrap();
    assert_eq!(record["failures"][0]["error"]["kind"], "max-steps");
}

#[test]
fn resume_refuses_a_different_specification() {
    let dir = temp_dir("respec");
    let d = dir.to_str().unwrap();
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--to", "1.12", "--points", "3", "--out", d]);
    ok(&args);
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--to", "1.11", "--points", "3", "--out", d, "--resume"]);
    let err = fails(&args);
    assert!(err.contains("different sweep specification"), "{err}");
}

#[test]
fn sweep_bad_input() {
    let base = ["sweep", "--transient", "1", "--record", "1"];
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "--param", "omega", "--from", "1.1", "--to", "1.1", "--points", "5",
            ],
            "empty",
        ),
        (
            &[
                "--param", "omega", "--from", "1.1", "--to", "1.2", "--points", "0",
            ],
            "points",
        ),
        (
            &[
                "--param", "omega", "--from", "1.1", "--to", "1.2", "--points", "-3",
            ],
            "points",
        ),
        (
            &[
                "--param", "foo", "--from", "1", "--to", "2", "--points", "3",
            ],
            "unknown parameter `foo`",
        ),
        (
            &[
                "--param",
                "omega",
                "--from",
                "1",
                "--to",
                "2",
                "--points",
                "3",
                "--ordinate",
                "speed",
            ],
            "unknown ordinate `speed`",
        ),
        (
            &[
                "--param", "zeta", "--from", "-0.1", "--to", "0.1", "--points", "3",
            ],
            "zeta",
        ),
    ];
    for (extra, needle) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra);
        let err = fails(&args);
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
    }
}

#[test]
fn plot_draws_each_kind_from_csv() {
    let dir = temp_dir("plot");
    let d = dir.to_str().unwrap();
    ok(&[
        "simulate",
        "--transient",
        "20",
        "--record",
        "10",
        "--out",
        d,
    ]);
    let sw = dir.join("sweep");
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend([
        "--to",
        "1.13",
        "--points",
        "3",
        "--out",
        sw.to_str().unwrap(),
    ]);
    ok(&args);
    let kinds: [(&str, PathBuf, &[&str]); 6] = [
        ("bifurcation", sw.join("sweep.csv"), &[]),
        (
            "poincare",
            dir.join("section.csv"),
            &["--x", "x2", "--y", "v2"],
        ),
        (
            "poincare",
            dir.join("section.csv"),
            &["--zoom", "1.5,1.7,1.1,1.3"],
        ),
        ("phase", dir.join("timeseries.csv"), &[]),
        ("time", dir.join("timeseries.csv"), &["--y", "x2"]),
        ("spectrum", dir.join("spectrum.csv"), &[]),
    ];
    for (i, (kind, input, extra)) in kinds.iter().enumerate() {
        let stem = dir.join(format!("fig{i}"));
        let mut args = vec![
            "plot",
            kind,
            "--input",
            input.to_str().unwrap(),
            "--out",
            stem.to_str().unwrap(),
        ];
        args.extend(*extra);
        ok(&args);
        for ext in ["png", "svg"] {
            let f = stem.with_extension(ext);
            assert!(
                std::fs::metadata(&f)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                f.display()
            );
        }
    }
    // Missing column and unknown kind.
    let err = fails(&[
        "plot",
        "bifurcation",
        "--input",
        dir.join("section.csv").to_str().unwrap(),
        "--x",
        "omega",
    ]);
    assert!(
        err.contains("no column `omega`") && err.contains("section.csv"),
        "{err}"
    );
    let err = fails(&[
        "plot",
        "histogram",
        "--input",
        dir.join("section.csv").to_str().unwrap(),
    ]);
    assert!(err.contains("unknown diagram `histogram`"), "{err}");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t,x1\n0,abc\n").unwrap();
    let err = fails(&["plot", "time", "--input", bad.to_str().unwrap()]);
    assert!(err.contains("line 2") && err.contains("abc"), "{err}");
}

#[test]
fn simulate_plot_writes_figures() {
    let dir = temp_dir("simplot");
    ok(&[
        "simulate",
        "--transient",
        "20",
        "--record",
        "10",
        "--plot",
        "--out",
        dir.to_str().unwrap(),
    ]);
    for f in [
        "poincare",
        "phase_x1",
        "phase_x2",
        "time_x1",
        "spectrum_x1",
        "panel",
    ] {
        for ext in ["png", "svg"] {
            assert!(dir.join(format!("{f}.{ext}")).exists(), "{f}.{ext}");
        }
    }
}
