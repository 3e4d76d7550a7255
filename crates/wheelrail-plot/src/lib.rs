//! Figures of the wheel-rail toolkit, written as PNG and SVG.
//!
//! The crate draws the five diagram types of Jin, Li & Zhang, "Transition
//! characteristics of the dynamic behavior of a vehicle wheel-rail
//! vibro-impact system", from plain data (vectors of `f64`); it does not
//! depend on the `wheelrail` simulation crate.
//!
//! | function | draws |
//! |---|---|
//! | [`bifurcation`] | scatter of (parameter, section coordinate), several overlaid series |
//! | [`bifurcation_with_branches`] | the same with continuation branches (stable solid, unstable dashed, bifurcation points marked) |
//! | [`poincare`] | scatter of two section coordinates, optionally with a partial enlargement |
//! | [`phase_plane`] | trajectory lines (x, x′) |
//! | [`time_history`] | lines (t, x) |
//! | [`spectrum`] | one line (frequency, amplitude) with labelled peaks |
//! | [`panel`], [`panel_grid`] | several of the above in one figure (e.g. the paper's Figs 10–19) |
//! | [`heatmap::heat_map`] | a categorical heat map (period maps, basins) with a legend and overlays |
//!
//! # Print size
//!
//! Every figure is designed to be printed one journal column wide ([`PRINT_WIDTH_MM`] =
//! 85 mm): tick labels, legends and peak labels are 8 pt there, axis titles and captions 9
//! pt, the figure title 10 pt, data lines 0.4 pt, whatever the pixel size (which sets the
//! resolution only; 1000 pixels is about 300 dpi). Markers follow one rule in every figure:
//! a radius of 1.5 pt for at most 64 points in a chart, 0.6 pt up to 4000, 0.35 pt beyond.
//!
//! # Output
//!
//! Every function takes a *stem* path such as `out/fig3` and writes both
//! `out/fig3.png` and `out/fig3.svg` (the extensions are appended, so a stem
//! like `out/mu0.25` keeps its dot). Both files are first drawn to temporary
//! files in the same directory (`<stem>.<pid>-<n>.tmp.png` / `.tmp.svg`; the
//! PNG encoder picks its format from the extension, so it must stay `.png`)
//! and renamed into place only when both are complete; on error the temporary
//! files are removed. Missing parent directories are not created.
//!
//! The SVG is drawn at four times the figure's size and shown at the figure's size (its
//! `viewBox` keeps the drawn size), so that its coordinates resolve a quarter pixel and
//! curves are not faceted. [`Written::tick_labels`] holds the box of every tick label the
//! layout placed; [`overlapping_labels`] finds those that overlap.
//!
//! # Fonts
//!
//! The DejaVu Sans font is embedded (see `assets/DejaVuSans-LICENSE.txt`) and
//! registered with plotters under the family name [`FONT_FAMILY`], so no system
//! font (fontconfig) is needed and two runs give byte-identical PNGs. DejaVu
//! Sans covers Greek and the usual mathematical marks; prefer precomposed
//! characters (`ẋ` U+1E8B, `ẍ`, `x₁′`, `ω`, `μ`) to combining marks: plotters'
//! PNG text renderer ignores glyph offsets, so a combining dot (U+0307) is
//! lost or misplaced. In the SVG the text stays text; the viewer falls back
//! to its own sans-serif font when DejaVu Sans is missing.
//!
//! # Scatter de-duplication
//!
//! Bifurcation diagrams and Poincaré maps often hold tens of thousands of
//! points, most of which land on a pixel already drawn; one SVG `<circle>`
//! costs about 90 bytes. Before drawing a scatter series, points that map to
//! the same output pixel as an earlier point *of the same series* are dropped
//! (the first is kept), in both backends. All markers of a series are equal
//! and opaque, so the picture is unchanged. The SVG then holds at most one
//! marker per plot-area pixel and series: points on curves or finite sets stay
//! small (kilobytes), a chaotic cloud that fills the whole plot area can still
//! reach several megabytes. Lines likewise drop consecutive points that map to
//! the same pixel.
//!
//! # Ranges, data cleaning, colours
//!
//! Axis ranges follow the finite data with a 5 % margin (see [`data_range`]), so no point
//! sits on the frame, unless given in [`Axes`]; when only one range is given, the other follows
//! the data visible inside it. Points with a non-finite coordinate are skipped
//! and counted in [`Written::non_finite`]; in lines they leave a gap. Points
//! outside the ranges are not drawn and lines are clipped at the plot border.
//! Series take their colours in order from [`PALETTE`] (blue, red, green,
//! orange, …), so "sweep up" / "sweep down" come out blue / red. A legend is
//! drawn when any series has a non-empty label, in the plot corner that covers
//! the fewest points.
//!
//! # Example
//!
//! ```
//! use wheelrail_plot::{bifurcation, Axes, FigureSize, Series};
//!
//! let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-lib-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let mu: Vec<f64> = (0..200).map(|i| 2.8 + i as f64 * 0.006).collect();
//! let x: Vec<f64> = mu.iter().map(|m| 1.0 - 1.0 / m).collect();
//! let axes = Axes::new("Bifurcation diagram", "μ", "x₁");
//! let written = bifurcation(&dir.join("bif"), &[Series::new("", mu, x)], &axes, FigureSize::default())?;
//! assert!(written.png.exists() && written.svg.exists());
//! std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), wheelrail_plot::PlotError>(())
//! ```

#![warn(missing_docs)]

use std::path::{Path, PathBuf};

pub mod heatmap;
mod prepare;
mod render;

pub use prepare::data_range;

/// Family name under which the embedded DejaVu Sans font is registered.
///
/// It doubles as the SVG `font-family` attribute, hence the CSS fallback list.
pub const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

/// Series colours as RGB, used in order (and cyclically) for the series of a figure.
pub const PALETTE: [(u8, u8, u8); 8] = [
    (31, 119, 180),  // blue
    (214, 39, 40),   // red
    (44, 160, 44),   // green
    (255, 127, 14),  // orange
    (148, 103, 189), // purple
    (140, 86, 75),   // brown
    (227, 119, 194), // pink
    (23, 190, 207),  // cyan
];

/// One data series: points `(x[i], y[i])` and a legend label.
///
/// `x` and `y` must have the same length. An empty `label` adds no legend entry.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; empty for none.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, one per abscissa.
    pub y: Vec<f64>,
}

impl Series {
    /// A series from its label and coordinate vectors.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
        }
    }

    /// A series from `(x, y)` pairs.
    pub fn from_points(
        label: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
    ) -> Self {
        let (x, y) = points.into_iter().unzip();
        Self::new(label, x, y)
    }
}

/// Title, axis labels and optional fixed axis ranges of one chart.
///
/// Labels are plain Unicode text (`"ω / Hz"`, `"x₁′"`, `"ẋ₁"`). An empty title draws no
/// caption, so a figure without titles (a journal's captions go below it) is drawn by
/// passing empty titles.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Axes {
    /// Caption above the chart; empty for none.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Fixed horizontal range `(min, max)`; `None` follows the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range `(min, max)`; `None` follows the data. With `y_log` it is in
    /// data units, not decades.
    pub y_range: Option<(f64, f64)>,
    /// A second horizontal scale drawn along the top edge (e.g. the speed in km/h beside
    /// the dimensionless ω).
    pub x_secondary: Option<SecondaryAxis>,
    /// A logarithmic vertical axis (decades labelled 10ᵏ); values at or below zero, or
    /// below [`LOG_FLOOR`] times the largest value, are drawn at that floor.
    pub y_log: bool,
}

/// A second horizontal scale along the top edge of a chart: the value `scale · x + offset`
/// of each abscissa x, with its own ticks and label.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondaryAxis {
    /// Label of the scale, e.g. `"v (km/h)"`.
    pub label: String,
    /// Slope of the map from the primary abscissa (must be finite and non-zero).
    pub scale: f64,
    /// Offset of the map.
    pub offset: f64,
}

/// The lowest value a logarithmic axis shows, relative to the largest: 10⁻⁶.
pub const LOG_FLOOR: f64 = 1e-6;

/// Width in millimetres a figure is designed to be printed at: one journal column. All
/// text is at least [`MIN_TEXT_PT`] points when the figure is scaled to this width.
pub const PRINT_WIDTH_MM: f64 = 85.0;

/// The smallest text size, in points, at [`PRINT_WIDTH_MM`].
pub const MIN_TEXT_PT: f64 = 8.0;

/// Pixels per typographic point for a figure `width` pixels wide printed at
/// [`PRINT_WIDTH_MM`] (1 pt = 25.4/72 mm).
///
/// ```
/// // 85 mm at 300 dpi is 1004 pixels: 1 pt is 300/72 pixels.
/// let k = wheelrail_plot::pixels_per_point(1004);
/// assert!((k - 300.0 / 72.0).abs() < 0.01);
/// ```
pub fn pixels_per_point(width: u32) -> f64 {
    f64::from(width) / PRINT_WIDTH_MM * 25.4 / 72.0
}

/// A branch of periodic orbits from continuation, drawn over a bifurcation diagram: its
/// points (parameter, section coordinate, stable) joined by a solid line where stable and
/// a dashed line where unstable, and its bifurcation points marked and labelled.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Branch {
    /// Legend text; empty for none.
    pub label: String,
    /// The points in continuation order: (parameter, section coordinate, stable).
    pub points: Vec<(f64, f64, bool)>,
    /// Marked points: (parameter, section coordinate, label such as `"PD"` or `"NS"`).
    pub marks: Vec<(f64, f64, String)>,
}

impl Axes {
    /// Axes with the given texts and ranges that follow the data.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range: None,
            y_range: None,
            x_secondary: None,
            y_log: false,
        }
    }

    /// The same axes with a fixed horizontal range.
    pub fn with_x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// The same axes with a fixed vertical range.
    pub fn with_y_range(mut self, min: f64, max: f64) -> Self {
        self.y_range = Some((min, max));
        self
    }

    /// The same axes with a logarithmic vertical axis.
    pub fn with_y_log(mut self) -> Self {
        self.y_log = true;
        self
    }

    /// The same axes with a second scale `scale · x + offset` along the top edge.
    pub fn with_x_secondary(mut self, label: impl Into<String>, scale: f64, offset: f64) -> Self {
        self.x_secondary = Some(SecondaryAxis {
            label: label.into(),
            scale,
            offset,
        });
        self
    }
}

/// Pixel size of a whole figure (PNG size and SVG view box).
///
/// Both sides must lie in [`FigureSize::MIN`]`..=`[`FigureSize::MAX`].
/// Text sizes and line widths are set in points for the figure printed
/// [`PRINT_WIDTH_MM`] wide (see [`pixels_per_point`]), so they grow with the width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSize {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl FigureSize {
    /// Smallest accepted side, in pixels.
    pub const MIN: u32 = 200;
    /// Largest accepted side, in pixels.
    pub const MAX: u32 = 10_000;

    /// A figure size in pixels.
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height }
    }
}

impl Default for FigureSize {
    /// 1000 × 750 pixels.
    fn default() -> Self {
        Self::new(1000, 750)
    }
}

/// Window of a Poincaré-map "partial enlargement": `(min, max)` per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zoom {
    /// Horizontal range of the enlarged view.
    pub x_range: (f64, f64),
    /// Vertical range of the enlarged view.
    pub y_range: (f64, f64),
}

impl Zoom {
    /// A zoom window from its horizontal and vertical ranges.
    pub fn new(x_range: (f64, f64), y_range: (f64, f64)) -> Self {
        Self { x_range, y_range }
    }
}

/// The files a figure function wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// The PNG file, `<stem>.png`.
    pub png: PathBuf,
    /// The SVG file, `<stem>.svg`.
    pub svg: PathBuf,
    /// Number of input points skipped because a coordinate was NaN or infinite
    /// (peaks included; in a panel, summed over its charts).
    pub non_finite: usize,
    /// The box of every tick label drawn, in PNG pixels, from the layout (see
    /// [`overlapping_labels`]); empty for heat maps.
    pub tick_labels: Vec<LabelBox>,
}

/// Which scale a tick label belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TickAxis {
    /// The horizontal axis along the bottom.
    X,
    /// The vertical axis along the left.
    Y,
    /// The second horizontal scale along the top ([`SecondaryAxis`]).
    Secondary,
}

/// The box a tick label takes in the PNG, in pixels (`x0 < x1`, `y0 < y1`, y down), as the
/// layout placed it: the text size is plotters' estimate for the embedded font.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabelBox {
    /// Index of the chart in the figure (row by row).
    pub chart: usize,
    /// The scale.
    pub axis: TickAxis,
    /// The label's text.
    pub text: String,
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge.
    pub x1: i32,
    /// Bottom edge.
    pub y1: i32,
}

/// The pairs `(i, j)`, `i < j`, of tick labels of one axis of one chart whose boxes
/// overlap (touching edges do not count): a figure is legible when this is empty. Labels of
/// different axes are not compared: their offsets from the axes are plotters' own, and the
/// boxes place them at a common gap.
///
/// ```
/// use wheelrail_plot::{overlapping_labels, LabelBox, TickAxis};
/// let b = |x0, x1| LabelBox { chart: 0, axis: TickAxis::X, text: "1.5".into(), x0, y0: 0, x1, y1: 10 };
/// assert_eq!(overlapping_labels(&[b(0, 10), b(10, 20), b(15, 25)]), vec![(1, 2)]);
/// ```
pub fn overlapping_labels(labels: &[LabelBox]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (i, a) in labels.iter().enumerate() {
        for (j, b) in labels.iter().enumerate().skip(i + 1) {
            let apart = a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0;
            if a.chart == b.chart && a.axis == b.axis && !apart {
                out.push((i, j));
            }
        }
    }
    out
}

/// One chart of a [`panel`] figure; the data are borrowed.
///
/// Each variant draws like the function of the same name; `axes.title` is
/// the chart's caption (e.g. `"(a) Poincaré map"`).
#[derive(Debug, Clone, Copy)]
pub enum Panel<'a> {
    /// Scatter like [`bifurcation`].
    Bifurcation {
        /// Overlaid series.
        series: &'a [Series],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Scatter like [`bifurcation`] with continuation branches drawn over it.
    Branches {
        /// Overlaid series.
        series: &'a [Series],
        /// The branches.
        branches: &'a [Branch],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Scatter like [`poincare`] without zoom; for an enlarged view set `axes` ranges.
    Poincare {
        /// Overlaid series.
        series: &'a [Series],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Lines like [`phase_plane`].
    PhasePlane {
        /// Trajectories.
        series: &'a [Series],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Lines like [`time_history`].
    TimeHistory {
        /// Signals.
        series: &'a [Series],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Line with labelled peaks like [`spectrum`].
    Spectrum {
        /// The amplitude spectrum.
        series: &'a Series,
        /// Peaks `(frequency, amplitude)` to mark.
        peaks: &'a [(f64, f64)],
        /// Texts and ranges.
        axes: &'a Axes,
    },
    /// Line with peaks marked like [`Panel::Spectrum`], each labelled with its own text
    /// (e.g. its combination `2ω₀ − ω₂`) instead of its frequency.
    LabelledSpectrum {
        /// The amplitude spectrum.
        series: &'a Series,
        /// Peaks `(frequency, amplitude, label)` to mark, the most important first (a label
        /// that would overlap one drawn before it is left out).
        peaks: &'a [(f64, f64, String)],
        /// Texts and ranges.
        axes: &'a Axes,
    },
}

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Reading or writing a file failed.
    #[error("I/O error on `{path}`: {source}")]
    Io {
        /// The file concerned (possibly the temporary file).
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// plotters failed while drawing or encoding.
    #[error("drawing `{path}` failed: {message}")]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// plotters' error message.
        message: String,
    },
    /// A chart has no finite point to draw (no series, empty series, or only NaN/∞).
    #[error("{figure} `{stem}`: no finite data points to draw")]
    EmptyData {
        /// Which chart, e.g. `"Poincaré map"` or `"panel 2 (time history)"`.
        figure: String,
        /// The figure's stem path.
        stem: PathBuf,
    },
    /// A series has `x` and `y` of different lengths.
    #[error("{figure} `{stem}`: series \"{label}\" has {x_len} x values but {y_len} y values")]
    LengthMismatch {
        /// Which chart.
        figure: String,
        /// The figure's stem path.
        stem: PathBuf,
        /// The series' label.
        label: String,
        /// Length of `x`.
        x_len: usize,
        /// Length of `y`.
        y_len: usize,
    },
    /// A fixed axis range is not finite or has `min >= max`.
    #[error("{figure} `{stem}`: invalid {axis} range [{min}, {max}] (need finite min < max)")]
    InvalidRange {
        /// Which chart.
        figure: String,
        /// The figure's stem path.
        stem: PathBuf,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Given minimum.
        min: f64,
        /// Given maximum.
        max: f64,
    },
    /// A zoom window is not finite or has `min >= max` on an axis.
    #[error(
        "Poincaré map `{stem}`: invalid zoom window x [{}, {}], y [{}, {}] (need finite min < max on both axes)",
        zoom.x_range.0, zoom.x_range.1, zoom.y_range.0, zoom.y_range.1
    )]
    InvalidZoom {
        /// The figure's stem path.
        stem: PathBuf,
        /// The rejected window.
        zoom: Zoom,
    },
    /// A secondary axis has a non-finite or zero scale, or a non-finite offset.
    #[error(
        "{figure} `{stem}`: invalid secondary axis {scale}·x + {offset} (need a finite, non-zero scale)"
    )]
    InvalidSecondaryAxis {
        /// Which chart.
        figure: String,
        /// The figure's stem path.
        stem: PathBuf,
        /// The scale.
        scale: f64,
        /// The offset.
        offset: f64,
    },
    /// The figure size is outside [`FigureSize::MIN`]`..=`[`FigureSize::MAX`].
    #[error(
        "`{stem}`: figure size {width}×{height} outside {}..={} pixels per side",
        FigureSize::MIN,
        FigureSize::MAX
    )]
    InvalidSize {
        /// The figure's stem path.
        stem: PathBuf,
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// The stem has no file name (e.g. empty or ending in `..`).
    #[error("`{stem}` is not usable as a file stem")]
    InvalidStem {
        /// The rejected stem.
        stem: PathBuf,
    },
    /// [`panel`] was called without charts, or with more than the grid holds.
    #[error("panel figure `{stem}`: no panels given, or more than the grid holds")]
    NoPanels {
        /// The figure's stem path.
        stem: PathBuf,
    },
}

/// Writes a bifurcation diagram: a scatter of (parameter value, section
/// coordinate) for each series, overlaid in palette colours, with a legend
/// when labelled (e.g. `"sweep up"` blue, `"sweep down"` red).
///
/// Points on an already drawn pixel of the same series are skipped (see the
/// crate docs); markers are larger when there are only a few points.
///
/// ```
/// use wheelrail_plot::{bifurcation, Axes, FigureSize, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-bif-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let (mut p, mut x) = (Vec::new(), Vec::new());
/// for i in 0..300 {
///     let r = 2.9 + i as f64 * 0.0036;
///     let mut v = 0.5;
///     for k in 0..300 {
///         v = r * v * (1.0 - v);
///         if k >= 250 {
///             p.push(r);
///             x.push(v);
///         }
///     }
/// }
/// let up = Series::new("sweep up", p, x);
/// let axes = Axes::new("Bifurcation diagram", "μ", "x₁ / mm");
/// let w = bifurcation(&dir.join("bif"), &[up], &axes, FigureSize::default())?;
/// assert!(std::fs::metadata(&w.svg).unwrap().len() > 0);
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn bifurcation(
    stem: &Path,
    series: &[Series],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::Bifurcation { series, axes };
    let chart = prepare::prepare(stem, "bifurcation diagram", &panel, None)?;
    render::write(stem, size, &render::Layout::Single(Box::new(chart)))
}

/// Writes a bifurcation diagram with continuation branches over it: the scatter of
/// [`bifurcation`], then each [`Branch`] as a black line, solid where stable and dashed
/// where unstable, with its marked points as labelled diamonds.
///
/// ```
/// use wheelrail_plot::{bifurcation_with_branches, Axes, Branch, FigureSize, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-branch-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// // The logistic map's fixed point 1 − 1/μ: stable below μ = 3, a period doubling there.
/// let mu: Vec<f64> = (0..101).map(|i| 2.5 + i as f64 * 0.01).collect();
/// let fixed = Branch {
///     label: "fixed point".into(),
///     points: mu.iter().map(|&m| (m, 1.0 - 1.0 / m, m < 3.0)).collect(),
///     marks: vec![(3.0, 2.0 / 3.0, "PD".into())],
/// };
/// let axes = Axes::new("", "μ", "x");
/// bifurcation_with_branches(&dir.join("b"), &[Series::new("", mu.clone(), mu.iter().map(|m| 1.0 - 1.0 / m).collect())], &[fixed], &axes, FigureSize::default())?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn bifurcation_with_branches(
    stem: &Path,
    series: &[Series],
    branches: &[Branch],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::Branches {
        series,
        branches,
        axes,
    };
    let chart = prepare::prepare(stem, "bifurcation diagram", &panel, None)?;
    render::write(stem, size, &render::Layout::Single(Box::new(chart)))
}

/// Writes a Poincaré map: a scatter of two section coordinates per series.
///
/// Without `zoom` the figure is one chart. With `zoom` the figure is split
/// into two side-by-side charts: on the left the whole map with the zoom
/// window outlined, on the right the window enlarged (caption `"partial
/// enlargement"`, none when the title is empty), so both views share one file; choose
/// a wide `size` (e.g. 1600 × 750). For the enlargement alone, pass the window
/// as `axes.x_range` / `axes.y_range` and no zoom. The zoom window must be
/// finite with min < max on both axes; it may be empty of points. Points are
/// de-duplicated per pixel as for [`bifurcation`]; a periodic orbit's few
/// section points get large markers.
///
/// ```
/// use wheelrail_plot::{poincare, Axes, FigureSize, Series, Zoom};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-poi-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let pts = (0..2000).map(|i| {
///     let a = i as f64 * 0.618_034 * std::f64::consts::TAU;
///     (a.cos(), 0.5 * a.sin())
/// });
/// let map = Series::from_points("", pts);
/// let axes = Axes::new("Poincaré map", "x₁", "ẋ₁");
/// let zoom = Zoom::new((0.6, 1.05), (-0.3, 0.3));
/// let w = poincare(&dir.join("map"), &[map], &axes, Some(zoom), FigureSize::new(1600, 750))?;
/// assert!(w.png.exists());
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn poincare(
    stem: &Path,
    series: &[Series],
    axes: &Axes,
    zoom: Option<Zoom>,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::Poincare { series, axes };
    let layout = match zoom {
        None => render::Layout::Single(Box::new(prepare::prepare(
            stem,
            "Poincaré map",
            &panel,
            None,
        )?)),
        Some(zoom) => {
            prepare::check_zoom(stem, zoom)?;
            let mut full = prepare::prepare(stem, "Poincaré map", &panel, None)?;
            full.mark = Some(zoom);
            let mut enlarged = prepare::prepare(stem, "Poincaré map", &panel, Some(zoom))?;
            // The enlarged view's caption stays short: a half-width chart at print size.
            enlarged.title = if axes.title.is_empty() {
                String::new()
            } else {
                "partial enlargement".to_string()
            };
            // Both charts read the same input: count skipped points once.
            enlarged.non_finite = 0;
            // The same markers in both views.
            enlarged.marker_count = Some(
                full.series
                    .iter()
                    .map(|s| s.runs.iter().map(Vec::len).sum::<usize>())
                    .sum(),
            );
            render::Layout::Row(vec![full, enlarged])
        }
    };
    render::write(stem, size, &layout)
}

/// Writes a phase plane: each series is a trajectory line (x, x′).
///
/// ```
/// use wheelrail_plot::{phase_plane, Axes, FigureSize, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-phase-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
/// let x = t.iter().map(|t| (-0.05 * t).exp() * t.cos()).collect();
/// let v = t.iter().map(|t| -(-0.05 * t).exp() * (t.sin() + 0.05 * t.cos())).collect();
/// let axes = Axes::new("Phase plane", "x₁", "ẋ₁");
/// phase_plane(&dir.join("phase"), &[Series::new("", x, v)], &axes, FigureSize::default())?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn phase_plane(
    stem: &Path,
    series: &[Series],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::PhasePlane { series, axes };
    let chart = prepare::prepare(stem, "phase plane", &panel, None)?;
    render::write(stem, size, &render::Layout::Single(Box::new(chart)))
}

/// Writes a time history: each series is a line (t, x).
///
/// To show only a late stretch (e.g. after transients), set `axes.x_range`;
/// the vertical range then follows the visible part.
///
/// ```
/// use wheelrail_plot::{time_history, Axes, FigureSize, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-time-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let t: Vec<f64> = (0..5000).map(|i| i as f64 * 0.002).collect();
/// let x = t.iter().map(|t| (6.0 * t).sin() + 0.3 * (17.0 * t).sin()).collect();
/// let axes = Axes::new("Time history", "t / s", "x₁ / mm").with_x_range(5.0, 10.0);
/// time_history(&dir.join("time"), &[Series::new("", t, x)], &axes, FigureSize::default())?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn time_history(
    stem: &Path,
    series: &[Series],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::TimeHistory { series, axes };
    let chart = prepare::prepare(stem, "time history", &panel, None)?;
    render::write(stem, size, &render::Layout::Single(Box::new(chart)))
}

/// Writes an amplitude spectrum: a line (frequency, amplitude) and, at each
/// `(frequency, amplitude)` of `peaks`, a small red marker labelled with the
/// frequency (4 significant digits).
///
/// The vertical range starts at 0 when no amplitude is negative and leaves
/// head room for the labels. Labels of peaks closer than a label width overlap.
///
/// ```
/// use wheelrail_plot::{spectrum, Axes, FigureSize, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-spec-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let f: Vec<f64> = (0..500).map(|i| i as f64 * 0.1).collect();
/// let a = f.iter().map(|f| 1.0 / (1.0 + (f - 12.5) * (f - 12.5)) + 0.4 / (1.0 + (f - 25.0) * (f - 25.0))).collect();
/// let axes = Axes::new("Amplitude spectrum", "f / Hz", "amplitude");
/// spectrum(&dir.join("spec"), &Series::new("", f, a), &[(12.5, 1.0), (25.0, 0.4)], &axes, FigureSize::default())?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn spectrum(
    stem: &Path,
    series: &Series,
    peaks: &[(f64, f64)],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
    let panel = Panel::Spectrum {
        series,
        peaks,
        axes,
    };
    let chart = prepare::prepare(stem, "amplitude spectrum", &panel, None)?;
    render::write(stem, size, &render::Layout::Single(Box::new(chart)))
}

/// Writes several charts into one figure under a common `title` (empty for none).
///
/// Layout: 1–3 charts in one row, 4 as 2 × 2, more in a grid of
/// ⌈√n⌉ columns, filled row by row. Each chart is drawn like its function
/// (see [`Panel`]); errors name the chart as `"panel <i> (<kind>)"`, counted
/// from 1. The paper's Figs 10–19 are `[Poincare, Spectrum, TimeHistory, PhasePlane]`.
///
/// ```
/// use wheelrail_plot::{panel, Axes, FigureSize, Panel, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-panel-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
/// let x: Vec<f64> = t.iter().map(|t| t.sin()).collect();
/// let v: Vec<f64> = t.iter().map(|t| t.cos()).collect();
/// let time = Series::new("", t, x.clone());
/// let phase = Series::new("", x, v);
/// let (ta, pa) = (Axes::new("(a) time history", "t / s", "x₁"), Axes::new("(b) phase plane", "x₁", "ẋ₁"));
/// let charts = [
///     Panel::TimeHistory { series: std::slice::from_ref(&time), axes: &ta },
///     Panel::PhasePlane { series: std::slice::from_ref(&phase), axes: &pa },
/// ];
/// panel(&dir.join("case"), "μ = 0.25", &charts, FigureSize::new(1400, 600))?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn panel(
    stem: &Path,
    title: &str,
    panels: &[Panel<'_>],
    size: FigureSize,
) -> Result<Written, PlotError> {
    let n = panels.len();
    let cols = match n {
        1..=3 => n,
        4 => 2,
        _ => (n as f64).sqrt().ceil() as usize,
    };
    panel_grid(stem, title, panels, (n.div_ceil(cols.max(1)), cols), size)
}

/// [`panel`] with the charts in a grid of `(rows, cols)`, filled row by row: e.g.
/// `(2, 1)` stacks an up and a down sweep, `(3, 1)` three maps in one column.
///
/// ```
/// use wheelrail_plot::{panel_grid, Axes, FigureSize, Panel, Series};
///
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-grid-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let s = [Series::new("", vec![0.0, 1.0, 2.0], vec![1.0, 0.0, 1.0])];
/// let (a, b) = (Axes::new("(a) up", "μ", "x"), Axes::new("(b) down", "μ", "x"));
/// let charts = [Panel::Bifurcation { series: &s, axes: &a }, Panel::Bifurcation { series: &s, axes: &b }];
/// panel_grid(&dir.join("pair"), "", &charts, (2, 1), FigureSize::new(1000, 1100))?;
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn panel_grid(
    stem: &Path,
    title: &str,
    panels: &[Panel<'_>],
    (rows, cols): (usize, usize),
    size: FigureSize,
) -> Result<Written, PlotError> {
    if panels.is_empty() || rows * cols < panels.len() {
        return Err(PlotError::NoPanels {
            stem: stem.to_path_buf(),
        });
    }
    let mut charts = Vec::with_capacity(panels.len());
    for (i, p) in panels.iter().enumerate() {
        let figure = format!("panel {} ({})", i + 1, prepare::kind_name(p));
        charts.push(prepare::prepare(stem, &figure, p, None)?);
    }
    render::write(
        stem,
        size,
        &render::Layout::Grid {
            title: title.to_string(),
            rows,
            cols,
            charts,
        },
    )
}
