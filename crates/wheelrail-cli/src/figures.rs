//! Figures drawn from results: bifurcation diagrams, the panels of one case, and the
//! up/down comparison of a continuation sweep.

use crate::output::write_atomic;
use anyhow::{Result, anyhow};
use std::path::Path;
use wheelrail::analysis::sweep::PointResult;
use wheelrail_plot::{Axes, FigureSize, Panel, Series, Written};

/// Upper end of a spectrum's frequency axis: the paper's frequency-domain diagrams show the
/// low harmonics, up to 6ω of the forcing (or the Nyquist frequency if lower).
pub fn spectrum_omega_max(forcing_omega: f64, omega: &[f64]) -> f64 {
    (6.0 * forcing_omega).min(omega.last().copied().unwrap_or(1.0))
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

/// Draws a bifurcation diagram of section coordinate `ordinate` over the swept values, one
/// series per (label, results).
pub fn bifurcation_from_results(
    stem: &Path,
    series: &[(&str, &[PointResult])],
    param: &str,
    ordinate_name: &str,
    ordinate: usize,
) -> Result<Written> {
    let mut out = Vec::new();
    for (name, results) in series {
        let mut x = Vec::new();
        let mut y = Vec::new();
        for r in *results {
            if let Ok(d) = &r.outcome {
                for p in &d.section {
                    x.push(r.value);
                    y.push(p.row()[ordinate]);
                }
            }
        }
        out.push(Series::new(if series.len() > 1 { *name } else { "" }, x, y));
    }
    let axes = Axes::new(
        format!(
            "Bifurcation diagram: {} over {}",
            label(ordinate_name),
            label(param)
        ),
        label(param),
        label(ordinate_name),
    );
    wheelrail_plot::bifurcation(stem, &out, &axes, FigureSize::new(1400, 900))
        .map_err(|e| anyhow!("{e}"))
}

/// Writes value, q up, q down and whether they differ, for a sweep run both ways. Point i of
/// the up sweep and point n−1−i of the down sweep share a value.
pub fn write_hysteresis(path: &Path, up: &[PointResult], down: &[PointResult]) -> Result<()> {
    let q = |r: &PointResult| match &r.outcome {
        Ok(d) => d.periodicity.q(),
        Err(_) => "failed".to_string(),
    };
    write_atomic(path, |w| {
        writeln!(w, "value,q_up,q_down,differ")?;
        for (i, u) in up.iter().enumerate() {
            let d = &down[down.len() - 1 - i];
            let (qu, qd) = (q(u), q(d));
            writeln!(w, "{},{},{},{}", u.value, qu, qd, u8::from(qu != qd))?;
        }
        Ok(())
    })
}

/// The data of one case: section points, time samples and the spectrum of x1.
pub struct CaseData<'a> {
    /// Section points as rows [t, phase, x1, v1, x2, v2].
    pub section: &'a [[f64; 6]],
    /// Time samples as rows [t, phase, x1, v1, x2, v2].
    pub samples: &'a [[f64; 6]],
    /// Spectrum (ω, amplitude) of x1.
    pub spectrum: (&'a [f64], &'a [f64]),
    /// Marked peaks (ω, amplitude).
    pub peaks: &'a [(f64, f64)],
    /// Upper end of the frequency axis.
    pub omega_max: f64,
}

/// A 2×2 panel: Poincaré map (section coordinates `px`, `py`), amplitude spectrum of x1,
/// time history of x1, phase plane (x1, ẋ1).
pub fn case_panel(
    stem: &Path,
    title: &str,
    data: &CaseData<'_>,
    px: usize,
    py: usize,
) -> Result<Written> {
    let names = crate::sweep::COLUMNS;
    let col = |rows: &[[f64; 6]], c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let poincare = [Series::new(
        "",
        col(data.section, px),
        col(data.section, py),
    )];
    let ax_p = Axes::new("(a) Poincaré map", label(names[px]), label(names[py]));
    let spec = Series::new("", data.spectrum.0.to_vec(), data.spectrum.1.to_vec());
    let ax_s = Axes::new(
        "(b) amplitude spectrum of x₁",
        "angular frequency (rad per unit t)",
        "amplitude",
    )
    .with_x_range(0.0, data.omega_max);
    let time = [Series::new("", col(data.samples, 0), col(data.samples, 2))];
    let ax_t = Axes::new("(c) time history", label("t"), label("x1"));
    let phase = [Series::new("", col(data.samples, 2), col(data.samples, 3))];
    let ax_ph = Axes::new("(d) phase plane", label("x1"), label("v1"));
    let mut panels = Vec::new();
    if !data.section.is_empty() {
        panels.push(Panel::Poincare {
            series: &poincare,
            axes: &ax_p,
        });
    }
    panels.push(Panel::Spectrum {
        series: &spec,
        peaks: data.peaks,
        axes: &ax_s,
    });
    panels.push(Panel::TimeHistory {
        series: &time,
        axes: &ax_t,
    });
    panels.push(Panel::PhasePlane {
        series: &phase,
        axes: &ax_ph,
    });
    wheelrail_plot::panel(stem, title, &panels, FigureSize::new(1400, 1050))
        .map_err(|e| anyhow!("{e}"))
}
