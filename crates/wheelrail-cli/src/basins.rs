//! `wheelrail basins`: basins of attraction on a grid of initial states, with the
//! attractors identified from the runs (and refined by shooting), in parallel, resumable and
//! shardable like `map`.

use crate::config::{ModelArgs, RunArgs, resolve_with};
use crate::output::{prepare_dir, write_atomic, write_json};
use crate::sweep::{progress_bar, worker_pool};
use anyhow::{Context, Result, anyhow, bail};
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::analysis::basins::{
    AttractorKind, BasinChunk, BasinLabel, BasinResult, BasinSpec, MatchOptions, STATE_NAMES,
    StateAxis, run_basins, write_fractions_csv,
};
use wheelrail::analysis::map2d::{Axis, LyapunovPlan, LyapunovWhen};
use wheelrail::analysis::shard::Shard;
use wheelrail::options::OptionsGiven;
use wheelrail::stability::stability_map_options;
use wheelrail_plot::heatmap::{
    CATEGORY_PALETTE, Category, FAILED_COLOR, HeatMap, NOT_SETTLED_COLOR, Overlay,
    UNCLASSIFIED_COLOR, heat_map,
};
use wheelrail_plot::{Axes, FigureSize};

/// Options of `wheelrail basins`.
#[derive(Debug, Clone, clap::Args)]
pub struct BasinsArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Horizontal axis COORD:FROM:TO:POINTS, COORD one of x1, v1, x2, v2 (the other two
    /// coordinates stay at their --initial values).
    #[arg(long, value_name = "COORD:FROM:TO:N", allow_hyphen_values = true)]
    pub x: String,
    /// Vertical axis COORD:FROM:TO:POINTS.
    #[arg(long, value_name = "COORD:FROM:TO:N", allow_hyphen_values = true)]
    pub y: String,
    /// Forcing phase ωt + τ (rad) of the initial states and of the section the attractors
    /// are matched on [default: τ, i.e. t = 0].
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    pub phase: Option<f64>,
    /// Points per chunk [default: one row].
    #[arg(long, value_name = "N", value_parser = crate::config::parse_whole::<usize>)]
    pub chunk: Option<usize>,
    /// λ1 where the periodicity test finds no period (`aperiodic`, the default when given),
    /// to tell quasi-periodic, chaotic and not-settled runs apart; or `always`.
    #[arg(long, value_name = "WHEN", num_args = 0..=1, default_missing_value = "aperiodic")]
    pub lyapunov: Option<String>,
    /// Forcing periods λ1 is averaged over [default: 200].
    #[arg(long = "lyapunov-periods", value_name = "N", value_parser = crate::config::parse_whole::<u64>)]
    pub lyapunov_periods: Option<u64>,
    /// Relative distance within which two runs' section points are the same attractor
    /// [default: 1e-3].
    #[arg(long = "match-tol", allow_hyphen_values = true)]
    pub match_tol: Option<f64>,
    /// Do not refine the periodic attractors by shooting.
    #[arg(long = "no-refine")]
    pub no_refine: bool,
    /// Worker threads [default: all cores].
    #[arg(long, value_parser = crate::config::parse_whole::<usize>)]
    pub threads: Option<usize>,
    /// Reuse the journalled chunks and compute only the others.
    #[arg(long)]
    pub resume: bool,
    /// Run only shard I of N, into DIR/shard-I-of-N; `wheelrail merge DIR` then writes the
    /// basins.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Also draw the basins (basins.png and basins.svg).
    #[arg(long)]
    pub plot: bool,
    /// Run the grid at each value of a parameter NAME:FROM:TO:N, each into DIR/NAME-KKK,
    /// and write how the basin fractions change in DIR/fractions.csv.
    #[arg(long, value_name = "NAME:FROM:TO:N", allow_hyphen_values = true)]
    pub along: Option<String>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/basins")]
    pub out: PathBuf,
}

/// The grid's specification from the options, and the preset name.
pub fn spec_of(args: &BasinsArgs) -> Result<(BasinSpec, String)> {
    let along = args
        .along
        .as_deref()
        .map(Axis::parse)
        .transpose()
        .context("--along")?;
    let given = OptionsGiven {
        swept: along.as_ref().map(|a| a.param),
        along: along.as_ref().map(|a| (a.from, a.to, a.points)),
        ..OptionsGiven::default()
    };
    let resolved = resolve_with(&args.model, &args.run, given)?;
    let x = StateAxis::parse(&args.x, &STATE_NAMES).context("--x")?;
    let y = StateAxis::parse(&args.y, &STATE_NAMES).context("--y")?;
    let when = match args.lyapunov.as_deref() {
        None => LyapunovWhen::Never,
        Some("aperiodic") => LyapunovWhen::Aperiodic,
        Some("always") => LyapunovWhen::Always,
        Some(other) => bail!("unknown --lyapunov `{other}`; known: aperiodic, always"),
    };
    if args.chunk == Some(0) {
        bail!("invalid value 0 for `chunk`: must be >= 1");
    }
    let spec = BasinSpec {
        base: resolved.spec,
        x,
        y,
        phase: args.phase.unwrap_or(resolved.spec.params.tau),
        chunk: args.chunk.unwrap_or(0),
        lyapunov: LyapunovPlan {
            when,
            periods: args
                .lyapunov_periods
                .unwrap_or(LyapunovPlan::default().periods),
            ..LyapunovPlan::default()
        },
        matching: MatchOptions {
            tol: args.match_tol.unwrap_or(MatchOptions::default().tol),
        },
        refine: !args.no_refine,
    };
    spec.validate()?;
    spec.check_step_budget()?;
    Ok((spec, resolved.preset))
}

/// The `spec.json` of a basin grid's journal.
pub fn journal_spec(spec: &BasinSpec) -> serde_json::Value {
    serde_json::json!({
        "version": env!("CARGO_PKG_VERSION"),
        "basins": spec,
        "chunks": spec.chunks().len(),
    })
}

fn check_chunk(spec: &BasinSpec) -> impl Fn(usize, &BasinChunk) -> Result<(), String> + '_ {
    let ranges = spec.chunks();
    move |k, c| {
        crate::journal::check_chunk_points(
            k,
            c.index,
            c.points.iter().map(|p| p.index),
            &ranges[k],
            "grid",
        )
    }
}

/// Reads the chunks journalled in `dir/chunks` (for `wheelrail merge`).
pub fn read_chunks(dir: &Path, spec: &BasinSpec) -> Result<Vec<Option<BasinChunk>>> {
    Ok(crate::journal::read(
        &dir.join("chunks"),
        &journal_spec(spec),
        spec.chunks().len(),
        "basins",
        &check_chunk(spec),
    )?)
}

/// Runs the command.
pub fn run(args: &BasinsArgs) -> Result<()> {
    let (spec, preset) = spec_of(args)?;
    let Some(along) = &args.along else {
        return run_grid(args, &spec, &preset, &args.out).map(|_| ());
    };
    if args.shard.is_some() {
        bail!("--shard cannot be combined with --along: shard each value's grid on its own");
    }
    let axis = Axis::parse(along).context("--along")?;
    let mut grids = Vec::new();
    for (k, value) in axis.values().into_iter().enumerate() {
        let mut at = spec;
        at.base.params.set(axis.param, value)?;
        at.validate()?;
        let out = args.out.join(format!("{}-{k:03}", axis.param.name()));
        println!("{} = {value}:", axis.param.name());
        let result = run_grid(args, &at, &preset, &out)?
            .expect("a grid run without --shard assembles its result");
        grids.push((value, result));
    }
    let path = args.out.join("fractions.csv");
    let table: Vec<(f64, &BasinResult)> = grids.iter().map(|(v, r)| (*v, r)).collect();
    write_atomic(&path, |w| Ok(write_fractions_csv(axis.param, &table, w)?))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Runs one basin grid into `out` (or its shard folder); returns the assembled result
/// unless only a shard ran.
fn run_grid(
    args: &BasinsArgs,
    spec: &BasinSpec,
    preset: &str,
    out: &Path,
) -> Result<Option<BasinResult>> {
    let shard = args.shard.as_deref().map(crate::shard::parse).transpose()?;
    let dir = match shard {
        Some(s) => crate::shard::folder(out, s),
        None => out.to_path_buf(),
    };
    let shard = shard.unwrap_or(Shard::WHOLE);
    let (pool, threads) = worker_pool(args.threads)?;
    prepare_dir(&dir)?;
    let ranges = spec.chunks();
    let owned = shard.units(ranges.len());
    let owned_points: usize = owned.iter().map(|k| ranges[*k].len()).sum();
    eprintln!(
        "wheelrail basins: {} × {} = {} initial states at phase {}, {} chunks{}, {threads} \
         threads, out {}",
        spec.x.points,
        spec.y.points,
        spec.len(),
        spec.phase,
        ranges.len(),
        if shard == Shard::WHOLE {
            String::new()
        } else {
            format!(", shard {} with {} chunks", shard.label(), owned.len())
        },
        dir.display()
    );
    if shard != Shard::WHOLE {
        crate::shard::write_manifest(&dir, "basins", shard, false, 0.0, threads)?;
    }
    let (journal, done) = crate::journal::open(
        &dir.join("chunks"),
        &journal_spec(spec),
        ranges.len(),
        args.resume,
        "basins",
        &check_chunk(spec),
    )?;
    let reused = owned.iter().filter(|k| done[**k].is_some()).count();
    let progress = progress_bar(owned_points, "initial states");
    if args.resume {
        progress.suspend(|| {
            eprintln!(
                "resuming `{}`: reused {reused} of {} chunks from the journal, computing {}",
                dir.display(),
                owned.len(),
                owned.len() - reused
            )
        });
    }
    progress.inc(
        owned
            .iter()
            .filter(|k| done[**k].is_some())
            .map(|k| ranges[*k].len() as u64)
            .sum(),
    );
    let started = Instant::now();
    let on_chunk = |k: usize, c: &BasinChunk| {
        journal.record(k, c);
        progress.inc(c.points.len() as u64);
    };
    let chunks = pool
        .install(|| run_basins(spec, shard, &done, &on_chunk, &|| false))
        .map_err(|e| anyhow!("{e}"))?;
    journal.finish()?;
    progress.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    if shard != Shard::WHOLE {
        crate::shard::write_manifest(&dir, "basins", shard, true, elapsed, threads)?;
        println!(
            "{}",
            crate::shard::done_message("basins", &dir, shard, owned_points, "initial states")
        );
        return Ok(None);
    }
    let result = BasinResult::assemble(spec, chunks, &stability_map_options())?;
    let execution = serde_json::json!({
        "threads": threads,
        "elapsed_s": elapsed,
        "chunks_reused": reused,
        "shards": 1,
    });
    write_outputs(args, out, spec, preset, &result, execution)?;
    Ok(Some(result))
}

/// Writes basins.csv, attractors.json (with `execution`) and the figure, and prints the
/// attractors with their basin fractions.
pub fn write_outputs(
    args: &BasinsArgs,
    out: &Path,
    spec: &BasinSpec,
    preset: &str,
    result: &BasinResult,
    execution: serde_json::Value,
) -> Result<()> {
    prepare_dir(out)?;
    write_atomic(&out.join("basins.csv"), |w| Ok(result.write_csv(spec, w)?))?;
    let mut record = serde_json::to_value(result.record(spec, Some(preset)))?;
    record["execution"] = execution;
    write_json(&out.join("attractors.json"), &record)?;
    let figure = if args.plot {
        Some(plot(&out.join("basins"), spec, result)?)
    } else {
        None
    };
    let b = &result.basins;
    println!(
        "basins over ({}, {}) at phase {}: {} attractors; wrote {}/{{basins.csv, attractors.json}}",
        STATE_NAMES[spec.x.coord],
        STATE_NAMES[spec.y.coord],
        spec.phase,
        b.attractors.len(),
        out.display()
    );
    for a in &b.attractors {
        let refined = match (&a.orbit, &a.refine_error) {
            (Some(o), _) => format!(
                ", refined: q = {}, {}, |μ|max = {:.6}",
                o.q,
                if o.stable { "stable" } else { "unstable" },
                o.multipliers.first().map_or(f64::NAN, |m| m.modulus)
            ),
            (None, Some(e)) => format!(", refinement failed: {e}"),
            (None, None) => String::new(),
        };
        println!(
            "  A{} {:<14} {:>8} points ({:.2} %){refined}",
            a.id,
            a.kind.name(),
            a.basin_points,
            100.0 * a.fraction
        );
    }
    for (name, n) in [
        ("not settled", b.not_settled),
        ("unclassified", b.unclassified),
        ("failed", b.failed),
    ] {
        if n > 0 {
            println!(
                "  {name:<17} {n:>8} points ({:.2} %)",
                100.0 * n as f64 / result.points.len().max(1) as f64
            );
        }
    }
    if let Some(w) = figure {
        println!("  drew {} and {}", w.png.display(), w.svg.display());
    }
    Ok(())
}

/// Draws the basins at `stem`: one colour per attractor, its section points marked.
pub fn plot(
    stem: &Path,
    spec: &BasinSpec,
    result: &BasinResult,
) -> Result<wheelrail_plot::Written> {
    let b = &result.basins;
    let mut categories: Vec<Category> = b
        .attractors
        .iter()
        .map(|a| Category {
            label: format!("A{}: {}", a.id, a.kind.name()),
            color: CATEGORY_PALETTE[(a.id - 1) % CATEGORY_PALETTE.len()],
        })
        .collect();
    let extra = [
        (
            BasinLabel::NotSettled,
            "not settled",
            NOT_SETTLED_COLOR,
            b.not_settled,
        ),
        (
            BasinLabel::Unclassified,
            "unclassified",
            UNCLASSIFIED_COLOR,
            b.unclassified,
        ),
        (BasinLabel::Failed, "failed", FAILED_COLOR, b.failed),
    ];
    let mut extra_index = Vec::new();
    for (label, name, color, count) in extra {
        if count > 0 {
            extra_index.push((label, categories.len()));
            categories.push(Category {
                label: name.into(),
                color,
            });
        }
    }
    let cells = b
        .labels
        .iter()
        .map(|l| match l {
            BasinLabel::Attractor { id } => Some(id - 1),
            other => extra_index
                .iter()
                .find(|(k, _)| k == other)
                .map(|(_, i)| *i),
        })
        .collect();
    let (cx, cy) = (spec.x.coord, spec.y.coord);
    // The attractors' stroboscopic points, projected on the grid's two coordinates.
    let overlays: Vec<Overlay> = b
        .attractors
        .iter()
        .filter(|a| matches!(a.kind, AttractorKind::Periodic { .. }))
        .enumerate()
        .map(|(k, a)| Overlay {
            label: if k == 0 {
                "attractor points".into()
            } else {
                String::new()
            },
            color: CATEGORY_PALETTE[(a.id - 1) % CATEGORY_PALETTE.len()],
            markers: true,
            x: a.cycle.iter().map(|p| p[cx]).collect(),
            y: a.cycle.iter().map(|p| p[cy]).collect(),
        })
        .collect();
    let map = HeatMap {
        x: spec.x.values(),
        y: spec.y.values(),
        cells,
        categories,
    };
    let fixed: Vec<String> = (0..4)
        .filter(|c| *c != cx && *c != cy)
        .map(|c| format!("{} = {}", STATE_NAMES[c], spec.base.initial[c]))
        .collect();
    let title = format!(
        "Basins at phase {} ({})",
        wheelrail::error::format_number(spec.phase),
        fixed.join(", ")
    );
    let label = |c: usize| ["x₁", "x₁′", "x₂", "x₂′"][c].to_string();
    let axes = Axes::new(title, label(cx), label(cy));
    Ok(heat_map(
        stem,
        &map,
        &overlays,
        &axes,
        FigureSize::new(1100, 900),
    )?)
}
