//! `wheelrail reproduce`: runs the paper study of the library (`wheelrail_study`), draws
//! Figs 9–25 with the probes, and writes REPORT.md, evidence.json and the data of every
//! run. This module only parses the options, journals the sweeps (so `--resume` works),
//! and draws.

use crate::compare::symbol_value;
use crate::config::{ModelArgs, RunArgs, resolve_with};
use crate::figures::{
    CaseData, Column, Style, UpDownDiagram, branch_q, column_of_three, plot_branches,
    up_down_bifurcation, write_hysteresis, zoom_window,
};
use crate::output::{prepare_dir, write_csv, write_json};
use crate::simulate::{SECTION_HEADER, TIMESERIES_HEADER, timeseries_rows, write_spectrum_csv};
use crate::sweep::{Plan, run_plan, run_record};
use anyhow::{Result, anyhow};
use indicatif::ProgressBar;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::Param;
use wheelrail::analysis::sweep::{PointResult, SweepSpec};
use wheelrail::model::{PhysicalInputs, SpeedMapping};
use wheelrail::options::OptionsGiven;
use wheelrail_plot::{Axes, FigureSize, Series};
use wheelrail_study::gather::{CaseRun, planned_runs};
use wheelrail_study::{
    ModelSetup, Rules, StudyError, StudyHooks, StudyOptions, StudyOutcome, StudySettings, run_study,
};

/// Options of `wheelrail reproduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ReproduceArgs {
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    pub out: PathBuf,
    /// A coarse version (fewer points, shorter runs) for a smoke test.
    #[arg(long)]
    pub quick: bool,
    /// Reuse finished sweep points journalled by an earlier, interrupted run in DIR.
    #[arg(long)]
    pub resume: bool,
    /// Keep the sweeps' point journals (`points/` folders) after a successful run; without
    /// it they are removed at the end, since the sweep files hold the results.
    #[arg(long = "keep-journal")]
    pub keep_journal: bool,
    /// Draw the figures without titles (panel letters only), as a journal prints them.
    #[arg(long = "no-titles")]
    pub no_titles: bool,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Integration method (the help text is the library's list and default: `method_help`).
    #[arg(long, value_name = "NAME")]
    pub method: Option<String>,
    /// Relative tolerance [default: 1e-9].
    #[arg(long, allow_hyphen_values = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance [default: 1e-12].
    #[arg(long, allow_hyphen_values = true)]
    pub atol: Option<f64>,
    /// Contact law [default: one-sided].
    #[arg(long, value_name = "LAW")]
    pub contact: Option<String>,
    /// Override a parameter of the `paper` preset for every run, e.g. `--set b=0.055`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// After the study, run it again under each variant of the tolerance (1e-8 … 1e-11),
    /// method (DOP853, DP5, RK4), transient (300, 1000, 3000), gap b (0.55, 0.5547, 0.055)
    /// and contact law, and mark the claims whose verdict changes (SENSITIVITY.md,
    /// sensitivity.json; REPORT.md marks the rows). With --quick the variants run on the
    /// quick settings. It takes about as long as one study per variant.
    #[arg(long)]
    pub sensitivity: bool,
}

/// The model of the study: the `paper` preset with the user's overrides.
fn model_setup(args: &ReproduceArgs) -> Result<ModelSetup> {
    let model = ModelArgs {
        preset: Some("paper".into()),
        set: args.set.clone(),
        contact: args.contact.clone(),
        ..ModelArgs::default()
    };
    let run = RunArgs {
        method: args.method.clone(),
        rtol: args.rtol,
        atol: args.atol,
        ..RunArgs::default()
    };
    let given = OptionsGiven {
        study: true,
        ..OptionsGiven::default()
    };
    let spec = resolve_with(&model, &run, given)?.spec;
    Ok(ModelSetup {
        params: spec.params,
        contact: spec.contact,
        method: spec.solver.method,
        tol: spec.solver.tol,
    })
}

/// Journals each sweep in `DIR/<figure>/<up|down>` as `wheelrail sweep` does.
struct Journalled<'a> {
    out: &'a Path,
    resume: bool,
    progress: &'a ProgressBar,
    threads: usize,
}

/// The folder and direction label of a study sweep name such as `fig09-up`.
fn sweep_dir(out: &Path, name: &str) -> (PathBuf, &'static str) {
    let (fig, dir) = name.split_once('-').unwrap_or((name, "up"));
    let label = if dir == "down" { "down" } else { "up" };
    (out.join(fig).join(label), label)
}

/// The figure number ("09", "20", "23") of the bifurcation diagram a claim of section
/// 5.1, 5.2 or 5.3 is read from.
fn claim_figure(id: &str) -> Option<&'static str> {
    match id.get(..3) {
        Some("5.1") => Some("09"),
        Some("5.2") => Some("20"),
        Some("5.3") => Some("23"),
        _ => None,
    }
}

/// The ordinate of a sweep's diagram: ẋ1 for ω sweeps (Fig 9), x2 for μk22; its name and
/// its index in a section row (t, phase, x1, v1, x2, v2).
fn ordinate_of(param: Param) -> (&'static str, usize) {
    if param == Param::Omega {
        ("v1", 3)
    } else {
        ("x2", 4)
    }
}

impl StudyHooks for Journalled<'_> {
    fn sweep(&self, name: &str, spec: &SweepSpec) -> Result<Vec<PointResult>, StudyError> {
        let (dir, label) = sweep_dir(self.out, name);
        let plan = Plan {
            spec: *spec,
            dir,
            label,
        };
        // A pruned (finished) run left no journal: compute the sweep again.
        let resume = self.resume && plan.dir.join("points").join("spec.json").exists();
        let (ordinate_name, ordinate) = ordinate_of(spec.param);
        let started = Instant::now();
        let wrap = |e: anyhow::Error| StudyError::Sweep {
            name: name.to_string(),
            source: e.into(),
        };
        let results = run_plan(&plan, resume, ordinate, self.progress).map_err(wrap)?;
        let record = run_record(
            &plan,
            &results,
            0,
            "paper",
            ordinate_name,
            self.threads,
            started.elapsed().as_secs_f64(),
        );
        write_json(&plan.dir.join("run.json"), &record).map_err(wrap)?;
        Ok(results)
    }

    fn progress(&self, runs: u64) {
        self.progress.inc(runs);
    }
}

/// Section rows of a case.
fn section_rows(run: &CaseRun) -> Vec<[f64; 6]> {
    run.output.section.iter().map(|q| q.row()).collect()
}

/// Periods of the time series written beside each case (the spectrum uses the whole
/// record).
const TIMESERIES_PERIODS: u64 = 30;

/// Harmonics of the forcing frequency kept in spectrum.csv.
const SPECTRUM_HARMONICS: f64 = 8.0;

/// Writes a case's folder: section.csv, timeseries.csv (the last periods, with the
/// contact state), trajectory.csv (the resolved plotted periods), spectrum.csv and run.json.
fn write_case_data(dir: &Path, run: &CaseRun) -> Result<()> {
    let cdir = dir.join(&run.name);
    prepare_dir(&cdir)?;
    let p = &run.spec.params;
    write_csv(&cdir.join("section.csv"), SECTION_HEADER, section_rows(run))?;
    let from = run.output.final_time - TIMESERIES_PERIODS as f64 * run.output.period;
    let rows: Vec<[f64; 7]> = timeseries_rows(&run.output, p.omega, p.tau)
        .into_iter()
        .filter(|r| r[0] >= from - 1e-9)
        .collect();
    write_csv(&cdir.join("timeseries.csv"), TIMESERIES_HEADER, rows.iter())?;
    write_csv(
        &cdir.join("trajectory.csv"),
        "t,x1,v1,x2,v2,contact,after_reset",
        run.output.trajectory.iter().map(|s| {
            [
                s.t,
                s.state[0],
                s.state[1],
                s.state[2],
                s.state[3],
                f64::from(u8::from(s.mode == wheelrail::ContactMode::Contact)),
                f64::from(u8::from(s.after_reset)),
            ]
        }),
    )?;
    if let Some(s) = &run.spectra {
        let keep = SPECTRUM_HARMONICS * p.omega;
        let mut cut = s.clone();
        let n = cut.coords[0]
            .omega
            .iter()
            .take_while(|w| **w <= keep)
            .count();
        for c in &mut cut.coords {
            c.omega.truncate(n);
            c.amplitude.truncate(n);
        }
        write_spectrum_csv(&cdir.join("spectrum.csv"), &cut)?;
    }
    write_json(
        &cdir.join("run.json"),
        &json!({
            "case": run.name, "description": run.description, "param": run.param.name(),
            "value": run.value, "spec": run.spec, "evidence": run.evidence,
            "stats": run.output.stats, "contact_fraction": run.output.contact_fraction,
            "timeseries_periods": TIMESERIES_PERIODS,
            "spectrum_up_to_omega": SPECTRUM_HARMONICS * p.omega,
        }),
    )
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default()
}

/// The class of a case, for titles, with the convergence gate's state where it changed or
/// withheld the record's label (`1/1, converging, |μ|max = 0.998`).
fn state_of(run: &CaseRun) -> String {
    run.evidence.describe()
}

/// Draws the 2×2 panel of a case, or of a group of cases that show one motion (their
/// Poincaré maps overlaid, the first case's other panels, the file named after every
/// case: `fig11+fig13`), with our motion at our matching values below it where the claims
/// are not reproduced; and, if asked, each case's zoomed Poincaré map.
fn draw_case(
    dir: &Path,
    outcome: &StudyOutcome,
    group: &[&CaseRun],
    zoom: bool,
    style: Style,
) -> Result<Vec<String>> {
    let Some(run) = group.first() else {
        return Ok(Vec::new());
    };
    let section = section_rows(run);
    let p = &run.spec.params;
    let (px, py) = if run.param == Param::Omega {
        (1, 3)
    } else {
        (4, 5)
    };
    let (omega, amp, peaks) = run
        .spectra
        .as_ref()
        .map_or_else(Default::default, |s| s.first_plot_data(4));
    let omega_max = crate::figures::spectrum_omega_max(p.omega, &omega);
    let frequencies = run
        .evidence
        .outcome
        .as_ref()
        .ok()
        .and_then(|m| m.frequencies.as_ref());
    let labelled = frequencies
        .map(|f| crate::figures::combination_peaks(f, omega_max, 6))
        .unwrap_or_default();
    let name = if run.name.starts_with("probe-") {
        "Probe".to_string()
    } else if run.name == "coexistence-confirmed" {
        "Second motion".to_string()
    } else if group.len() > 1 {
        let figs: Vec<String> = group
            .iter()
            .map(|r| r.name.trim_start_matches("fig").to_string())
            .collect();
        format!("Figs {}", figs.join(", "))
    } else {
        run.name.replace("fig", "Fig ")
    };
    let names: Vec<&str> = group.iter().map(|r| r.name.as_str()).collect();
    let ours = crate::compare::ours_of(outcome, &names);
    let state = state_of(run);
    let title = crate::compare::title(
        &name,
        group.len() > 1,
        &crate::compare::paper_values(outcome, group),
        &state,
        &ours,
    );
    // A group's Poincaré map holds the section points of every case (one fixed point each
    // for a 1/1 group) and names the figures: `Figs 11–14, 1/1 each`.
    let members: Vec<Series> = if group.len() > 1 {
        let rows: Vec<[f64; 6]> = group.iter().flat_map(|r| section_rows(r)).collect();
        vec![Series::new(
            "",
            rows.iter().map(|q| q[px]).collect(),
            rows.iter().map(|q| q[py]).collect(),
        )]
    } else {
        Vec::new()
    };
    let figs = crate::compare::map_caption(&names, &state, !ours.is_empty());
    let ours_panels: Vec<crate::figures::Ours> = ours.into_iter().map(|(_, o)| o).collect();
    let mut files = Vec::new();
    let w = crate::figures::case_figure(
        &dir.join(names.join("+")),
        &title,
        &CaseData {
            section: &section,
            samples: &[],
            trajectory: &run.output.trajectory,
            spectrum: (&omega, &amp),
            peaks: &peaks,
            labelled_peaks: &labelled,
            resolution: frequencies.map(|f| f.d_omega),
            omega_max,
            log_spectrum: true,
            hertz_per_omega: Some(PhysicalInputs::default().hertz_per_omega()),
        },
        (&figs, &members),
        (px, py),
        &ours_panels,
        style,
    )?;
    files.push(file_name(&w.png));
    for run in group.iter().filter(|_| zoom) {
        let section = section_rows(run);
        if section.is_empty() {
            continue;
        }
        let name = run.name.replace("fig", "Fig ");
        let col = |k: usize| section.iter().map(|s| s[k]).collect::<Vec<f64>>();
        let names = crate::sweep::COLUMNS;
        let w = wheelrail_plot::poincare(
            &dir.join(format!("{}_zoom", run.name)),
            &[Series::new("", col(px), col(py))],
            &Axes::new(
                style.title(format!("{name}: Poincaré map")),
                crate::figures::symbol(names[px]),
                crate::figures::symbol(names[py]),
            ),
            zoom_window(&section, px, py),
            FigureSize::new(1000, 560),
        )
        .map_err(|e| anyhow!("{e}"))?;
        files.push(file_name(&w.png));
    }
    Ok(files)
}

/// The figures drawn (PNG file names in report order) and those left out, with why.
#[derive(Default)]
struct Drawn {
    files: Vec<String>,
    skipped: Vec<String>,
}

/// Draws every figure with data; a figure whose runs all failed is listed as not drawn.
fn draw(out: &Path, outcome: &StudyOutcome, style: Style) -> Result<Drawn> {
    let mut files = Vec::new();
    let mut skipped = Vec::new();
    let report = &outcome.report;
    // The speed scale of Fig 9: the paper's empirical mapping with Table 2's M1 and K1.
    let phys = PhysicalInputs::default();
    let kmh_per_omega = SpeedMapping::PaperEmpirical.speed_from_omega(1.0, phys.m1, phys.k1)?;
    let chosen = |section: &str| {
        report
            .chosen
            .iter()
            .find(|c| c.section.name() == section)
            .map_or(f64::NAN, |c| c.value)
    };
    for (stem, fig, title) in [
        (
            "fig09_bifurcation",
            "fig09",
            "Fig 9: ẋ₁ at impact over ω".to_string(),
        ),
        (
            "fig20_bifurcation",
            "fig20",
            format!("Fig 20: ζ = 0.013, ω = {:.4} (chosen)", chosen("5.2")),
        ),
        (
            "fig23_bifurcation",
            "fig23",
            format!("Fig 23: ζ = 0.023, ω = {:.4} (chosen)", chosen("5.3")),
        ),
    ] {
        let (Some(up), Some(down)) = (
            outcome.sweep(&format!("{fig}-up")),
            outcome.sweep(&format!("{fig}-down")),
        ) else {
            continue;
        };
        write_hysteresis(
            &out.join(fig).join("hysteresis.csv"),
            up.spec.param,
            &up.points,
            &down.points,
        )?;
        let param = up.spec.param;
        // The orbits continued for this figure's bifurcation claims, over both panels.
        let section = fig.trim_start_matches("fig");
        let impact_section = up.spec.base.section == wheelrail::section::SectionSpec::Impact;
        let branches: Vec<wheelrail_plot::Branch> = outcome
            .branches
            .iter()
            .filter(|(id, _)| claim_figure(id) == Some(section))
            .flat_map(|(_, b)| {
                plot_branches(
                    b,
                    impact_section,
                    ordinate_of(param).1 - 2,
                    &format!("{} orbit by continuation", branch_q(b)),
                )
            })
            .collect();
        let w = up_down_bifurcation(
            &out.join(stem),
            &UpDownDiagram {
                up: &up.points,
                down: &down.points,
                param: param.name(),
                ordinate: ordinate_of(param),
                secondary: (param == Param::Omega).then_some(("v (km/h)", kmh_per_omega)),
                branches: &branches,
                title: &title,
            },
            style,
        )?;
        match w {
            Some(w) => files.push(file_name(&w.png)),
            None => skipped.push(format!("{stem}: every sweep point failed")),
        }
    }
    for (name, ..) in wheelrail_study::gather::OMEGA_FIGURES {
        if outcome.case(name).is_none() {
            skipped.push(format!("{name}: its run failed or had no start"));
        }
    }
    for run in &outcome.cases {
        write_case_data(out, run)?;
    }
    let figure_cases: Vec<&CaseRun> = outcome
        .cases
        .iter()
        .filter(|c| c.name.starts_with("fig1"))
        .collect();
    for group in crate::compare::groups(outcome, &figure_cases) {
        let zoom = group
            .iter()
            .any(|r| matches!(r.name.as_str(), "fig15" | "fig16"));
        files.extend(draw_case(out, outcome, &group, zoom, style)?);
    }
    for run in outcome
        .cases
        .iter()
        .filter(|c| c.name.starts_with("probe-") || c.name == "coexistence-confirmed")
    {
        files.extend(draw_case(out, outcome, &[run], false, style)?);
    }
    for (stem, title, names, phase) in [
        (
            "fig21_poincare",
            "Fig 21: Poincaré maps",
            ["fig21a", "fig21b", "fig21c"],
            false,
        ),
        (
            "fig22_phase",
            "Fig 22: phase planes",
            ["fig21a", "fig21b", "fig21c"],
            true,
        ),
        (
            "fig24_poincare",
            "Fig 24: Poincaré maps",
            ["fig24a", "fig24b", "fig24c"],
            false,
        ),
        (
            "fig25_phase",
            "Fig 25: phase planes",
            ["fig24a", "fig24b", "fig24c"],
            true,
        ),
    ] {
        let runs: Vec<&CaseRun> = names.iter().filter_map(|n| outcome.case(n)).collect();
        let sections: Vec<Vec<[f64; 6]>> = runs.iter().map(|r| section_rows(r)).collect();
        let mut charts: Vec<Column<'_>> = runs
            .iter()
            .zip(&sections)
            .map(|(r, s)| Column {
                caption: format!("{}: {}", symbol_value(r.param, r.value), state_of(r)),
                section: s,
                trajectory: &r.output.trajectory,
            })
            .collect();
        // Below the maps at the paper's values, our maps at our matching values (a sweep
        // point's section: no trajectory, so the phase planes have none).
        let ours = if phase {
            Vec::new()
        } else {
            crate::compare::ours_of(outcome, &names)
        };
        charts.extend(ours.iter().map(|(_, o)| Column {
            caption: format!("{}, {}", o.caption, o.legend),
            section: &o.section,
            trajectory: &[],
        }));
        let section = if names[0].starts_with("fig21") {
            "5.2"
        } else {
            "5.3"
        };
        let title = format!("{title}, ω = {:.4} (chosen)", chosen(section));
        match column_of_three(&out.join(stem), &title, &charts, phase, style)? {
            Some(w) => files.push(file_name(&w.png)),
            None => skipped.push(format!("{stem}: its runs failed")),
        }
    }
    Ok(Drawn { files, skipped })
}

/// Removes the point journals of every sweep folder.
fn prune_journals(out: &Path) -> Result<()> {
    for fig in ["fig09", "fig20", "fig23"] {
        for dir in ["up", "down"] {
            let j = out.join(fig).join(dir).join("points");
            if j.exists() {
                std::fs::remove_dir_all(&j)
                    .map_err(|e| anyhow!("cannot remove the journal `{}`: {e}", j.display()))?;
            }
        }
    }
    Ok(())
}

/// Runs the command.
pub fn run(args: &ReproduceArgs) -> Result<()> {
    let options = StudyOptions {
        model: model_setup(args)?,
        settings: if args.quick {
            StudySettings::quick()
        } else {
            StudySettings::full()
        },
        rules: Rules::default(),
    };
    let (pool, threads) = crate::sweep::worker_pool(args.threads)?;
    let out = &args.out;
    prepare_dir(out)?;
    let started = Instant::now();
    let total = planned_runs(&options.settings);
    let progress = crate::sweep::progress_bar(total as usize, "runs");
    eprintln!(
        "wheelrail reproduce{}: about {total} runs on {threads} threads into {}",
        if args.quick { " --quick" } else { "" },
        out.display()
    );
    let hooks = Journalled {
        out,
        resume: args.resume,
        progress: &progress,
        threads,
    };
    let outcome = pool.install(|| run_study(&options, &hooks))?;
    progress.finish_and_clear();
    let study_s = started.elapsed().as_secs_f64();
    let style = Style {
        titles: !args.no_titles,
    };
    let Drawn { files, skipped } = pool.install(|| draw(out, &outcome, style))?;
    let elapsed = started.elapsed().as_secs_f64();
    let figures_s = elapsed - study_s;
    // The sensitivity's variants run after the base study and its figures, timed apart.
    let sensitivity = if args.sensitivity {
        let report =
            pool.install(|| crate::sensitivity::run(&options, &outcome.report, study_s, out))?;
        Some(report.changed())
    } else {
        None
    };
    let command = std::iter::once("wheelrail".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    crate::report::write_all(
        out,
        &outcome.report,
        &wheelrail_study::RenderContext {
            command,
            elapsed_s: elapsed,
            threads,
            files: files.clone(),
            skipped: skipped.clone(),
            sensitivity,
        },
    )?;
    write_json(
        &out.join("run.json"),
        &json!({
            "tool": "wheelrail", "version": env!("CARGO_PKG_VERSION"), "command": "reproduce",
            "options": options, "elapsed_s": elapsed, "study_s": study_s,
            "figures_and_data_s": figures_s, "threads": threads, "figures": files,
            "figures_not_drawn": skipped,
            "chosen": outcome.report.chosen,
        }),
    )?;
    if !args.keep_journal {
        prune_journals(out)?;
    }
    let chosen: Vec<String> = outcome
        .report
        .chosen
        .iter()
        .map(|c| format!("ω for §{} = {:.4}", c.section.name(), c.value))
        .collect();
    println!(
        "wheelrail reproduce: {} figures, REPORT.md and evidence.json in {} ({:.0} s: runs {:.0} s, \
         figures and data {:.0} s); {}",
        files.len(),
        out.display(),
        elapsed,
        study_s,
        figures_s,
        chosen.join(", ")
    );
    Ok(())
}
