//! Output files: written atomically (a file is either complete or absent), CSV with a
//! header line, and JSON.

use anyhow::{Context, Result, bail};
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Creates `dir` (and parents) and checks that it is writable.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output folder `{}`", dir.display()))?;
    let probe = dir.join(".wheelrail-write-probe");
    File::create(&probe)
        .and_then(|_| fs::remove_file(&probe))
        .with_context(|| format!("output folder `{}` is not writable", dir.display()))?;
    Ok(())
}

/// Prints a warning: the input is legal but probably not what was meant.
pub fn warn(message: impl std::fmt::Display) {
    eprintln!("warning: {message}");
}

/// Writes `path` through `fill`: into `<path>.tmp` first, renamed over `path` only when
/// `fill` and the flush succeeded. On failure the temporary file is removed. Errors name
/// `path`, the file the user asked for, not the temporary one.
///
/// A path that exists and is not a regular file (a symbolic link, a FIFO, a device, a
/// folder) is refused before anything is written: the rename would replace it, so that
/// `--out /dev/stdout` would put a CSV file where the link was.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    check_replaceable(path)?;
    let tmp = tmp_path(path);
    let result = (|| -> Result<()> {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        fs::rename(&tmp, path)?;
        Ok(())
    })()
    .with_context(|| format!("cannot write `{}`", path.display()));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Fails when `path` exists and is not a regular file, naming what it is.
pub fn check_replaceable(path: &Path) -> Result<()> {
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
    bail!(
        "cannot write `{}`: it is {what}, not a regular file; output files are written to a \
         temporary file renamed into place, which would replace it: give the path of a \
         regular file{}",
        path.display(),
        if kind.is_dir() {
            ""
        } else {
            " (or `-` for standard output, where the command writes a single file)"
        }
    )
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

/// Writes a CSV file as [`write_csv`] does, or to standard output when `path` is `-`.
pub fn write_csv_or_stdout<I>(path: &Path, header: &str, rows: I) -> Result<()>
where
    I: IntoIterator,
    I::Item: AsRef<[f64]>,
{
    if path != Path::new("-") {
        return write_csv(path, header, rows);
    }
    let stdout = std::io::stdout();
    let mut w = BufWriter::new(stdout.lock());
    writeln!(w, "{header}")?;
    for row in rows {
        write_row(&mut w, row.as_ref())?;
    }
    w.flush()?;
    Ok(())
}

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes a CSV file: `header` (comma-separated names), then one line per row.
pub fn write_csv<I>(path: &Path, header: &str, rows: I) -> Result<()>
where
    I: IntoIterator,
    I::Item: AsRef<[f64]>,
{
    write_atomic(path, |w| {
        writeln!(w, "{header}")?;
        for row in rows {
            write_row(w, row.as_ref())?;
        }
        Ok(())
    })
}

/// One CSV row of numbers, each in the shortest form that reads back to the same f64
/// (scientific notation for magnitudes outside [1e-5, 1e16)).
pub fn write_row(w: &mut dyn Write, row: &[f64]) -> Result<()> {
    let mut first = true;
    for v in row {
        if !first {
            w.write_all(b",")?;
        }
        w.write_all(wheelrail::error::format_number(*v).as_bytes())?;
        first = false;
    }
    w.write_all(b"\n")?;
    Ok(())
}

/// Writes pretty-printed JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        writeln!(w)?;
        Ok(())
    })
}
