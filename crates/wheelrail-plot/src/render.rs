//! Drawing prepared charts with plotters, and writing the PNG and SVG files.

use std::collections::HashSet;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::Once;
use std::sync::atomic::{AtomicUsize, Ordering};

use plotters::coord::Shift;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::prepare::{Chart, Corner, Kind};
use crate::{
    FONT_FAMILY, FigureSize, LabelBox, MIN_TEXT_PT, PALETTE, PlotError, TickAxis, Written,
    pixels_per_point,
};

static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static FONT_ONCE: Once = Once::new();

/// Colour of the spectrum peak markers; distinct from the first series colour.
const PEAK_COLOR: RGBColor = RGBColor(214, 39, 40);
const GRID_COLOR: RGBColor = RGBColor(228, 228, 228);

/// Arrangement of the charts in a figure.
pub(crate) enum Layout {
    Single(Box<Chart>),
    /// Side by side, equal widths.
    Row(Vec<Chart>),
    /// A grid under a common title, filled row by row.
    Grid {
        title: String,
        rows: usize,
        cols: usize,
        charts: Vec<Chart>,
    },
}

impl Layout {
    fn charts(&self) -> &[Chart] {
        match self {
            Layout::Single(c) => std::slice::from_ref(c.as_ref()),
            Layout::Row(cs) | Layout::Grid { charts: cs, .. } => cs,
        }
    }
}

/// Registers the embedded font with plotters (once per process).
pub(crate) fn register_font() {
    // register_font only fails on unparsable font data; the embedded font is
    // fixed, and a failure would surface as a drawing error anyway.
    FONT_ONCE.call_once(|| {
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES);
    });
}

/// Draws `layout` to `<stem>.png` and `<stem>.svg` via temporary files.
pub(crate) fn write(stem: &Path, size: FigureSize, layout: &Layout) -> Result<Written, PlotError> {
    if stem.file_name().is_none() {
        return Err(PlotError::InvalidStem {
            stem: stem.to_path_buf(),
        });
    }
    let sides = FigureSize::MIN..=FigureSize::MAX;
    if !sides.contains(&size.width) || !sides.contains(&size.height) {
        return Err(PlotError::InvalidSize {
            stem: stem.to_path_buf(),
            width: size.width,
            height: size.height,
        });
    }
    register_font();

    // Unique per process and call, so concurrent writers never share a temporary file.
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let tag = format!(
        ".{}-{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let png = with_suffix(stem, ".png");
    let svg = with_suffix(stem, ".svg");
    let png_tmp = with_suffix(stem, &format!("{tag}.png"));
    let svg_tmp = with_suffix(stem, &format!("{tag}.svg"));

    let mut tick_labels = Vec::new();
    let result = render_png(&png_tmp, size, layout, &mut tick_labels)
        .and_then(|()| render_svg(&svg_tmp, size, layout))
        .and_then(|()| rename(&png_tmp, &png))
        .and_then(|()| rename(&svg_tmp, &svg));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&png_tmp);
        let _ = std::fs::remove_file(&svg_tmp);
        return Err(e);
    }
    Ok(Written {
        png,
        svg,
        non_finite: layout.charts().iter().map(|c| c.non_finite).sum(),
        tick_labels,
    })
}

/// `stem` with `suffix` appended to its file name (not replacing an extension).
pub(crate) fn with_suffix(stem: &Path, suffix: &str) -> PathBuf {
    let mut s = OsString::from(stem.as_os_str());
    s.push(suffix);
    PathBuf::from(s)
}

fn rename(from: &Path, to: &Path) -> Result<(), PlotError> {
    std::fs::rename(from, to).map_err(|source| PlotError::Io {
        path: to.to_path_buf(),
        source,
    })
}

fn draw_error<E: std::error::Error + Send + Sync>(
    path: &Path,
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn render_png(
    path: &Path,
    size: FigureSize,
    layout: &Layout,
    labels: &mut Vec<LabelBox>,
) -> Result<(), PlotError> {
    // Creating the file first reports a missing directory or lacking
    // permission as a plain I/O error rather than an opaque encoder error.
    std::fs::File::create(path).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let root = BitMapBackend::new(path, (size.width, size.height)).into_drawing_area();
    draw_layout(&root, layout, true, Some(labels)).map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// The SVG is drawn this many times the figure's size and shown at the figure's size (its
/// `width` and `height`, the `viewBox` keeping the drawn size), so that its coordinates,
/// whole numbers in plotters' backends, resolve a quarter pixel: curves such as phase
/// planes are not faceted to the pixel grid. Every size in the layout follows the width
/// ([`pixels_per_point`]), so the figure is the same.
pub(crate) const SVG_SUBPIXELS: u32 = 4;

fn render_svg(path: &Path, size: FigureSize, layout: &Layout) -> Result<(), PlotError> {
    // Drawing into memory keeps file I/O (and its errors) in our hands.
    let mut doc = String::new();
    let drawn = (size.width * SVG_SUBPIXELS, size.height * SVG_SUBPIXELS);
    {
        let root = SVGBackend::with_string(&mut doc, drawn).into_drawing_area();
        draw_layout(&root, layout, false, None).map_err(|e| draw_error(path, e))?;
        root.present().map_err(|e| draw_error(path, e))?;
    }
    let doc = doc.replacen(
        &format!("width=\"{}\" height=\"{}\"", drawn.0, drawn.1),
        &format!("width=\"{}\" height=\"{}\"", size.width, size.height),
        1,
    );
    std::fs::write(path, doc).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// plotters draws a font of nominal size s with an em of s/1.24 pixels in both backends
/// (its SVG backend writes `font-size` = s/1.24; measured in the bitmap: nominal 100 gives
/// DejaVu Sans capitals 60 pixels high, an em of 60/0.729 = 82 pixels).
const PLOTTERS_FONT_SCALE: f64 = 1.24;

/// The font whose em is `size` pixels.
pub(crate) fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(
        FontFamily::Name(FONT_FAMILY),
        size * PLOTTERS_FONT_SCALE,
        FontStyle::Normal,
    )
}

/// Text sizes in points at the print width (see the crate docs).
pub(crate) mod pt {
    /// Tick labels, legends, peak labels.
    pub const TICK: f64 = super::MIN_TEXT_PT;
    /// Axis titles and chart captions.
    pub const LABEL: f64 = 9.0;
    /// The figure title.
    pub const TITLE: f64 = 10.0;
    /// Line width of data lines.
    pub const LINE: f64 = 0.4;
}

/// `raster` selects our own line rasteriser (bitmaps) over backend paths (SVG).
/// `labels`, when given, receives the box of every tick label drawn.
fn draw_layout<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    raster: bool,
    mut labels: Option<&mut Vec<LabelBox>>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    // Points to pixels for the whole figure printed at the print width.
    let k = pixels_per_point(root.dim_in_pixel().0);
    match layout {
        Layout::Single(chart) => draw_chart(root, chart, raster, k, (0, labels)),
        Layout::Row(charts) => {
            for (i, (area, chart)) in root
                .split_evenly((1, charts.len()))
                .iter()
                .zip(charts)
                .enumerate()
            {
                draw_chart(area, chart, raster, k, (i, labels.as_deref_mut()))?;
            }
            Ok(())
        }
        Layout::Grid {
            title,
            rows,
            cols,
            charts,
        } => {
            let area = if title.is_empty() {
                root.clone()
            } else {
                // titled() puts the text flush with the top edge; leave a gap.
                let top = (3.0 * k).round() as u32;
                root.margin(top, 0, 0, 0)
                    .titled(title, font(pt::TITLE * k))?
            };
            for (i, (cell, chart)) in area
                .split_evenly((*rows, *cols))
                .iter()
                .zip(charts)
                .enumerate()
            {
                draw_chart(cell, chart, raster, k, (i, labels.as_deref_mut()))?;
            }
            Ok(())
        }
    }
}

/// At most `max + 1` ticks at multiples of 1, 2 or 5 × 10^k inside `range`.
fn nice_ticks((lo, hi): (f64, f64), max: usize) -> Vec<f64> {
    let ticks_at = |step: f64| {
        // Tolerance keeps ticks that sit on the range ends despite rounding.
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        (first, last)
    };
    // The finest step of 1, 2 or 5 × 10^k that gives at most max + 1 ticks: as many ticks
    // as allowed, never a single one where the range holds two.
    let raw = (hi - lo) / max.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor() - 1.0);
    let step = (0..12)
        .map(|i| [1.0, 2.0, 5.0][i % 3] * magnitude * 10f64.powi((i / 3) as i32))
        .find(|&step| {
            let (a, b) = ticks_at(step);
            b - a <= max as i64
        })
        .unwrap_or(10.0 * raw);
    let (first, last) = ticks_at(step);
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Tick label format chosen from the tick spacing, so that all ticks of an
/// axis have the same, minimal number of decimals.
#[derive(Clone, Copy)]
struct TickFormat {
    scientific: bool,
    decimals: usize,
    step: f64,
    /// The values are decades: label v as 10^v.
    log: bool,
}

/// Superscript digits and minus sign.
fn superscript(k: i64) -> String {
    let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if k < 0 {
        out.push('⁻');
    }
    for c in k.unsigned_abs().to_string().chars() {
        out.push(digits[c.to_digit(10).unwrap_or(0) as usize]);
    }
    out
}

/// Ticks of a logarithmic axis (in decades): whole decades, every second or fifth one when
/// there are many.
fn log_ticks((lo, hi): (f64, f64), max: usize) -> Vec<f64> {
    let (a, b) = (lo.ceil() as i64, hi.floor() as i64);
    let n = (b - a + 1).max(1) as usize;
    let every = [1usize, 2, 5, 10]
        .into_iter()
        .find(|e| n.div_ceil(*e) <= max.max(1) + 1)
        .unwrap_or(10);
    (a..=b)
        .filter(|k| k.rem_euclid(every as i64) == 0)
        .map(|k| k as f64)
        .collect()
}

/// Smallest number of decimals (at most `max`) that writes `v` exactly
/// enough (relative 10⁻⁶). A non-zero `v` needs at least its first significant digit (a
/// step of 2e-7 is not "0": the ticks of a narrow range would all read the same).
fn decimals_for(v: f64, max: usize) -> usize {
    (0..=max)
        .find(|&d| {
            let s = v * 10f64.powi(d as i32);
            (v == 0.0 || s.abs() >= 0.5) && (s - s.round()).abs() <= 1e-6 * s.abs().max(1.0)
        })
        .unwrap_or(max)
}

impl TickFormat {
    fn new(ticks: &[f64], range: (f64, f64)) -> Self {
        // A single tick is written with the decimals of its own value.
        let step = match ticks {
            [a, b, ..] => (b - a).abs(),
            [v] if *v != 0.0 => 10f64.powi(-(decimals_for(*v, 6) as i32)),
            _ => (range.1 - range.0).abs(),
        };
        let mag = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scientific = mag >= 1e5 || (mag > 0.0 && mag < 1e-3);
        let decimals = if scientific {
            let exponent = mag.log10().floor() as i32;
            decimals_for(step / 10f64.powi(exponent), 6)
        } else {
            decimals_for(step, 10)
        };
        Self {
            scientific,
            decimals,
            step,
            log: false,
        }
    }

    fn log() -> Self {
        Self {
            scientific: false,
            decimals: 0,
            step: 1.0,
            log: true,
        }
    }

    fn format(&self, v: f64) -> String {
        if self.log {
            return format!("10{}", superscript(v.round() as i64));
        }
        // Ticks at zero come out as ±1e-17 from floating-point steps.
        let v = if v.abs() < 1e-9 * self.step { 0.0 } else { v };
        if self.scientific && v == 0.0 {
            "0".to_string()
        } else if self.scientific {
            format!("{:.*e}", self.decimals, v)
        } else {
            format!("{:.*}", self.decimals, v)
        }
    }
}

/// A peak's frequency with 4 significant digits, trailing zeros trimmed.
fn peak_label(f: f64) -> String {
    if f == 0.0 {
        return "0".to_string();
    }
    let exponent = f.abs().log10().floor() as i32;
    if !(-3..5).contains(&exponent) {
        return format!("{f:.3e}");
    }
    let s = format!("{:.*}", (3 - exponent).max(0) as usize, f);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn series_color(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

fn legend_position(corner: Corner) -> SeriesLabelPosition {
    match corner {
        Corner::UpperRight => SeriesLabelPosition::UpperRight,
        Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
        Corner::LowerRight => SeriesLabelPosition::LowerRight,
        Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
    }
}

/// Draws chart `index` of a figure; `labels`, when given, receives its tick label boxes.
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    raster: bool,
    k: f64,
    (index, labels): (usize, Option<&mut Vec<LabelBox>>),
) -> DrawResult<DB> {
    let (w, h) = area.dim_in_pixel();
    let px = |v: f64| (v * k).round().max(1.0) as u32;
    let tick_size = pt::TICK * k;
    let desc_size = pt::LABEL * k;
    let tick_font = font(tick_size);
    let desc_font = font(desc_size);

    // About one tick per 35 pt across and 25 pt up, at least three.
    let nx = (f64::from(w) / (35.0 * k)).clamp(3.0, 8.0) as usize;
    let ny = (f64::from(h) / (25.0 * k)).clamp(3.0, 8.0) as usize;
    let (y_ticks, yf) = if c.y_log {
        (log_ticks(c.y_range, ny), TickFormat::log())
    } else {
        let t = nice_ticks(c.y_range, ny);
        let f = TickFormat::new(&t, c.y_range);
        (t, f)
    };
    let text_width = |text: &str| -> Result<u32, DrawingAreaErrorKind<DB::ErrorType>> {
        Ok(area
            .estimate_text_size(text, &TextStyle::from(tick_font.clone()))?
            .0)
    };
    let mut y_tick_width = 0;
    for v in &y_ticks {
        y_tick_width = y_tick_width.max(text_width(&yf.format(*v))?);
    }
    // As many x ticks as fit (each label and a gap of 5 pt within the spacing of the ticks),
    // but two at least where the range holds two: the finest fitting set, else the coarsest
    // set of two or more.
    let plot_width = f64::from(w) - f64::from(y_tick_width) - (pt::LABEL + 21.0) * k;
    let mut fitting = None;
    let mut coarsest_two = None;
    for max in (1..=nx).rev() {
        let ticks = nice_ticks(c.x_range, max);
        let format = TickFormat::new(&ticks, c.x_range);
        let mut widest = 0;
        for v in &ticks {
            widest = widest.max(text_width(&format.format(*v))?);
        }
        let step = match ticks.as_slice() {
            [a, b, ..] => b - a,
            _ => c.x_range.1 - c.x_range.0,
        };
        let spacing = plot_width * step / (c.x_range.1 - c.x_range.0);
        let needed = f64::from(widest) + 5.0 * k;
        if ticks.len() >= 2 {
            if needed <= spacing && fitting.is_none() {
                fitting = Some((ticks.clone(), format));
            }
            coarsest_two = Some((ticks, format, needed / spacing));
        } else if fitting.is_none() && coarsest_two.is_none() && max == 1 {
            fitting = Some((ticks, format));
        }
    }
    // Where no set of two or more fits (long labels on a narrow range, such as 1.582 …
    // 1.588 in half a column), every m-th tick of the coarsest set, m the least that fits:
    // labels never overlap.
    let thinned = coarsest_two.map(|(ticks, format, ratio)| {
        let m = ratio.ceil().max(1.0) as usize;
        let kept = ticks.into_iter().step_by(m).collect::<Vec<f64>>();
        (kept, format)
    });
    let (x_ticks, xf) = fitting.or(thinned).unwrap_or_else(|| {
        let t = nice_ticks(c.x_range, nx);
        let f = TickFormat::new(&t, c.x_range);
        (t, f)
    });

    // The secondary scale's ticks along the top, in primary coordinates.
    let secondary = c.secondary.as_ref().map(|sec| {
        let map = |x: f64| sec.scale * x + sec.offset;
        let (a, b) = (map(c.x_range.0), map(c.x_range.1));
        let range = (a.min(b), a.max(b));
        let ticks = nice_ticks(range, nx);
        let format = TickFormat::new(&ticks, range);
        let at: Vec<(f64, String)> = ticks
            .iter()
            .map(|v| ((v - sec.offset) / sec.scale, format.format(*v)))
            .filter(|(x, _)| *x >= c.x_range.0 && *x <= c.x_range.1)
            .collect();
        (at, sec.label.clone())
    });
    let top_area = match &secondary {
        Some(_) => (tick_size + desc_size + 8.0 * k).round() as u32,
        None => 0,
    };

    // The caption goes above everything, the secondary scale included.
    let titled;
    let area = if c.title.is_empty() {
        area
    } else {
        let gap = (2.0 * k).round() as u32;
        titled = area
            .margin(gap, 0, 0, 0)
            .titled(&c.title, font(pt::LABEL * k))?;
        &titled
    };
    let mut builder = ChartBuilder::on(area);
    // The secondary scale is drawn by hand in the top margin (a top label area would make
    // plotters repeat the primary tick labels there).
    builder
        .margin(px(3.0))
        .margin_top(px(3.0) + top_area)
        .margin_right(px(8.0))
        .x_label_area_size((tick_size + desc_size + 5.0 * k).round() as u32)
        .y_label_area_size(y_tick_width + (desc_size + 5.0 * k).round() as u32);
    let (x_tick_values, y_tick_values) = (x_ticks.clone(), y_ticks.clone());
    let mut chart = builder.build_cartesian_2d(
        TickedAxis::new(c.x_range, x_ticks, xf),
        TickedAxis::new(c.y_range, y_ticks, yf),
    )?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .bold_line_style(GRID_COLOR)
        .axis_style(BLACK)
        .draw()?;

    if let Some(labels) = labels {
        // The tick labels as plotters places them: centred under their tick below the
        // plot, right-aligned left of it, and the secondary scale's centred above the top
        // edge; the gap to the axis is the same for all labels of an axis, so it does not
        // change which labels overlap.
        let style = TextStyle::from(tick_font.clone());
        let (left, bottom) = chart.backend_coord(&(c.x_range.0, c.y_range.0));
        let (_, top) = chart.backend_coord(&(c.x_range.0, c.y_range.1));
        let gap = px(1.5) as i32;
        let mut push = |axis, text: String, (x, y): (i32, i32)| -> DrawResult<DB> {
            let (w, h) = area.estimate_text_size(&text, &style)?;
            let (w, h) = (w as i32, h as i32);
            let (x0, y0) = match axis {
                TickAxis::X => (x - w / 2, bottom + gap),
                TickAxis::Y => (left - gap - w, y - h / 2),
                TickAxis::Secondary => (x - w / 2, top - gap - h),
            };
            labels.push(LabelBox {
                chart: index,
                axis,
                text,
                x0,
                y0,
                x1: x0 + w,
                y1: y0 + h,
            });
            Ok(())
        };
        for v in &x_tick_values {
            push(
                TickAxis::X,
                xf.format(*v),
                chart.backend_coord(&(*v, c.y_range.0)),
            )?;
        }
        for v in &y_tick_values {
            push(
                TickAxis::Y,
                yf.format(*v),
                chart.backend_coord(&(c.x_range.0, *v)),
            )?;
        }
        for (x, text) in secondary.iter().flat_map(|s| &s.0) {
            push(
                TickAxis::Secondary,
                text.clone(),
                chart.backend_coord(&(*x, c.y_range.1)),
            )?;
        }
    }

    match c.kind {
        Kind::Scatter => draw_scatter(&mut chart, c, k, raster)?,
        Kind::Line => draw_lines(&mut chart, c, k, raster)?,
    }
    draw_branches(&mut chart, c, k, raster)?;

    if !c.peaks.is_empty() {
        let r = px(1.2);
        let label_style =
            TextStyle::from(font(pt::TICK * k)).pos(Pos::new(HPos::Center, VPos::Bottom));
        let lift = -((r + px(1.0)) as i32);
        chart.draw_series(c.peaks.iter().map(|&(f, a)| {
            EmptyElement::at((f, a)) + Circle::new((0, 0), r, PEAK_COLOR.filled())
        }))?;
        // Labels in the order given (the strongest first), each only where it overlaps no
        // label drawn before it.
        let mut boxes: Vec<(i32, i32, i32, i32)> = Vec::new();
        let mut labels = Vec::new();
        for (i, &(f, a)) in c.peaks.iter().enumerate() {
            let text = c
                .peak_texts
                .get(i)
                .cloned()
                .flatten()
                .unwrap_or_else(|| peak_label(f));
            let (tw, th) = area.estimate_text_size(&text, &label_style)?;
            let (x, y) = chart.backend_coord(&(f, a));
            let b = (
                x - tw as i32 / 2 - px(1.0) as i32,
                x + tw as i32 / 2 + px(1.0) as i32,
                y + lift - th as i32,
                y + lift,
            );
            if boxes
                .iter()
                .all(|o| b.1 < o.0 || b.0 > o.1 || b.3 < o.2 || b.2 > o.3)
            {
                boxes.push(b);
                labels.push((f, a, text));
            }
        }
        chart.draw_series(labels.into_iter().map(|(f, a, text)| {
            EmptyElement::at((f, a)) + Text::new(text, (0, lift), label_style.clone())
        }))?;
    }

    if let Some(z) = c.mark {
        let corners = [(z.x_range.0, z.y_range.0), (z.x_range.1, z.y_range.1)];
        chart.draw_series(std::iter::once(Rectangle::new(
            corners,
            BLACK.stroke_width(px(0.8)),
        )))?;
    }

    // Frame the plot on all four sides (the mesh draws only the left and bottom axes).
    let frame = [(c.x_range.0, c.y_range.0), (c.x_range.1, c.y_range.1)];
    chart.draw_series(std::iter::once(Rectangle::new(
        frame,
        BLACK.stroke_width(px(0.5)),
    )))?;

    if let Some((ticks, label)) = &secondary {
        // Ticks pointing into the plot from the top edge, labels above, the title above them.
        let tick_len = (2.5 * k).round() as i32;
        let style = TextStyle::from(tick_font.clone()).pos(Pos::new(HPos::Center, VPos::Bottom));
        let gap = (1.5 * k).round() as i32;
        chart.draw_series(ticks.iter().map(|(x, text)| {
            EmptyElement::at((*x, c.y_range.1))
                + PathElement::new(vec![(0, 0), (0, tick_len)], BLACK.stroke_width(px(0.5)))
                + Text::new(text.clone(), (0, -gap), style.clone())
        }))?;
        let mid = 0.5 * (c.x_range.0 + c.x_range.1);
        let title_style = TextStyle::from(desc_font).pos(Pos::new(HPos::Center, VPos::Bottom));
        let lift = -(gap + (tick_size * 1.25).round() as i32);
        chart.draw_series(std::iter::once(
            EmptyElement::at((mid, c.y_range.1)) + Text::new(label.clone(), (0, lift), title_style),
        ))?;
    }

    if let Some(corner) = c.legend {
        chart
            .configure_series_labels()
            .position(legend_position(corner))
            .margin(px(3.0))
            .label_font(font(pt::TICK * k))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Colour of continuation branches and their marks.
const BRANCH_COLOR: RGBColor = RGBColor(0, 0, 0);

/// Continuation branches: stable pieces solid, unstable ones dashed (dash 3 pt, gap 2 pt),
/// bifurcation points as labelled diamonds.
fn draw_branches<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    c: &Chart,
    k: f64,
    raster: bool,
) -> DrawResult<DB> {
    let width = (1.0 * k).round().max(1.0) as u32;
    for b in &c.branches {
        let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
        for (stable, piece) in &b.pieces {
            if *stable {
                segments.push(piece.clone());
            } else {
                segments.extend(dashes(chart, piece, 3.0 * k, 2.0 * k));
            }
        }
        if raster {
            let area = chart.plotting_area().strip_coord_spec();
            let (ox, oy) = area.get_base_pixel();
            let mut result = Ok(());
            for seg in &segments {
                for w in seg.windows(2) {
                    let (a, b2) = (chart.backend_coord(&w[0]), chart.backend_coord(&w[1]));
                    thick_line_pixels(a, b2, width, |x, y, alpha| {
                        if result.is_ok() {
                            result = area.draw_pixel((x - ox, y - oy), &BRANCH_COLOR.mix(alpha));
                        }
                    });
                }
            }
            result?;
        } else {
            chart.draw_series(
                segments
                    .iter()
                    .map(|seg| PathElement::new(seg.clone(), BRANCH_COLOR.stroke_width(width))),
            )?;
        }
        if !b.label.is_empty() {
            let dx = (6.0 * k).round() as i32;
            let text = if b.pieces.iter().any(|(stable, _)| !stable) {
                format!("{} (dashed: unstable)", b.label)
            } else {
                b.label.clone()
            };
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(text)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + dx, y)], BRANCH_COLOR.stroke_width(width))
                });
        }
        let r = (2.5 * k).round() as i32;
        // Each label goes above right of its mark unless that box meets a label already
        // placed; then the first free of below right, above left, below left (two marks a
        // few pixels apart, such as two Neimark-Sacker points, keep both labels legible).
        let (char_w, text_h) = ((0.62 * pt::TICK * k) as i32, (pt::TICK * k) as i32);
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        let mut labelled = Vec::with_capacity(b.marks.len());
        for (p, label) in &b.marks {
            let (px, py) = chart.backend_coord(p);
            let w = char_w * label.chars().count() as i32;
            let options = [
                (
                    r + 2,
                    -r,
                    HPos::Left,
                    VPos::Bottom,
                    (px + r + 2, py - r - text_h),
                ),
                (r + 2, r, HPos::Left, VPos::Top, (px + r + 2, py + r)),
                (
                    -r - 2,
                    -r,
                    HPos::Right,
                    VPos::Bottom,
                    (px - r - 2 - w, py - r - text_h),
                ),
                (-r - 2, r, HPos::Right, VPos::Top, (px - r - 2 - w, py + r)),
            ];
            let free = |(x0, y0): (i32, i32)| {
                placed.iter().all(|&(a0, b0, a1, b1)| {
                    x0 + w <= a0 || a1 <= x0 || y0 + text_h <= b0 || b1 <= y0
                })
            };
            let choice = options.iter().find(|o| free(o.4)).unwrap_or(&options[0]);
            let (x0, y0) = choice.4;
            placed.push((x0, y0, x0 + w, y0 + text_h));
            labelled.push((
                *p,
                label.clone(),
                (choice.0, choice.1),
                Pos::new(choice.2, choice.3),
            ));
        }
        chart.draw_series(labelled.into_iter().map(|(p, label, offset, pos)| {
            let style = TextStyle::from(font(pt::TICK * k)).pos(pos);
            EmptyElement::at(p)
                + Polygon::new(vec![(0, -r), (r, 0), (0, r), (-r, 0)], WHITE.filled())
                + PathElement::new(
                    vec![(0, -r), (r, 0), (0, r), (-r, 0), (0, -r)],
                    BRANCH_COLOR.stroke_width(width),
                )
                + Text::new(label, offset, style)
        }))?;
    }
    // The legend names every style the branches use: a branch's entry says that its
    // unstable part is dashed (in its own label), and one entry shows the diamond of the
    // located points with the words of each mark drawn.
    let labelled = c.branches.iter().any(|b| !b.label.is_empty());
    let mut kinds: Vec<&str> = Vec::new();
    for (_, m) in c.branches.iter().flat_map(|b| &b.marks) {
        if !kinds.contains(&m.as_str()) {
            kinds.push(m);
        }
    }
    if labelled && !kinds.is_empty() {
        // Up to two kinds with their words (`NS Neimark-Sacker`); more as abbreviations
        // only, so that the entry stays within the plot's width.
        let text = if kinds.len() <= 2 {
            kinds
                .iter()
                .map(|m| mark_words(m))
                .collect::<Vec<_>>()
                .join(", ")
        } else {
            format!("located: {}", kinds.join(", "))
        };
        let r = (2.0 * k).round() as i32;
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(text)
            .legend(move |(x, y)| {
                let cx = x + r;
                PathElement::new(
                    vec![
                        (cx, y - r),
                        (cx + r, y),
                        (cx, y + r),
                        (cx - r, y),
                        (cx, y - r),
                    ],
                    BRANCH_COLOR.stroke_width(width),
                )
            });
    }
    Ok(())
}

/// The legend's words for a mark of a located point (`PD` → `PD period doubling`); a mark
/// the list does not know stands for itself.
fn mark_words(mark: &str) -> String {
    let words = match mark {
        "LP" => "fold",
        "BP" => "branch point",
        "PD" => "period doubling",
        "NS" => "Neimark-Sacker",
        "G" => "grazing",
        _ => return mark.to_string(),
    };
    format!("{mark} {words}")
}

/// The dashes of a polyline: pieces `dash` pixels long separated by `gap` pixels, measured
/// along the line in backend pixels.
fn dashes<DB: DrawingBackend>(
    chart: &Chart2d<'_, DB>,
    line: &[(f64, f64)],
    dash: f64,
    gap: f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut on = true;
    let mut left = dash;
    for w in line.windows(2) {
        let (p, q) = (w[0], w[1]);
        let (a, b) = (chart.backend_coord(&p), chart.backend_coord(&q));
        let len = f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1));
        let mut t = 0.0;
        if on && cur.is_empty() {
            cur.push(p);
        }
        while len > 0.0 && (len - t) > left {
            t += left;
            let f = t / len;
            let at = (p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1));
            if on {
                cur.push(at);
                out.push(std::mem::take(&mut cur));
                left = gap;
            } else {
                cur.push(at);
                left = dash;
            }
            on = !on;
        }
        left -= len - t;
        if on {
            cur.push(q);
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// [`line_pixels`] `width` pixels wide: parallel lines offset along the minor axis.
fn thick_line_pixels(
    a: BackendPixel,
    b: BackendPixel,
    width: u32,
    mut put: impl FnMut(i32, i32, f64),
) {
    let steep = (b.1 - a.1).abs() > (b.0 - a.0).abs();
    let w = width.max(1) as i32;
    for o in 0..w {
        let d = o - (w - 1) / 2;
        let (a2, b2) = if steep {
            ((a.0 + d, a.1), (b.0 + d, b.1))
        } else {
            ((a.0, a.1 + d), (b.0, b.1 + d))
        };
        line_pixels(a2, b2, &mut put);
    }
}

/// Anti-aliased pixels `(x, y, coverage)` of the segment `a`–`b` (Wu's
/// algorithm on integer end points): every column (or row, for steep
/// segments) from `a` to `b` gets its pixel pair, so joined segments leave no gap.
fn line_pixels(a: BackendPixel, b: BackendPixel, put: &mut impl FnMut(i32, i32, f64)) {
    let steep = (b.1 - a.1).abs() > (b.0 - a.0).abs();
    // Work along the major axis u, with the minor axis v.
    let (mut a, mut b) = if steep {
        ((a.1, a.0), (b.1, b.0))
    } else {
        (a, b)
    };
    if a.0 > b.0 {
        std::mem::swap(&mut a, &mut b);
    }
    let grad = if b.0 == a.0 {
        0.0
    } else {
        f64::from(b.1 - a.1) / f64::from(b.0 - a.0)
    };
    for u in a.0..=b.0 {
        let v = f64::from(a.1) + grad * f64::from(u - a.0);
        let (v0, frac) = (v.floor(), v - v.floor());
        for (v, coverage) in [(v0 as i32, 1.0 - frac), (v0 as i32 + 1, frac)] {
            // Faint pixels would not change an 8-bit colour.
            if coverage > 1.0 / 512.0 {
                if steep {
                    put(v, u, coverage)
                } else {
                    put(u, v, coverage)
                }
            }
        }
    }
}

/// Absolute pixel position, as plotters maps data points.
type BackendPixel = (i32, i32);
type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<TickedAxis, TickedAxis>>;

/// A linear f64 axis with our ticks and tick labels, and no minor grid lines.
/// (plotters' own key points lose the last tick to rounding, e.g. 4.0 in
/// 2.74..4.06, and print all ticks with at least one decimal.)
#[derive(Clone)]
struct TickedAxis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
    format: TickFormat,
}

impl TickedAxis {
    fn new(range: (f64, f64), ticks: Vec<f64>, format: TickFormat) -> Self {
        Self {
            inner: (range.0..range.1).into(),
            ticks,
            format,
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

impl ValueFormatter<f64> for TickedAxis {
    fn format_ext(&self, value: &f64) -> String {
        self.format.format(*value)
    }
}

/// The figure pixel of a backend position: the SVG is drawn at [`SVG_SUBPIXELS`] times
/// the figure's size, so the de-duplication of points on one pixel (see the crate docs)
/// keys on the figure's pixels in both backends and the SVG stays as small as before.
fn figure_pixel((x, y): BackendPixel, raster: bool) -> BackendPixel {
    let s = if raster { 1 } else { SVG_SUBPIXELS as i32 };
    (x.div_euclid(s), y.div_euclid(s))
}

fn draw_scatter<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    c: &Chart,
    k: f64,
    raster: bool,
) -> DrawResult<DB> {
    // Keep the first point per output pixel and series (see the crate docs).
    let kept: Vec<Vec<(f64, f64)>> = c
        .series
        .iter()
        .map(|series| {
            let mut seen = HashSet::new();
            series
                .runs
                .iter()
                .flatten()
                .filter(|p| seen.insert(figure_pixel(chart.backend_coord(p), raster)))
                .copied()
                .collect()
        })
        .collect();
    // A few points (a periodic orbit's section) need big markers to be seen;
    // dense clouds need small ones to show structure.
    let total: usize = c
        .marker_count
        .unwrap_or_else(|| kept.iter().map(Vec::len).sum());
    let r = (marker_radius_pt(total) * k).round().max(1.0) as u32;
    for (i, (series, points)) in c.series.iter().zip(kept).enumerate() {
        let color = series_color(i);
        let anno = chart.draw_series(
            points
                .into_iter()
                .map(|p| Circle::new(p, r, color.filled())),
        )?;
        if !series.label.is_empty() {
            let lr = (1.8 * k).round() as u32;
            let dx = (3.0 * k).round() as i32;
            anno.label(series.label.as_str())
                .legend(move |(x, y)| Circle::new((x + dx, y), lr, color.filled()));
        }
    }
    Ok(())
}

/// The marker radius in points of a scatter chart with `points` drawn points: the one rule
/// of every figure (a periodic orbit's few section points must be seen, a dense cloud must
/// show its structure).
pub(crate) fn marker_radius_pt(points: usize) -> f64 {
    match points {
        0..=crate::prepare::SPARSE_POINTS => 1.5,
        65..=4000 => 0.6,
        _ => 0.35,
    }
}

fn draw_lines<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    c: &Chart,
    k: f64,
    raster: bool,
) -> DrawResult<DB> {
    let width = (pt::LINE * k).round().max(1.0) as u32;
    for (i, series) in c.series.iter().enumerate() {
        let color = series_color(i);
        let mut paths = Vec::new();
        let mut dots = Vec::new();
        for run in &series.runs {
            // Consecutive points on one pixel add nothing to the drawn line.
            let mut path: Vec<((f64, f64), BackendPixel)> = Vec::with_capacity(run.len());
            for p in run {
                let pixel = figure_pixel(chart.backend_coord(p), raster);
                if path.last().is_none_or(|last| last.1 != pixel) {
                    path.push((*p, pixel));
                }
            }
            match path.len() {
                0 => {}
                1 => dots.push(path[0].0),
                _ => paths.push(path),
            }
        }
        if raster {
            // plotters' 1-pixel line rasteriser drops the last-but-one pixel
            // of many shallow segments (a rounded-down step count), which
            // breaks dense trajectories into dashes; so bitmaps get our own.
            let area = chart.plotting_area().strip_coord_spec();
            let (ox, oy) = area.get_base_pixel();
            let mut result = Ok(());
            for path in &paths {
                for w in path.windows(2) {
                    thick_line_pixels(w[0].1, w[1].1, width, |x, y, alpha| {
                        if result.is_ok() {
                            result = area.draw_pixel((x - ox, y - oy), &color.mix(alpha));
                        }
                    });
                }
            }
            result?;
        }
        let svg_paths = paths.into_iter().filter(|_| !raster);
        let anno = chart.draw_series(svg_paths.map(|p| {
            PathElement::new(
                p.into_iter().map(|q| q.0).collect::<Vec<_>>(),
                color.stroke_width(width),
            )
        }))?;
        if !series.label.is_empty() {
            let (dx, sw) = ((6.0 * k).round() as i32, (1.0 * k).round().max(1.0) as u32);
            anno.label(series.label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + dx, y)], color.stroke_width(sw))
            });
        }
        // A run reduced to one pixel (a single sample) still shows as a dot.
        let r = (0.8 * k).round().max(1.0) as u32;
        chart.draw_series(dots.into_iter().map(|p| Circle::new(p, r, color.filled())))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_use_the_step_precision() {
        let f = TickFormat::new(&[0.0, 0.25, 0.5], (0.0, 0.5));
        assert_eq!(f.format(0.25), "0.25");
        assert_eq!(f.format(0.5), "0.50");
        let f = TickFormat::new(&[-2.0, 0.0, 2.0], (-2.0, 2.0));
        assert_eq!(f.format(-2.0), "-2");
        assert_eq!(f.format(1e-18), "0");
        let f = TickFormat::new(&[1e-5, 2e-5], (0.0, 3e-5));
        assert_eq!(f.format(2e-5), "2e-5");
        assert_eq!(f.format(0.0), "0");
        let f = TickFormat::new(&[0.0, 2.5e5, 5e5], (0.0, 5e5));
        assert_eq!(f.format(2.5e5), "2.5e5");
    }

    #[test]
    fn rasterised_lines_have_no_gaps() {
        for (a, b) in [
            ((0, 100), (5, 99)),
            ((0, 0), (7, 2)),
            ((3, 3), (3, 9)),
            ((10, 0), (0, 3)),
            ((0, 0), (2, 9)),
        ] {
            let mut cols = std::collections::BTreeMap::new();
            let mut rows = std::collections::BTreeMap::new();
            line_pixels(a, b, &mut |x, y, c| {
                *cols.entry(x).or_insert(0.0) += c;
                *rows.entry(y).or_insert(0.0) += c;
            });
            let steep = (b.1 - a.1).abs() > (b.0 - a.0).abs();
            let (map, lo, hi) = if steep {
                (&rows, a.1.min(b.1), a.1.max(b.1))
            } else {
                (&cols, a.0.min(b.0), a.0.max(b.0))
            };
            for k in lo..=hi {
                let total: f64 = map.get(&k).copied().unwrap_or(0.0);
                assert!(
                    (total - 1.0).abs() < 1e-9,
                    "{a:?}-{b:?}: line {k} has coverage {total}"
                );
            }
        }
    }

    #[test]
    fn nice_ticks_keep_the_end_points() {
        let t = nice_ticks((2.74, 4.06), 8);
        assert_eq!(t.len(), 7);
        assert!((t[6] - 4.0).abs() < 1e-12);
        assert_eq!(nice_ticks((-1.0, 1.0), 4), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert!(nice_ticks((1.0, 1.0 + 1e-12), 10).len() <= 11);
        // Never one tick where the range holds three at the finest allowed step.
        assert_eq!(nice_ticks((-1.6, 1.6), 3), vec![-1.0, 0.0, 1.0]);
    }

    #[test]
    fn peak_labels_have_four_significant_digits() {
        assert_eq!(peak_label(12.5), "12.5");
        assert_eq!(peak_label(1.234_56), "1.235");
        assert_eq!(peak_label(1234.56), "1235");
        assert_eq!(peak_label(0.0), "0");
        assert_eq!(peak_label(123456.0), "1.235e5");
    }

    /// A font of em `size` pixels draws DejaVu Sans capitals 0.729 em high in the bitmap,
    /// so text sizes in points are the sizes printed.
    #[test]
    fn font_em_is_the_size_asked_for() {
        FONT_ONCE.call_once(|| {
            let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES);
        });
        let (w, h) = (400usize, 300usize);
        let mut buf = vec![255u8; w * h * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            let style = TextStyle::from(font(100.0)).color(&BLACK);
            root.draw_text("HHHH", &style, (10, 10)).unwrap();
            root.present().unwrap();
        }
        let dark: Vec<usize> = (0..h)
            .filter(|y| (0..w).any(|x| buf[(y * w + x) * 3] < 128))
            .collect();
        let cap = (dark.last().unwrap() - dark.first().unwrap() + 1) as f64;
        assert!(
            (cap - 72.9).abs() <= 3.0,
            "capital height {cap} px for a 100 px em"
        );
    }

    #[test]
    fn suffix_is_appended_not_substituted() {
        assert_eq!(
            with_suffix(Path::new("out/mu0.25"), ".png"),
            PathBuf::from("out/mu0.25.png")
        );
    }
}
