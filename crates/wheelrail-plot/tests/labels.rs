//! Legibility of every figure kind `wheelrail reproduce` draws: no two tick labels overlap
//! (measured on the layout's label boxes, `Written::tick_labels`, not on pixels), the labels
//! of an axis differ, and the SVG resolves less than a pixel.

use std::path::PathBuf;

use wheelrail_plot::{
    Axes, Branch, FigureSize, LabelBox, Panel, Series, TickAxis, Written, Zoom,
    bifurcation_with_branches, overlapping_labels, panel_grid, phase_plane, poincare,
};

/// A fresh directory under the system temp dir, removed on drop.
struct TestDir(PathBuf);

impl TestDir {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "wheelrail-plot-labels-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `n` points of an ellipse centred at (cx, cy) with half-axes (ax, ay).
fn ring(n: usize, (cx, cy): (f64, f64), (ax, ay): (f64, f64)) -> Series {
    Series::from_points(
        "",
        (0..n).map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            (cx + ax * a.cos(), cy + ay * a.sin())
        }),
    )
}

/// Fails with the texts of the first overlapping pair, and when an axis repeats a label
/// (`0 0 0` on a range narrower than its decimals).
fn assert_legible(what: &str, w: &Written) {
    assert!(!w.tick_labels.is_empty(), "{what}: no tick labels recorded");
    let pairs = overlapping_labels(&w.tick_labels);
    if let Some(&(i, j)) = pairs.first() {
        let (a, b) = (&w.tick_labels[i], &w.tick_labels[j]);
        panic!(
            "{what}: tick labels overlap: {a:?} and {b:?} ({} pairs)",
            pairs.len()
        );
    }
    for (i, a) in w.tick_labels.iter().enumerate() {
        for b in &w.tick_labels[i + 1..] {
            assert!(
                !(a.chart == b.chart && a.axis == b.axis && a.text == b.text),
                "{what}: two ticks of one axis read {:?} (chart {}, {:?})",
                a.text,
                a.chart,
                a.axis
            );
        }
    }
}

fn x_labels(w: &Written, chart: usize) -> Vec<&LabelBox> {
    w.tick_labels
        .iter()
        .filter(|l| l.chart == chart && l.axis == TickAxis::X)
        .collect()
}

/// Fig 9's kind: up and down sweeps stacked, continuation branches with marks, the speed
/// along the top.
#[test]
fn bifurcation_diagram_with_a_speed_scale() {
    let dir = TestDir::new("bif");
    let omega: Vec<f64> = (0..=700).map(|i| 1.08 + 1e-4 * i as f64).collect();
    let v: Vec<f64> = omega
        .iter()
        .map(|w| 1.1 + (w * 40.0).sin() * 0.05)
        .collect();
    let s = [Series::new("", omega.clone(), v.clone())];
    let branch = [Branch {
        label: "1/1 orbit by continuation".into(),
        points: omega
            .iter()
            .zip(&v)
            .map(|(w, y)| (*w, *y, *w > 1.12))
            .collect(),
        marks: vec![(1.1223, 1.15, "NS".into()), (1.1224, 1.151, "NS".into())],
    }];
    let axes = |t: &str| {
        Axes::new(t, "ω", "ẋ₁")
            .with_x_range(1.08, 1.15)
            .with_x_secondary("v (km/h)", 227.9, 0.0)
    };
    let (a, b) = (axes("(a) sweep up"), axes("(b) sweep down"));
    let panels = [
        Panel::Branches {
            series: &s,
            branches: &branch,
            axes: &a,
        },
        Panel::Branches {
            series: &s,
            branches: &branch,
            axes: &b,
        },
    ];
    let w = panel_grid(
        &dir.0.join("fig09"),
        "Fig 9",
        &panels,
        (2, 1),
        FigureSize::new(1000, 1300),
    )
    .unwrap();
    assert_legible("bifurcation", &w);
    assert!(w.tick_labels.iter().any(|l| l.axis == TickAxis::Secondary));
    let single = bifurcation_with_branches(
        &dir.0.join("single"),
        &s,
        &branch,
        &axes(""),
        FigureSize::new(1000, 750),
    )
    .unwrap();
    assert_legible("single bifurcation", &single);
}

/// The case figure with our panel below it (a 3×2 grid): a fixed point's narrow range,
/// a logarithmic spectrum with combination labels, a time history, a phase plane, and a
/// ring on the range of the quick run's Fig 11 panel, 1.581 … 1.589 in half a column, whose
/// labels overlapped before the coarsest tick set was thinned.
#[test]
fn case_figure_with_our_panel() {
    let dir = TestDir::new("case");
    let fixed = [Series::new(
        "",
        vec![1.58682, 1.58701],
        vec![1.1704, 1.1744],
    )];
    let omega: Vec<f64> = (0..2000).map(|i| i as f64 * 0.004).collect();
    let amp: Vec<f64> = omega
        .iter()
        .map(|w| 1e-6 + (-((w - 1.1377) * 200.0).powi(2)).exp())
        .collect();
    let spec = Series::new("", omega, amp);
    let peaks = vec![(1.1377, 1.0, "ω₀".to_string()), (2.2755, 0.1, "2ω₀".into())];
    let t: Vec<f64> = (0..3000).map(|i| 1770.0 + i as f64 * 0.05).collect();
    let x: Vec<f64> = t.iter().map(|t| (t * 1.1377).sin()).collect();
    let time = [Series::new("", t, x.clone())];
    let phase = [ring(500, (0.0, 0.0), (0.9, 1.2))];
    let ours = [ring(60, (1.585, 1.158), (0.004, 0.0038))];
    let ax = [
        Axes::new("(a) Figs 11–14: 1/1", "ωt + τ (mod 2π)", "ẋ₁"),
        Axes::new("(b) spectrum, bin 7.6e-3", "angular frequency", "amplitude")
            .with_x_range(-0.15, 7.4)
            .with_y_log(),
        Axes::new("(c) time history", "t", "x₁"),
        Axes::new("(d) phase plane", "x₁", "ẋ₁"),
        Axes::new("(e) ours: ω = 1.122", "ωt + τ (mod 2π)", "ẋ₁"),
    ];
    let panels = [
        Panel::Poincare {
            series: &fixed,
            axes: &ax[0],
        },
        Panel::LabelledSpectrum {
            series: &spec,
            peaks: &peaks,
            axes: &ax[1],
        },
        Panel::TimeHistory {
            series: &time,
            axes: &ax[2],
        },
        Panel::PhasePlane {
            series: &phase,
            axes: &ax[3],
        },
        Panel::Poincare {
            series: &ours,
            axes: &ax[4],
        },
    ];
    let w = panel_grid(
        &dir.0.join("case"),
        "paper: ω = 1.13415…1.13775 / ours: 1.122",
        &panels,
        (3, 2),
        FigureSize::new(1000, 1500),
    )
    .unwrap();
    assert_legible("case figure", &w);
    assert!(x_labels(&w, 4).len() >= 2, "{:?}", x_labels(&w, 4));
}

/// Figs 21 and 24: a column of Poincaré maps, one of them a converging spiral whose x₂
/// spans 1.3e-6 around 0.1228 (the quick run's Fig 21(c)), and a zoomed map.
#[test]
fn column_of_maps_and_a_zoom() {
    let dir = TestDir::new("column");
    let two = [Series::new("", vec![0.1374, 0.1449], vec![-0.14, 0.15])];
    let cloud = [ring(3000, (0.12, 0.0), (0.05, 0.35))];
    let spiral = [ring(200, (0.122772, 0.009048), (6.7e-7, 4e-6))];
    let ax = [
        Axes::new("(a) μₖ₂₂ = 750: 2/2", "x₂", "ẋ₂"),
        Axes::new("(b) μₖ₂₂ = 900: quasi-periodic", "x₂", "ẋ₂"),
        Axes::new("(c) μₖ₂₂ = 1091: not settled", "x₂", "ẋ₂"),
    ];
    let panels = [
        Panel::Poincare {
            series: &two,
            axes: &ax[0],
        },
        Panel::Poincare {
            series: &cloud,
            axes: &ax[1],
        },
        Panel::Poincare {
            series: &spiral,
            axes: &ax[2],
        },
    ];
    let w = panel_grid(
        &dir.0.join("column"),
        "Fig 21: Poincaré maps",
        &panels,
        (3, 1),
        FigureSize::new(1000, 1450),
    )
    .unwrap();
    assert_legible("column of maps", &w);
    let zoom = poincare(
        &dir.0.join("zoom"),
        &cloud,
        &Axes::new("Fig 15: Poincaré map", "ωt + τ (mod 2π)", "ẋ₁"),
        Some(Zoom::new((0.165, 0.171), (-0.05, 0.05))),
        FigureSize::new(1000, 560),
    )
    .unwrap();
    assert_legible("zoom", &zoom);
}

/// The SVG is drawn at `SVG_SUBPIXELS` = 4 times the figure's size and shown at the
/// figure's size: a phase plane's polyline has coordinates off the whole pixels of the
/// figure (faceted curves before).
#[test]
fn svg_coordinates_resolve_a_quarter_pixel() {
    let dir = TestDir::new("svg");
    let w = phase_plane(
        &dir.0.join("phase"),
        &[ring(400, (0.0, 0.0), (0.9, 1.2))],
        &Axes::new("phase plane", "x₁", "ẋ₁"),
        FigureSize::new(800, 600),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    let root = &svg[svg.find("<svg").unwrap()..];
    let root = &root[..root.find('>').unwrap()];
    assert!(root.contains("width=\"800\""), "{root}");
    assert!(root.contains("height=\"600\""), "{root}");
    assert!(root.contains("viewBox=\"0 0 3200 2400\""), "{root}");
    // Every coordinate of the polylines, in figure pixels.
    let coords: Vec<f64> = svg
        .split("points=\"")
        .skip(1)
        .flat_map(|rest| {
            rest[..rest.find('"').unwrap()]
                .split([' ', ','])
                .filter_map(|v| v.parse::<f64>().ok())
                .collect::<Vec<_>>()
        })
        .map(|v| v / 4.0)
        .collect();
    assert!(coords.len() > 100, "{} coordinates", coords.len());
    let off_grid = coords.iter().filter(|v| v.fract() != 0.0).count();
    assert!(
        off_grid * 2 > coords.len(),
        "{off_grid} of {} coordinates off the whole pixels",
        coords.len()
    );
}
