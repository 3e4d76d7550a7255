//! The journal of a long run: one JSON file per finished unit (a sweep point, a chunk of a
//! map or a basin grid), `NNNNNN.json` in a folder beside `spec.json`, each written
//! atomically ([`crate::output::write_atomic`]) as soon as the unit is done. A killed run
//! started again with `--resume` checks that `spec.json` is the same, reuses the units it
//! finds and computes the rest; `wheelrail merge` and `wheelrail.distributed` read the
//! journals of the shards of a run the same way.

use crate::output::{OutputError, write_atomic};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why a journal could not be read, opened or written.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// No `spec.json` in the folder.
    #[error("no journal in `{}` (nothing to resume; run without --resume)", folder.display())]
    Missing {
        /// The journal folder.
        folder: PathBuf,
    },
    /// A file of the journal could not be read.
    #[error("cannot read `{}`: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `spec.json` is not JSON.
    #[error("`{}` is not valid JSON: {source}", path.display())]
    SpecNotJson {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
    /// The journal was made for another specification.
    #[error(
        "the journal in `{}` was made with a different {what} specification; rerun without \
         --resume or choose another --out",
        folder.display()
    )]
    DifferentSpec {
        /// The journal folder.
        folder: PathBuf,
        /// The kind of run (`sweep`, `map`, `basins`).
        what: String,
    },
    /// A unit's file does not parse.
    #[error("journal file `{}` is damaged: {source}", path.display())]
    Damaged {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
    /// A unit's file parses but holds another unit than its name says.
    #[error("journal file `{}`: {why}", path.display())]
    WrongUnit {
        /// The file.
        path: PathBuf,
        /// What is wrong, from the run's check.
        why: String,
    },
    /// The folder of an old journal could not be cleared, or a new one not created.
    #[error("cannot {action} the journal folder `{}`: {source}", folder.display())]
    Folder {
        /// `clear` or `create`.
        action: &'static str,
        /// The journal folder.
        folder: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `spec.json` or a finished unit could not be written.
    #[error("cannot journal a finished unit: {0}")]
    Write(#[from] OutputError),
}

/// The file of unit `index` in `folder`.
pub fn entry_path(folder: &Path, index: usize) -> PathBuf {
    folder.join(format!("{index:06}.json"))
}

/// Checks that a journalled chunk is chunk `k` of its grid: its own index is `k` and its
/// points' indices are exactly `range` (the chunking of the grid's specification). `grid`
/// names the grid in the message (`map`, `grid`).
pub fn check_chunk_points(
    k: usize,
    index: usize,
    points: impl Iterator<Item = usize>,
    range: &std::ops::Range<usize>,
    grid: &str,
) -> Result<(), String> {
    if index != k || !points.eq(range.clone()) {
        return Err(format!("it does not hold chunk {k} of this {grid}"));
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
    check: &dyn Fn(usize, &T) -> Result<(), String>,
) -> Result<Vec<Option<T>>, JournalError> {
    let spec_file = folder.join("spec.json");
    if !spec_file.exists() {
        return Err(JournalError::Missing {
            folder: folder.to_path_buf(),
        });
    }
    let read_text = |path: &Path| {
        std::fs::read_to_string(path).map_err(|source| JournalError::Read {
            path: path.to_path_buf(),
            source,
        })
    };
    let old: serde_json::Value =
        serde_json::from_str(&read_text(&spec_file)?).map_err(|source| {
            JournalError::SpecNotJson {
                path: spec_file.clone(),
                source,
            }
        })?;
    if &old != spec_json {
        return Err(JournalError::DifferentSpec {
            folder: folder.to_path_buf(),
            what: what.to_string(),
        });
    }
    let mut units = Vec::with_capacity(total);
    for k in 0..total {
        let path = entry_path(folder, k);
        if !path.exists() {
            units.push(None);
            continue;
        }
        let unit: T =
            serde_json::from_str(&read_text(&path)?).map_err(|source| JournalError::Damaged {
                path: path.clone(),
                source,
            })?;
        check(k, &unit).map_err(|why| JournalError::WrongUnit {
            path: path.clone(),
            why,
        })?;
        units.push(Some(unit));
    }
    Ok(units)
}

/// A journal folder, open for writing.
pub struct Journal {
    folder: PathBuf,
    error: Mutex<Option<OutputError>>,
}

impl Journal {
    /// Opens the journal in `folder` for a run of `total` units described by `spec_json`.
    /// Without `resume` an old journal there is cleared; with it, the units it holds are
    /// returned (see [`read`]). Either way `spec.json` is (re)written.
    ///
    /// ```
    /// use wheelrail::journal::{Journal, read};
    /// let dir = std::env::temp_dir().join(format!("wheelrail-doc-journal-{}", std::process::id()));
    /// let spec = serde_json::json!({"points": 3});
    /// let any = |_: usize, _: &f64| Ok(());
    /// let (journal, done) = Journal::open::<f64>(&dir, &spec, 3, false, "sweep", &any).unwrap();
    /// assert_eq!(done, [None, None, None]);
    /// journal.record(1, &0.5);
    /// journal.finish().unwrap();
    /// // A resumed run finds unit 1; another specification is refused.
    /// let (_, done) = Journal::open::<f64>(&dir, &spec, 3, true, "sweep", &any).unwrap();
    /// assert_eq!(done, [None, Some(0.5), None]);
    /// let other = serde_json::json!({"points": 4});
    /// assert!(read::<f64>(&dir, &other, 4, "sweep", &any).is_err());
    /// # std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn open<T: DeserializeOwned>(
        folder: &Path,
        spec_json: &serde_json::Value,
        total: usize,
        resume: bool,
        what: &str,
        check: &dyn Fn(usize, &T) -> Result<(), String>,
    ) -> Result<(Journal, Vec<Option<T>>), JournalError> {
        let folder_error = |action, source| JournalError::Folder {
            action,
            folder: folder.to_path_buf(),
            source,
        };
        let done = if resume {
            read(folder, spec_json, total, what, check)?
        } else {
            if folder.exists() {
                std::fs::remove_dir_all(folder).map_err(|e| folder_error("clear", e))?;
            }
            (0..total).map(|_| None).collect()
        };
        std::fs::create_dir_all(folder).map_err(|e| folder_error("create", e))?;
        write_json(&folder.join("spec.json"), spec_json)?;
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
    pub fn finish(self) -> Result<(), JournalError> {
        match self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(JournalError::Write(e)),
            None => Ok(()),
        }
    }
}

/// Writes `value` as pretty JSON and a newline, atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), OutputError> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        writeln!(w)?;
        Ok(())
    })
}
