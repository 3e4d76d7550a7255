//! Categorical heat maps: a grid of cells, each coloured by its category (the q = p/n of
//! a period map, the attractor of a basin grid), with a legend beside the chart, and
//! optional overlays (bifurcation curves as lines, attractor points as markers).

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::render::{font, marker_radius_pt, pt, register_font, with_suffix};
use crate::{Axes, FigureSize, PlotError, Written, pixels_per_point};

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
        tick_labels: Vec::new(),
    })
}

/// Line width of overlaid curves, in points: twice a data line, to stand out on the cells.
const CURVE_PT: f64 = 2.0 * pt::LINE;

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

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
    // Sizes in points at the print width, as in every figure of the crate (crate docs).
    let k = pixels_per_point(w);
    let px = |points: f64| (points * k).round().max(1.0) as u32;
    let tick_size = pt::TICK * k;
    let desc_size = pt::LABEL * k;
    let legend_size = pt::TICK * k;
    // The title at its size, or smaller (not below the smallest text) to fit the width.
    let mut title_size = pt::TITLE * k;
    if !axes.title.is_empty() {
        let width = root
            .estimate_text_size(&axes.title, &font(title_size).into())?
            .0;
        let room = f64::from(w) - 6.0 * k;
        if f64::from(width) > room {
            title_size = (title_size * room / f64::from(width)).max(pt::TICK * k);
        }
    }

    // The legend below the chart, in as many columns of equal width as fit, so that it
    // hides no cell and leaves the chart the full width.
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
    let swatch = px(6.0);
    let column_width = text_width + swatch + px(2.5) + px(8.0);
    let columns = ((w - px(6.0)) / column_width).max(1) as usize;
    let legend_rows = entries.len().div_ceil(columns) as u32;
    let line_h = (legend_size * 1.4).round() as u32;
    let legend_height = legend_rows * line_h + px(3.0);
    let title_height = if axes.title.is_empty() {
        px(2.0)
    } else {
        px(3.0) + title_size.round() as u32 + px(2.0)
    };
    let (title_area, rest) = root.split_vertically(title_height);
    let (chart_area, legend_area) = rest.split_vertically(h - title_height - legend_height);
    if !axes.title.is_empty() {
        let style = TextStyle::from(font(title_size))
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        title_area.draw(&Text::new(
            axes.title.clone(),
            ((w / 2) as i32, px(3.0) as i32),
            style,
        ))?;
    }

    let xe = edges(&map.x);
    let ye = edges(&map.y);
    let x_range = axes.x_range.unwrap_or_else(|| span(&xe));
    let y_range = axes.y_range.unwrap_or_else(|| span(&ye));
    let tick_font = font(tick_size).into();
    let yd = decimals((y_range.1 - y_range.0) / 8.0);
    let mut y_tick_width = 0;
    for v in [y_range.0, y_range.1] {
        let text = format!("{v:.yd$}");
        y_tick_width = y_tick_width.max(root.estimate_text_size(&text, &tick_font)?.0);
    }
    let y_label_area = y_tick_width + desc_size.round() as u32 + px(7.0);
    // As many x ticks as fit with a gap of their width between them (at most 8).
    let plot_width = w.saturating_sub(y_label_area + px(8.0));
    let mut x_tick_width = 1;
    for v in [x_range.0, x_range.1] {
        let text = format!("{v:.*}", decimals((x_range.1 - x_range.0) / 8.0));
        x_tick_width = x_tick_width.max(root.estimate_text_size(&text, &tick_font)?.0);
    }
    let x_ticks = ((f64::from(plot_width) / (1.8 * f64::from(x_tick_width))) as usize).clamp(2, 8);
    let xd = decimals((x_range.1 - x_range.0) / x_ticks as f64);
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .margin(px(3.0))
        // Room for half a tick label at the right end of the x axis.
        .margin_right(px(5.0).max(x_tick_width / 2 + px(1.0)))
        .x_label_area_size((tick_size + desc_size).round() as u32 + px(6.0))
        .y_label_area_size(y_label_area);
    let mut chart = builder.build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let x_fmt = move |v: &f64| format!("{v:.xd$}");
    let y_fmt = move |v: &f64| format!("{v:.yd$}");
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(axes.x_label.as_str())
        .y_desc(axes.y_label.as_str())
        .x_labels(x_ticks)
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
            let r = px(marker_radius_pt(o.x.len()));
            chart.draw_series(o.x.iter().zip(&o.y).filter(|(x, y)| inside(**x, **y)).map(
                |(x, y)| {
                    EmptyElement::at((*x, *y))
                        + Circle::new((0, 0), r, color.filled())
                        + Circle::new((0, 0), r, BLACK.stroke_width(px(0.4)))
                },
            ))?;
        } else {
            let style = color.stroke_width(px(CURVE_PT));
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

    // Legend: swatches, then the labelled overlays, filled row by row.
    let style = TextStyle::from(font(legend_size)).color(&BLACK);
    let swatch = swatch as i32;
    let place = |entry: usize| {
        let (row, col) = (entry / columns, entry % columns);
        let x = px(3.0) as i32 + (col as u32 * column_width) as i32;
        let y = px(1.0) as i32 + (row as u32 * line_h) as i32;
        (x, y)
    };
    for (entry, c) in map.categories.iter().enumerate() {
        let (x, y) = place(entry);
        let cell = [(x, y), (x + swatch, y + swatch)];
        legend_area.draw(&Rectangle::new(cell, rgb(c.color).filled()))?;
        legend_area.draw(&Rectangle::new(cell, BLACK.stroke_width(1)))?;
        let text_x = x + swatch + px(2.5) as i32;
        legend_area.draw(&Text::new(c.label.clone(), (text_x, y), style.clone()))?;
    }
    let labelled = overlays.iter().filter(|o| !o.label.is_empty());
    for (entry, o) in (map.categories.len()..).zip(labelled) {
        let (x, y) = place(entry);
        let mid = y + swatch / 2;
        if o.markers {
            let centre = (x + swatch / 2, mid);
            legend_area.draw(&Circle::new(centre, px(1.5), rgb(o.color).filled()))?;
            legend_area.draw(&Circle::new(centre, px(1.5), BLACK.stroke_width(px(0.4))))?;
        } else {
            legend_area.draw(&PathElement::new(
                vec![(x, mid), (x + swatch, mid)],
                rgb(o.color).stroke_width(px(CURVE_PT)),
            ))?;
        }
        let text_x = x + swatch + px(2.5) as i32;
        legend_area.draw(&Text::new(o.label.clone(), (text_x, y), style.clone()))?;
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

    /// At one journal column every text is at least 8 pt (the crate's print rule), also a
    /// title too long for the width (it shrinks, to 8 pt at least), and the fourteen
    /// entries of a large period map's legend all fit the figure below the chart.
    #[test]
    fn text_is_at_least_8_pt_at_one_column() {
        let dir = std::env::temp_dir().join(format!("wheelrail-heat-print-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let x: Vec<f64> = (0..30).map(|i| 1.08 + 0.07 * f64::from(i) / 29.0).collect();
        let y: Vec<f64> = (0..30)
            .map(|j| 100.0 + 1300.0 * f64::from(j) / 29.0)
            .collect();
        let categories: Vec<Category> = (0..12)
            .map(|c| Category {
                label: format!("{c}/{c} periodic"),
                color: CATEGORY_PALETTE[c],
            })
            .collect();
        let cells = (0..900).map(|k| Some(k % 12)).collect();
        let map = HeatMap {
            x,
            y,
            cells,
            categories,
        };
        let curves: Vec<Overlay> = ["fold", "period doubling"]
            .iter()
            .map(|label| Overlay {
                label: label.to_string(),
                color: (0, 0, 0),
                markers: false,
                x: vec![1.09, 1.14],
                y: vec![500.0, 900.0],
            })
            .collect();
        let long = "a title much too long to fit one column at ten points, which must shrink";
        for (size, title) in [
            (FigureSize::new(600, 500), "map"),
            (FigureSize::new(1100, 1000), long),
            (FigureSize::new(2000, 1600), long),
        ] {
            let stem = dir.join(format!("h{}", size.width));
            let axes = Axes::new(title, "ω", "μk22");
            let w = heat_map(&stem, &map, &curves, &axes, size).unwrap();
            let svg = std::fs::read_to_string(&w.svg).unwrap();
            let min_px = crate::MIN_TEXT_PT * pixels_per_point(size.width);
            let sizes: Vec<f64> = svg
                .split("font-size=\"")
                .skip(1)
                .filter_map(|r| r.split('"').next()?.parse().ok())
                .collect();
            assert!(sizes.len() > 14, "{sizes:?}");
            assert!(
                sizes.iter().all(|s| *s >= min_px - 1e-9),
                "{sizes:?} < {min_px}"
            );
            // Every legend entry is drawn inside the figure.
            for label in ["11/11 periodic", "period doubling"] {
                let at = svg.find(label).unwrap();
                let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
                let y: f64 = tag
                    .split("y=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap();
                assert!(y < f64::from(size.height), "{label} at y = {y}");
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
