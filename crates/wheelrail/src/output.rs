//! Output files written atomically: into `<name>.tmp` beside the target, flushed and synced,
//! then renamed over it, so that a file is either complete or absent, whatever interrupts
//! the run. Every front end (the CLI, the Python package's distributed runs) writes through
//! [`write_atomic`].

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What the writer of a file's contents may fail with.
pub type FillError = Box<dyn std::error::Error + Send + Sync>;

/// Why an output file was not written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The path exists and is not a regular file: the rename would replace it.
    #[error(
        "cannot write `{}`: it is {what}, not a regular file; output files are written to a \
         temporary file renamed into place, which would replace it: give the path of a \
         regular file{}",
        path.display(),
        if *folder { "" } else { " (or `-` for standard output, where the command writes a single file)" }
    )]
    NotRegularFile {
        /// The path asked for.
        path: PathBuf,
        /// What it is: `a symbolic link`, `a folder`, `a FIFO (named pipe)`, ….
        what: &'static str,
        /// Whether it is a folder (no standard-output alternative is offered then).
        folder: bool,
    },
    /// Creating, filling, syncing or renaming the file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    Write {
        /// The path asked for (not the temporary one).
        path: PathBuf,
        /// The cause.
        source: FillError,
    },
}

/// Fails when `path` exists and is not a regular file, naming what it is.
pub fn check_replaceable(path: &Path) -> Result<(), OutputError> {
    let Ok(meta) = fs::symlink_metadata(path) else {
        return Ok(());
    };
    let kind = meta.file_type();
    if kind.is_file() {
        return Ok(());
    }
    let what = if kind.is_symlink() {
        "a symbolic link"
    } else if kind.is_dir() {
        "a folder"
    } else {
        special_kind(&kind)
    };
    Err(OutputError::NotRegularFile {
        path: path.to_path_buf(),
        what,
        folder: kind.is_dir(),
    })
}

#[cfg(unix)]
fn special_kind(kind: &fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &fs::FileType) -> &'static str {
    "a special file"
}

/// The temporary name of `path`: `<name>.tmp` in the same folder (so the rename stays on
/// one file system).
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `path` through `fill`: into [`tmp_path`] first, renamed over `path` only when
/// `fill`, the flush and the sync succeeded; on failure the temporary file is removed. A
/// path that exists and is not a regular file (a symbolic link, a FIFO, a device, a folder)
/// is refused before anything is written ([`check_replaceable`]).
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("wheelrail-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("a.csv");
/// wheelrail::output::write_atomic(&path, |w| Ok(writeln!(w, "x,y")?)).unwrap();
/// // A failing writer leaves the old file as it was, and no temporary file.
/// let failed = wheelrail::output::write_atomic(&path, |_| Err("no data".into()));
/// assert!(failed.unwrap_err().to_string().ends_with("a.csv`: no data"));
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "x,y\n");
/// assert!(!wheelrail::output::tmp_path(&path).exists());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), FillError>,
) -> Result<(), OutputError> {
    check_replaceable(path)?;
    let tmp = tmp_path(path);
    let result = (|| -> Result<(), FillError> {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        fs::rename(&tmp, path)?;
        Ok(())
    })();
    result.map_err(|source| {
        let _ = fs::remove_file(&tmp);
        OutputError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}
