//! Slow validation, opt-in: `cargo test --release -- --ignored` (`.ci/run` runs it).
//!
//! The full `wheelrail reproduce` run: its written evidence, judged again, gives its written
//! verdicts; every shifted verdict lies within the bound of its section; and every claim's
//! verdict equals the one recorded in `full_verdicts.txt` beside this file. A change of the
//! model, the numerics or the rules that flips a verdict fails here until the record is
//! rewritten on purpose (`WHEELRAIL_BLESS=1 cargo test --release -- --ignored`), in the
//! same commit that says why.

use std::path::Path;
use std::process::Command;
use wheelrail_study::{Rules, StudyReport, Verdict};

/// One line per claim: `id<TAB>verdict label`, in the report's order.
fn verdict_lines(report: &StudyReport) -> String {
    report
        .claims
        .iter()
        .map(|c| format!("{}\t{}\n", c.claim.id, c.judgement.verdict.label()))
        .collect()
}

#[test]
#[ignore = "runs the full reproduce (about 1 to 3 minutes in release)"]
fn full_reproduce_is_consistent_and_keeps_its_recorded_verdicts() {
    let dir = std::env::temp_dir().join(format!("wheelrail-slow-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(["reproduce", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("evidence.json")).unwrap();
    let report: StudyReport = serde_json::from_str(&text).unwrap();
    let rules = Rules::default();
    for (id, again) in report.rejudge(&rules) {
        let written = report.claims.iter().find(|c| c.claim.id == id).unwrap();
        assert_eq!(again, written.judgement, "{id}");
    }
    for c in &report.claims {
        if let Verdict::Shifted { shift, .. } = c.judgement.verdict {
            let bound = rules.shift_bound * c.claim.section.window().width();
            assert!(
                shift.abs() <= bound,
                "{}: shift {shift} > {bound}",
                c.claim.id
            );
        }
    }
    let record = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cli/full_verdicts.txt");
    let now = verdict_lines(&report);
    if std::env::var_os("WHEELRAIL_BLESS").is_some() {
        std::fs::write(&record, &now).unwrap();
    }
    let recorded = std::fs::read_to_string(&record).unwrap_or_default();
    let changed: Vec<String> = now
        .lines()
        .filter(|l| !recorded.lines().any(|r| r == *l))
        .map(|l| format!("now {l}"))
        .chain(
            recorded
                .lines()
                .filter(|r| !now.lines().any(|l| l == *r))
                .map(|r| format!("was {r}")),
        )
        .collect();
    assert!(
        changed.is_empty(),
        "verdicts differ from {}:\n{}",
        record.display(),
        changed.join("\n")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
