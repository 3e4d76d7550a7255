//! Slow validation, opt-in (`.ci/run` runs it): every command docs/guide.md shows runs, in
//! the guide's order, in one scratch folder (as a reader would type them), and the numbers
//! the guide prints are those of these runs.
//!
//! The numbers are checked by formatting each run's result at the guide's precision and
//! finding that text in the guide, so an edit of the guide or a change of the results that
//! makes them disagree fails here. The full `wheelrail reproduce` is the one command not run
//! here: the slow reproduce test beside this file runs it and checks its verdicts.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn guide() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/guide.md");
    std::fs::read_to_string(path).unwrap()
}

/// The bodies of the guide's fenced blocks of one language, in order.
fn blocks<'a>(text: &'a str, lang: &str) -> Vec<&'a str> {
    let open = format!("```{lang}\n");
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(&open) {
        let body = &rest[i + open.len()..];
        let end = body.find("```").expect("an unclosed block in the guide");
        out.push(&body[..end]);
        rest = &body[end + 3..];
    }
    out
}

/// The `wheelrail …` commands of the shell blocks: continuation lines joined, trailing
/// comments removed.
fn guide_commands(text: &str) -> Vec<String> {
    let mut commands = Vec::new();
    for block in blocks(text, "sh") {
        let joined = block.replace("\\\n", " ");
        for line in joined.lines() {
            let line = line.trim();
            let line = match line.find(" #") {
                Some(i) => line[..i].trim_end(),
                None => line,
            };
            if let Some(rest) = line.strip_prefix("wheelrail ") {
                commands.push(rest.split_whitespace().collect::<Vec<_>>().join(" "));
            } else if line == "wheelrail" {
                commands.push(String::new());
            }
        }
    }
    commands
}

fn value_after<'a>(args: &'a [&'a str], flag: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| *a == flag)
        .and_then(|i| args.get(i + 1).copied())
}

/// `-0.5903` as the guide prints it, with a minus sign.
fn signed(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    text.replace('-', "−")
}

fn read_json(path: PathBuf) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{}: {e}", path.display());
    }))
    .unwrap()
}

/// The rows of a CSV file as maps from column name to text.
fn read_csv(path: PathBuf) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{}: {e}", path.display());
    });
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap()
}

/// Whitespace runs as one space, so that the guide's line breaks do not matter.
fn flat(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn assert_says(guide: &str, text: &str, what: &str) {
    assert!(
        flat(guide).contains(&flat(text)),
        "docs/guide.md should say {text:?} ({what}, from the run of its own command)"
    );
}

#[test]
#[ignore = "runs every command of docs/guide.md (about 1 to 3 minutes in release)"]
fn every_guide_command_runs_and_the_guide_prints_its_numbers() {
    let text = guide();
    let commands = guide_commands(&text);
    assert!(
        commands.len() >= 25,
        "found only {} commands",
        commands.len()
    );

    let dir = std::env::temp_dir().join(format!("wheelrail-guide-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The settings file the guide shows, under the name its first line gives.
    let toml = blocks(&text, "toml")
        .into_iter()
        .find(|b| b.starts_with("# run.toml"))
        .expect("the guide's run.toml block");
    std::fs::write(dir.join("run.toml"), toml).unwrap();

    // One --out folder per distinct run: a folder reused by a different command would leave
    // the old run's files beside the new (the guide's sections 5 and 7 once did).
    let mut outs: HashMap<String, String> = HashMap::new();
    let mut skipped = Vec::new();
    for command in &commands {
        assert!(
            !command.contains(['"', '\'', '$', '|', '>']),
            "the test splits commands on spaces only: {command}"
        );
        let args: Vec<&str> = command.split_whitespace().collect();
        if args == ["reproduce"] {
            skipped.push(command.clone());
            continue;
        }
        if let Some(out) = value_after(&args, "--out")
            && let Some(before) = outs.insert(out.to_string(), command.clone())
        {
            assert_eq!(&before, command, "two different runs write to {out}");
        }
        let run = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
            .args(&args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "`wheelrail {command}` failed:\n{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    assert_eq!(
        skipped,
        ["reproduce"],
        "only the full reproduce is left out"
    );
    let out = dir.join("out");

    // §5: periodic points of the two ω sweeps.
    let periodic = |name: &str| {
        read_csv(out.join(name).join("summary.csv"))
            .iter()
            .filter(|r| r["label"] == "periodic")
            .count()
    };
    let sentence = format!(
        "{} of 71 points are periodic after the default 500 transient periods and {} after 2000",
        periodic("omega"),
        periodic("omega2000")
    );
    assert_says(&text, &sentence, "the sweeps' periodic counts");

    // §8: the orbit, its Newton residuals and multipliers.
    let orbit = read_json(out.join("orbit/orbit.json"));
    let history: Vec<f64> = orbit["residual_history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_f64().unwrap())
        .collect();
    let steps = history.len() - 1;
    let words = ["no step", "one step", "two steps", "three steps"];
    let residuals = format!(
        "Newton needs {} here (residual {:.0e} → {:.0e})",
        words[steps.min(3)],
        history[0],
        history[steps]
    );
    assert_says(&text, &residuals, "Newton's residuals");
    let pairs: Vec<String> = orbit["floquet"]["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["im"].as_f64().unwrap() > 0.0)
        .map(|m| {
            format!(
                "{} ± {:.4}i (|μ| = {:.4})",
                signed(m["re"].as_f64().unwrap(), 4),
                m["im"].as_f64().unwrap(),
                m["modulus"].as_f64().unwrap()
            )
        })
        .collect();
    assert_eq!(pairs.len(), 2, "two complex pairs");
    assert_says(
        &text,
        &format!("{} and {}", pairs[0], pairs[1]),
        "the multipliers",
    );

    // §8: the branch down to 1.08 and its two Neimark-Sacker points.
    let ns = read_csv(out.join("branch/bifurcations.csv"));
    assert_eq!(ns.len(), 2, "two located points");
    assert!(ns.iter().all(|r| r["type"] == "neimark-sacker"));
    assert_says(
        &text,
        &format!(
            "at ω = {:.10} and {:.10}",
            number(&ns[0], "omega"),
            number(&ns[1], "omega")
        ),
        "the NS points",
    );
    assert_says(
        &text,
        &format!(
            "argument ±{:.4} and ±{:.4} rad",
            number(&ns[0], "argument"),
            number(&ns[1], "argument")
        ),
        "the NS arguments",
    );
    assert_says(
        &text,
        &format!(
            "rotation number {:.3} per forcing period",
            number(&ns[0], "rotation_number")
        ),
        "the torus' rotation number",
    );

    // §8: the two period doublings above 1.15.
    let pd = read_csv(out.join("branch-up/bifurcations.csv"));
    let pd: Vec<f64> = pd
        .iter()
        .filter(|r| r["branch"] == "main" && r["type"] == "period-doubling")
        .map(|r| number(r, "omega"))
        .collect();
    assert_eq!(pd.len(), 2, "two period doublings on the 1/1 branch");
    assert_says(
        &text,
        &format!("period-doubles at {:.7} and {:.7}", pd[0], pd[1]),
        "the PD points",
    );

    // §8: the NS curve reaches the paper's ω = 1.138 at this μk22.
    let curve = read_csv(out.join("ns-curve/curves.csv"));
    let at = curve
        .windows(2)
        .find(|w| (number(&w[0], "omega") - 1.138) * (number(&w[1], "omega") - 1.138) <= 0.0)
        .expect("the NS curve crosses ω = 1.138");
    let (w0, w1) = (number(&at[0], "omega"), number(&at[1], "omega"));
    let (m0, m1) = (number(&at[0], "mu_k22"), number(&at[1], "mu_k22"));
    let mu = m0 + (m1 - m0) * (1.138 - w0) / (w1 - w0);
    assert_says(
        &text,
        &format!("needs μk22 ≈ {mu:.0}"),
        "the μk22 of ω = 1.138 on the NS curve",
    );

    // §8: the chaotic case, λ1 with its bound and the 0-1 test's K.
    let chaos = read_json(out.join("chaos/run.json"));
    let first = &chaos["lyapunov_spectrum"]["spectrum"]["evidence"][0];
    let lambda1 = first["exponent"].as_f64().unwrap();
    let bound =
        (3.0 * first["standard_error"].as_f64().unwrap()).max(first["drift"].as_f64().unwrap());
    assert_eq!(chaos["motion_class"]["class"], "chaotic");
    assert_says(
        &text,
        &format!(
            "λ1 = {lambda1:.3} against an error bound of {bound:.3}: chaotic (K = {:.2})",
            chaos["zero_one"]["result"]["k"].as_f64().unwrap()
        ),
        "λ1, its bound and K",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
