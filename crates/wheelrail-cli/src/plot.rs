//! `wheelrail plot`: draws any of the five diagram types from the CSV files that
//! `simulate` and `sweep` write.

use anyhow::{Context, Result, anyhow, bail};
use std::path::{Path, PathBuf};
use wheelrail::analysis::spectrum::{PeakOptions, Spectrum, Window, find_peaks};
use wheelrail_plot::{Axes, FigureSize, Series, Zoom};

use crate::figures::label;
use crate::output::{prepare_dir, warn};

/// The legend labels when none are given.
const DEFAULT_LABELS: &str = "sweep up,sweep down";

/// Options of `wheelrail plot`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlotArgs {
    /// Diagram: bifurcation, poincare, phase, time, spectrum.
    pub kind: String,
    /// Input CSV (sweep.csv, section.csv, impacts.csv, timeseries.csv or spectrum.csv).
    #[arg(long, value_name = "FILE")]
    pub input: PathBuf,
    /// Column on the abscissa [default: the swept parameter (first column), phase, x1, t,
    /// omega by kind].
    #[arg(long)]
    pub x: Option<String>,
    /// Column on the ordinate [default: v1, v1, v1, x1, x1 by kind].
    #[arg(long)]
    pub y: Option<String>,
    /// Second input drawn over the first (e.g. the other direction of a sweep).
    #[arg(long, value_name = "FILE")]
    pub overlay: Option<PathBuf>,
    /// Legend labels of the input and the overlay.
    #[arg(long, value_name = "A,B", default_value = DEFAULT_LABELS)]
    pub labels: String,
    /// Zoom window of a Poincaré map: x_min,x_max,y_min,y_max (a partial enlargement).
    #[arg(long, value_name = "X0,X1,Y0,Y1", allow_hyphen_values = true)]
    pub zoom: Option<String>,
    /// Figure title.
    #[arg(long)]
    pub title: Option<String>,
    /// Output file stem: writes STEM.png and STEM.svg [default: next to the input].
    #[arg(long, value_name = "STEM")]
    pub out: Option<PathBuf>,
    /// Width in pixels.
    #[arg(long, default_value_t = 1200, value_parser = crate::config::parse_whole::<u32>)]
    pub width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 900, value_parser = crate::config::parse_whole::<u32>)]
    pub height: u32,
    /// Number of spectral peaks marked.
    #[arg(long, default_value_t = 6, value_parser = crate::config::parse_whole::<usize>)]
    pub peaks: usize,
}

/// A CSV file read into named numeric columns.
pub struct Table {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    /// The line number (from 1) of each row in the file.
    lines: Vec<usize>,
}

impl Table {
    /// Reads a CSV file with a header line.
    pub fn read(path: &Path) -> Result<Table> {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read `{}`", path.display()))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| anyhow!("`{}` is not UTF-8 text ({e})", path.display()))?;
        Table::parse(&text, path)
    }

    /// Parses CSV text with a header line; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Table> {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .filter(|l| !l.trim().is_empty())
            .ok_or_else(|| anyhow!("`{}` is empty: no header line", path.display()))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        let mut numbers = Vec::new();
        for (i, l) in lines.enumerate() {
            if !l.trim().is_empty() {
                let row: Vec<String> = l.split(',').map(|s| s.trim().to_string()).collect();
                // A row of another width is a cut or garbled file, even where the columns
                // drawn are present: refuse it rather than draw the rest.
                if row.len() != header.len() {
                    bail!(
                        "`{}` line {}: {} fields, but the header has {} ({})",
                        path.display(),
                        i + 2,
                        row.len(),
                        header.len(),
                        header.join(",")
                    );
                }
                rows.push(row);
                numbers.push(i + 2);
            }
        }
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
            lines: numbers,
        })
    }

    /// The line number in the file of row `i`.
    fn line_of(&self, i: usize) -> usize {
        self.lines[i]
    }

    /// The numbers of column `name`.
    pub fn column(&self, name: &str) -> Result<Vec<f64>> {
        let i = self.header.iter().position(|h| h == name).ok_or_else(|| {
            anyhow!(
                "`{}` has no column `{name}` (columns: {})",
                self.path.display(),
                self.header.join(", ")
            )
        })?;
        self.rows
            .iter()
            .enumerate()
            .map(|(r, row)| {
                let cell = row.get(i).ok_or_else(|| {
                    anyhow!(
                        "`{}` line {}: missing column `{name}`",
                        self.path.display(),
                        self.lines[r]
                    )
                })?;
                cell.parse::<f64>().map_err(|_| {
                    anyhow!(
                        "`{}` line {}: `{cell}` in column `{name}` is not a number",
                        self.path.display(),
                        self.lines[r]
                    )
                })
            })
            .collect()
    }
}

/// The (x, y) pairs of two columns where both are finite. Rows with NaN or ±∞ cannot be
/// drawn: they are left out with a warning that counts them (and an error when no row is
/// left).
pub fn finite_pairs(table: &Table, xname: &str, yname: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let xs = table.column(xname)?;
    let ys = table.column(yname)?;
    let mut bad_lines = Vec::new();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (i, (a, b)) in xs.iter().zip(&ys).enumerate() {
        if a.is_finite() && b.is_finite() {
            x.push(*a);
            y.push(*b);
        } else {
            bad_lines.push(table.line_of(i));
        }
    }
    if !bad_lines.is_empty() {
        let shown: Vec<String> = bad_lines.iter().take(5).map(|l| l.to_string()).collect();
        let more = if bad_lines.len() > 5 { ", …" } else { "" };
        let message = format!(
            "`{}`: {} of {} rows have a NaN or infinite value in `{xname}` or `{yname}` (lines {}{more})",
            table.path.display(),
            bad_lines.len(),
            xs.len(),
            shown.join(", ")
        );
        if x.is_empty() {
            bail!("{message}: nothing left to draw");
        }
        warn(format!("{message}; they are not drawn"));
    }
    if x.is_empty() {
        bail!("`{}` has no data rows to draw", table.path.display());
    }
    Ok((x, y))
}

fn parse_zoom(text: &str) -> Result<Zoom> {
    let v: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| anyhow!("--zoom: `{s}` is not a number"))
        })
        .collect::<Result<_>>()?;
    if v.len() != 4 {
        bail!("--zoom needs x_min,x_max,y_min,y_max, got `{text}`");
    }
    Ok(Zoom::new((v[0], v[1]), (v[2], v[3])))
}

/// Runs the command.
pub fn run(args: &PlotArgs) -> Result<()> {
    let main = Table::read(&args.input)?;
    let (dx, dy) = match args.kind.as_str() {
        // sweep.csv names its first column after the swept parameter.
        "bifurcation" => (main.header.first().map_or("", String::as_str), "v1"),
        "poincare" => ("phase", "v1"),
        "phase" => ("x1", "v1"),
        "time" => ("t", "x1"),
        "spectrum" => ("omega", "x1"),
        other => {
            bail!("unknown diagram `{other}`; known: bifurcation, poincare, phase, time, spectrum")
        }
    };
    let xname = args.x.as_deref().unwrap_or(dx);
    let yname = args.y.as_deref().unwrap_or(dy);
    let size = FigureSize::new(args.width, args.height);
    let (label_a, label_b) = args
        .labels
        .split_once(',')
        .unwrap_or((args.labels.as_str(), "overlay"));
    if args.zoom.is_some() && args.kind != "poincare" {
        bail!(
            "`--zoom` applies only to `plot poincare`, not to `plot {}`",
            args.kind
        );
    }
    if args.overlay.is_none() && args.labels != DEFAULT_LABELS {
        warn("`--labels` applies only with `--overlay`; it is ignored");
    }
    let mut series = Vec::new();
    let (xs, ys) = finite_pairs(&main, xname, yname)?;
    let overlay = args.overlay.is_some();
    series.push(Series::new(
        if overlay { label_a } else { "" },
        xs.clone(),
        ys.clone(),
    ));
    if let Some(o) = &args.overlay {
        let t = Table::read(o)?;
        let (x, y) = finite_pairs(&t, xname, yname)?;
        series.push(Series::new(label_b, x, y));
    }
    let stem = args.out.clone().unwrap_or_else(|| {
        let name = args
            .input
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        args.input.with_file_name(format!("{name}-{}", args.kind))
    });
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        prepare_dir(dir)?;
    }
    let title = args
        .title
        .clone()
        .unwrap_or_else(|| match args.kind.as_str() {
            "bifurcation" => "Bifurcation diagram".into(),
            "poincare" => "Poincaré map".into(),
            "phase" => "Phase plane".into(),
            "time" => "Time history".into(),
            _ => "Amplitude spectrum".into(),
        });
    let axes = Axes::new(title, label(xname), label(yname));
    let map_err = |e: wheelrail_plot::PlotError| {
        anyhow!("{e}").context(format!("cannot draw `{}` (.png and .svg)", stem.display()))
    };
    let written = match args.kind.as_str() {
        "bifurcation" => {
            wheelrail_plot::bifurcation(&stem, &series, &axes, size).map_err(map_err)?
        }
        "poincare" => {
            let zoom = args.zoom.as_deref().map(parse_zoom).transpose()?;
            wheelrail_plot::poincare(&stem, &series, &axes, zoom, size).map_err(map_err)?
        }
        "phase" => wheelrail_plot::phase_plane(&stem, &series, &axes, size).map_err(map_err)?,
        "time" => wheelrail_plot::time_history(&stem, &series, &axes, size).map_err(map_err)?,
        _ => {
            // Peaks from the spectrum in the file (Hann window, as `simulate` writes it).
            let d_omega = if xs.len() > 1 { xs[1] - xs[0] } else { 1.0 };
            let spectrum = Spectrum {
                omega: xs.clone(),
                amplitude: ys.clone(),
                d_omega,
                window: Window::Hann,
                len: 2 * xs.len().saturating_sub(1),
            };
            let peaks: Vec<(f64, f64)> = find_peaks(&spectrum, &PeakOptions::default())
                .iter()
                .take(args.peaks)
                .map(|p| (p.omega, p.amplitude))
                .collect();
            wheelrail_plot::spectrum(&stem, &series[0], &peaks, &axes, size).map_err(map_err)?
        }
    };
    println!(
        "wrote {} and {}",
        written.png.display(),
        written.svg.display()
    );
    Ok(())
}
