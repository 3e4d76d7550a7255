//! `wheelrail plot`: draws any of the five diagram types from the CSV files that
//! `simulate` and `sweep` write.

use anyhow::{Context, Result, anyhow, bail};
use std::path::{Path, PathBuf};
use wheelrail::analysis::spectrum::{PeakOptions, Spectrum, Window, find_peaks};
use wheelrail_plot::{Axes, FigureSize, Series, Zoom};

use crate::figures::label;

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
    #[arg(long, value_name = "A,B", default_value = "sweep up,sweep down")]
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
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 900)]
    pub height: u32,
    /// Number of spectral peaks marked.
    #[arg(long, default_value_t = 6)]
    pub peaks: usize,
}

/// A CSV file read into named numeric columns.
pub struct Table {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// Reads a CSV file with a header line.
    pub fn read(path: &Path) -> Result<Table> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read `{}`", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| anyhow!("`{}` is empty: no header line", path.display()))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
            .collect();
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
        })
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
                        r + 2
                    )
                })?;
                cell.parse::<f64>().map_err(|_| {
                    anyhow!(
                        "`{}` line {}: `{cell}` in column `{name}` is not a number",
                        self.path.display(),
                        r + 2
                    )
                })
            })
            .collect()
    }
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
    let mut series = Vec::new();
    let xs = main.column(xname)?;
    let ys = main.column(yname)?;
    let overlay = args.overlay.is_some();
    series.push(Series::new(
        if overlay { label_a } else { "" },
        xs.clone(),
        ys.clone(),
    ));
    if let Some(o) = &args.overlay {
        let t = Table::read(o)?;
        series.push(Series::new(label_b, t.column(xname)?, t.column(yname)?));
    }
    let stem = args.out.clone().unwrap_or_else(|| {
        let name = args
            .input
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        args.input.with_file_name(format!("{name}-{}", args.kind))
    });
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
    let map_err = |e: wheelrail_plot::PlotError| anyhow!("{e}");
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
