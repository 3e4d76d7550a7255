//! Slow validation, opt-in: `cargo test --workspace --release -- --ignored`.
//!
//! The full `wheelrail reproduce` run, and the claims of the paper it must keep reproducing
//! (see REPORT.md): a change that loses one of them is a regression of the model or the
//! numerics.

use std::process::Command;

#[test]
#[ignore = "runs the full reproduce (about 2 minutes in release)"]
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
    let report = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    let row = |needle: &str| -> String {
        report
            .lines()
            .find(|l| l.starts_with('|') && l.contains(needle))
            .unwrap_or_else(|| panic!("no row `{needle}` in REPORT.md"))
            .to_string()
    };
    for (needle, status) in [
        (
            "period-doubling route to chaos as μk22 increases",
            "**reproduced**",
        ),
        ("q = 2/2 at μk22 = 750", "**reproduced**"),
        ("chaos at μk22 = 1091", "**reproduced**"),
        ("q = 1/1 at μk22 = 400", "**reproduced**"),
        ("q = 2/2 at μk22 = 1091", "**reproduced**"),
        ("chaos at ω = 1.0935", "**reproduced**"),
        (
            "stable q = 1/1 on ω ∈ [1.1382, 1.15]",
            "**reproduced at a shifted value**",
        ),
        (
            "Hopf bifurcation of the 1/1 motion",
            "**reproduced at a shifted value**",
        ),
    ] {
        let r = row(needle);
        assert!(r.contains(status), "`{needle}` is no longer {status}: {r}");
    }
}
