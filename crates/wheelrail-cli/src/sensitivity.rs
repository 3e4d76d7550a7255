//! `wheelrail reproduce --sensitivity`: runs the library's sensitivity study
//! (`wheelrail_study::sensitivity`) after the base study and writes SENSITIVITY.md and
//! sensitivity.json. This module only calls, prints and writes.

use crate::output::{write_atomic, write_json};
use anyhow::Result;
use std::path::Path;
use wheelrail_study::sensitivity::{
    BUDGET_FACTOR, SensitivityReport, render_sensitivity, run_sensitivity, standard_variants,
};
use wheelrail_study::{InMemory, StudyOptions, StudyReport};

/// Runs every standard variant of `options` (the base study's, which gave `base` in
/// `base_s` seconds) and writes the two files into `out`.
pub fn run(
    options: &StudyOptions,
    base: &StudyReport,
    base_s: f64,
    out: &Path,
) -> Result<SensitivityReport> {
    let variants = standard_variants(options);
    eprintln!(
        "wheelrail reproduce --sensitivity: {} variants ({}), one study each",
        variants.len(),
        variants
            .iter()
            .map(|v| v.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let report = run_sensitivity(
        options,
        base,
        base_s,
        &variants,
        BUDGET_FACTOR,
        &InMemory,
        &|v| match &v.verdicts {
            Ok(_) => eprintln!("  {} done in {:.1} s", v.name, v.wall_s),
            Err(e) if v.over_budget => eprintln!("  {} not run: {e}", v.name),
            Err(e) => eprintln!("  {} failed after {:.1} s: {e}", v.name, v.wall_s),
        },
    );
    let md = render_sensitivity(&report);
    write_atomic(&out.join("SENSITIVITY.md"), |w| {
        w.write_all(md.as_bytes())?;
        Ok(())
    })?;
    write_json(
        &out.join("sensitivity.json"),
        &serde_json::to_value(&report)?,
    )?;
    Ok(report)
}
