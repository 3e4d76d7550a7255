//! The journal of a long run is the library's ([`wheelrail::journal`]); this adds the
//! command's wording: errors met while resuming are prefixed with `--resume`.

use anyhow::{Result, anyhow};
use serde::de::DeserializeOwned;
use std::path::Path;
pub use wheelrail::journal::{Journal, check_chunk_points, read};

/// [`Journal::open`], with the errors of a resumed journal naming `--resume`.
pub fn open<T: DeserializeOwned>(
    folder: &Path,
    spec_json: &serde_json::Value,
    total: usize,
    resume: bool,
    what: &str,
    check: &dyn Fn(usize, &T) -> Result<(), String>,
) -> Result<(Journal, Vec<Option<T>>)> {
    Journal::open(folder, spec_json, total, resume, what, check).map_err(|e| {
        if resume {
            anyhow!("--resume: {e}")
        } else {
            e.into()
        }
    })
}
