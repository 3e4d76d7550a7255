//! Figures drawn from results: bifurcation diagrams (up and down sweeps stacked, the speed
//! as a second scale, continuation branches over them when given), the 2×2 panel of one
//! case, and the up/down comparison of a continuation sweep.
//!
//! Figures are sized for one 85 mm journal column (see `wheelrail_plot`'s print size):
//! axis titles are symbols, and a figure without titles keeps only the panel letters.

use crate::output::write_atomic;
use anyhow::{Result, anyhow};
use std::path::Path;
use wheelrail::ContactMode;
use wheelrail::Param;
use wheelrail::analysis::sweep::PointResult;
use wheelrail::section::TrajectorySample;
use wheelrail_plot::{Axes, Branch, FigureSize, Panel, Series, Written};

/// Titles on or off (a journal puts its captions below the figure).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Style {
    /// Figure titles and the words of the panel captions.
    pub titles: bool,
}

impl Style {
    /// A figure title, or none.
    pub fn title(&self, text: impl Into<String>) -> String {
        if self.titles {
            text.into()
        } else {
            String::new()
        }
    }

    /// A panel caption: the letter and the words, or the letter only.
    pub fn caption(&self, letter: &str, words: &str) -> String {
        if self.titles && !words.is_empty() {
            format!("{letter} {words}")
        } else {
            letter.to_string()
        }
    }
}

impl Default for Style {
    fn default() -> Self {
        Style { titles: true }
    }
}

/// The `n` strongest measured lines below `omega_max` that the verdict names, as (ω,
/// amplitude, combination such as `2ω₀ − ω₂`); unnamed lines (a broadband motion's) are
/// left out. The NAFF amplitude has the spectrum's one-sided normalisation.
pub fn combination_peaks(
    f: &wheelrail::analysis::frequency::FrequencyContent,
    omega_max: f64,
    n: usize,
) -> Vec<(f64, f64, String)> {
    f.lines
        .iter()
        .zip(f.labels())
        .filter(|(l, _)| l.omega <= omega_max)
        .filter_map(|(l, label)| label.map(|text| (l.omega, l.amplitude, text)))
        .take(n)
        .collect()
}

/// Upper end of a spectrum's frequency axis: the paper's frequency-domain diagrams show the
/// low harmonics; the axis ends half a harmonic after the sixth, so that it does not cut
/// the last one (or at the Nyquist frequency if lower).
pub fn spectrum_omega_max(forcing_omega: f64, omega: &[f64]) -> f64 {
    (6.5 * forcing_omega).min(omega.last().copied().unwrap_or(1.0))
}

/// Axis label of a coordinate or parameter name, in the paper's notation.
pub fn label(name: &str) -> String {
    match name {
        "v1" => "ẋ₁ (wheelset velocity)".into(),
        "x1" => "x₁ (wheelset displacement)".into(),
        "v2" => "ẋ₂ (bogie velocity)".into(),
        "x2" => "x₂ (bogie displacement)".into(),
        "phase" => "phase ωt + τ (mod 2π)".into(),
        "t" => "t (dimensionless time)".into(),
        other => symbol(other),
    }
}

/// The short symbol of a coordinate or parameter name (the axis titles of print-size
/// figures).
pub fn symbol(name: &str) -> String {
    match name {
        "v1" => "ẋ₁".into(),
        "x1" => "x₁".into(),
        "v2" => "ẋ₂".into(),
        "x2" => "x₂".into(),
        "phase" => "ωt + τ (mod 2π)".into(),
        "t" => "t".into(),
        "omega" => "ω".into(),
        "mu_k22" => "μₖ₂₂".into(),
        "mu_k21" => "μₖ₂₁".into(),
        "mu_k3" => "μₖ₃".into(),
        "mu_c2" => "μ_c2".into(),
        "mu_c3" => "μ_c3".into(),
        "mu_m" => "μₘ".into(),
        "zeta" => "ζ".into(),
        "tau" => "τ".into(),
        other => other.into(),
    }
}

/// The (parameter, section ordinate) points of a sweep's results.
fn sweep_points(results: &[PointResult], ordinate: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = Vec::new();
    let mut y = Vec::new();
    for r in results {
        if let Ok(d) = &r.outcome {
            for p in &d.section {
                x.push(r.value);
                y.push(p.row()[ordinate]);
            }
        }
    }
    (x, y)
}

/// Draws a bifurcation diagram of section coordinate `ordinate` over the swept values, one
/// series per (label, results), overlaid (the `sweep` command's diagram).
pub fn bifurcation_from_results(
    stem: &Path,
    series: &[(&str, &[PointResult])],
    param: &str,
    ordinate_name: &str,
    ordinate: usize,
) -> Result<Written> {
    let out: Vec<Series> = series
        .iter()
        .map(|(name, results)| {
            let (x, y) = sweep_points(results, ordinate);
            Series::new(if series.len() > 1 { *name } else { "" }, x, y)
        })
        .collect();
    let axes = Axes::new(
        format!(
            "Bifurcation diagram: {} over {}",
            symbol(ordinate_name),
            symbol(param)
        ),
        symbol(param),
        symbol(ordinate_name),
    );
    wheelrail_plot::bifurcation(stem, &out, &axes, FigureSize::new(1000, 750))
        .map_err(|e| anyhow!("{e}"))
}

/// A bifurcation diagram with the up sweep above the down sweep on the same axes, so that
/// neither hides the other, with an optional second scale (the speed) along the top and
/// continuation branches drawn over both.
pub struct UpDownDiagram<'a> {
    /// The up sweep.
    pub up: &'a [PointResult],
    /// The down sweep.
    pub down: &'a [PointResult],
    /// The swept parameter's name.
    pub param: &'a str,
    /// The ordinate's name and its index in a section row.
    pub ordinate: (&'a str, usize),
    /// A second scale `(label, slope)` along the top of each chart.
    pub secondary: Option<(&'a str, f64)>,
    /// Branches from continuation (none until continuation results are wired in).
    pub branches: &'a [Branch],
    /// The figure's title.
    pub title: &'a str,
}

/// Draws an [`UpDownDiagram`]; a direction whose points all failed is left out, and
/// nothing is drawn (`None`) when both did.
pub fn up_down_bifurcation(
    stem: &Path,
    d: &UpDownDiagram<'_>,
    style: Style,
) -> Result<Option<Written>> {
    let (ox, oy) = sweep_points(d.up, d.ordinate.1);
    let (dx, dy) = sweep_points(d.down, d.ordinate.1);
    let range = |v: &[f64], w: &[f64]| {
        wheelrail_plot::data_range(v.iter().chain(w).copied()).unwrap_or((0.0, 1.0))
    };
    // The branches count for the ranges too, so that no unstable part leaves the axes.
    let (bx, by): (Vec<f64>, Vec<f64>) = d
        .branches
        .iter()
        .flat_map(|b| {
            b.points
                .iter()
                .map(|p| (p.0, p.1))
                .chain(b.marks.iter().map(|m| (m.0, m.1)))
        })
        .unzip();
    let all = |a: &[f64], b: &[f64]| [a, b].concat();
    let (xr, yr) = (range(&all(&ox, &bx), &dx), range(&all(&oy, &by), &dy));
    // Headroom above the data for the legend, so that it covers no point, branch or mark
    // label: up to three lines (the sweep points, the continued orbit, the located points'
    // marks), each about 0.13 of the plot's height (less in a panel under a speed axis), plus its margins. The data keep the
    // lower 1 − h of the height.
    let lines = 1 + 2 * usize::from(!d.branches.is_empty());
    let h = 0.13 * lines as f64 + 0.05;
    let yr = (yr.0, yr.1 + h / (1.0 - h) * (yr.1 - yr.0));
    let up = [Series::new("sweep points", ox, oy)];
    let down = [Series::new("sweep points", dx, dy)];
    let axes = |letter: &str, words: &str| {
        let mut a = Axes::new(
            style.caption(letter, words),
            symbol(d.param),
            symbol(d.ordinate.0),
        )
        .with_x_range(xr.0, xr.1)
        .with_y_range(yr.0, yr.1);
        if let Some((label, slope)) = d.secondary {
            a = a.with_x_secondary(label, slope, 0.0);
        }
        a
    };
    let (au, ad) = (axes("(a)", "sweep up"), axes("(b)", "sweep down"));
    let panels: Vec<Panel<'_>> = [(&up, &au), (&down, &ad)]
        .into_iter()
        .filter(|(s, _)| !s[0].x.is_empty())
        .map(|(series, axes)| Panel::Branches {
            series,
            branches: d.branches,
            axes,
        })
        .collect();
    if panels.is_empty() {
        return Ok(None);
    }
    let rows = panels.len();
    wheelrail_plot::panel_grid(
        stem,
        &style.title(d.title),
        &panels,
        (rows, 1),
        FigureSize::new(1000, 650 * rows as u32),
    )
    .map(Some)
    .map_err(|e| anyhow!("{e}"))
}

/// Writes `<param>,q_up,q_down,differ` for a sweep run both ways, paired by the library's
/// rule ([`wheelrail::analysis::hysteresis::compare_directions`]).
pub fn write_hysteresis(
    path: &Path,
    param: Param,
    up: &[PointResult],
    down: &[PointResult],
) -> Result<()> {
    let q = |rs: &[PointResult]| -> Vec<(f64, String)> {
        rs.iter()
            .map(|r| {
                let q = match &r.outcome {
                    Ok(d) => d.periodicity.q(),
                    Err(_) => "failed".to_string(),
                };
                (r.value, q)
            })
            .collect()
    };
    let pairs =
        wheelrail::analysis::hysteresis::compare_directions(&q(up), &q(down)).ok_or_else(|| {
            anyhow!(
                "the up sweep has {} points and the down sweep {}: not one grid run both ways",
                up.len(),
                down.len()
            )
        })?;
    write_atomic(path, |w| {
        writeln!(w, "{param},q_up,q_down,differ")?;
        for p in &pairs {
            writeln!(
                w,
                "{},{},{},{}",
                p.value,
                p.q_up,
                p.q_down,
                u8::from(p.differ())
            )?;
        }
        Ok(())
    })
}

/// The free and the contact phases of a resolved trajectory as two line series in the
/// (`x`, `y`) state coordinates: each breaks (a NaN) where the other mode takes over and
/// after a reset, and both hold the crossing points, so the lines meet there and no chord
/// crosses a phase. `x` or `y` = 4 is the time.
pub fn phase_series(
    trajectory: &[TrajectorySample<4, ContactMode>],
    x: usize,
    y: usize,
) -> (Series, Series) {
    let coord = |s: &TrajectorySample<4, ContactMode>, i: usize| {
        if i == 4 { s.t } else { s.state[i] }
    };
    // Named, so that every figure with the contact colour has its legend.
    let mut free = Series::new("free flight", vec![], vec![]);
    let mut contact = Series::new("in contact", vec![], vec![]);
    let mut last: Option<ContactMode> = None;
    for s in trajectory {
        let (own, other) = match s.mode {
            ContactMode::Free => (&mut free, &mut contact),
            ContactMode::Contact => (&mut contact, &mut free),
        };
        if last.is_some_and(|m| m != s.mode) {
            other.x.push(f64::NAN);
            other.y.push(f64::NAN);
        }
        if s.after_reset {
            own.x.push(f64::NAN);
            own.y.push(f64::NAN);
        }
        own.x.push(coord(s, x));
        own.y.push(coord(s, y));
        last = Some(s.mode);
    }
    (free, contact)
}

/// The data of one case: section points, the resolved trajectory of its last periods and
/// the spectrum of x1.
pub struct CaseData<'a> {
    /// Section points as rows [t, phase, x1, v1, x2, v2].
    pub section: &'a [[f64; 6]],
    /// Uniform time samples as rows [t, phase, x1, v1, x2, v2], drawn when there is no
    /// resolved trajectory.
    pub samples: &'a [[f64; 6]],
    /// The resolved trajectory (preferred for the time history and the phase plane).
    pub trajectory: &'a [TrajectorySample<4, ContactMode>],
    /// Spectrum (ω, amplitude) of x1.
    pub spectrum: (&'a [f64], &'a [f64]),
    /// Marked peaks (ω, amplitude).
    pub peaks: &'a [(f64, f64)],
    /// Peaks (ω, amplitude, combination) from the measured frequencies, drawn instead of
    /// `peaks` when not empty.
    pub labelled_peaks: &'a [(f64, f64, String)],
    /// The frequency resolution stated in the spectrum's caption (the FFT bin 2π/T).
    pub resolution: Option<f64>,
    /// Upper end of the frequency axis.
    pub omega_max: f64,
    /// A logarithmic amplitude axis (where sidebands matter).
    pub log_spectrum: bool,
    /// Hz per unit of angular frequency, for a second scale in Hz along the spectrum's top
    /// (`PhysicalInputs::hertz_per_omega`); none without physical inputs.
    pub hertz_per_omega: Option<f64>,
}

/// Two series (free, contact) of the case's motion in state coordinates `x`, `y` (4 = t).
fn motion(data: &CaseData<'_>, x: usize, y: usize) -> [Series; 2] {
    if data.trajectory.is_empty() {
        // Sample rows hold [t, phase, state]: state coordinate i is column i + 2.
        let col = |i: usize| if i == 4 { 0 } else { i + 2 };
        let s = Series::new(
            "",
            data.samples.iter().map(|r| r[col(x)]).collect(),
            data.samples.iter().map(|r| r[col(y)]).collect(),
        );
        [s, Series::default()]
    } else {
        let (free, contact) = phase_series(data.trajectory, x, y);
        [free, contact]
    }
}

/// Drops empty series (a chart needs at least one point).
fn present(series: &[Series; 2]) -> &[Series] {
    if series[1].x.is_empty() {
        &series[..1]
    } else {
        series
    }
}

/// A 2×2 panel: Poincaré map (section columns `px`, `py`), amplitude spectrum of x1, time
/// history of x1 and phase plane (x1, ẋ1), the last two with the contact phases in red.
pub fn case_panel(
    stem: &Path,
    title: &str,
    data: &CaseData<'_>,
    px: usize,
    py: usize,
    style: Style,
) -> Result<Written> {
    case_figure(stem, title, data, ("", &[]), (px, py), &[], style)
}

/// A Poincaré map drawn beside a case's figure: our motion at our matching value (a sweep
/// point's section), captioned with that value.
pub struct Ours {
    /// Caption words (after the letter), e.g. `ours: ω = 1.1208`.
    pub caption: String,
    /// The legend of its points: the class of the sweep point's band, e.g.
    /// `quasi-periodic`.
    pub legend: String,
    /// Section points [t, phase, x1, v1, x2, v2].
    pub section: Vec<[f64; 6]>,
}

/// A case's 2×2 panel ([`case_panel`]) with, below it, one Poincaré map per entry of
/// `ours`, two to a row. `members.1` (when not empty) replaces the case's own Poincaré map
/// by the section points of every case the figure stands for; `members.0` (when not empty)
/// captions the map, `Poincaré map` otherwise.
pub fn case_figure(
    stem: &Path,
    title: &str,
    data: &CaseData<'_>,
    members: (&str, &[Series]),
    (px, py): (usize, usize),
    ours: &[Ours],
    style: Style,
) -> Result<Written> {
    let names = crate::sweep::COLUMNS;
    let col = |rows: &[[f64; 6]], c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let own = [Series::new(
        "",
        col(data.section, px),
        col(data.section, py),
    )];
    let poincare: &[Series] = if members.1.is_empty() {
        &own
    } else {
        members.1
    };
    let words = if members.0.is_empty() {
        "Poincaré map"
    } else {
        members.0
    };
    let ax_p = Axes::new(
        style.caption("(a)", words),
        symbol(names[px]),
        symbol(names[py]),
    );
    let spec = Series::new("", data.spectrum.0.to_vec(), data.spectrum.1.to_vec());
    let caption = match data.resolution {
        Some(r) => format!("spectrum, bin {r:.1e}"),
        None => "spectrum of x₁".to_string(),
    };
    let mut ax_s = Axes::new(
        style.caption("(b)", &caption),
        "angular frequency",
        "amplitude",
    )
    .with_x_range(-0.02 * data.omega_max, data.omega_max);
    if data.log_spectrum {
        ax_s = ax_s.with_y_log();
    }
    if let Some(hz) = data.hertz_per_omega {
        ax_s = ax_s.with_x_secondary("f (Hz)", hz, 0.0);
    }
    // The time history shows the same colours as the phase plane beside it, whose legend
    // names them; a legend here would cover the contacts at the top of the signal.
    let mut time = motion(data, 4, 0);
    for s in &mut time {
        s.label.clear();
    }
    let ax_t = Axes::new(style.caption("(c)", "time history"), "t", "x₁");
    let phase = motion(data, 0, 1);
    let ax_ph = Axes::new(style.caption("(d)", "phase plane"), "x₁", "ẋ₁");
    let letters = ["(e)", "(f)", "(g)", "(h)", "(i)", "(j)"];
    let ours_series: Vec<[Series; 1]> = ours
        .iter()
        .map(|o| {
            [Series::new(
                o.legend.as_str(),
                col(&o.section, px),
                col(&o.section, py),
            )]
        })
        .collect();
    let ours_axes: Vec<Axes> = ours
        .iter()
        .enumerate()
        .map(|(i, o)| {
            Axes::new(
                style.caption(letters[i.min(letters.len() - 1)], &o.caption),
                symbol(names[px]),
                symbol(names[py]),
            )
        })
        .collect();
    let mut panels = Vec::new();
    if poincare.iter().any(|s| !s.x.is_empty()) {
        panels.push(Panel::Poincare {
            series: poincare,
            axes: &ax_p,
        });
    }
    if !data.spectrum.0.is_empty() {
        panels.push(if data.labelled_peaks.is_empty() {
            Panel::Spectrum {
                series: &spec,
                peaks: data.peaks,
                axes: &ax_s,
            }
        } else {
            Panel::LabelledSpectrum {
                series: &spec,
                peaks: data.labelled_peaks,
                axes: &ax_s,
            }
        });
    }
    panels.push(Panel::TimeHistory {
        series: present(&time),
        axes: &ax_t,
    });
    panels.push(Panel::PhasePlane {
        series: present(&phase),
        axes: &ax_ph,
    });
    for (series, axes) in ours_series.iter().zip(&ours_axes) {
        if !series[0].x.is_empty() {
            panels.push(Panel::Poincare { series, axes });
        }
    }
    let rows = panels.len().div_ceil(2).max(2);
    wheelrail_plot::panel_grid(
        stem,
        &style.title(title),
        &panels,
        (rows, 2),
        FigureSize::new(1000, 500 * rows as u32),
    )
    .map_err(|e| anyhow!("{e}"))
}

/// One chart of a column of three (Figs 21, 22, 24, 25): a Poincaré map or a phase plane.
pub struct Column<'a> {
    /// Caption words (after the letter).
    pub caption: String,
    /// Section points [t, phase, x1, v1, x2, v2] (maps) or the trajectory (phase planes).
    pub section: &'a [[f64; 6]],
    /// The resolved trajectory.
    pub trajectory: &'a [TrajectorySample<4, ContactMode>],
}

/// Three Poincaré maps (x₂, ẋ₂) or three phase planes (x₂, ẋ₂) in one column; a chart
/// without data is left out, and nothing is drawn (`None`) when none has any.
pub fn column_of_three(
    stem: &Path,
    title: &str,
    charts: &[Column<'_>],
    phase: bool,
    style: Style,
) -> Result<Option<Written>> {
    let letters = ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"];
    let series: Vec<[Series; 2]> = charts
        .iter()
        .map(|c| {
            if phase {
                let (f, k) = phase_series(c.trajectory, 2, 3);
                [f, k]
            } else {
                [
                    Series::new(
                        "",
                        c.section.iter().map(|r| r[4]).collect(),
                        c.section.iter().map(|r| r[5]).collect(),
                    ),
                    Series::default(),
                ]
            }
        })
        .collect();
    // One range for the whole column (the paper's sequences share their axes), with room
    // above the phase planes' curves for the legend of the contact colour.
    let range = shared_range(&series, if phase { 0.4 } else { 0.05 });
    let axes: Vec<Axes> = charts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let a = Axes::new(style.caption(letters[i.min(5)], &c.caption), "x₂", "ẋ₂");
            match range {
                Some(((x0, x1), (y0, y1))) => a.with_x_range(x0, x1).with_y_range(y0, y1),
                None => a,
            }
        })
        .collect();
    let panels: Vec<Panel<'_>> = series
        .iter()
        .zip(&axes)
        .filter(|(s, _)| !s[0].x.is_empty())
        .map(|(s, a)| {
            if phase {
                Panel::PhasePlane {
                    series: present(s),
                    axes: a,
                }
            } else {
                Panel::Poincare {
                    series: &s[..1],
                    axes: a,
                }
            }
        })
        .collect();
    if panels.is_empty() {
        return Ok(None);
    }
    let rows = panels.len();
    wheelrail_plot::panel_grid(
        stem,
        &style.title(title),
        &panels,
        (rows, 1),
        FigureSize::new(1000, 450 * rows as u32 + 100),
    )
    .map(Some)
    .map_err(|e| anyhow!("{e}"))
}

/// The x and y range of every finite point of `series`, padded by 5 % of each span on
/// every side and by `top` of the y span above: one range for the charts of a sequence.
/// `None` without a finite point.
pub fn shared_range(series: &[[Series; 2]], top: f64) -> Option<((f64, f64), (f64, f64))> {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series.iter().flatten() {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if x.is_finite() && y.is_finite() {
                b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
            }
        }
    }
    if !(b.0 <= b.1 && b.2 <= b.3) {
        return None;
    }
    let (sx, sy) = ((b.1 - b.0).max(1e-9), (b.3 - b.2).max(1e-9));
    Some((
        (b.0 - 0.05 * sx, b.1 + 0.05 * sx),
        (b.2 - 0.05 * sy, b.3 + top.max(0.05) * sy),
    ))
}

/// A zoom window around the first section point: the bounding box of the points within a
/// tenth of the attractor's span of it, padded.
pub fn zoom_window(section: &[[f64; 6]], px: usize, py: usize) -> Option<wheelrail_plot::Zoom> {
    let first = section.first()?;
    let span = |c: usize| {
        let (lo, hi) = section
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                (a.min(r[c]), b.max(r[c]))
            });
        (hi - lo).max(1e-9)
    };
    let (sx, sy) = (span(px), span(py));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for r in section.iter().filter(|r| {
        ((r[px] - first[px]) / sx).abs() < 0.1 && ((r[py] - first[py]) / sy).abs() < 0.1
    }) {
        x0 = x0.min(r[px]);
        x1 = x1.max(r[px]);
        y0 = y0.min(r[py]);
        y1 = y1.max(r[py]);
    }
    let pad_x = ((x1 - x0) * 0.3).max(sx * 0.01);
    let pad_y = ((y1 - y0) * 0.3).max(sy * 0.01);
    Some(wheelrail_plot::Zoom::new(
        (x0 - pad_x, x1 + pad_x),
        (y0 - pad_y, y1 + pad_y),
    ))
}

/// The short mark of a located bifurcation on a diagram: LP (fold), BP (branch point),
/// PD (period doubling), NS (Neimark-Sacker), G (grazing).
pub fn bifurcation_mark(kind: &wheelrail::stability::BifurcationKind) -> &'static str {
    use wheelrail::stability::BifurcationKind as K;
    match kind {
        K::Fold => "LP",
        K::BranchPoint => "BP",
        K::PeriodDoubling => "PD",
        K::NeimarkSacker { .. } => "NS",
        K::Grazing { .. } => "G",
    }
}

/// The q = p/n of a continued branch at its first point, e.g. `1/1` (empty for no points).
pub fn branch_q(branch: &wheelrail::stability::Branch<4>) -> String {
    branch.points.first().map_or(String::new(), |p| {
        format!("{}/{}", p.impacts, branch.periods)
    })
}

/// A continued branch as lines over a bifurcation diagram of state coordinate
/// `state_index` (0..4: x1, x1′, x2, x2′). On the impact section (`impact_section`, the
/// sweeps' default) each impact of the orbit gives a line, from the impact states in time
/// order, split where the number of impacts changes; on the stroboscopic section the line
/// is the orbit's point at the section phase. Stable parts are drawn solid, unstable dashed
/// (by [`wheelrail_plot::bifurcation_with_branches`]), and each located bifurcation is
/// marked once, where the branch's first line passes it (linearly interpolated between its
/// two branch points): one event gives one LP/PD/NS/G mark, however many impact lines a
/// period-n orbit draws and however many copies of the point the branch located (the same
/// kind within 1e-6 of the parameter).
pub fn plot_branches(
    branch: &wheelrail::stability::Branch<4>,
    impact_section: bool,
    state_index: usize,
    label: &str,
) -> Vec<Branch> {
    let pts = &branch.points;
    let coords = |i: usize| -> Vec<f64> {
        if impact_section {
            pts[i]
                .impact_states
                .iter()
                .filter_map(|s| s.get(state_index).copied())
                .collect()
        } else {
            vec![pts[i].state[state_index]]
        }
    };
    let mut lines: Vec<Branch> = Vec::new();
    let mut i = 0;
    while i < pts.len() {
        let width = coords(i).len();
        let mut j = i;
        while j + 1 < pts.len() && coords(j + 1).len() == width {
            j += 1;
        }
        for k in 0..width {
            lines.push(Branch {
                label: if lines.is_empty() {
                    label.to_string()
                } else {
                    String::new()
                },
                points: (i..=j)
                    .map(|m| (pts[m].param, coords(m)[k], pts[m].stable()))
                    .collect(),
                marks: Vec::new(),
            });
        }
        i = j + 1;
    }
    let mut marks = Vec::new();
    for b in &branch.bifurcations {
        let (a, c) = b.between;
        if a >= pts.len() || c >= pts.len() {
            continue;
        }
        let (ya, yc) = (coords(a), coords(c));
        let span = pts[c].param - pts[a].param;
        let w = if span != 0.0 && ya.len() == yc.len() {
            ((b.param - pts[a].param) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let Some(&y) = ya.first() else {
            continue;
        };
        let y = match yc.first() {
            Some(&y1) if ya.len() == yc.len() => y + w * (y1 - y),
            _ => y,
        };
        // A period-n branch can pass the same orbit twice (its n section points are n
        // copies of one orbit, joined where it was born), and each pass locates the point:
        // one event, one mark.
        let mark = bifurcation_mark(&b.kind);
        let seen = marks.iter().any(|(x0, _, m): &(f64, f64, String)| {
            m == mark && (x0 - b.param).abs() <= 1e-6 * b.param.abs().max(1.0)
        });
        if !seen {
            marks.push((b.param, y, mark.to_string()));
        }
    }
    match lines.first_mut() {
        Some(first) => first.marks = marks,
        None if !marks.is_empty() => lines.push(Branch {
            label: label.to_string(),
            points: Vec::new(),
            marks,
        }),
        None => {}
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(
        t: f64,
        x: f64,
        mode: ContactMode,
        after_reset: bool,
    ) -> TrajectorySample<4, ContactMode> {
        TrajectorySample {
            t,
            state: [x, t, 0.0, 0.0],
            mode,
            after_reset,
        }
    }

    /// One located event gives one mark: a 2/2 branch draws two impact lines through its
    /// period doubling, and the branch located the point twice (once per pass of the doubled
    /// orbit, 1e-8 apart); the figure shows one PD, on the first line, and one LP.
    #[test]
    fn one_event_gives_one_mark() {
        use wheelrail::stability::{
            Bifurcation, BifurcationKind, Branch, BranchEnd, BranchPoint, Floquet, TestFunctions,
        };
        let floquet = Floquet {
            multipliers: Vec::new(),
            unstable: 0,
            real_above_one: 0,
            real_below_minus_one: 0,
            complex_outside: 0,
            determinant: 0.0,
        };
        let point = |param: f64| BranchPoint {
            param,
            state: [0.0; 4],
            floquet: floquet.clone(),
            impacts: 2,
            impact_states: vec![vec![0.0, 0.0, 0.1, 0.0], vec![0.0, 0.0, 0.2, 0.0]],
            test: TestFunctions {
                fold: 1.0,
                period_doubling: 1.0,
                neimark_sacker: 1.0,
                grazing: None,
            },
            tangent: Vec::new(),
            arclength: 0.0,
        };
        let event = |kind, param: f64, between| Bifurcation {
            kind,
            param,
            uncertainty: None,
            bracket: 0.0,
            state: [0.0; 4],
            floquet: floquet.clone(),
            between,
            tangent: Vec::new(),
            jump: None,
        };
        let branch = Branch {
            param: "mu_k22".into(),
            periods: 2,
            phase: 0.0,
            param_scale: 1.0,
            points: vec![point(900.0), point(905.0), point(910.0)],
            bifurcations: vec![
                event(BifurcationKind::PeriodDoubling, 904.6, (0, 1)),
                event(BifurcationKind::PeriodDoubling, 904.6 + 1e-8, (0, 1)),
                event(BifurcationKind::Fold, 908.0, (1, 2)),
            ],
            end: BranchEnd::MaxPoints,
            start_end: None,
        };
        let lines = plot_branches(&branch, true, 2, "2/2");
        assert_eq!(lines.len(), 2);
        let marks: Vec<(f64, f64, &str)> = lines
            .iter()
            .flat_map(|l| l.marks.iter().map(|(x, y, m)| (*x, *y, m.as_str())))
            .collect();
        assert_eq!(marks, vec![(904.6, 0.1, "PD"), (908.0, 0.1, "LP")]);
    }

    /// The free line ends at the entry point and resumes at the exit point; the contact line
    /// holds exactly the contact phase: no chord joins the free points across the contact.
    /// The column's range holds every chart's points (NaN breaks ignored), with the
    /// padding and the room on top asked for.
    #[test]
    fn shared_range_covers_every_chart() {
        let a = Series::new("", vec![0.0, f64::NAN, 1.0], vec![-1.0, f64::NAN, 0.0]);
        let b = Series::new("", vec![2.0], vec![3.0]);
        let r = shared_range(&[[a, Series::default()], [b, Series::default()]], 0.4);
        let ((x0, x1), (y0, y1)) = r.expect("a range");
        assert!((x0 + 0.1).abs() < 1e-12 && (x1 - 2.1).abs() < 1e-12);
        assert!((y0 + 1.2).abs() < 1e-12 && (y1 - 4.6).abs() < 1e-12);
        assert_eq!(
            shared_range(&[[Series::default(), Series::default()]], 0.4),
            None
        );
    }

    #[test]
    fn phase_series_break_at_the_contacts() {
        use ContactMode::{Contact, Free};
        let traj = [
            sample(0.0, 0.0, Free, false),
            sample(1.0, 1.0, Free, false),
            sample(1.0, 1.0, Contact, false),
            sample(1.1, 1.2, Contact, false),
            sample(1.2, 1.0, Contact, false),
            sample(1.2, 1.0, Free, false),
            sample(2.0, 0.0, Free, false),
            sample(3.0, 0.5, Free, true),
        ];
        let (free, contact) = phase_series(&traj, 4, 0);
        let runs = |s: &Series| {
            s.x.split(|v| v.is_nan())
                .filter(|r| !r.is_empty())
                .map(|r| r.to_vec())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            runs(&free),
            vec![vec![0.0, 1.0], vec![1.2, 2.0], vec![3.0]],
            "{:?}",
            free.x
        );
        assert_eq!(runs(&contact), vec![vec![1.0, 1.1, 1.2]]);
    }
}
