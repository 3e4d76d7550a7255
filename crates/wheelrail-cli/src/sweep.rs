//! `wheelrail sweep`: a bifurcation diagram over one parameter, in parallel, resumable.
//!
//! Finished points are journalled one file each in `DIR/points/` (written atomically) as
//! they complete; `sweep.csv`, `summary.csv` and `run.json` are assembled at the end, also
//! atomically. `--resume` reads the journal, checks that it was made with the same
//! specification, and computes only the missing points.

use crate::config::{ModelArgs, RunArgs, resolve_with};
use crate::journal::Journal;
use crate::output::{prepare_dir, warn, write_atomic, write_json, write_row};
use anyhow::{Result, anyhow, bail};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::Param;
use wheelrail::analysis::MotionLabel;
use wheelrail::analysis::settling::{NEAR_MISS_FACTOR, SettlingEvidence};
use wheelrail::analysis::shard::Shard;
use wheelrail::analysis::sweep::{PointResult, SweepMode, SweepSpec, run_sweep_shard};
use wheelrail::error::format_number as num;
use wheelrail::options::OptionsGiven;

/// Options of `wheelrail sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Swept parameter (any name `--set` takes).
    #[arg(long, value_name = "NAME")]
    pub param: String,
    /// First value.
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    /// Last value (may lie below --from).
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// Number of values, both ends included.
    #[arg(long, value_parser = crate::config::parse_whole::<usize>)]
    pub points: usize,
    /// Continuation instead of independent runs: up (increasing values), down
    /// (decreasing), or both (two sweeps, in DIR/up and DIR/down, compared in
    /// DIR/hysteresis.csv).
    #[arg(long, value_name = "DIR")]
    pub follow: Option<String>,
    /// Continuation blocks run in parallel, each started from the initial state; 1 gives a
    /// pure continuation. The result depends on this number, never on --threads.
    /// [default: 8]; at most --points.
    #[arg(long, value_parser = crate::config::parse_whole::<usize>)]
    pub blocks: Option<usize>,
    /// Section coordinate shown on the diagram: v1 (impact velocity x1', the default), x1,
    /// x2, v2, phase or t.
    #[arg(long, default_value = "v1")]
    pub ordinate: String,
    /// Worker threads [default: all cores].
    #[arg(long, value_parser = crate::config::parse_whole::<usize>)]
    pub threads: Option<usize>,
    /// Reuse the finished points journalled in DIR/points and compute only the others.
    #[arg(long)]
    pub resume: bool,
    /// Run only shard I of N (0 <= I < N; blocks k with k mod N = I), journalled in
    /// DIR/shard-I-of-N; `wheelrail merge DIR` then writes the sweep's files.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Also draw the bifurcation diagram (PNG and SVG).
    #[arg(long)]
    pub plot: bool,
    /// Also compute each point's Lyapunov spectrum (tangent dynamics) over the recorded
    /// periods: columns lambda1..lambda4 and lambda1_bound of summary.csv, and the class.
    #[arg(long = "lyapunov-spectrum")]
    pub lyapunov_spectrum: bool,
    /// What the step control of the spectrum's tangent dynamics watches: `full` (the state
    /// and the tangent vectors) or `state-only` (cheaper; its exponents can be wrong once the
    /// motion settles) [default: full].
    #[arg(long = "spectrum-error-control", value_parser = crate::simulate::parse_error_control)]
    pub spectrum_error_control: Option<wheelrail::tangent::TangentErrorControl>,
    /// Also run the 0-1 test on each point's stroboscopic x1 (needs --record >= 100):
    /// column zero_one_k of summary.csv.
    #[arg(long = "zero-one")]
    pub zero_one: bool,
    /// Put every point through the convergence gate (docs/stability.md, "The convergence
    /// gate"): shooting from its end, the spread of its record's halves and, for a stationary
    /// aperiodic record, λ1 and λ2; a point that is not settled has its transient doubled
    /// up to --gate-cap. Columns gated_label, convergence, modulus_max and gate_extensions of
    /// summary.csv.
    #[arg(long)]
    pub gate: bool,
    /// The cap on the transient of the gate's extension, in forcing periods (also its
    /// horizon).
    #[arg(long = "gate-cap", default_value_t = 3000, value_parser = crate::config::parse_whole::<u64>)]
    pub gate_cap: u64,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/sweep")]
    pub out: PathBuf,
}

/// Columns of sweep.csv after the first, which is named after the swept parameter.
pub const SWEEP_COLUMNS: &str = "t,phase,x1,v1,x2,v2";
/// Columns of summary.csv after the first, which is named after the swept parameter.
pub const SUMMARY_COLUMNS: &str = "impacts_per_period,p,n,label,mismatch,ordinate_min,ordinate_max,start_x1,start_v1,start_x2,start_v2,transient_used,class,lambda1,lambda2,lambda3,lambda4,lambda1_bound,zero_one_k,gated_label,convergence,modulus_max,gate_extensions";

/// Version of the point journal's format: 2 since a failed point keeps its typed error.
/// A journal of another version is refused by `--resume` as a different specification.
pub const JOURNAL_FORMAT: u32 = 2;

/// Names of the columns of a section row, in order.
pub const COLUMNS: [&str; 6] = ["t", "phase", "x1", "v1", "x2", "v2"];

/// Column index in a section row [t, phase, x1, v1, x2, v2] of an ordinate name.
pub fn ordinate_index(name: &str) -> Result<usize> {
    COLUMNS
        .iter()
        .position(|c| *c == name)
        .ok_or_else(|| anyhow!("unknown ordinate `{name}`; known: v1, x1, x2, v2, phase, t"))
}

/// One direction of a sweep, ready to run.
pub struct Plan {
    /// The sweep of this direction.
    pub spec: SweepSpec,
    /// Its output folder.
    pub dir: PathBuf,
    /// `independent`, `up` or `down`.
    pub label: &'static str,
}

/// Builds the sweep specification(s) from the options.
pub fn plans(args: &SweepArgs) -> Result<(Vec<Plan>, crate::config::Resolved)> {
    let param = Param::parse(&args.param)?;
    let points = args.points;
    let given = OptionsGiven {
        swept: Some(param),
        zero_one: args.zero_one,
        lyapunov_spectrum: Some(args.lyapunov_spectrum),
        spectrum_error_control: args.spectrum_error_control.is_some(),
        points: Some(points),
        blocks: args.blocks,
        ..OptionsGiven::default()
    };
    let resolved = resolve_with(&args.model, &args.run, given)?;
    let blocks = args.blocks.unwrap_or(DEFAULT_BLOCKS);
    ordinate_index(&args.ordinate)?;
    let (lo, hi) = (args.from.min(args.to), args.from.max(args.to));
    let make = |from: f64, to: f64, mode: SweepMode| SweepSpec {
        base: resolved.spec,
        param,
        from,
        to,
        points,
        mode,
        blocks,
        analyses: wheelrail::analysis::sweep::PointAnalyses {
            lyapunov_spectrum: args.lyapunov_spectrum,
            spectrum_error_control: args.spectrum_error_control,
            zero_one: args.zero_one,
            convergence_gate: args
                .gate
                .then_some(wheelrail::analysis::gate_run::GateOptions {
                    cap: args.gate_cap,
                    ..Default::default()
                }),
        },
    };
    let out = &args.out;
    let plans = match args.follow.as_deref() {
        None => vec![Plan {
            spec: make(args.from, args.to, SweepMode::Independent),
            dir: out.clone(),
            label: "independent",
        }],
        Some("up") => vec![Plan {
            spec: make(lo, hi, SweepMode::Follow),
            dir: out.clone(),
            label: "up",
        }],
        Some("down") => vec![Plan {
            spec: make(hi, lo, SweepMode::Follow),
            dir: out.clone(),
            label: "down",
        }],
        Some("both") => vec![
            Plan {
                spec: make(lo, hi, SweepMode::Follow),
                dir: out.join("up"),
                label: "up",
            },
            Plan {
                spec: make(hi, lo, SweepMode::Follow),
                dir: out.join("down"),
                label: "down",
            },
        ],
        Some(other) => bail!("unknown --follow `{other}`; known: up, down, both"),
    };
    for p in &plans {
        p.spec.validate()?;
    }
    // Both directions share the ends: one pilot pair is enough.
    if let Some(p) = plans.first() {
        p.spec.check_step_budget()?;
    }
    Ok((plans, resolved))
}

fn journal_dir(dir: &Path) -> PathBuf {
    dir.join("points")
}

/// Checks that a journalled point is point `i` of `values`.
fn check_point(values: &[f64], i: usize, r: &PointResult) -> Result<()> {
    if r.index != i {
        bail!("it holds point {} instead of {i}", r.index);
    }
    if r.value.to_bits() != values[i].to_bits() {
        bail!(
            "it holds the value {} for point {i}, but the sweep has {} there",
            r.value,
            values[i]
        );
    }
    Ok(())
}

/// The `spec.json` of a plan's journal.
pub fn journal_spec(plan: &Plan) -> serde_json::Value {
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "journal_format": JOURNAL_FORMAT,
        "spec": plan.spec,
        "points": plan.spec.points,
    })
}

/// Reads the finished points journalled in `dir` by a sweep of `plan`'s specification
/// (for `wheelrail merge`).
pub fn read_points(dir: &Path, plan: &Plan) -> Result<Vec<Option<PointResult>>> {
    let values = plan.spec.values();
    crate::journal::read(
        &journal_dir(dir),
        &journal_spec(plan),
        values.len(),
        "sweep",
        &|i, r| check_point(&values, i, r),
    )
}

/// Runs one planned direction: journal, compute, assemble. Returns the points.
pub fn run_plan(
    plan: &Plan,
    resume: bool,
    ordinate: usize,
    progress: &ProgressBar,
) -> Result<Vec<PointResult>> {
    Ok(run_plan_counted(plan, resume, ordinate, progress)?.0)
}

/// [`run_plan`], also returning how many points were reused from the journal. When
/// resuming, says so on stderr.
pub fn run_plan_counted(
    plan: &Plan,
    resume: bool,
    ordinate: usize,
    progress: &ProgressBar,
) -> Result<(Vec<PointResult>, usize)> {
    let (results, reused) = compute_plan(plan, Shard::WHOLE, resume, progress)?;
    write_results(&plan.dir, plan.spec.param, &results, ordinate)?;
    Ok((results, reused))
}

/// Computes the points of `plan` that `shard` owns, journalled in `plan.dir` (reusing the
/// journal when resuming, and saying so on stderr); returns them with the count reused.
pub fn compute_plan(
    plan: &Plan,
    shard: Shard,
    resume: bool,
    progress: &ProgressBar,
) -> Result<(Vec<PointResult>, usize)> {
    prepare_dir(&plan.dir)?;
    let values = plan.spec.values();
    let (journal, done) = Journal::open(
        &journal_dir(&plan.dir),
        &journal_spec(plan),
        values.len(),
        resume,
        "sweep",
        &|i, r: &PointResult| check_point(&values, i, r),
    )?;
    let reused = done.iter().filter(|d| d.is_some()).count();
    if resume {
        progress.suspend(|| {
            eprintln!(
                "resuming `{}`: reused {reused} of {} points from the journal, computing {}",
                plan.dir.display(),
                done.len(),
                done.len() - reused
            )
        });
    }
    progress.inc(reused as u64);
    let on_point = |r: &PointResult| {
        journal.record(r.index, r);
        progress.inc(1);
    };
    let results = run_sweep_shard(&plan.spec, shard, &done, &on_point, &|| false)
        .expect("a sweep that is never cancelled finishes");
    journal.finish()?;
    Ok((results, reused))
}

/// Writes sweep.csv and summary.csv for `results`.
/// The class and optional stability columns of a summary row: class, lambda1..lambda4,
/// lambda1_bound, zero_one_k (empty where not computed).
fn stability_columns(d: &wheelrail::analysis::sweep::PointData) -> String {
    let class = d.class.map_or(String::new(), |c| c.name());
    let mut cells = vec![class];
    let st = d.stability.as_ref();
    let exps = st.and_then(|s| s.exponents.clone()).unwrap_or_default();
    for i in 0..4 {
        cells.push(exps.get(i).map_or(String::new(), |v| v.to_string()));
    }
    cells.push(
        st.and_then(|s| s.lambda1)
            .map_or(String::new(), |e| e.bound().to_string()),
    );
    cells.push(
        st.and_then(|s| s.zero_one)
            .map_or(String::new(), |k| k.to_string()),
    );
    match &d.gate {
        Some(g) => {
            cells.push(g.verdict.label());
            cells.push(g.verdict.state().to_string());
            cells.push(g.verdict.modulus().map_or(String::new(), |m| m.to_string()));
            cells.push(g.extensions.to_string());
        }
        None => cells.extend([String::new(), String::new(), String::new(), String::new()]),
    }
    cells.join(",")
}

/// Writes sweep.csv and summary.csv for `results`, their first column named after `param`.
pub fn write_results(
    dir: &Path,
    param: Param,
    results: &[PointResult],
    ordinate: usize,
) -> Result<()> {
    write_atomic(&dir.join("sweep.csv"), |w| {
        writeln!(w, "{param},{SWEEP_COLUMNS}")?;
        for r in results {
            if let Ok(d) = &r.outcome {
                for p in &d.section {
                    write_row(
                        w,
                        &[
                            r.value, p.t, p.phase, p.state[0], p.state[1], p.state[2], p.state[3],
                        ],
                    )?;
                }
            }
        }
        Ok(())
    })?;
    write_atomic(&dir.join("summary.csv"), |w| {
        writeln!(w, "{param},{SUMMARY_COLUMNS}")?;
        for r in results {
            let s = r.start;
            match &r.outcome {
                Ok(d) => {
                    let per = d.periodicity;
                    let ord: Vec<f64> = d.section.iter().map(|p| p.row()[ordinate]).collect();
                    let (lo, hi) = ord
                        .iter()
                        .fold((f64::NAN, f64::NAN), |(a, b), &v| (a.min(v), b.max(v)));
                    write!(
                        w,
                        "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                        r.value,
                        per.impacts_per_period,
                        per.p,
                        per.n,
                        per.label.name(),
                        per.mismatch.map_or(String::new(), |m| m.to_string()),
                        if lo.is_nan() {
                            String::new()
                        } else {
                            lo.to_string()
                        },
                        if hi.is_nan() {
                            String::new()
                        } else {
                            hi.to_string()
                        },
                        s[0],
                        s[1],
                        s[2],
                        s[3],
                        d.transient_used
                    )?;
                    writeln!(w, ",{}", stability_columns(d))?;
                }
                Err(_) => writeln!(
                    w,
                    "{},,0,0,failed,,,,{},{},{},{},,failed,,,,,,,failed,,,",
                    r.value, s[0], s[1], s[2], s[3]
                )?,
            }
        }
        Ok(())
    })
}

/// Ranges of consecutive values with the same q, for the printed summary.
pub fn regimes(results: &[PointResult]) -> Vec<(f64, f64, String)> {
    wheelrail::analysis::sweep::regimes(results)
        .iter()
        .map(|r| (r.from, r.to, r.label.name()))
        .collect()
}

/// The run.json of one direction of a sweep: the specification, the timings, the counts,
/// the points reused from the journal, the settling evidence, the failures with their
/// errors and the regimes.
#[allow(clippy::too_many_arguments)]
pub fn run_record(
    plan: &Plan,
    results: &[PointResult],
    reused: usize,
    preset: &str,
    ordinate: &str,
    threads: usize,
    elapsed: f64,
) -> serde_json::Value {
    let c = counts(results);
    let evidence = settling(results);
    json!({
        "tool": "wheelrail",
        "version": env!("CARGO_PKG_VERSION"),
        "command": "sweep",
        "direction": plan.label,
        "preset": preset,
        "sweep": plan.spec,
        "ordinate": ordinate,
        "threads": threads,
        "elapsed_s": elapsed,
        "points_periodic": c.periodic,
        "points_aperiodic": c.aperiodic,
        "points_failed": c.failed,
        "points_reused": reused,
        "settling": evidence,
        "gate": wheelrail::analysis::sweep::gate_counts(results),
        "looks_unsettled": evidence.looks_unsettled(),
        "transient_periods_used": results.iter().filter_map(|r| r.outcome.as_ref().ok().map(|d| d.transient_used)).sum::<u64>(),
        "failures": results.iter().filter_map(|r| r.outcome.as_ref().err().map(|e| json!({"value": r.value, "error": e}))).collect::<Vec<_>>(),
        "regimes": regimes(results).iter().map(|(a, b, q)| json!({"from": a, "to": b, "q": q})).collect::<Vec<_>>(),
        "files": ["sweep.csv", "summary.csv", "run.json", "points/"],
    })
}

/// Continuation blocks of a sweep when `--blocks` is not given.
pub const DEFAULT_BLOCKS: usize = 8;

/// The library's worker pool (all cores when `None`), and its size.
pub fn worker_pool(threads: Option<usize>) -> Result<(rayon::ThreadPool, usize)> {
    let threads = threads.map(|n| i64::try_from(n).unwrap_or(i64::MAX));
    Ok(wheelrail::analysis::pool::worker_pool(threads)?)
}

/// A progress bar over `total` items called `unit`; it draws only on a terminal.
pub fn progress_bar(total: usize, unit: &str) -> ProgressBar {
    let progress = ProgressBar::new(total as u64);
    progress.set_style(
        ProgressStyle::with_template(&format!(
            "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {unit}, eta {{eta}}"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let command = std::env::args().nth(1).unwrap_or_default();
    crate::progress::heartbeat(&progress, &format!("wheelrail {command}"), unit);
    progress
}

/// The counts of one direction's points.
struct Counts {
    periodic: usize,
    aperiodic: usize,
    failed: usize,
}

fn counts(results: &[PointResult]) -> Counts {
    let failed = results.iter().filter(|r| r.outcome.is_err()).count();
    let periodic = results
        .iter()
        .filter(|r| matches!(&r.outcome, Ok(d) if d.periodicity.label == MotionLabel::Periodic))
        .count();
    Counts {
        periodic,
        aperiodic: results.len() - periodic - failed,
        failed,
    }
}

/// The evidence that the transient was too short (see [`SettlingEvidence`]).
pub fn settling(results: &[PointResult]) -> SettlingEvidence {
    SettlingEvidence::of(
        results
            .iter()
            .filter_map(|r| r.outcome.as_ref().ok().map(|d| &d.periodicity)),
    )
}

/// Runs the command.
pub fn run(args: &SweepArgs) -> Result<()> {
    let (plans, resolved) = plans(args)?;
    let ordinate = ordinate_index(&args.ordinate)?;
    let (pool, threads) = worker_pool(args.threads)?;
    let total: usize = plans.iter().map(|p| p.spec.points).sum();
    let progress = progress_bar(total, "points");
    eprintln!(
        "wheelrail sweep: {} from {} to {} ({} points, {}), {} threads, out {}",
        args.param,
        num(args.from),
        num(args.to),
        args.points,
        args.follow
            .as_deref()
            .map_or("independent runs".to_string(), |f| format!(
                "continuation {f}, {} blocks",
                args.blocks.unwrap_or(DEFAULT_BLOCKS)
            )),
        threads,
        args.out.display()
    );
    if let Some(text) = &args.shard {
        return crate::shard::run_sweep_shard(args, &plans, text, &pool, &progress);
    }
    let started = Instant::now();
    let mut all = Vec::new();
    for plan in &plans {
        let (results, reused) =
            pool.install(|| run_plan_counted(plan, args.resume, ordinate, &progress))?;
        all.push((plan, results, reused));
    }
    progress.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    write_outputs(args, &resolved, &all, threads, elapsed)
}

/// Writes what follows the computation of a sweep (run.json, hysteresis.csv, the figures)
/// and prints the summary; `wheelrail merge` calls it for the assembled shards.
pub fn write_outputs(
    args: &SweepArgs,
    resolved: &crate::config::Resolved,
    all: &[(&Plan, Vec<PointResult>, usize)],
    threads: usize,
    elapsed: f64,
) -> Result<()> {
    let ordinate = ordinate_index(&args.ordinate)?;
    // Every file first, then the summary, so that a closed pipe cannot cut the work short.
    let mut figures = Vec::new();
    for (plan, results, reused) in all {
        let record = run_record(
            plan,
            results,
            *reused,
            &resolved.preset,
            &args.ordinate,
            threads,
            elapsed,
        );
        write_json(&plan.dir.join("run.json"), &record)?;
        if args.plot {
            figures.push(crate::figures::bifurcation_from_results(
                &plan.dir.join("bifurcation"),
                &[(plan.label, results.as_slice())],
                &args.param,
                &args.ordinate,
                ordinate,
            )?);
        }
    }
    if all.len() == 2 {
        let (up, down) = (&all[0].1, &all[1].1);
        crate::figures::write_hysteresis(
            &args.out.join("hysteresis.csv"),
            all[0].0.spec.param,
            up,
            down,
        )?;
        if args.plot {
            let w = crate::figures::up_down_bifurcation(
                &args.out.join("bifurcation"),
                &crate::figures::UpDownDiagram {
                    up,
                    down,
                    param: &args.param,
                    ordinate: (&args.ordinate, ordinate),
                    secondary: None,
                    branches: &[],
                    title: "Bifurcation diagram",
                },
                crate::figures::Style::default(),
            )?;
            match w {
                Some(w) => figures.push(w),
                None => warn("no up/down diagram: every point failed"),
            }
        }
    }
    for (plan, results, _) in all {
        let c = counts(results);
        println!(
            "{} sweep ({}): {} periodic, {} aperiodic, {} failed; wrote {}/{{sweep.csv, summary.csv, run.json}}",
            args.param,
            plan.label,
            c.periodic,
            c.aperiodic,
            c.failed,
            plan.dir.display()
        );
        for (a, b, q) in regimes(results) {
            println!("  {a:>12.6} … {b:<12.6} {q}");
        }
        if let Some(g) = wheelrail::analysis::sweep::gate_counts(results) {
            println!(
                "  convergence gate: {} confirmed, {} converging (relabelled near misses), {} \
                 approaching, {} unconfirmed, {} aperiodic not settled, {} stationary",
                g.confirmed,
                g.converging,
                g.approaching,
                g.unconfirmed,
                g.not_settled,
                g.stationary
            );
        }
        let evidence = settling(results);
        if evidence.looks_unsettled() {
            warn(format!(
                "{} of {} points are aperiodic ({} of them narrowly, within {:e} times the \
                 periodicity tolerance): the transient of {} periods may be too short for the \
                 motion to settle (this system has long, even chaotic, transients); rerun with \
                 a longer `--transient` and compare",
                evidence.aperiodic,
                evidence.points,
                evidence.near_misses,
                NEAR_MISS_FACTOR,
                plan.spec.base.transient_periods
            ));
        }
    }
    for w in &figures {
        println!("  drew {} and {}", w.png.display(), w.svg.display());
    }
    println!("finished in {elapsed:.1} s");
    Ok(())
}
