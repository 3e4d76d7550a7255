//! `--shard I/N`: one deterministic slice of a sweep, map or basin grid, for one task of a
//! cluster array job. A shard writes its journal, and a manifest `shard.json`, into
//! `DIR/shard-I-of-N` (DIR the run's `--out`); `wheelrail merge DIR` assembles the shards
//! into the files the unsharded run writes.
//!
//! The manifest records the command line (without `--shard` and `--resume`) and the
//! folder it ran in, so that merge can rebuild the run's specification exactly and check
//! every shard against it.

use crate::output::{prepare_dir, write_json};
use crate::sweep::{Plan, SweepArgs, compute_plan};
use anyhow::{Context, Result, anyhow};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::analysis::shard::Shard;

/// The manifest file of a shard folder.
pub const MANIFEST: &str = "shard.json";

/// What a shard folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `wheelrail`.
    pub tool: String,
    /// The version that wrote it.
    pub version: String,
    /// `sweep`, `map` or `basins`.
    pub command: String,
    /// The command's options, without `--shard` and `--resume`.
    pub args: Vec<String>,
    /// The folder the command ran in (relative paths in `args` are relative to it).
    pub cwd: PathBuf,
    /// Which shard.
    pub shard: Shard,
    /// Whether every unit of the shard is journalled.
    pub complete: bool,
    /// Seconds the shard computed for.
    pub elapsed_s: f64,
    /// Worker threads.
    pub threads: usize,
}

/// Parses `--shard`.
pub fn parse(text: &str) -> Result<Shard> {
    Ok(Shard::parse(text)?)
}

/// The folder of `shard` under `out`: `shard-I-of-N`, zero-padded to N's width so that
/// the folders sort in shard order.
pub fn folder(out: &Path, shard: Shard) -> PathBuf {
    let width = shard.count.to_string().len().max(3);
    out.join(format!(
        "shard-{:0width$}-of-{:0width$}",
        shard.index, shard.count
    ))
}

/// The current command's options after the subcommand, without those that do not change
/// the result: `--shard` and `--threads` (with their values) and `--resume`. Shards may
/// then run on nodes of different sizes.
pub fn replay_args() -> Vec<String> {
    let mut out = Vec::new();
    let mut args = std::env::args().skip(2);
    while let Some(a) = args.next() {
        if a == "--shard" || a == "--threads" {
            args.next();
        } else if a.starts_with("--shard=") || a.starts_with("--threads=") || a == "--resume" {
            continue;
        } else {
            out.push(a);
        }
    }
    out
}

/// Writes the manifest of `shard` in `dir`.
pub fn write_manifest(
    dir: &Path,
    command: &str,
    shard: Shard,
    complete: bool,
    elapsed_s: f64,
    threads: usize,
) -> Result<()> {
    let manifest = Manifest {
        tool: "wheelrail".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        command: command.into(),
        args: replay_args(),
        cwd: std::env::current_dir().context("cannot read the current folder")?,
        shard,
        complete,
        elapsed_s,
        threads,
    };
    write_json(&dir.join(MANIFEST), &serde_json::to_value(&manifest)?)
}

/// Reads the manifest of the shard folder `dir`.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read `{}`", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("`{}` is not a shard manifest", path.display()))
}

/// The message printed when a shard is done.
pub fn done_message(command: &str, dir: &Path, shard: Shard, units: usize, what: &str) -> String {
    format!(
        "{command} shard {}: {units} {what} journalled in {}; when every shard is done, run \
         `wheelrail merge {}`",
        shard.label(),
        dir.display(),
        dir.parent()
            .map_or_else(|| ".".into(), |p| p.display().to_string())
    )
}

/// `wheelrail sweep --shard I/N`: computes the shard's blocks of every planned direction,
/// journalled under `DIR/shard-I-of-N` (with `up/` and `down/` for `--follow both`).
pub fn run_sweep_shard(
    args: &SweepArgs,
    plans: &[Plan],
    text: &str,
    pool: &rayon::ThreadPool,
    progress: &ProgressBar,
) -> Result<()> {
    let shard = parse(text)?;
    let root = folder(&args.out, shard);
    prepare_dir(&root)?;
    let threads = pool.current_num_threads();
    write_manifest(&root, "sweep", shard, false, 0.0, threads)?;
    let owned: usize = plans
        .iter()
        .flat_map(|p| p.spec.blocks().into_iter().enumerate())
        .filter(|(k, _)| shard.owns(*k))
        .map(|(_, r)| r.len())
        .sum();
    progress.set_length(owned as u64);
    let started = Instant::now();
    let mut computed = 0;
    for plan in plans {
        let rel = plan
            .dir
            .strip_prefix(&args.out)
            .map_err(|_| anyhow!("internal error: a sweep folder outside --out"))?;
        let shard_plan = Plan {
            spec: plan.spec,
            dir: root.join(rel),
            label: plan.label,
        };
        let (results, _) =
            pool.install(|| compute_plan(&shard_plan, shard, args.resume, progress))?;
        computed += results.len();
    }
    progress.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    write_manifest(&root, "sweep", shard, true, elapsed, threads)?;
    println!(
        "{}",
        done_message("sweep", &root, shard, computed, "points")
    );
    Ok(())
}
