//! The journal of a long run: one JSON file per finished unit (a sweep point, a chunk of a
//! map or a basin grid), `NNNNNN.json` in a folder beside `spec.json`, each written
//! atomically as soon as the unit is done. A killed run started again with `--resume`
//! checks that `spec.json` is the same, reuses the units it finds and computes the rest;
//! `wheelrail merge` reads the journals of the shards of a run the same way.

use crate::output::write_atomic;
use anyhow::{Context, Result, anyhow, bail};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A journal folder, open for writing.
pub struct Journal {
    folder: PathBuf,
    error: Mutex<Option<anyhow::Error>>,
}

/// The file of unit `index` in `folder`.
pub fn entry_path(folder: &Path, index: usize) -> PathBuf {
    folder.join(format!("{index:06}.json"))
}

/// Checks that a journalled chunk is chunk `k` of its grid: its own index is `k` and its
/// points' indices are exactly `range` (the chunking of the grid's specification).
pub fn check_chunk_points(
    k: usize,
    index: usize,
    points: impl Iterator<Item = usize>,
    range: &std::ops::Range<usize>,
    grid: &str,
) -> Result<()> {
    if index != k || !points.eq(range.clone()) {
        bail!("it does not hold chunk {k} of this {grid}");
    }
    Ok(())
}

/// Reads the units of the journal in `folder` made for `spec_json` (an error when its
/// `spec.json` differs or is missing): `total` slots, each the unit found there or `None`.
/// `check(k, unit)` judges every unit read (its index, its value); `what` names the kind of
/// run in messages (`sweep`, `map`, …).
pub fn read<T: DeserializeOwned>(
    folder: &Path,
    spec_json: &serde_json::Value,
    total: usize,
    what: &str,
    check: &dyn Fn(usize, &T) -> Result<()>,
) -> Result<Vec<Option<T>>> {
    let spec_file = folder.join("spec.json");
    if !spec_file.exists() {
        bail!(
            "no journal in `{}` (nothing to resume; run without --resume)",
            folder.display()
        );
    }
    let old: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&spec_file)
            .with_context(|| format!("cannot read `{}`", spec_file.display()))?,
    )
    .with_context(|| format!("`{}` is not valid JSON", spec_file.display()))?;
    if &old != spec_json {
        bail!(
            "the journal in `{}` was made with a different {what} specification; rerun \
             without --resume or choose another --out",
            folder.display()
        );
    }
    let mut units = Vec::with_capacity(total);
    for k in 0..total {
        let path = entry_path(folder, k);
        if !path.exists() {
            units.push(None);
            continue;
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read `{}`", path.display()))?;
        let unit: T = serde_json::from_str(&text)
            .with_context(|| format!("journal file `{}` is damaged", path.display()))?;
        check(k, &unit).with_context(|| format!("journal file `{}`", path.display()))?;
        units.push(Some(unit));
    }
    Ok(units)
}

impl Journal {
    /// Opens the journal in `folder` for a run of `total` units described by `spec_json`.
    /// Without `resume` an old journal there is cleared; with it, the units it holds are
    /// returned (see [`read`]). Either way `spec.json` is (re)written.
    pub fn open<T: DeserializeOwned>(
        folder: &Path,
        spec_json: &serde_json::Value,
        total: usize,
        resume: bool,
        what: &str,
        check: &dyn Fn(usize, &T) -> Result<()>,
    ) -> Result<(Journal, Vec<Option<T>>)> {
        let done = if resume {
            read(folder, spec_json, total, what, check).map_err(|e| anyhow!("--resume: {e:#}"))?
        } else {
            if folder.exists() {
                std::fs::remove_dir_all(folder).with_context(|| {
                    format!("cannot clear the old journal `{}`", folder.display())
                })?;
            }
            (0..total).map(|_| None).collect()
        };
        std::fs::create_dir_all(folder)
            .with_context(|| format!("cannot create the journal folder `{}`", folder.display()))?;
        crate::output::write_json(&folder.join("spec.json"), spec_json)?;
        Ok((
            Journal {
                folder: folder.to_path_buf(),
                error: Mutex::new(None),
            },
            done,
        ))
    }

    /// Writes unit `index` atomically. Called from worker threads: the first error is kept
    /// for [`Journal::finish`], so a failed write never goes unnoticed.
    pub fn record<T: Serialize>(&self, index: usize, unit: &T) {
        let res = write_atomic(&entry_path(&self.folder, index), |w| {
            serde_json::to_writer(&mut *w, unit)?;
            Ok(())
        });
        if let Err(e) = res {
            let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
            slot.get_or_insert(e);
        }
    }

    /// The first error of [`Journal::record`], if any.
    pub fn finish(self) -> Result<()> {
        match self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e.context("cannot journal a finished unit")),
            None => Ok(()),
        }
    }
}
