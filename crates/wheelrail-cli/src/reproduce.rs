//! `wheelrail reproduce`: regenerates the figures of the paper's section 5 (Figs 9–25) and
//! writes REPORT.md, which holds our results against each claim of section 5.
//!
//! The run, in order (independent parts run in parallel):
//! 1. Fig 9: the ω sweep as a continuation, first up from rest at ω = 1.08 to 1.15, then down
//!    from the up sweep's final state at 1.15 back to 1.08 (so that the down sweep starts on
//!    the branch the paper shows at 1.15), both drawn on one diagram.
//! 2. The ω scan for §5.2 and §5.3, which state no ω: at each ω of a grid, the three stated
//!    (μk22, state) pairs of each section are run from rest and scored; the ω chosen is the
//!    middle of the longest run of best-scoring grid values.
//! 3. Figs 20 and 23: μk22 sweeps at the chosen ω, as continuations up then down.
//! 4. Figs 10–19, 21–22 and 24–25: each case at its parameter value, started from the
//!    nearest point of the corresponding sweep, with its spectrum and largest Lyapunov
//!    exponent.
//! 5. REPORT.md and run.json.

use crate::config::{ModelArgs, RunArgs, resolve};
use crate::figures::{CaseData, bifurcation_from_results, case_panel, label, write_hysteresis};
use crate::output::{prepare_dir, write_atomic, write_csv, write_json};
use crate::simulate::{SECTION_HEADER, lyapunov, sample_rows, spectra};
use crate::sweep::{Plan, regimes, run_plan};
use anyhow::{Result, anyhow};
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::Param;
use wheelrail::analysis::sweep::{PointResult, SweepMode, SweepSpec};
use wheelrail::analysis::{MotionLabel, Periodicity};
use wheelrail::model::SpeedMapping;
use wheelrail::run::{RunOutput, RunSpec, simulate};
use wheelrail_plot::{Axes, FigureSize, Panel, Series};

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
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Integration method [default: dp5].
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
}

/// Run lengths and grid sizes of the full and the quick version.
#[derive(Debug, Clone, Copy, serde::Serialize)]
struct Settings {
    fig9_points: usize,
    sweep_transient: u64,
    sweep_record: u64,
    scan_points: usize,
    scan_transient: u64,
    scan_record: u64,
    mk_step: f64,
    case_transient: u64,
    case_record: u64,
    lyapunov_periods: u64,
}

impl Settings {
    fn new(quick: bool) -> Settings {
        if quick {
            Settings {
                fig9_points: 71,
                sweep_transient: 150,
                sweep_record: 50,
                scan_points: 15,
                scan_transient: 200,
                scan_record: 50,
                mk_step: 25.0,
                case_transient: 200,
                case_record: 150,
                lyapunov_periods: 80,
            }
        } else {
            Settings {
                fig9_points: 351,
                sweep_transient: 300,
                sweep_record: 150,
                scan_points: 71,
                scan_transient: 400,
                scan_record: 100,
                mk_step: 5.0,
                case_transient: 400,
                case_record: 600,
                lyapunov_periods: 300,
            }
        }
    }
}

/// Threshold on λ1 (per unit time) between quasi-periodic and chaotic motion: our
/// quasi-periodic runs give |λ1| < 1e-3, the chaotic ones 0.05–0.1.
const LAMBDA_CHAOS: f64 = 0.01;

/// One case: a figure of the paper at one parameter value.
#[derive(Debug, Clone)]
struct Case {
    /// Figure name, e.g. `fig10`.
    name: String,
    /// The parameter and its value, for titles.
    param: Param,
    value: f64,
    /// The run.
    spec: RunSpec,
    /// Poincaré map coordinates (indices in t, phase, x1, v1, x2, v2).
    poincare: (usize, usize),
    /// Zoom on one cluster of section points (the paper's partial enlargements).
    zoom: bool,
    /// What the paper says of it.
    paper: &'static str,
    /// Drawn as its own 2×2 panel (false: part of a 1×3 figure of §5.2/§5.3).
    own_panel: bool,
}

/// What a case produced.
struct CaseResult {
    case: Case,
    out: RunOutput,
    spectra: Option<crate::simulate::Spectra>,
    lambda: Option<f64>,
    bases: Vec<(f64, bool)>,
    spectral_class: String,
}

impl CaseResult {
    /// periodic p/n, quasi-periodic or chaotic, from the periodicity test and λ1.
    fn state(&self) -> String {
        let per = self.out.periodicity;
        if per.label == MotionLabel::Periodic {
            return format!("{} periodic", per.q());
        }
        match self.lambda {
            Some(l) if l > LAMBDA_CHAOS => format!("chaotic (λ1 = {l:.3})"),
            Some(l) if l >= -LAMBDA_CHAOS => format!("quasi-periodic (λ1 = {l:.4})"),
            Some(l) => format!("aperiodic, not settled (λ1 = {l:.3})"),
            None => "aperiodic".to_string(),
        }
    }

    fn is_chaotic(&self) -> bool {
        self.out.periodicity.label == MotionLabel::Aperiodic
            && self.lambda.is_some_and(|l| l > LAMBDA_CHAOS)
    }

    fn is_quasi_periodic(&self) -> bool {
        self.out.periodicity.label == MotionLabel::Aperiodic
            && self.lambda.is_some_and(|l| l.abs() <= LAMBDA_CHAOS)
    }

    fn q(&self) -> Option<(usize, usize)> {
        let p = self.out.periodicity;
        (p.label == MotionLabel::Periodic).then_some((p.p, p.n))
    }
}

fn q_of(r: &PointResult) -> Option<(usize, usize)> {
    match &r.outcome {
        Ok(d) if d.periodicity.label == MotionLabel::Periodic => {
            Some((d.periodicity.p, d.periodicity.n))
        }
        _ => None,
    }
}

fn q_text(r: &PointResult) -> String {
    match &r.outcome {
        Ok(d) => d.periodicity.q(),
        Err(_) => "failed".to_string(),
    }
}

fn periodicity_of(r: &PointResult) -> Option<Periodicity> {
    r.outcome.as_ref().ok().map(|d| d.periodicity)
}

/// The base run specification: the `paper` preset with the user's overrides.
fn base_spec(args: &ReproduceArgs) -> Result<RunSpec> {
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
    Ok(resolve(&model, &run)?.spec)
}

fn with(spec: &RunSpec, param: Param, value: f64) -> Result<RunSpec> {
    let mut s = *spec;
    s.params.set(param, value)?;
    Ok(s)
}

fn follow_plan(
    base: &RunSpec,
    param: Param,
    from: f64,
    to: f64,
    points: usize,
    dir: PathBuf,
    label: &'static str,
) -> Plan {
    Plan {
        spec: SweepSpec {
            base: *base,
            param,
            from,
            to,
            points,
            mode: SweepMode::Follow,
            blocks: 1,
        },
        dir,
        label,
    }
}

/// Runs an up sweep from rest, then a down sweep from the up sweep's final state.
/// A sweep run up from rest, then down from the up sweep's final state.
struct UpDown<'a> {
    base: RunSpec,
    param: Param,
    lo: f64,
    hi: f64,
    points: usize,
    dir: PathBuf,
    /// Section coordinate of the summaries.
    ordinate: usize,
    resume: bool,
    progress: &'a ProgressBar,
}

/// The up and the down results of a sweep.
type Pair = (Vec<PointResult>, Vec<PointResult>);

impl UpDown<'_> {
    fn run(&self) -> Result<Pair> {
        let (base, param, lo, hi, points, dir) = (
            &self.base,
            self.param,
            self.lo,
            self.hi,
            self.points,
            &self.dir,
        );
        let up = follow_plan(base, param, lo, hi, points, dir.join("up"), "up");
        let up_results = run_plan(&up, self.resume, self.ordinate, self.progress)?;
        let mut down_base = *base;
        if let Some(Ok(d)) = up_results.last().map(|r| &r.outcome) {
            down_base.initial = d.final_state;
        }
        let down = follow_plan(&down_base, param, hi, lo, points, dir.join("down"), "down");
        let down_results = run_plan(&down, self.resume, self.ordinate, self.progress)?;
        write_hysteresis(&dir.join("hysteresis.csv"), &up_results, &down_results)?;
        Ok((up_results, down_results))
    }
}

/// What the scan and the μk22 sweeps produce.
struct MuSweeps {
    scan52: Vec<ScanRow>,
    scan53: Vec<ScanRow>,
    w52: f64,
    w53: f64,
    s52: Pair,
    s53: Pair,
}

/// The point of `results` nearest to `value`.
fn nearest(results: &[PointResult], value: f64) -> Option<&PointResult> {
    results
        .iter()
        .min_by(|a, b| (a.value - value).abs().total_cmp(&(b.value - value).abs()))
}

/// The start state for a case at `value`: the final state of the nearest sweep point.
fn start_from(results: &[PointResult], value: f64, fallback: [f64; 4]) -> [f64; 4] {
    match nearest(results, value).map(|r| &r.outcome) {
        Some(Ok(d)) => d.final_state,
        _ => fallback,
    }
}

fn run_case(case: &Case, s: &Settings) -> Result<CaseResult> {
    let out = simulate(&case.spec).map_err(|e| anyhow!("{}: {e}", case.name))?;
    let dt = case.spec.sample_dt.unwrap_or(out.period / 64.0);
    let sp = spectra(&out.samples, dt)?;
    let lambda = lyapunov(&case.spec, &out, s.lyapunov_periods, 1e-6)
        .ok()
        .map(|l| l.exponent);
    let (bases, spectral_class) = match &sp {
        Some(sp) => (
            sp.basis
                .bases
                .iter()
                .map(|b| (b.omega, b.incommensurate))
                .collect(),
            sp.basis.class.name().to_string(),
        ),
        None => (Vec::new(), "none".to_string()),
    };
    Ok(CaseResult {
        case: case.clone(),
        out,
        spectra: sp,
        lambda,
        bases,
        spectral_class,
    })
}

/// A zoom window around the first section point: the bounding box of the points within a
/// tenth of the attractor's span of it, padded.
fn zoom_window(section: &[[f64; 6]], px: usize, py: usize) -> Option<wheelrail_plot::Zoom> {
    let first = section.first()?;
    let span = |c: usize| {
        let (lo, hi) = section
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                (a.min(r[c]), b.max(r[c]))
            });
        (hi - lo).max(1e-9)
    };
    let (sx, sy) = (span(px), span(py));
    let near: Vec<&[f64; 6]> = section
        .iter()
        .filter(|r| {
            ((r[px] - first[px]) / sx).abs() < 0.1 && ((r[py] - first[py]) / sy).abs() < 0.1
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for r in near {
        x0 = x0.min(r[px]);
        x1 = x1.max(r[px]);
        y0 = y0.min(r[py]);
        y1 = y1.max(r[py]);
    }
    let pad_x = ((x1 - x0) * 0.3).max(sx * 0.01);
    let pad_y = ((y1 - y0) * 0.3).max(sy * 0.01);
    Some(wheelrail_plot::Zoom::new(
        (x0 - pad_x, x1 + pad_x),
        (y0 - pad_y, y1 + pad_y),
    ))
}

/// Writes a case's data files and its 2×2 panel (and a zoomed Poincaré map if asked).
fn write_case(dir: &Path, r: &CaseResult) -> Result<Vec<String>> {
    let c = &r.case;
    let cdir = dir.join(&c.name);
    prepare_dir(&cdir)?;
    let p = &c.spec.params;
    let section: Vec<[f64; 6]> = r.out.section.iter().map(|q| q.row()).collect();
    let samples = sample_rows(&r.out, p.omega, p.tau);
    write_csv(&cdir.join("section.csv"), SECTION_HEADER, section.iter())?;
    write_csv(&cdir.join("timeseries.csv"), SECTION_HEADER, samples.iter())?;
    let (omega, amp, peaks) = r
        .spectra
        .as_ref()
        .map_or_else(Default::default, |s| s.first_plot_data(6));
    if let Some(s) = &r.spectra {
        crate::simulate::write_spectrum_csv(&cdir.join("spectrum.csv"), s)?;
    }
    write_json(
        &cdir.join("run.json"),
        &json!({
            "case": c.name, "param": c.param.name(), "value": c.value, "spec": c.spec,
            "periodicity": r.out.periodicity, "q": r.out.periodicity.q(),
            "lyapunov_exponent": r.lambda, "spectral_class": r.spectral_class,
            "base_frequencies": r.bases, "state": r.state(), "stats": r.out.stats,
            "contact_fraction": r.out.contact_fraction,
        }),
    )?;
    // The panel shows the last 30 periods of the time history and phase plane.
    let tail_from = r.out.final_time - 30.0 * r.out.period;
    let tail: Vec<[f64; 6]> = samples
        .iter()
        .filter(|s| s[0] >= tail_from)
        .copied()
        .collect();
    let title = if c.name.starts_with("route") {
        format!(
            "{}: {} = {}, {}",
            c.name,
            label(c.param.name()),
            c.value,
            c.paper
        )
    } else {
        // The title keeps the first clause of the paper's description.
        let short = c.paper.split([',', ':']).next().unwrap_or(c.paper);
        format!(
            "{}: {} = {} (paper: {short})",
            c.name.replace("fig", "Fig "),
            label(c.param.name()),
            c.value
        )
    };
    let (px, py) = c.poincare;
    let omega_max = crate::figures::spectrum_omega_max(p.omega, &omega);
    let mut files = Vec::new();
    let w = case_panel(
        &dir.join(&c.name),
        &title,
        &CaseData {
            section: &section,
            samples: &tail,
            spectrum: (&omega, &amp),
            peaks: &peaks,
            omega_max,
        },
        px,
        py,
    )?;
    files.push(file_name(&w.png));
    if c.zoom && !section.is_empty() {
        let names = crate::sweep::COLUMNS;
        let col = |k: usize| section.iter().map(|s| s[k]).collect::<Vec<f64>>();
        let zoom = zoom_window(&section, px, py);
        let w = wheelrail_plot::poincare(
            &dir.join(format!("{}_zoom", c.name)),
            &[Series::new("", col(px), col(py))],
            &Axes::new(
                format!("{title}: Poincaré map"),
                label(names[px]),
                label(names[py]),
            ),
            zoom,
            FigureSize::new(1600, 750),
        )
        .map_err(|e| anyhow!("{e}"))?;
        files.push(file_name(&w.png));
    }
    Ok(files)
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default()
}

/// A 1×3 figure of the Poincaré maps (x2, x2') or phase planes of three cases.
fn triple(
    dir: &Path,
    name: &str,
    title: &str,
    cases: &[&CaseResult],
    phase: bool,
) -> Result<String> {
    let mut series = Vec::new();
    let mut axes = Vec::new();
    for (i, r) in cases.iter().enumerate() {
        let sub = ["(a)", "(b)", "(c)"][i.min(2)];
        let t = format!("{sub} μₖ₂₂ = {}: {}", r.case.value, r.state());
        if phase {
            let tail_from = r.out.final_time - 30.0 * r.out.period;
            let (x, y): (Vec<f64>, Vec<f64>) = r
                .out
                .samples
                .iter()
                .filter(|(t, _)| *t >= tail_from)
                .map(|(_, s)| (s[2], s[3]))
                .unzip();
            series.push(vec![Series::new("", x, y)]);
        } else {
            let (x, y): (Vec<f64>, Vec<f64>) = r
                .out
                .section
                .iter()
                .map(|p| (p.state[2], p.state[3]))
                .unzip();
            series.push(vec![Series::new("", x, y)]);
        }
        axes.push(Axes::new(t, label("x2"), label("v2")));
    }
    let panels: Vec<Panel<'_>> = series
        .iter()
        .zip(&axes)
        .map(|(s, a)| {
            if phase {
                Panel::PhasePlane { series: s, axes: a }
            } else {
                Panel::Poincare { series: s, axes: a }
            }
        })
        .collect();
    let w = wheelrail_plot::panel(&dir.join(name), title, &panels, FigureSize::new(1800, 650))
        .map_err(|e| anyhow!("{e}"))?;
    Ok(file_name(&w.png))
}

/// The ω scan of one section: q at each stated μk22, and the score.
#[derive(Debug, Clone)]
struct ScanRow {
    omega: f64,
    q: Vec<String>,
    score: usize,
}

/// Matches a stated state: "p/n" periodic, or "chaos" for an aperiodic run.
fn matches_claim(per: &Periodicity, claim: &str) -> bool {
    if claim == "chaos" {
        per.label == MotionLabel::Aperiodic
    } else {
        per.label == MotionLabel::Periodic && per.q() == claim
    }
}

/// Chooses the middle of the longest run of consecutive grid values with the best score.
fn choose(rows: &[ScanRow]) -> Option<(f64, usize, (f64, f64))> {
    let best = rows.iter().map(|r| r.score).max()?;
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.score == best {
            match runs.last_mut() {
                Some((_, end)) if *end + 1 == i => *end = i,
                _ => runs.push((i, i)),
            }
        }
    }
    let (a, b) = *runs.iter().max_by_key(|(a, b)| (b - a, usize::MAX - a))?;
    let mid = (a + b) / 2;
    Some((rows[mid].omega, best, (rows[a].omega, rows[b].omega)))
}

/// The stated (μk22, state) pairs of §5.2 and §5.3.
const CLAIMS_52: [(f64, &str); 3] = [(750.0, "2/2"), (900.0, "4/4"), (1091.0, "chaos")];
const CLAIMS_53: [(f64, &str); 3] = [(400.0, "1/1"), (1091.0, "2/2"), (1377.0, "chaos")];

fn scan(
    base: &RunSpec,
    zeta: f64,
    claims: &[(f64, &str); 3],
    s: &Settings,
    progress: &ProgressBar,
) -> Result<Vec<ScanRow>> {
    let omegas: Vec<f64> = (0..s.scan_points)
        .map(|i| 1.08 + (1.15 - 1.08) * i as f64 / (s.scan_points - 1).max(1) as f64)
        .collect();
    let tasks: Vec<(usize, usize)> = (0..omegas.len())
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .collect();
    let results: Vec<Result<Periodicity>> = tasks
        .par_iter()
        .map(|&(i, j)| {
            let mut spec = with(base, Param::Zeta, zeta)?;
            spec.params.set(Param::Omega, omegas[i])?;
            spec.params.set(Param::MuK22, claims[j].0)?;
            spec.transient_periods = s.scan_transient;
            spec.record_periods = s.scan_record;
            spec.initial = [0.0; 4];
            let out = simulate(&spec);
            progress.inc(1);
            out.map(|o| o.periodicity).map_err(|e| anyhow!("{e}"))
        })
        .collect();
    let mut rows = Vec::new();
    for (i, &omega) in omegas.iter().enumerate() {
        let mut q = Vec::new();
        let mut score = 0;
        for j in 0..3 {
            match &results[i * 3 + j] {
                Ok(per) => {
                    q.push(per.q());
                    score += usize::from(matches_claim(per, claims[j].1));
                }
                Err(_) => q.push("failed".into()),
            }
        }
        rows.push(ScanRow { omega, q, score });
    }
    Ok(rows)
}

/// The grid of a μk22 sweep over [lo, hi] with step `step`.
fn mk_points(lo: f64, hi: f64, step: f64) -> usize {
    ((hi - lo) / step).round() as usize + 1
}

/// Runs the command.
pub fn run(args: &ReproduceArgs) -> Result<()> {
    let s = Settings::new(args.quick);
    let base = base_spec(args)?;
    let (pool, threads) = crate::sweep::worker_pool(args.threads)?;
    let out = &args.out;
    prepare_dir(out)?;
    let started = Instant::now();
    let mut sweep_base = base;
    sweep_base.transient_periods = s.sweep_transient;
    sweep_base.record_periods = s.sweep_record;
    let n52 = mk_points(100.0, 1100.0, s.mk_step);
    let n53 = mk_points(100.0, 1450.0, s.mk_step);
    let total = 2 * s.fig9_points + 6 * s.scan_points + 2 * n52 + 2 * n53 + 20;
    let progress = crate::sweep::progress_bar(total, "runs");
    eprintln!(
        "wheelrail reproduce{}: {} runs on {threads} threads into {}",
        if args.quick { " --quick" } else { "" },
        total,
        out.display()
    );
    let v1 = crate::sweep::ordinate_index("v1")?;
    let x2 = crate::sweep::ordinate_index("x2")?;

    // 1. Fig 9 and 2.–3. the scan and the μk22 sweeps, side by side.
    let job = |base: RunSpec,
               param: Param,
               lo: f64,
               hi: f64,
               points: usize,
               dir: &str,
               ordinate: usize| UpDown {
        base,
        param,
        lo,
        hi,
        points,
        dir: out.join(dir),
        ordinate,
        resume: args.resume,
        progress: &progress,
    };
    let (fig9, rest): (Result<Pair>, Result<MuSweeps>) = pool.install(|| {
        rayon::join(
            || {
                job(
                    sweep_base,
                    Param::Omega,
                    1.08,
                    1.15,
                    s.fig9_points,
                    "fig09",
                    v1,
                )
                .run()
            },
            || -> Result<MuSweeps> {
                let (scan52, scan53) = rayon::join(
                    || scan(&base, 0.013, &CLAIMS_52, &s, &progress),
                    || scan(&base, 0.023, &CLAIMS_53, &s, &progress),
                );
                let (scan52, scan53) = (scan52?, scan53?);
                let w52 = choose(&scan52).map_or(1.09, |c| c.0);
                let w53 = choose(&scan53).map_or(1.15, |c| c.0);
                let b52 = with(&with(&sweep_base, Param::Zeta, 0.013)?, Param::Omega, w52)?;
                let b53 = with(&with(&sweep_base, Param::Zeta, 0.023)?, Param::Omega, w53)?;
                let (s52, s53) = rayon::join(
                    || job(b52, Param::MuK22, 100.0, 1100.0, n52, "fig20", x2).run(),
                    || job(b53, Param::MuK22, 100.0, 1450.0, n53, "fig23", x2).run(),
                );
                Ok(MuSweeps {
                    scan52,
                    scan53,
                    w52,
                    w53,
                    s52: s52?,
                    s53: s53?,
                })
            },
        )
    });
    let (up9, down9) = fig9?;
    let MuSweeps {
        scan52,
        scan53,
        w52,
        w53,
        s52: (up52, down52),
        s53: (up53, down53),
    } = rest?;
    write_scan(&out.join("omega_scan.csv"), &scan52, &scan53)?;

    // Bifurcation diagrams.
    let mut files = Vec::new();
    for (stem, up, down, param, ordinate, index) in [
        ("fig09_bifurcation", &up9, &down9, "omega", "v1", v1),
        ("fig20_bifurcation", &up52, &down52, "mu_k22", "x2", x2),
        ("fig23_bifurcation", &up53, &down53, "mu_k22", "x2", x2),
    ] {
        let series = [("sweep up", up.as_slice()), ("sweep down", down.as_slice())];
        let w = bifurcation_from_results(&out.join(stem), &series, param, ordinate, index)?;
        files.push(file_name(&w.png));
    }

    // 4. The cases.
    let cases = build_cases(&base, &s, &down9, &up52, &up53, w52, w53)?;
    let results: Vec<Result<CaseResult>> = pool.install(|| {
        cases
            .par_iter()
            .map(|c| {
                let r = run_case(c, &s);
                progress.inc(1);
                r
            })
            .collect()
    });
    let results: Vec<CaseResult> = results.into_iter().collect::<Result<_>>()?;
    progress.finish_and_clear();
    for r in results.iter().filter(|r| r.case.own_panel) {
        files.extend(write_case(out, r)?);
    }
    let by = |name: &str| results.iter().find(|r| r.case.name == name);
    let triple_of =
        |names: [&str; 3]| -> Vec<&CaseResult> { names.iter().filter_map(|n| by(n)).collect() };
    for r in results.iter().filter(|r| !r.case.own_panel) {
        // Keep the data of the §5.2/§5.3 cases too.
        write_case_data_only(out, r)?;
    }
    files.push(triple(
        out,
        "fig21_poincare",
        &format!("Fig 21: Poincaré maps (x₂, ẋ₂), ζ = 0.013, ω = {w52:.4}"),
        &triple_of(["fig21a", "fig21b", "fig21c"]),
        false,
    )?);
    files.push(triple(
        out,
        "fig22_phase",
        &format!("Fig 22: phase planes (x₂, ẋ₂), ζ = 0.013, ω = {w52:.4}"),
        &triple_of(["fig21a", "fig21b", "fig21c"]),
        true,
    )?);
    files.push(triple(
        out,
        "fig24_poincare",
        &format!("Fig 24: Poincaré maps (x₂, ẋ₂), ζ = 0.023, ω = {w53:.4}"),
        &triple_of(["fig24a", "fig24b", "fig24c"]),
        false,
    )?);
    files.push(triple(
        out,
        "fig25_phase",
        &format!("Fig 25: phase planes (x₂, ẋ₂), ζ = 0.023, ω = {w53:.4}"),
        &triple_of(["fig24a", "fig24b", "fig24c"]),
        true,
    )?);

    // 5. The report.
    let elapsed = started.elapsed().as_secs_f64();
    let report = crate::report::write_report(&crate::report::Inputs {
        quick: args.quick,
        base: &base,
        settings: serde_json::to_value(s)?,
        up9: &up9,
        down9: &down9,
        up52: &up52,
        down52: &down52,
        up53: &up53,
        down53: &down53,
        scan52: &scan52
            .iter()
            .map(|r| (r.omega, r.q.clone(), r.score))
            .collect::<Vec<_>>(),
        scan53: &scan53
            .iter()
            .map(|r| (r.omega, r.q.clone(), r.score))
            .collect::<Vec<_>>(),
        w52,
        w53,
        choice52: choose(&scan52).map(|c| (c.1, c.2)),
        choice53: choose(&scan53).map(|c| (c.1, c.2)),
        crisis_spread: route_marks(&down9, &up53).crisis_spread,
        cases: &results
            .iter()
            .map(|r| crate::report::CaseRow {
                name: r.case.name.clone(),
                param: r.case.param,
                value: r.case.value,
                paper: r.case.paper,
                state: r.state(),
                q: r.q(),
                chaotic: r.is_chaotic(),
                quasi_periodic: r.is_quasi_periodic(),
                lambda: r.lambda,
                bases: r.bases.clone(),
                spectral_class: r.spectral_class.clone(),
            })
            .collect::<Vec<_>>(),
        files: &files,
        elapsed,
        threads,
    })?;
    write_atomic(&out.join("REPORT.md"), |w| {
        w.write_all(report.as_bytes())?;
        Ok(())
    })?;
    write_json(
        &out.join("run.json"),
        &json!({
            "tool": "wheelrail", "version": env!("CARGO_PKG_VERSION"), "command": "reproduce",
            "quick": args.quick, "base": base, "settings": s, "omega_5_2": w52, "omega_5_3": w53,
            "elapsed_s": elapsed, "threads": threads, "figures": files,
            "regimes_fig09_down": regimes(&down9).iter().map(|(a, b, q)| json!({"from": a, "to": b, "q": q})).collect::<Vec<_>>(),
        }),
    )?;
    println!(
        "wheelrail reproduce: {} figures and REPORT.md in {} ({:.0} s); ω for §5.2 = {w52:.4}, for §5.3 = {w53:.4}",
        files.len(),
        out.display(),
        elapsed
    );
    Ok(())
}

/// Data files of a §5.2/§5.3 case (their figures are the 1×3 panels).
fn write_case_data_only(dir: &Path, r: &CaseResult) -> Result<()> {
    let cdir = dir.join(&r.case.name);
    prepare_dir(&cdir)?;
    let p = &r.case.spec.params;
    write_csv(
        &cdir.join("section.csv"),
        SECTION_HEADER,
        r.out.section.iter().map(|q| q.row()),
    )?;
    write_csv(
        &cdir.join("timeseries.csv"),
        SECTION_HEADER,
        sample_rows(&r.out, p.omega, p.tau).iter(),
    )?;
    write_json(
        &cdir.join("run.json"),
        &json!({"case": r.case.name, "value": r.case.value, "spec": r.case.spec, "q": r.out.periodicity.q(),
                "periodicity": r.out.periodicity, "lyapunov_exponent": r.lambda, "state": r.state()}),
    )
}

fn write_scan(path: &Path, a: &[ScanRow], b: &[ScanRow]) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "omega,q_5_2_mu750,q_5_2_mu900,q_5_2_mu1091,score_5_2,q_5_3_mu400,q_5_3_mu1091,q_5_3_mu1377,score_5_3"
        )?;
        for (x, y) in a.iter().zip(b) {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                x.omega, x.q[0], x.q[1], x.q[2], x.score, y.q[0], y.q[1], y.q[2], y.score
            )?;
        }
        Ok(())
    })
}

fn build_cases(
    base: &RunSpec,
    s: &Settings,
    down9: &[PointResult],
    up52: &[PointResult],
    up53: &[PointResult],
    w52: f64,
    w53: f64,
) -> Result<Vec<Case>> {
    let phase = 1;
    let v1 = 3;
    let (x2, v2) = (4, 5);
    let mut cases = Vec::new();
    let mut case_spec = *base;
    case_spec.transient_periods = s.case_transient;
    case_spec.record_periods = s.case_record;
    let omega_cases: [(&str, f64, bool, &'static str); 11] = [
        (
            "fig10",
            1.13820,
            false,
            "stable 1/1, fundamental frequency only",
        ),
        (
            "fig11",
            1.13775,
            false,
            "quasi-periodic after the Hopf bifurcation, smooth invariant circle, ω1/ω2 irrational",
        ),
        (
            "fig12a",
            1.1365,
            false,
            "quasi-periodic, the invariant ring breaks and grows (ω not stated; our choice)",
        ),
        (
            "fig12b",
            1.1358,
            false,
            "27/27 phase locking (ω not stated; our choice)",
        ),
        (
            "fig13",
            1.1352,
            false,
            "quasi-periodic, two main frequencies, more secondary ones",
        ),
        (
            "fig14",
            1.13415,
            false,
            "Neimark-Sacker: three incommensurate frequencies",
        ),
        ("fig15", 1.0972, true, "9/9 periodic, 9 fixed points"),
        (
            "fig16",
            1.0961,
            true,
            "9 invariant circles T¹₉/₉ after a Hopf bifurcation",
        ),
        (
            "fig17",
            1.0957,
            false,
            "the 9 circles deform, multi-period oscillation",
        ),
        (
            "fig18",
            1.0945,
            false,
            "2T¹₉/₉ torus doubling, four main frequencies",
        ),
        ("fig19", 1.0935, false, "chaos, strange attractor"),
    ];
    for (name, omega, zoom, paper) in omega_cases {
        let mut spec = with(&case_spec, Param::Omega, omega)?;
        spec.initial = start_from(down9, omega, base.initial);
        spec.sample_dt = Some(spec.params.forcing_period() / 64.0);
        cases.push(Case {
            name: name.into(),
            param: Param::Omega,
            value: omega,
            spec,
            poincare: (phase, v1),
            zoom,
            paper,
            own_panel: true,
        });
    }
    // Route cases: where our own sweeps show the transitions the paper describes.
    let mut route = |name: &str,
                     value: Option<f64>,
                     sweep: &[PointResult],
                     zeta: f64,
                     omega: Option<f64>,
                     param: Param,
                     paper: &'static str|
     -> Result<()> {
        let Some(v) = value else { return Ok(()) };
        let mut spec = with(&with(&case_spec, Param::Zeta, zeta)?, param, v)?;
        if let Some(w) = omega {
            spec.params.set(Param::Omega, w)?;
        }
        spec.initial = start_from(sweep, v, base.initial);
        spec.sample_dt = Some(spec.params.forcing_period() / 64.0);
        let poincare = if param == Param::Omega {
            (phase, v1)
        } else {
            (x2, v2)
        };
        cases.push(Case {
            name: name.into(),
            param,
            value: v,
            spec,
            poincare,
            zoom: false,
            paper,
            own_panel: true,
        });
        Ok(())
    };
    let marks = route_marks(down9, up53);
    route(
        "route_hopf",
        marks.hopf,
        down9,
        base.params.zeta,
        None,
        Param::Omega,
        "our torus below the 1/1 range (the paper's Hopf)",
    )?;
    route(
        "route_chaos",
        marks.chaos,
        down9,
        base.params.zeta,
        None,
        Param::Omega,
        "our widest aperiodic range (the paper's chaos)",
    )?;
    route(
        "route_crisis",
        marks.crisis,
        up53,
        0.023,
        Some(w53),
        Param::MuK22,
        "our sudden widening (the paper's crisis)",
    )?;
    /// A §5.2/§5.3 case: name, ζ, ω, μk22, the sweep it starts from, the paper's words.
    struct MkCase<'a>(&'a str, f64, f64, f64, &'a [PointResult], &'static str);
    let mk_cases = [
        MkCase("fig21a", 0.013, w52, 750.0, up52, "2/2, two fixed points"),
        MkCase("fig21b", 0.013, w52, 900.0, up52, "4/4 by period doubling"),
        MkCase(
            "fig21c",
            0.013,
            w52,
            1091.0,
            up52,
            "chaos by period doubling",
        ),
        MkCase("fig24a", 0.023, w53, 400.0, up53, "1/1, one fixed point"),
        MkCase("fig24b", 0.023, w53, 1091.0, up53, "2/2 by period doubling"),
        MkCase(
            "fig24c",
            0.023,
            w53,
            1377.0,
            up53,
            "chaos after a boundary crisis",
        ),
    ];
    for MkCase(name, zeta, omega, mu, sweep, paper) in mk_cases {
        let mut spec = with(
            &with(&with(&case_spec, Param::Zeta, zeta)?, Param::Omega, omega)?,
            Param::MuK22,
            mu,
        )?;
        spec.initial = start_from(sweep, mu, base.initial);
        spec.sample_dt = Some(spec.params.forcing_period() / 64.0);
        cases.push(Case {
            name: name.into(),
            param: Param::MuK22,
            value: mu,
            spec,
            poincare: (x2, v2),
            zoom: false,
            paper,
            own_panel: false,
        });
    }
    Ok(cases)
}

/// Transition values read off our own sweeps.
pub struct RouteMarks {
    /// Middle of the first aperiodic band below the 1/1 range that starts at 1.15 (down
    /// sweep).
    pub hopf: Option<f64>,
    /// Middle of the longest run of aperiodic points (down sweep).
    pub chaos: Option<f64>,
    /// The μk22 above 1100 where the spread of x2 on the section jumps most (by at least
    /// a factor 2, largest absolute jump) into aperiodic motion (up sweep, ζ = 0.023).
    pub crisis: Option<f64>,
    /// Spreads of x2 before and after that jump.
    pub crisis_spread: Option<(f64, f64)>,
}

fn x2_spread(r: &PointResult) -> f64 {
    match &r.outcome {
        Ok(d) if !d.section.is_empty() => {
            let (lo, hi) = d
                .section
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.state[2]), b.max(p.state[2]))
                });
            hi - lo
        }
        _ => 0.0,
    }
}

fn aperiodic(r: &PointResult) -> bool {
    periodicity_of(r).is_some_and(|p| p.label == MotionLabel::Aperiodic)
}

/// Finds the route marks.
pub fn route_marks(down9: &[PointResult], up53: &[PointResult]) -> RouteMarks {
    // The first aperiodic band below the 1/1 range: its middle. Right at the band's edge
    // the 1/1 point converges too slowly (multipliers near the unit circle) to be told
    // from a torus in a finite record.
    let prefix = down9.iter().take_while(|r| q_of(r) == Some((1, 1))).count();
    let hopf = if prefix > 0 {
        let rest = &down9[prefix..];
        rest.iter().position(aperiodic).map(|a| {
            let len = rest[a..].iter().take_while(|r| aperiodic(r)).count();
            rest[a + len / 2].value
        })
    } else {
        None
    };
    let mut best: Option<(usize, usize)> = None;
    let mut start: Option<usize> = None;
    for (i, r) in down9.iter().enumerate() {
        if aperiodic(r) {
            let a = *start.get_or_insert(i);
            if best.is_none_or(|(x, y)| i - a > y - x) {
                best = Some((a, i));
            }
        } else {
            start = None;
        }
    }
    let chaos = best.map(|(a, b)| down9[(a + b) / 2].value);
    let mut crisis = None;
    let mut crisis_spread = None;
    let mut best_jump = 0.0;
    for w in up53.windows(2) {
        if w[1].value > 1100.0 && aperiodic(&w[1]) {
            let (a, b) = (x2_spread(&w[0]), x2_spread(&w[1]));
            if b >= 2.0 * a && b - a > best_jump {
                best_jump = b - a;
                crisis = Some(w[1].value);
                crisis_spread = Some((a, b));
            }
        }
    }
    RouteMarks {
        hopf,
        chaos,
        crisis,
        crisis_spread,
    }
}

/// Helpers shared with the report.
pub mod util {
    use super::*;

    /// The q of a sweep point, or `aperiodic`/`failed`.
    pub fn q(r: &PointResult) -> String {
        q_text(r)
    }

    /// The (p, n) of a periodic sweep point.
    pub fn pn(r: &PointResult) -> Option<(usize, usize)> {
        q_of(r)
    }

    /// The periodicity of a sweep point.
    pub fn periodicity(r: &PointResult) -> Option<Periodicity> {
        periodicity_of(r)
    }

    /// Speed in km/h of ω by the paper's empirical mapping.
    pub fn speed(omega: f64) -> f64 {
        SpeedMapping::PaperEmpirical
            .speed_from_omega(omega, 950.0, 2.4e6)
            .unwrap_or(f64::NAN)
    }

    /// Appends a formatted line.
    pub fn line(out: &mut String, text: impl AsRef<str>) {
        let _ = writeln!(out, "{}", text.as_ref());
    }
}
