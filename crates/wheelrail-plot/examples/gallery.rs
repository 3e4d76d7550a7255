//! Draws one figure of each kind from synthetic data, for a visual check:
//! `cargo run -p wheelrail-plot --example gallery -- <output directory>`.

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use wheelrail_plot::{Axes, Branch, FigureSize, Panel, PlotError, Series, Zoom};

/// Forced Duffing oscillator x″ + 0.25 x′ − x + x³ = 0.4 cos(ωt) (chaotic),
/// integrated with RK4.
struct Duffing {
    t: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    /// Stroboscopic (once per forcing period) section after transients.
    section: Vec<(f64, f64)>,
}

fn duffing(periods: usize, steps_per_period: usize) -> Duffing {
    let omega = 1.0;
    let h = TAU / omega / steps_per_period as f64;
    let f = |t: f64, x: f64, v: f64| (v, -0.25 * v + x - x * x * x + 0.4 * (omega * t).cos());
    let (mut x, mut v) = (0.1, 0.0);
    let (mut ts, mut xs, mut vs, mut section) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..periods * steps_per_period {
        let t = k as f64 * h;
        if k % steps_per_period == 0 && k >= 100 * steps_per_period {
            section.push((x, v));
        }
        ts.push(t);
        xs.push(x);
        vs.push(v);
        let (a1, b1) = f(t, x, v);
        let (a2, b2) = f(t + h / 2.0, x + h / 2.0 * a1, v + h / 2.0 * b1);
        let (a3, b3) = f(t + h / 2.0, x + h / 2.0 * a2, v + h / 2.0 * b2);
        let (a4, b4) = f(t + h, x + h * a3, v + h * b3);
        x += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    Duffing {
        t: ts,
        x: xs,
        v: vs,
        section,
    }
}

/// One-sided amplitude spectrum by a plain DFT (fine for a few thousand samples).
fn amplitude_spectrum(x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let (mut freq, mut amp) = (Vec::new(), Vec::new());
    for k in 0..n / 2 {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, xj) in x.iter().enumerate() {
            let a = TAU * (k * j) as f64 / n as f64;
            re += xj * a.cos();
            im -= xj * a.sin();
        }
        freq.push(k as f64 / (n as f64 * dt));
        amp.push(2.0 * (re * re + im * im).sqrt() / n as f64);
    }
    (freq, amp)
}

fn main() -> Result<(), PlotError> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "gallery".to_string()),
    );
    std::fs::create_dir_all(&dir).expect("create the output directory");
    let size = FigureSize::default();

    // Bifurcation diagram: logistic map (sweep up) and sine map (sweep down).
    let (mut up, mut down) = (
        Series::new("sweep up", vec![], vec![]),
        Series::new("sweep down", vec![], vec![]),
    );
    for i in 0..1000 {
        let mu = 2.8 + 1.2 * i as f64 / 999.0;
        let (mut a, mut b) = (0.3, 0.3);
        for k in 0..400 {
            a = mu * a * (1.0 - a);
            b = mu / 4.0 * (PI * b).sin();
            if k >= 300 {
                up.x.push(mu);
                up.y.push(a);
                down.x.push(mu);
                down.y.push(b);
            }
        }
    }
    let axes = Axes::new("Bifurcation diagram", "μ", "x₁ / mm");
    wheelrail_plot::bifurcation(&dir.join("bifurcation"), &[up.clone(), down], &axes, size)?;

    // The logistic map's fixed point as a continuation branch (stable below its period
    // doubling at μ = 3, dashed above) and the 2-cycle born there, over the sweep.
    let mu: Vec<f64> = (0..=300).map(|i| 2.8 + i as f64 * 0.004).collect();
    let fixed = Branch {
        label: "fixed point".into(),
        points: mu.iter().map(|&m| (m, 1.0 - 1.0 / m, m <= 3.0)).collect(),
        marks: vec![(3.0, 2.0 / 3.0, "PD".into())],
    };
    let cycle = |sign: f64| Branch {
        label: String::new(),
        points: mu
            .iter()
            .filter(|&&m| (3.0..=3.5).contains(&m))
            .map(|&m| {
                let x = (m + 1.0 + sign * ((m + 1.0) * (m - 3.0)).sqrt()) / (2.0 * m);
                (m, x, m <= 1.0 + 6f64.sqrt())
            })
            .collect(),
        marks: if sign > 0.0 {
            vec![(1.0 + 6f64.sqrt(), 0.8499, "PD".into())]
        } else {
            Vec::new()
        },
    };
    let axes = Axes::new("", "μ", "x").with_x_secondary("μ / 4", 0.25, 0.0);
    wheelrail_plot::bifurcation_with_branches(
        &dir.join("branches"),
        &[Series::new("", up.x, up.y)],
        &[fixed, cycle(1.0), cycle(-1.0)],
        &axes,
        size,
    )?;

    let Duffing { t, x, v, section } = duffing(3100, 100);
    let map = Series::from_points("", section);
    let axes = Axes::new("Poincaré map", "x₁", "ẋ₁");
    wheelrail_plot::poincare(
        &dir.join("poincare"),
        std::slice::from_ref(&map),
        &axes,
        None,
        size,
    )?;
    let zoom = Zoom::new((0.9, 1.3), (-0.1, 0.3));
    wheelrail_plot::poincare(
        &dir.join("poincare_zoom"),
        std::slice::from_ref(&map),
        &axes,
        Some(zoom),
        FigureSize::new(1600, 750),
    )?;

    let last = t.len() - 5000;
    let phase = Series::new("", x[last..].to_vec(), v[last..].to_vec());
    let axes = Axes::new("Phase plane", "x₁ / mm", "x₁′ / (mm/s)");
    wheelrail_plot::phase_plane(
        &dir.join("phase"),
        std::slice::from_ref(&phase),
        &axes,
        size,
    )?;

    let time = Series::new("x₁", t.clone(), x.clone());
    let time2 = Series::new("ẋ₁", t.clone(), v.clone());
    let axes = Axes::new("Time history", "t / s", "x₁, ẋ₁").with_x_range(t[last], t[t.len() - 1]);
    wheelrail_plot::time_history(&dir.join("time"), &[time.clone(), time2], &axes, size)?;

    // Spectrum of a two-tone signal sampled at 100 Hz.
    let dt = 0.01;
    let sig: Vec<f64> = (0..2000)
        .map(|j| {
            let t = j as f64 * dt;
            (TAU * 5.0 * t).sin() + 0.4 * (TAU * 12.5 * t).sin() + 0.1 * (TAU * 31.0 * t).cos()
        })
        .collect();
    let (freq, amp) = amplitude_spectrum(&sig, dt);
    let spec = Series::new("", freq, amp);
    let peaks = [(5.0, 1.0), (12.5, 0.4), (31.0, 0.1)];
    let axes = Axes::new("Amplitude spectrum", "f / Hz", "amplitude / mm").with_y_log();
    wheelrail_plot::spectrum(&dir.join("spectrum"), &spec, &peaks, &axes, size)?;

    let (pa, sa, ta, fa) = (
        Axes::new("(a) Poincaré map", "x₁", "ẋ₁"),
        Axes::new("(b) amplitude spectrum", "f / Hz", "amplitude"),
        Axes::new("(c) time history", "t / s", "x₁").with_x_range(t[last], t[t.len() - 1]),
        Axes::new("(d) phase plane", "x₁", "ẋ₁"),
    );
    let time = Series::new("", t, x);
    let charts = [
        Panel::Poincare {
            series: std::slice::from_ref(&map),
            axes: &pa,
        },
        Panel::Spectrum {
            series: &spec,
            peaks: &peaks,
            axes: &sa,
        },
        Panel::TimeHistory {
            series: std::slice::from_ref(&time),
            axes: &ta,
        },
        Panel::PhasePlane {
            series: std::slice::from_ref(&phase),
            axes: &fa,
        },
    ];
    wheelrail_plot::panel(
        &dir.join("panel"),
        "Case μ = 0.25, ω = 1.0",
        &charts,
        FigureSize::new(1400, 1050),
    )?;
    println!("figures written to {}", dir.display());
    Ok(())
}
