//! The written results of `wheelrail reproduce`: REPORT.md (rendered by the library),
//! evidence.json (every claim with its evidence and verdict, to be judged again) and
//! omega_scan.csv.

use crate::output::{write_atomic, write_json};
use anyhow::Result;
use std::path::Path;
use wheelrail_study::{RenderContext, StudyReport, render_markdown};

/// Writes REPORT.md, evidence.json and omega_scan.csv into `out`.
pub fn write_all(out: &Path, report: &StudyReport, ctx: &RenderContext) -> Result<()> {
    let md = render_markdown(report, ctx);
    write_atomic(&out.join("REPORT.md"), |w| {
        w.write_all(md.as_bytes())?;
        Ok(())
    })?;
    write_json(&out.join("evidence.json"), &serde_json::to_value(report)?)?;
    write_scan(&out.join("omega_scan.csv"), report)
}

/// `section,omega,<claim id>,…,score` per scan row: the class of each run from rest and
/// whether it reproduced the claim.
fn write_scan(path: &Path, report: &StudyReport) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "section,omega,claim,class,verdict,score")?;
        for scan in &report.scans {
            for row in &scan.rows {
                for e in &row.entries {
                    let class = match e.evidence.class() {
                        Ok(c) => c.name(),
                        Err(_) => "failed".into(),
                    };
                    writeln!(
                        w,
                        "{},{},{},{},{},{}",
                        scan.section.name(),
                        row.omega,
                        e.claim,
                        class,
                        e.verdict.label(),
                        row.score
                    )?;
                }
            }
        }
        Ok(())
    })
}
