//! Categorical heat maps: a grid of cells, each coloured by its category (the q = p/n of
//! a period map, the attractor of a basin grid), with a legend beside the chart, and
//! optional overlays (bifurcation curves as lines, attractor points as markers).

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{font, register_font, with_suffix};
use crate::{Axes, FigureSize, PlotError, Written};

/// Category colours for periodic classes and attractors, in order: distinct at print
/// size and clear of the fixed colours of [`QUASI_PERIODIC_COLOR`] and the others.
pub const CATEGORY_PALETTE: [(u8, u8, u8); 12] = [
    (31, 119, 180),  // blue
    (255, 127, 14),  // orange
    (44, 160, 44),   // green
    (214, 39, 40),   // red
    (148, 103, 189), // purple
    (23, 190, 207),  // cyan
    (227, 119, 194), // pink
    (188, 189, 34),  // olive
    (140, 86, 75),   // brown
    (174, 199, 232), // light blue
    (152, 223, 138), // light green
    (255, 187, 120), // light orange
];

/// Colour of quasi-periodic cells (light grey).
pub const QUASI_PERIODIC_COLOR: (u8, u8, u8) = (200, 200, 200);
/// Colour of chaotic cells (near black).
pub const CHAOTIC_COLOR: (u8, u8, u8) = (35, 35, 35);
/// Colour of cells whose motion has not settled (pale sand).
pub const NOT_SETTLED_COLOR: (u8, u8, u8) = (240, 228, 180);
/// Colour of unclassified cells (mid grey).
pub const UNCLASSIFIED_COLOR: (u8, u8, u8) = (128, 128, 128);
/// Colour of cells whose integration failed (magenta).
pub const FAILED_COLOR: (u8, u8, u8) = (255, 0, 255);

/// One category of a heat map: its legend text and colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Category {
    /// Legend text.
    pub label: String,
    /// Fill colour (RGB).
    pub color: (u8, u8, u8),
}

/// A grid of categorical cells: cell `(i, j)` is centred at `(x[i], y[j])` and holds
/// `cells[j·x.len() + i]`, an index into `categories` (`None`: left blank). Centres must be
/// monotone along each axis; a cell extends half-way to its neighbours (half a step past
/// the end centres).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeatMap {
    /// Cell centres along x.
    pub x: Vec<f64>,
    /// Cell centres along y.
    pub y: Vec<f64>,
    /// Category of every cell, row by row.
    pub cells: Vec<Option<usize>>,
    /// The categories, in legend order.
    pub categories: Vec<Category>,
}

/// Lines or markers drawn over a heat map.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlay {
    /// Legend text; empty for none.
    pub label: String,
    /// Colour (RGB).
    pub color: (u8, u8, u8),
    /// Markers at the points instead of a line through them.
    pub markers: bool,
    /// Abscissae; a NaN breaks a line.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// The cell edges of monotone centres.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        let c = centres[0];
        let half = if c == 0.0 { 0.5 } else { 0.05 * c.abs() };
        return vec![c - half, c + half];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for w in centres.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

fn span(e: &[f64]) -> (f64, f64) {
    let (a, b) = (e[0], e[e.len() - 1]);
    (a.min(b), a.max(b))
}

/// Decimals that tell ticks `step` apart.
fn decimals(step: f64) -> usize {
    if step <= 0.0 || !step.is_finite() {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 10.0) as usize
}

fn check(stem: &Path, map: &HeatMap, overlays: &[Overlay]) -> Result<(), PlotError> {
    let empty = || PlotError::EmptyData {
        figure: "heat map".into(),
        stem: stem.to_path_buf(),
    };
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if map.x.is_empty()
        || map.y.is_empty()
        || map.cells.len() != map.x.len() * map.y.len()
        || !finite(&map.x)
        || !finite(&map.y)
    {
        return Err(empty());
    }
    for c in map.cells.iter().flatten() {
        if *c >= map.categories.len() {
            return Err(empty());
        }
    }
    for o in overlays {
        if o.x.len() != o.y.len() {
            return Err(PlotError::LengthMismatch {
                figure: "heat map".into(),
                stem: stem.to_path_buf(),
                label: o.label.clone(),
                x_len: o.x.len(),
                y_len: o.y.len(),
            });
        }
    }
    Ok(())
}

/// Writes a categorical heat map with its legend (one swatch per category, then the
/// overlays) to `<stem>.png` and `<stem>.svg`, atomically like every figure of this crate.
/// Runs of equal cells along a row are drawn as one rectangle, so the SVG stays small
/// where the map has large regions. Overlay points outside the map are clipped.
///
/// ```
/// use wheelrail_plot::heatmap::{Category, HeatMap, Overlay, heat_map};
/// use wheelrail_plot::{Axes, FigureSize};
/// let dir = std::env::temp_dir().join(format!("wheelrail-plot-doc-heat-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let x: Vec<f64> = (0..20).map(|i| i as f64 / 19.0).collect();
/// let y = x.clone();
/// let cells = (0..400).map(|k| Some(usize::from((k % 20) > (k / 20)))).collect();
/// let categories = vec![
///     Category { label: "1/1".into(), color: (31, 119, 180) },
///     Category { label: "2/2".into(), color: (255, 127, 14) },
/// ];
/// let curve = Overlay { label: "period doubling".into(), color: (0, 0, 0), markers: false,
///                       x: vec![0.0, 1.0], y: vec![0.0, 1.0] };
/// let map = HeatMap { x, y, cells, categories };
/// let w = heat_map(&dir.join("map"), &map, &[curve], &Axes::new("q", "ω", "μk22"), FigureSize::default())?;
/// assert!(w.png.exists() && w.svg.exists());
/// std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), wheelrail_plot::PlotError>(())
/// ```
pub fn heat_map(
    stem: &Path,
    map: &HeatMap,
    overlays: &[Overlay],
    axes: &Axes,
    size: FigureSize,
) -> Result<Written, PlotError> {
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
    check(stem, map, overlays)?;
    register_font();
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let tag = format!(
        ".{}-heat{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let png = with_suffix(stem, ".png");
    let svg = with_suffix(stem, ".svg");
    let png_tmp = with_suffix(stem, &format!("{tag}.png"));
    let svg_tmp = with_suffix(stem, &format!("{tag}.svg"));
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let draw_err = |path: &Path, e: String| PlotError::Draw {
        path: path.to_path_buf(),
        message: e,
    };
    let result = (|| {
        std::fs::File::create(&png_tmp).map_err(io(&png_tmp))?;
        {
            let root = BitMapBackend::new(&png_tmp, (size.width, size.height)).into_drawing_area();
            draw(&root, map, overlays, axes).map_err(|e| draw_err(&png_tmp, e.to_string()))?;
            root.present()
                .map_err(|e| draw_err(&png_tmp, e.to_string()))?;
        }
        let mut doc = String::new();
        {
            let root =
                SVGBackend::with_string(&mut doc, (size.width, size.height)).into_drawing_area();
            draw(&root, map, overlays, axes).map_err(|e| draw_err(&svg_tmp, e.to_string()))?;
            root.present()
                .map_err(|e| draw_err(&svg_tmp, e.to_string()))?;
        }
        std::fs::write(&svg_tmp, doc).map_err(io(&svg_tmp))?;
        std::fs::rename(&png_tmp, &png).map_err(io(&png))?;
        std::fs::rename(&svg_tmp, &svg).map_err(io(&svg))?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&png_tmp);
        let _ = std::fs::remove_file(&svg_tmp);
        return Err(e);
    }
    Ok(Written {
        png,
        svg,
        non_finite: 0,
    })
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Text and line scale of an area: 1 at 1000 × 750 pixels, growing like the square root of
/// the size so that small figures keep readable text.
fn scale_of(w: u32, h: u32) -> f64 {
    (f64::from(w) / 1000.0)
        .min(f64::from(h) / 750.0)
        .sqrt()
        .clamp(0.6, 3.0)
}

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &HeatMap,
    overlays: &[Overlay],
    axes: &Axes,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let s = scale_of(w, h);
    let px = |v: f64| (v * s).round().max(1.0) as u32;
    let tick_size = (16.0 * s).max(12.0);
    let desc_size = (21.0 * s).max(14.0);
    let legend_size = (17.0 * s).max(12.0);

    // The legend column: as wide as its longest entry.
    let entries: Vec<&str> = map
        .categories
        .iter()
        .map(|c| c.label.as_str())
        .chain(
            overlays
                .iter()
                .filter(|o| !o.label.is_empty())
                .map(|o| o.label.as_str()),
        )
        .collect();
    let mut text_width = 0;
    for e in &entries {
        text_width = text_width.max(root.estimate_text_size(e, &font(legend_size).into())?.0);
    }
    let swatch = px(22.0);
    let legend_width = (text_width + swatch + px(40.0)).min(w / 2);
    let (chart_area, legend_area) = root.split_horizontally(w - legend_width);

    let xe = edges(&map.x);
    let ye = edges(&map.y);
    let x_range = axes.x_range.unwrap_or_else(|| span(&xe));
    let y_range = axes.y_range.unwrap_or_else(|| span(&ye));
    let xd = decimals((x_range.1 - x_range.0) / 8.0);
    let yd = decimals((y_range.1 - y_range.0) / 8.0);
    let mut y_tick_width = 0;
    for v in [y_range.0, y_range.1] {
        let text = format!("{v:.yd$}");
        y_tick_width = y_tick_width.max(root.estimate_text_size(&text, &font(tick_size).into())?.0);
    }
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .margin(px(12.0))
        .margin_right(px(20.0))
        .x_label_area_size((tick_size + desc_size + 26.0 * s).round() as u32)
        .y_label_area_size(y_tick_width + (desc_size + 28.0 * s).round() as u32);
    if !axes.title.is_empty() {
        builder.caption(&axes.title, font((26.0 * s).max(15.0)));
    }
    let mut chart = builder.build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let x_fmt = move |v: &f64| format!("{v:.xd$}");
    let y_fmt = move |v: &f64| format!("{v:.yd$}");
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(axes.x_label.as_str())
        .y_desc(axes.y_label.as_str())
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(tick_size))
        .axis_desc_style(font(desc_size))
        .axis_style(BLACK)
        .draw()?;

    // Cells: runs of equal categories along each row as one rectangle.
    let nx = map.x.len();
    let mut rects = Vec::new();
    for j in 0..map.y.len() {
        let row = &map.cells[j * nx..(j + 1) * nx];
        let mut i = 0;
        while i < nx {
            let mut k = i + 1;
            while k < nx && row[k] == row[i] {
                k += 1;
            }
            if let Some(c) = row[i] {
                rects.push(Rectangle::new(
                    [(xe[i], ye[j]), (xe[k], ye[j + 1])],
                    rgb(map.categories[c].color).filled(),
                ));
            }
            i = k;
        }
    }
    chart.draw_series(rects)?;

    let inside =
        |x: f64, y: f64| x >= x_range.0 && x <= x_range.1 && y >= y_range.0 && y <= y_range.1;
    for o in overlays {
        let color = rgb(o.color);
        if o.markers {
            let r = px(6.0);
            chart.draw_series(o.x.iter().zip(&o.y).filter(|(x, y)| inside(**x, **y)).map(
                |(x, y)| {
                    EmptyElement::at((*x, *y))
                        + Circle::new((0, 0), r, color.filled())
                        + Circle::new((0, 0), r, BLACK.stroke_width(px(2.0)))
                },
            ))?;
        } else {
            let style = color.stroke_width(px(2.5));
            let mut run: Vec<(f64, f64)> = Vec::new();
            let points = o.x.iter().zip(&o.y).map(|(x, y)| (*x, *y));
            for (x, y) in points.chain(std::iter::once((f64::NAN, f64::NAN))) {
                if x.is_finite() && y.is_finite() {
                    run.push((x, y));
                } else if !run.is_empty() {
                    chart.draw_series(LineSeries::new(run.drain(..), style))?;
                }
            }
        }
    }
    // The plotting area clips rectangles and lines; frame it on all four sides.
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x_range.0, y_range.0), (x_range.1, y_range.1)],
        BLACK.stroke_width(1),
    )))?;

    // Legend: swatches, then the labelled overlays.
    let line_h = (legend_size * 1.6).round() as i32;
    let top = (px(12.0) + (26.0 * s).max(15.0) as u32 + px(20.0)) as i32;
    let left = px(8.0) as i32;
    let style = TextStyle::from(font(legend_size)).color(&BLACK);
    let text_x = left + swatch as i32 + px(10.0) as i32;
    let mut y = top;
    for c in &map.categories {
        legend_area.draw(&Rectangle::new(
            [(left, y), (left + swatch as i32, y + swatch as i32)],
            rgb(c.color).filled(),
        ))?;
        legend_area.draw(&Rectangle::new(
            [(left, y), (left + swatch as i32, y + swatch as i32)],
            BLACK.stroke_width(1),
        ))?;
        legend_area.draw(&Text::new(c.label.clone(), (text_x, y), style.clone()))?;
        y += line_h;
    }
    for o in overlays.iter().filter(|o| !o.label.is_empty()) {
        let mid = y + swatch as i32 / 2;
        if o.markers {
            let centre = (left + swatch as i32 / 2, mid);
            legend_area.draw(&Circle::new(centre, px(6.0), rgb(o.color).filled()))?;
            legend_area.draw(&Circle::new(centre, px(6.0), BLACK.stroke_width(px(2.0))))?;
        } else {
            legend_area.draw(&PathElement::new(
                vec![(left, mid), (left + swatch as i32, mid)],
                rgb(o.color).stroke_width(px(2.5)),
            ))?;
        }
        legend_area.draw(&Text::new(o.label.clone(), (text_x, y), style.clone()))?;
        y += line_h;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_surround_the_centres() {
        assert_eq!(edges(&[0.0, 1.0, 2.0]), vec![-0.5, 0.5, 1.5, 2.5]);
        assert_eq!(edges(&[2.0, 1.0]), vec![2.5, 1.5, 0.5]);
        assert_eq!(span(&edges(&[2.0, 1.0])), (0.5, 2.5));
        assert_eq!(edges(&[0.0]), vec![-0.5, 0.5]);
    }

    #[test]
    fn bad_grids_are_refused() {
        let stem = std::env::temp_dir().join("wheelrail-heat-bad");
        let map = HeatMap {
            x: vec![0.0, 1.0],
            y: vec![0.0],
            cells: vec![Some(0)],
            categories: vec![],
        };
        let e = heat_map(&stem, &map, &[], &Axes::default(), FigureSize::default());
        assert!(matches!(e, Err(PlotError::EmptyData { .. })));
    }
}
