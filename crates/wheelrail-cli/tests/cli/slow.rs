//! Slow validation, opt-in: `cargo test --workspace --release -- --ignored`.
//!
//! The full `wheelrail reproduce` run: its written evidence, judged again, gives its written
//! verdicts, and the claims of the paper it reproduces keep their verdicts (see REPORT.md):
//! a change that loses one of them is a regression of the model or the numerics.

use std::process::Command;
use wheelrail_study::judge::{Finding, Mechanism};
use wheelrail_study::{Rules, StudyReport, Verdict};

#[test]
#[ignore = "runs the full reproduce (about 1 to 2 minutes in release)"]
fn full_reproduce_keeps_the_reproduced_claims() {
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
    for (id, again) in report.rejudge(&Rules::default()) {
        let written = report.claims.iter().find(|c| c.claim.id == id).unwrap();
        assert_eq!(again, written.judgement, "{id}");
    }
    let verdict = |id: &str| {
        &report
            .claims
            .iter()
            .find(|c| c.claim.id == id)
            .unwrap_or_else(|| panic!("no claim {id}"))
            .judgement
    };
    for id in [
        "5.1-fig19",
        "5.1-route",
        "5.2-fig21a",
        "5.2-pd",
        "5.2-fig21c",
        "5.3-fig24a",
        "5.3-pd",
        "5.3-fig24b",
    ] {
        assert_eq!(
            verdict(id).verdict,
            Verdict::Reproduced,
            "{id}: {:?}",
            verdict(id)
        );
    }
    // The 1/1 range ends about 1 % below the paper's 1.1382, where a torus is born (after a
    // 5/5 lock): shifted, within the bound.
    for id in ["5.1-range-1/1", "5.1-hopf"] {
        assert!(
            matches!(verdict(id).verdict, Verdict::Shifted { .. }),
            "{id}: {:?}",
            verdict(id)
        );
    }
    match &verdict("5.1-hopf").finding {
        Finding::Transition { sweep: Some(t), .. } => {
            assert!(matches!(t.mechanism, Mechanism::Torus { .. }), "{t:?}")
        }
        other => panic!("{other:?}"),
    }
    // The coexisting 2/2 motion at ω = 1.15 is computed.
    assert_eq!(report.coexistence.coexisting(), Some(((1, 1), (2, 2))));
}
