//! Output files: written atomically (a file is either complete or absent), CSV with a
//! header line, and JSON.

use anyhow::{Context, Result};
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::Path;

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

/// Writes `path` through `fill` atomically, by the library's rule
/// ([`wheelrail::output::write_atomic`]): into `<path>.tmp` first, renamed over `path` only
/// when `fill` and the flush succeeded; a path that exists and is not a regular file (a
/// symbolic link, a FIFO, a device, a folder) is refused before anything is written, so that
/// `--out /dev/stdout` never puts a CSV file where the link was.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    wheelrail::output::write_atomic(path, |w| fill(w).map_err(Into::into))?;
    Ok(())
}

/// Fails when `path` exists and is not a regular file, naming what it is.
pub fn check_replaceable(path: &Path) -> Result<()> {
    wheelrail::output::check_replaceable(path)?;
    Ok(())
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
