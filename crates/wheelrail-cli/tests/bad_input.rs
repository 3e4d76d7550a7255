//! Issue 11: every bad input of its table gets a clear error naming the value and the rule,
//! or a warning where the input is legal but likely a mistake. One test per row.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn wheelrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// Runs a command that must fail with exit code 1 or 2 (never a signal or a panic); returns
/// its stderr.
fn fails(args: &[&str]) -> String {
    let out = wheelrail(args);
    let err = stderr(&out);
    assert!(
        matches!(out.status.code(), Some(1 | 2)),
        "{args:?}: status {:?}: {err}",
        out.status
    );
    assert!(!err.contains("panicked"), "panic for {args:?}: {err}");
    err
}

/// Runs a command that must succeed; returns (stdout, stderr).
fn succeeds(args: &[&str]) -> (String, String) {
    let out = wheelrail(args);
    let err = stderr(&out);
    assert!(out.status.success(), "{args:?}: {err}");
    (String::from_utf8_lossy(&out.stdout).to_string(), err)
}

fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("wheelrail-bad-input-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn sweep_points_beyond_memory_are_refused_before_allocating() {
    let err = fails(&[
        "sweep",
        "--param",
        "omega",
        "--from",
        "1",
        "--to",
        "1.1",
        "--points",
        "100000000000",
    ]);
    assert!(
        err.contains("invalid value 100000000000 for `points`") && err.contains("at most"),
        "{err}"
    );
    // Scientific notation reaches the same rule.
    let err = fails(&[
        "sweep", "--param", "omega", "--from", "1", "--to", "1.1", "--points", "1e11",
    ]);
    assert!(err.contains("`points`"), "{err}");
}

/// A closed pipe ends the process quietly: killed by SIGPIPE (141 in a shell), with nothing
/// on stderr, instead of a "Broken pipe" panic with exit code 101.
#[cfg(unix)]
#[test]
fn broken_pipes_end_quietly() {
    use std::os::unix::process::ExitStatusExt;
    let dir = temp_dir("pipe");
    let cases: [&[&str]; 3] = [
        &["params", "--json"],
        &["params"],
        &[
            "simulate",
            "--transient",
            "2",
            "--record",
            "1",
            "--out",
            path(&dir),
        ],
    ];
    for args in cases {
        // A pipe whose reading end is closed before the command starts: its first write
        // to stdout meets a broken pipe, whatever the timing.
        let mut fds = [0; 2];
        // SAFETY: `pipe` fills two new descriptors; each is owned exactly once below.
        assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0);
        let (read, write) = unsafe {
            use std::os::fd::{FromRawFd, OwnedFd};
            (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1]))
        };
        drop(read);
        let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
            .args(args)
            .env("RUST_BACKTRACE", "1")
            .stdout(Stdio::from(write))
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = stderr(&out);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
        assert_eq!(
            out.status.signal(),
            Some(libc::SIGPIPE),
            "{args:?}: {:?} {err}",
            out.status
        );
    }
    // The files of the run were all written before the summary was printed.
    for f in ["impacts.csv", "section.csv", "timeseries.csv", "run.json"] {
        assert!(dir.join(f).exists(), "{f}");
    }
}

#[test]
fn a_forcing_period_below_the_time_resolution_is_refused() {
    let err = fails(&["simulate", "--set", "omega=1e300"]);
    assert!(
        err.contains("invalid value 1e300 for `omega`") && err.contains("resolution"),
        "{err}"
    );
    // The value is printed compactly, not as a 301-digit number.
    assert!(!err.contains("0000000000"), "{err}");
}

#[test]
fn a_forcing_period_beyond_the_step_budget_is_refused_up_front() {
    let err = fails(&["simulate", "--set", "omega=1e-300"]);
    assert!(
        err.contains("invalid value 1e-300 for `omega`") && err.contains("max_steps"),
        "{err}"
    );
    // Refused by the check, not after running into the step limit.
    assert!(!err.contains("integration failed"), "{err}");
}

#[test]
fn an_overflowing_amplitude_is_refused_with_the_reason() {
    let err = fails(&["simulate", "--set", "forcing=1e200"]);
    assert!(
        err.contains("invalid value 1e200 for `forcing`") && err.contains("overflow"),
        "{err}"
    );
    assert!(!err.contains("underflow"), "{err}");
}

#[test]
fn integer_options_accept_scientific_notation() {
    let dir = temp_dir("sci");
    succeeds(&[
        "simulate",
        "--max-steps",
        "1e8",
        "--transient",
        "2e0",
        "--record",
        "1e0",
        "--n-max",
        "1.6e1",
        "--out",
        path(&dir),
    ]);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["spec"]["solver"]["max_steps"], 100_000_000);
    assert_eq!(run["spec"]["periodicity"]["n_max"], 16);
    // The same in a config file.
    let cfg = dir.join("c.toml");
    std::fs::write(&cfg, "max_steps = 1e8\ntransient = 2.0\nrecord = 1\n").unwrap();
    succeeds(&["simulate", "--config", path(&cfg), "--out", path(&dir)]);
    // A fraction is not a count.
    let err = fails(&["simulate", "--max-steps", "1.5e0"]);
    assert!(err.contains("whole number"), "{err}");
    std::fs::write(&cfg, "max_steps = 2.5\n").unwrap();
    let err = fails(&["simulate", "--config", path(&cfg)]);
    assert!(
        err.contains("whole number") && err.contains("line 1"),
        "{err}"
    );
}

#[test]
fn a_record_too_long_blames_the_record() {
    // Beyond the step budget.
    let err = fails(&["simulate", "--record", "1000000000"]);
    assert!(err.contains("for `record`"), "{err}");
    assert!(!err.contains("`dt`"), "{err}");
    // Within the step budget, but too many samples at the default step.
    let err = fails(&["simulate", "--record", "1e7", "--max-steps", "1e12"]);
    assert!(
        err.contains("for `record`") && err.contains("--dt"),
        "{err}"
    );
    // With an explicit step, the step is to blame.
    let err = fails(&["simulate", "--record", "100", "--dt", "1e-9"]);
    assert!(err.contains("for `dt`"), "{err}");
}

#[test]
fn negative_numbers_are_accepted_the_same_way_by_every_command() {
    let dir = temp_dir("negative");
    let err = fails(&[
        "irregularity",
        "--delta1",
        "-1",
        "--out",
        path(&dir.join("j.csv")),
    ]);
    assert!(err.contains("invalid value -1 for `delta1`"), "{err}");
    assert!(!err.contains("unexpected argument"), "{err}");
    for args in [
        &["simulate", "--speed", "-250"][..],
        &["simulate", "--rtol", "-1e-3"],
        &["simulate", "--record", "-5"],
        &[
            "sweep", "--param", "omega", "--from", "-1", "--to", "1", "--points", "3",
        ],
        &["plot", "time", "--input", "x.csv", "--width", "-5"],
        &[
            "irregularity",
            "--speed",
            "-5",
            "--out",
            path(&dir.join("k.csv")),
        ],
        &["irregularity", "--points", "-5"],
    ] {
        let err = fails(args);
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
}

#[test]
fn one_sweep_point_over_a_range_is_an_error() {
    let err = fails(&[
        "sweep", "--param", "omega", "--from", "1.1", "--to", "1.2", "--points", "1",
    ]);
    assert!(
        err.contains("invalid value 1 for `points`") && err.contains("only `from`"),
        "{err}"
    );
}

#[test]
fn options_of_another_section_are_refused_or_warned() {
    for (args, option) in [
        (&["--plane-normal", "0,0,1,0"][..], "--plane-normal"),
        (&["--plane-offset", "0.1"], "--plane-offset"),
        (&["--plane-direction", "both"], "--plane-direction"),
        (
            &[
                "--section",
                "plane",
                "--plane-normal",
                "0,0,1,0",
                "--strobe-phase",
                "1",
            ],
            "--strobe-phase",
        ),
    ] {
        let mut a = vec!["simulate", "--section", "impact"];
        if args.contains(&"--section") {
            a.truncate(1);
        }
        a.extend(args);
        let err = fails(&a);
        assert!(
            err.contains(&format!("(`{option}`) applies only")),
            "{a:?}: {err}"
        );
    }
    // In a config file, the key is ignored with a warning.
    let dir = temp_dir("section-warn");
    let cfg = dir.join("c.toml");
    std::fs::write(&cfg, "section = \"strobe\"\nplane_offset = 0.1\n").unwrap();
    let (_, err) = succeeds(&[
        "simulate",
        "--config",
        path(&cfg),
        "--transient",
        "1",
        "--record",
        "1",
        "--out",
        path(&dir),
    ]);
    assert!(
        err.contains("warning") && err.contains("plane_offset"),
        "{err}"
    );
    // Other irrelevant options warn.
    let (_, err) = succeeds(&[
        "simulate",
        "--set",
        "restitution=0.5",
        "--lyapunov-d0",
        "1e-7",
        "--speed-map",
        "eq9-printed",
        "--transient",
        "1",
        "--record",
        "1",
        "--out",
        path(&dir),
    ]);
    for needle in [
        "`restitution` applies only",
        "(`--lyapunov-d0`) applies only",
        "(`--speed-map`) applies only",
    ] {
        assert!(err.contains(needle), "`{needle}` not in {err}");
    }
}

#[test]
fn plot_says_how_many_non_finite_rows_it_leaves_out() {
    let dir = temp_dir("plot-nan");
    let csv = dir.join("t.csv");
    std::fs::write(&csv, "t,x1\n0,1\n1,NaN\n2,2\n3,inf\n4,-inf\n5,3\n").unwrap();
    let (_, err) = succeeds(&[
        "plot",
        "time",
        "--input",
        path(&csv),
        "--out",
        path(&dir.join("fig")),
        "--width",
        "300",
        "--height",
        "200",
    ]);
    assert!(
        err.contains("warning") && err.contains("3 of 6 rows") && err.contains("lines 3, 5, 6"),
        "{err}"
    );
    assert!(dir.join("fig.png").exists());
    // Nothing finite: an error.
    std::fs::write(&csv, "t,x1\n0,NaN\n1,inf\n").unwrap();
    let err = fails(&[
        "plot",
        "time",
        "--input",
        path(&csv),
        "--out",
        path(&dir.join("g")),
    ]);
    assert!(
        err.contains("2 of 2 rows") && err.contains("nothing left"),
        "{err}"
    );
    assert!(!dir.join("g.png").exists());
}

#[test]
fn plot_errors_name_the_users_output_path() {
    let dir = temp_dir("plot-out");
    let csv = dir.join("t.csv");
    std::fs::write(&csv, "t,x1\n0,1\n1,2\n").unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    for stem in [PathBuf::from("/proc/nope/x"), file.join("x")] {
        let err = fails(&["plot", "time", "--input", path(&csv), "--out", path(&stem)]);
        let parent = stem.parent().unwrap();
        assert!(err.contains(path(parent)), "{err}");
        assert!(!err.contains(".tmp"), "{err}");
    }
}

const SWEEP: [&str; 10] = [
    "sweep", "--param", "omega", "--from", "1.15", "--to", "1.148", "--points", "3", "--record",
];

#[test]
fn resume_says_how_many_points_it_reused() {
    let dir = temp_dir("resume");
    let mut args = SWEEP.to_vec();
    args.extend(["6", "--transient", "10", "--out", path(&dir)]);
    succeeds(&args);
    std::fs::remove_file(dir.join("points").join("000001.json")).unwrap();
    args.push("--resume");
    let (_, err) = succeeds(&args);
    assert!(
        err.contains("reused 2 of 3 points") && err.contains("computing 1"),
        "{err}"
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["points_reused"], 2);
    // A journal point whose value is not the sweep's is refused.
    let p = dir.join("points").join("000002.json");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["value"] = serde_json::json!(1.0);
    std::fs::write(&p, v.to_string()).unwrap();
    let err = fails(&args);
    assert!(
        err.contains("000002.json") && err.contains("value 1"),
        "{err}"
    );
}

#[test]
fn a_mostly_aperiodic_sweep_hints_at_a_short_transient() {
    let dir = temp_dir("hint");
    // A transient of 5 periods: nothing has settled.
    let mut args = SWEEP.to_vec();
    args.extend(["6", "--transient", "5", "--out", path(&dir)]);
    let (_, err) = succeeds(&args);
    assert!(
        err.contains("3 of 3 points are aperiodic") && err.contains("may be too short"),
        "{err}"
    );
    // After 500 periods the 1/1 motion near ω = 1.15 has settled: no hint.
    let mut args = SWEEP.to_vec();
    args.extend(["20", "--transient", "500", "--out", path(&dir)]);
    let (out, err) = succeeds(&args);
    assert!(out.contains("3 periodic"), "{out}");
    assert!(!err.contains("may be too short"), "{err}");
}
