//! `wheelrail merge`: assembles the shards of a sweep, map or basin grid (each run with
//! `--shard I/N`) into the files the unsharded run writes, bit for bit (run.json differs
//! only in what depends on how it ran: threads and times).
//!
//! Every shard folder holds a manifest with the command line it ran; merge rebuilds the
//! specification from it (in the folder the shards ran in, so that relative paths such as
//! `--config` resolve as they did), checks that every shard ran the same command, that
//! shards `0..N` are all there and complete, and reads their journals against that
//! specification.

use crate::shard::{MANIFEST, Manifest, read_manifest};
use anyhow::{Context, Result, anyhow, bail};
use clap::FromArgMatches;
use std::path::{Path, PathBuf};
use wheelrail::analysis::shard::assemble;

/// Options of `wheelrail merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// The `--out` folder of the sharded run (holding its shard-I-of-N folders), or shard
    /// folders themselves (for example copied back from several machines).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output folder [default: the folder holding the shards].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The shard folders named by `dirs`, sorted.
fn shard_folders(dirs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for d in dirs {
        if d.join(MANIFEST).exists() {
            out.push(d.clone());
            continue;
        }
        let entries = std::fs::read_dir(d)
            .with_context(|| format!("cannot read folder `{}`", d.display()))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("shard-"))
                    && p.join(MANIFEST).exists()
            })
            .collect();
        if found.is_empty() {
            bail!(
                "`{}` holds no shard folder (shard-I-of-N with a {MANIFEST}); run the shards \
                 with --shard I/N and --out `{}` first",
                d.display(),
                d.display()
            );
        }
        found.sort();
        out.append(&mut found);
    }
    Ok(out)
}

/// Checks that the manifests are one complete set; returns the shard count.
fn check_set(folders: &[PathBuf], manifests: &[Manifest]) -> Result<usize> {
    let first = &manifests[0];
    for (f, m) in folders.iter().zip(manifests) {
        if (&m.command, &m.args, m.shard.count) != (&first.command, &first.args, first.shard.count)
        {
            bail!(
                "`{}` is shard {} of `wheelrail {} {}`, but `{}` is shard {} of `wheelrail {} \
                 {}`: merge only the shards of one run",
                f.display(),
                m.shard.label(),
                m.command,
                m.args.join(" "),
                folders[0].display(),
                first.shard.label(),
                first.command,
                first.args.join(" ")
            );
        }
        if !m.complete {
            bail!(
                "shard {} in `{}` did not finish; rerun it with `--shard {} --resume`",
                m.shard.label(),
                f.display(),
                m.shard.label()
            );
        }
        if m.version != env!("CARGO_PKG_VERSION") {
            crate::output::warn(format!(
                "`{}` was written by wheelrail {}, this is {}",
                f.display(),
                m.version,
                env!("CARGO_PKG_VERSION")
            ));
        }
    }
    let n = first.shard.count;
    let mut seen = vec![false; n];
    for (f, m) in folders.iter().zip(manifests) {
        if std::mem::replace(&mut seen[m.shard.index], true) {
            bail!(
                "shard {} is given twice (again in `{}`)",
                m.shard.label(),
                f.display()
            );
        }
    }
    let missing: Vec<String> = (0..n)
        .filter(|i| !seen[*i])
        .map(|i| format!("{i}/{n}"))
        .collect();
    if !missing.is_empty() {
        bail!(
            "{} of {n} shards are missing: {}; run `wheelrail {} {} --shard I/N` for each",
            missing.len(),
            missing.join(", "),
            first.command,
            first.args.join(" ")
        );
    }
    Ok(n)
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("cannot resolve the path `{}`", p.display()))
}

/// Runs the command.
pub fn run(args: &MergeArgs) -> Result<()> {
    let folders = shard_folders(&args.dirs)?;
    let manifests = folders
        .iter()
        .map(|f| read_manifest(f))
        .collect::<Result<Vec<_>>>()?;
    let shards = check_set(&folders, &manifests)?;
    let out = match &args.out {
        Some(o) => o.clone(),
        None => match folders[0].parent() {
            Some(p) if folders.iter().all(|f| f.parent() == Some(p)) => p.to_path_buf(),
            _ => bail!("the shard folders lie in different folders: give --out"),
        },
    };
    let out = absolute(&out)?;
    let folders = folders
        .iter()
        .map(|f| absolute(f))
        .collect::<Result<Vec<_>>>()?;
    let m = &manifests[0];
    std::env::set_current_dir(&m.cwd).with_context(|| {
        format!(
            "cannot enter `{}`, the folder the shards ran in",
            m.cwd.display()
        )
    })?;
    let mut argv = vec!["wheelrail".to_string(), m.command.clone()];
    argv.extend(m.args.iter().cloned());
    let matches = crate::command()
        .try_get_matches_from(&argv)
        .map_err(|e| anyhow!("the shards' command line no longer parses: {e}"))?;
    let cli = crate::Cli::from_arg_matches(&matches)?;
    let elapsed: f64 = manifests.iter().map(|m| m.elapsed_s).sum();
    let threads = manifests.iter().map(|m| m.threads).max().unwrap_or(1);
    let execution = serde_json::json!({
        "threads": threads,
        "elapsed_s": elapsed,
        "chunks_reused": 0,
        "shards": shards,
    });
    eprintln!(
        "wheelrail merge: {shards} shards of `wheelrail {} {}` into {}",
        m.command,
        m.args.join(" "),
        out.display()
    );
    match cli.command {
        crate::Command::Sweep(mut a) => {
            a.out = out;
            merge_sweep(&a, &folders, threads, elapsed)
        }
        crate::Command::Map(mut a) => {
            a.out = out;
            let (spec, preset) = crate::map::spec_of(&a)?;
            let mut chunks = Vec::new();
            for f in &folders {
                chunks.extend(crate::map::read_chunks(f, &spec)?.into_iter().flatten());
            }
            let result = wheelrail::analysis::map2d::MapResult::assemble(&spec, chunks)?;
            crate::map::write_outputs(&a, &spec, &preset, &result, execution)
        }
        crate::Command::Basins(mut a) => {
            a.out = out;
            let (spec, preset) = crate::basins::spec_of(&a)?;
            let mut chunks = Vec::new();
            for f in &folders {
                chunks.extend(crate::basins::read_chunks(f, &spec)?.into_iter().flatten());
            }
            let result = wheelrail::analysis::basins::BasinResult::assemble(
                &spec,
                chunks,
                &wheelrail::stability::stability_map_options(),
            )?;
            crate::basins::write_outputs(&a, &a.out, &spec, &preset, &result, execution)
        }
        _ => bail!("`{}` runs cannot be sharded or merged", m.command),
    }
}

fn merge_sweep(
    args: &crate::sweep::SweepArgs,
    folders: &[PathBuf],
    threads: usize,
    elapsed: f64,
) -> Result<()> {
    let (plans, resolved) = crate::sweep::plans(args)?;
    let ordinate = crate::sweep::ordinate_index(&args.ordinate)?;
    let mut all = Vec::new();
    for plan in &plans {
        let rel = plan
            .dir
            .strip_prefix(&args.out)
            .map_err(|_| anyhow!("internal error: a sweep folder outside --out"))?;
        let mut parts = Vec::new();
        for f in folders {
            let points = crate::sweep::read_points(&f.join(rel), plan)?;
            parts.extend(
                points
                    .into_iter()
                    .enumerate()
                    .filter_map(|(i, p)| p.map(|p| (i, p))),
            );
        }
        let results = assemble(plan.spec.points, parts)?;
        crate::output::prepare_dir(&plan.dir)?;
        crate::sweep::write_results(&plan.dir, plan.spec.param, &results, ordinate)?;
        all.push((plan, results, 0));
    }
    crate::sweep::write_outputs(args, &resolved, &all, threads, elapsed)
}
