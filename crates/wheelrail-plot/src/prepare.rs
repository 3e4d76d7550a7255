//! Backend-independent preparation of a chart: validation, cleaning of
//! non-finite points, axis ranges, clipping to the ranges, legend placement.

use std::path::Path;

use crate::{Branch, LOG_FLOOR, Panel, PlotError, SecondaryAxis, Zoom};

/// How a chart's series are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Scatter,
    Line,
}

/// Plot corner that holds the legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

/// A series reduced to what is drawn: finite points inside the ranges.
#[derive(Debug, Clone)]
pub(crate) struct CleanSeries {
    pub label: String,
    /// Scatter: one run holding all points. Line: the pieces of the line
    /// between gaps (non-finite points) and cuts at the plot border.
    pub runs: Vec<Vec<(f64, f64)>>,
}

/// A continuation branch reduced to what is drawn: pieces of constant stability, clipped.
#[derive(Debug, Clone)]
pub(crate) struct CleanBranch {
    pub label: String,
    /// (stable, polyline) pieces.
    pub pieces: Vec<(bool, Vec<(f64, f64)>)>,
    /// Marked points inside the ranges, with their labels.
    pub marks: Vec<((f64, f64), String)>,
}

/// Everything needed to draw one chart, in either backend.
#[derive(Debug, Clone)]
pub(crate) struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub kind: Kind,
    pub series: Vec<CleanSeries>,
    pub peaks: Vec<(f64, f64)>,
    /// The label of each peak; `None`: its frequency.
    pub peak_texts: Vec<Option<String>>,
    /// Zoom window to outline (full view of a zoomed Poincaré map).
    pub mark: Option<Zoom>,
    pub legend: Option<Corner>,
    pub non_finite: usize,
    /// The point count the marker size is chosen for, when not this chart's own (the
    /// enlarged view of a zoomed map uses the full map's, so both draw the same markers).
    pub marker_count: Option<usize>,
    /// A second scale along the top edge.
    pub secondary: Option<SecondaryAxis>,
    /// The vertical axis is log10 of the data (ranges and points are in decades).
    pub y_log: bool,
    /// Continuation branches over the scatter.
    pub branches: Vec<CleanBranch>,
}

/// A scatter of at most this many distinct points is drawn with large markers (see the
/// render rule) and gets a wider margin.
pub(crate) const SPARSE_POINTS: usize = 64;

/// The number of distinct cells of a 1000 × 1000 grid over the ranges that the points fall
/// in: a periodic orbit's section repeats a few points (up to rounding) many times.
fn distinct_cells(
    points: impl Iterator<Item = (f64, f64)>,
    xr: (f64, f64),
    yr: (f64, f64),
) -> usize {
    let cell = |v: f64, r: (f64, f64)| ((v - r.0) / (r.1 - r.0) * 1000.0).floor() as i64;
    let mut cells: Vec<(i64, i64)> = points.map(|p| (cell(p.0, xr), cell(p.1, yr))).collect();
    cells.sort_unstable();
    cells.dedup();
    cells.len()
}

/// Relative span below which data count as one value (guards plotters' tick
/// computation against ranges lost in rounding).
const DEGENERATE: f64 = 1e-9;

/// Axis range of the finite `values`: `(min, max)` widened by 5 % of the span
/// on each side, or `None` when no value is finite.
///
/// A degenerate set (a single value, all values equal up to a relative
/// 10⁻⁹) gets the span `v ± 10 %·|v|`, or `-1..1` around zero.
///
/// ```
/// use wheelrail_plot::data_range;
///
/// assert_eq!(data_range([0.0, 10.0, f64::NAN]), Some((-0.5, 10.5)));
/// assert_eq!(data_range([2.0, 2.0]), Some((1.8, 2.2)));
/// assert_eq!(data_range([0.0]), Some((-1.0, 1.0)));
/// assert_eq!(data_range([f64::INFINITY]), None);
/// ```
pub fn data_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = finite_min_max(values)?;
    let span = hi - lo;
    if span <= DEGENERATE * lo.abs().max(hi.abs()) {
        let c = 0.5 * (lo + hi);
        let half = if c == 0.0 { 1.0 } else { 0.1 * c.abs() };
        return Some((c - half, c + half));
    }
    let (a, b) = (lo - 0.05 * span, hi + 0.05 * span);
    // Near f64::MAX the margin overflows; drop it rather than plot to infinity.
    if a.is_finite() && b.is_finite() {
        Some((a, b))
    } else {
        Some((lo, hi))
    }
}

/// Vertical range of a spectrum: from just below 0 (2 % of the highest value, so the
/// baseline does not sit on the frame) when no amplitude is negative, with 25 % head room
/// above the highest value for the peak labels.
fn amplitude_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = finite_min_max(values)?;
    if lo < 0.0 {
        return data_range([lo, hi]);
    }
    if hi <= 0.0 {
        return Some((-0.02, 1.0));
    }
    Some((-0.02 * hi, hi * 1.25))
}

/// Vertical range of a logarithmic spectrum, in decades: the data's span with a margin of
/// a fifth of a decade below and a fifth of the span (at least a decade) above (room for the peak labels).
fn log_amplitude_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = finite_min_max(values)?;
    if hi - lo < 1e-9 {
        return Some((lo - 1.0, hi + 1.0));
    }
    Some((lo - 0.2, hi + (0.2 * (hi - lo)).max(1.0)))
}

fn finite_min_max(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

fn valid_range(r: (f64, f64)) -> bool {
    r.0.is_finite() && r.1.is_finite() && r.0 < r.1
}

fn within(v: f64, r: (f64, f64)) -> bool {
    r.0 <= v && v <= r.1
}

/// Rejects a zoom window that is not finite or has min >= max.
pub(crate) fn check_zoom(stem: &Path, zoom: Zoom) -> Result<(), PlotError> {
    if valid_range(zoom.x_range) && valid_range(zoom.y_range) {
        Ok(())
    } else {
        Err(PlotError::InvalidZoom {
            stem: stem.to_path_buf(),
            zoom,
        })
    }
}

/// Human name of a panel's diagram type, used in error messages.
pub(crate) fn kind_name(panel: &Panel<'_>) -> &'static str {
    match panel {
        Panel::Bifurcation { .. } | Panel::Branches { .. } => "bifurcation diagram",
        Panel::Poincare { .. } => "Poincaré map",
        Panel::PhasePlane { .. } => "phase plane",
        Panel::TimeHistory { .. } => "time history",
        Panel::Spectrum { .. } | Panel::LabelledSpectrum { .. } => "amplitude spectrum",
    }
}

/// Validates and cleans the data of one chart. `view` overrides the axes'
/// ranges (the enlarged view of a zoomed Poincaré map); `figure` names the
/// chart in errors.
pub(crate) fn prepare(
    stem: &Path,
    figure: &str,
    panel: &Panel<'_>,
    view: Option<Zoom>,
) -> Result<Chart, PlotError> {
    let mut branches: &[Branch] = &[];
    let (kind, series, axes, peaks, is_spectrum) = match *panel {
        Panel::Bifurcation { series, axes } | Panel::Poincare { series, axes } => {
            (Kind::Scatter, series, axes, Vec::new(), false)
        }
        Panel::Branches {
            series,
            branches: b,
            axes,
        } => {
            branches = b;
            (Kind::Scatter, series, axes, Vec::new(), false)
        }
        Panel::PhasePlane { series, axes } | Panel::TimeHistory { series, axes } => {
            (Kind::Line, series, axes, Vec::new(), false)
        }
        Panel::Spectrum {
            series,
            peaks,
            axes,
        } => (
            Kind::Line,
            std::slice::from_ref(series),
            axes,
            peaks.iter().map(|&(f, a)| (f, a, None)).collect(),
            true,
        ),
        Panel::LabelledSpectrum {
            series,
            peaks,
            axes,
        } => (
            Kind::Line,
            std::slice::from_ref(series),
            axes,
            peaks
                .iter()
                .map(|(f, a, t)| (*f, *a, Some(t.clone())))
                .collect(),
            true,
        ),
    };

    for (axis, range) in [("x", axes.x_range), ("y", axes.y_range)] {
        if let Some((min, max)) = range.filter(|r| !valid_range(*r)) {
            return Err(PlotError::InvalidRange {
                figure: figure.to_string(),
                stem: stem.to_path_buf(),
                axis,
                min,
                max,
            });
        }
    }

    if let Some(sec) = &axes.x_secondary
        && !(sec.scale.is_finite() && sec.scale != 0.0 && sec.offset.is_finite())
    {
        return Err(PlotError::InvalidSecondaryAxis {
            figure: figure.to_string(),
            stem: stem.to_path_buf(),
            scale: sec.scale,
            offset: sec.offset,
        });
    }
    // A logarithmic axis draws log10(y), floored at LOG_FLOOR times the largest value.
    let y_log = axes.y_log;
    let log_floor = if y_log {
        let top = series
            .iter()
            .flat_map(|s| s.y.iter())
            .chain(peaks.iter().map(|p| &p.1))
            .filter(|v| v.is_finite() && **v > 0.0)
            .fold(0.0f64, |m, v| m.max(*v));
        if top > 0.0 { top * LOG_FLOOR } else { 1.0 }
    } else {
        0.0
    };
    let ty = |y: f64| {
        if !y_log || y.is_nan() {
            y
        } else {
            y.max(log_floor).log10()
        }
    };
    let given_y_range = axes.y_range.map(|(a, b)| {
        if y_log {
            (a.max(log_floor).log10(), b.max(log_floor).log10())
        } else {
            (a, b)
        }
    });

    // Split each series into runs of finite points; a non-finite point ends a run.
    let mut non_finite = 0;
    let mut raw: Vec<Vec<Vec<(f64, f64)>>> = Vec::with_capacity(series.len());
    for s in series {
        if s.x.len() != s.y.len() {
            return Err(PlotError::LengthMismatch {
                figure: figure.to_string(),
                stem: stem.to_path_buf(),
                label: s.label.clone(),
                x_len: s.x.len(),
                y_len: s.y.len(),
            });
        }
        let mut runs = Vec::new();
        let mut run = Vec::new();
        for (&x, &y) in s.x.iter().zip(&s.y) {
            let y = ty(y);
            if x.is_finite() && y.is_finite() {
                run.push((x, y));
            } else {
                non_finite += 1;
                if !run.is_empty() {
                    runs.push(std::mem::take(&mut run));
                }
            }
        }
        if !run.is_empty() {
            runs.push(run);
        }
        raw.push(runs);
    }
    if raw.iter().all(|runs| runs.is_empty()) {
        return Err(PlotError::EmptyData {
            figure: figure.to_string(),
            stem: stem.to_path_buf(),
        });
    }
    let mut clean_peaks = Vec::with_capacity(peaks.len());
    let mut peak_texts = Vec::with_capacity(peaks.len());
    for (f, a, text) in peaks {
        let a = ty(a);
        if f.is_finite() && a.is_finite() {
            clean_peaks.push((f, a));
            peak_texts.push(text);
        } else {
            non_finite += 1;
        }
    }

    // Ranges: given ones win; an automatic range follows the data visible
    // within the other axis' range (falling back to all data).
    let (given_x, given_y) = match view {
        Some(z) => (Some(z.x_range), Some(z.y_range)),
        None => (axes.x_range, given_y_range),
    };
    let branch_points: Vec<(f64, f64)> = branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| (p.0, p.1)))
        .chain(
            branches
                .iter()
                .flat_map(|b| b.marks.iter().map(|m| (m.0, m.1))),
        )
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let points = || {
        raw.iter()
            .flatten()
            .flatten()
            .copied()
            .chain(branch_points.iter().copied())
    };
    let x_range = match given_x {
        Some(r) => r,
        None => data_range(
            points()
                .filter(|p| given_y.is_none_or(|r| within(p.1, r)))
                .map(|p| p.0),
        )
        .or_else(|| data_range(points().map(|p| p.0)))
        .expect("at least one finite point"),
    };
    let y_range = match given_y {
        Some(r) => r,
        None => {
            let visible = || {
                points()
                    .chain(clean_peaks.iter().copied())
                    .filter(|p| within(p.0, x_range))
                    .map(|p| p.1)
            };
            let all = || points().map(|p| p.1);
            if is_spectrum && y_log {
                log_amplitude_range(visible()).or_else(|| log_amplitude_range(all()))
            } else if is_spectrum {
                amplitude_range(visible()).or_else(|| amplitude_range(all()))
            } else {
                data_range(visible()).or_else(|| data_range(all()))
            }
            .expect("at least one finite point")
        }
    };

    // A few large markers (a periodic orbit's section points) need more room than the 5 %
    // margin to stay off the frame: widen automatic ranges of such a scatter to 12 %.
    let sparse =
        kind == Kind::Scatter && distinct_cells(points(), x_range, y_range) <= SPARSE_POINTS;
    let widen = |r: (f64, f64), given: bool| {
        if sparse && !given {
            let pad = (r.1 - r.0) * (0.12 - 0.05) / 1.1;
            (r.0 - pad, r.1 + pad)
        } else {
            r
        }
    };
    let x_range = widen(x_range, given_x.is_some());
    let y_range = widen(y_range, given_y.is_some());
    let inside = |p: &(f64, f64)| within(p.0, x_range) && within(p.1, y_range);
    let mut clean = Vec::with_capacity(raw.len());
    for (s, runs) in series.iter().zip(raw) {
        let runs = match kind {
            Kind::Scatter => vec![runs.into_iter().flatten().filter(inside).collect()],
            Kind::Line => {
                let mut out = Vec::new();
                for run in &runs {
                    clip_run(run, x_range, y_range, &mut out);
                }
                out
            }
        };
        clean.push(CleanSeries {
            label: s.label.clone(),
            runs,
        });
    }
    let keep: Vec<bool> = clean_peaks.iter().map(inside).collect();
    let mut kept = keep.iter();
    clean_peaks.retain(|_| *kept.next().unwrap_or(&false));
    let mut kept = keep.iter();
    peak_texts.retain(|_| *kept.next().unwrap_or(&false));

    let clean_branches: Vec<CleanBranch> = branches
        .iter()
        .map(|b| {
            // Pieces of constant stability; each piece ends at the first point of the next,
            // so the line has no gap where the stability changes.
            let mut pieces: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
            let mut cur: Vec<(f64, f64)> = Vec::new();
            let mut stable = None;
            for &(x, y, st) in &b.points {
                if !(x.is_finite() && y.is_finite()) {
                    if let Some(s0) = stable.take() {
                        pieces.push((s0, std::mem::take(&mut cur)));
                    }
                    continue;
                }
                if stable.is_some_and(|s0| s0 != st) {
                    cur.push((x, y));
                    pieces.push((stable.unwrap_or(st), std::mem::take(&mut cur)));
                }
                stable = Some(st);
                cur.push((x, y));
            }
            if let Some(s0) = stable {
                pieces.push((s0, cur));
            }
            let mut clipped = Vec::new();
            for (st, piece) in pieces {
                let mut out = Vec::new();
                clip_run(&piece, x_range, y_range, &mut out);
                clipped.extend(out.into_iter().map(|p| (st, p)));
            }
            CleanBranch {
                label: b.label.clone(),
                pieces: clipped,
                marks: b
                    .marks
                    .iter()
                    .filter(|m| inside(&(m.0, m.1)))
                    .map(|m| ((m.0, m.1), m.2.clone()))
                    .collect(),
            }
        })
        .collect();

    let legend = (clean.iter().any(|s| !s.label.is_empty())
        || clean_branches.iter().any(|b| !b.label.is_empty()))
    .then(|| {
        // The branches and their marks occupy corners too: the legend must not cover them.
        let branch_points: Vec<(f64, f64)> = clean_branches
            .iter()
            .flat_map(|b| {
                b.pieces
                    .iter()
                    .flat_map(|(_, line)| line.iter().copied())
                    .chain(b.marks.iter().map(|m| m.0))
            })
            .collect();
        let peaks: Vec<(f64, f64)> = clean_peaks.iter().copied().chain(branch_points).collect();
        emptiest_corner(&clean, &peaks, x_range, y_range)
    });

    Ok(Chart {
        title: axes.title.clone(),
        x_label: axes.x_label.clone(),
        y_label: axes.y_label.clone(),
        x_range,
        y_range,
        kind,
        series: clean,
        peaks: clean_peaks,
        peak_texts,
        mark: None,
        legend,
        non_finite,
        marker_count: None,
        secondary: axes.x_secondary.clone(),
        y_log,
        branches: clean_branches,
    })
}

/// The corner (of four, each about 40 % × 30 % of the plot) holding the
/// fewest points; ties prefer upper right, upper left, lower right, lower left.
fn emptiest_corner(
    series: &[CleanSeries],
    peaks: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Corner {
    let mut counts = [0usize; 4];
    let all = series
        .iter()
        .flat_map(|s| s.runs.iter().flatten())
        .chain(peaks);
    for &(x, y) in all {
        let u = (x - xr.0) / (xr.1 - xr.0);
        let v = (y - yr.0) / (yr.1 - yr.0);
        let (right, left, upper, lower) = (u > 0.6, u < 0.4, v > 0.7, v < 0.3);
        counts[0] += usize::from(right && upper);
        counts[1] += usize::from(left && upper);
        counts[2] += usize::from(right && lower);
        counts[3] += usize::from(left && lower);
    }
    let corners = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ];
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    corners[best]
}

/// Parameters `(t0, t1)` of the part of segment p→q inside the rectangle
/// (Liang–Barsky), or `None` when it misses the rectangle.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    xr: (f64, f64),
    yr: (f64, f64),
) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [
        (-dx, p.0 - xr.0),
        (dx, xr.1 - p.0),
        (-dy, p.1 - yr.0),
        (dy, yr.1 - p.1),
    ] {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Appends to `out` the pieces of polyline `run` inside the rectangle.
/// plotters clamps out-of-range coordinates onto the border instead of
/// clipping, which would draw false lines along the frame.
pub(crate) fn clip_run(
    run: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
    out: &mut Vec<Vec<(f64, f64)>>,
) {
    if let [p] = run {
        if within(p.0, xr) && within(p.1, yr) {
            out.push(vec![*p]);
        }
        return;
    }
    // Pieces that shrink to one point (a corner touch) are dropped.
    let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in run.windows(2) {
        let (p, q) = (w[0], w[1]);
        let Some((t0, t1)) = clip_segment(p, q, xr, yr) else {
            flush(&mut cur, out);
            continue;
        };
        let at = |t: f64| (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        // Keep exact input points where the segment is not cut.
        let a = if t0 == 0.0 { p } else { at(t0) };
        let b = if t1 == 1.0 { q } else { at(t1) };
        if t0 > 0.0 || cur.is_empty() {
            flush(&mut cur, out);
            cur.push(a);
        }
        cur.push(b);
        if t1 < 1.0 {
            flush(&mut cur, out);
        }
    }
    flush(&mut cur, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_with_margin_and_degenerate_cases() {
        assert_eq!(data_range([1.0, 3.0]), Some((0.9, 3.1)));
        assert_eq!(data_range([-5.0]), Some((-5.5, -4.5)));
        assert_eq!(data_range([0.0, 0.0, f64::NAN]), Some((-1.0, 1.0)));
        assert_eq!(data_range(Vec::<f64>::new()), None);
        let (a, b) = data_range([1.0, 1.0 + 1e-15]).unwrap();
        assert!(
            a < 0.95 && b > 1.05,
            "near-degenerate data get a usable span"
        );
        let (a, b) = data_range([-f64::MAX, f64::MAX]).unwrap();
        assert!(a.is_finite() && b.is_finite());
    }

    #[test]
    fn amplitude_range_starts_just_below_zero() {
        let (a, b) = amplitude_range([0.5, 2.0]).unwrap();
        assert!((a + 0.04).abs() < 1e-12 && (b - 2.5).abs() < 1e-12);
        assert_eq!(amplitude_range([0.0]), Some((-0.02, 1.0)));
        assert_eq!(amplitude_range([-1.0, 1.0]), Some((-1.1, 1.1)));
    }

    #[test]
    fn clipping_cuts_lines_at_the_border() {
        let mut out = Vec::new();
        // Enters at x = 0, leaves at x = 1, comes back and ends inside.
        let run = [(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (0.75, 0.5)];
        clip_run(&run, (0.0, 1.0), (0.0, 1.0), &mut out);
        assert_eq!(
            out,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(1.0, 0.5), (0.75, 0.5)]
            ]
        );

        out.clear();
        clip_run(&[(-1.0, 2.0), (2.0, 2.0)], (0.0, 1.0), (0.0, 1.0), &mut out);
        assert!(out.is_empty(), "segment above the box is dropped");

        out.clear();
        clip_run(
            &[(0.2, 0.2), (0.3, 0.3), (0.4, 0.4)],
            (0.0, 1.0),
            (0.0, 1.0),
            &mut out,
        );
        assert_eq!(out, vec![vec![(0.2, 0.2), (0.3, 0.3), (0.4, 0.4)]]);
    }
}
