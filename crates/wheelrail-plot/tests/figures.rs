//! Figure functions end to end: files, sizes, ranges, errors, determinism, file size.

use std::path::{Path, PathBuf};

use wheelrail_plot::{
    Axes, FigureSize, Panel, PlotError, Series, Zoom, bifurcation, data_range, panel, phase_plane,
    poincare, spectrum, time_history,
};

/// A fresh directory under the system temp dir, removed on drop.
struct TestDir(PathBuf);

impl TestDir {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("wheelrail-plot-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn stem(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn file_names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Width and height from a PNG's IHDR chunk (big-endian u32 at bytes 16..24).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The text contents of an SVG's `<text>` elements.
fn svg_texts(path: &Path) -> Vec<String> {
    let svg = std::fs::read_to_string(path).unwrap();
    let mut texts = Vec::new();
    let mut rest = svg.as_str();
    while let Some(start) = rest.find("<text") {
        rest = &rest[start..];
        let open_end = rest.find('>').unwrap() + 1;
        let close = rest.find("</text>").unwrap();
        texts.push(rest[open_end..close].trim().to_string());
        rest = &rest[close..];
    }
    texts
}

/// Tick labels (texts that parse as numbers) of an SVG.
fn svg_numbers(path: &Path) -> Vec<f64> {
    svg_texts(path)
        .iter()
        .filter_map(|t| t.parse().ok())
        .collect()
}

/// The SVG polylines of the first series (the axes are black polylines too).
fn series_lines(svg: &str) -> impl Iterator<Item = &str> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#1F77B4\""))
}

fn assert_written(w: &wheelrail_plot::Written, size: (u32, u32)) {
    assert!(std::fs::metadata(&w.png).unwrap().len() > 1000);
    assert!(std::fs::metadata(&w.svg).unwrap().len() > 1000);
    assert_eq!(png_size(&w.png), size);
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    assert!(svg.starts_with(&format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1)));
    assert!(svg.trim_end().ends_with("</svg>"));
}

/// Logistic-map bifurcation data: (μ, x) after transients.
fn logistic(n_mu: usize, per_mu: usize) -> Series {
    let mut s = Series::new("sweep up", vec![], vec![]);
    for i in 0..n_mu {
        let mu = 2.8 + 1.2 * i as f64 / (n_mu - 1) as f64;
        let mut x = 0.3;
        for k in 0..per_mu + 100 {
            x = mu * x * (1.0 - x);
            if k >= 100 {
                s.x.push(mu);
                s.y.push(x);
            }
        }
    }
    s
}

/// Points of a closed curve (quasi-periodic section), golden-angle sampled.
fn ring(n: usize) -> Series {
    Series::from_points(
        "",
        (0..n).map(|i| {
            let a = i as f64 * 0.618_033_988_75 * std::f64::consts::TAU;
            (1.0 + 0.4 * a.cos() + 0.1 * (3.0 * a).sin(), 0.5 * a.sin())
        }),
    )
}

fn sine(n: usize) -> Series {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let x = t.iter().map(|t| (2.0 * t).sin()).collect();
    Series::new("", t, x)
}

#[test]
fn bifurcation_writes_both_files_with_legend_and_labels() {
    let dir = TestDir::new("bif");
    let up = logistic(200, 50);
    let mut down = up.clone();
    down.label = "sweep down".into();
    down.y.iter_mut().for_each(|y| *y = 1.0 - *y);
    let axes = Axes::new("Bifurcation diagram", "μ / –", "x₁ / mm");
    let w = bifurcation(
        &dir.stem("bif"),
        &[up, down],
        &axes,
        FigureSize::new(800, 600),
    )
    .unwrap();
    assert_written(&w, (800, 600));
    assert_eq!(w.png, dir.stem("bif.png"));
    assert_eq!(w.svg, dir.stem("bif.svg"));
    assert_eq!(w.non_finite, 0);
    let texts = svg_texts(&w.svg);
    for label in [
        "Bifurcation diagram",
        "μ / –",
        "x₁ / mm",
        "sweep up",
        "sweep down",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "missing {label:?} in {texts:?}"
        );
    }
    // The two series have their own colours.
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    assert!(svg.contains("fill=\"#1F77B4\"") && svg.contains("fill=\"#D62728\""));
}

#[test]
fn poincare_plain_and_with_partial_enlargement() {
    let dir = TestDir::new("poincare");
    let map = ring(5000);
    let axes = Axes::new("Poincaré map", "x₁", "ẋ₁");
    let w = poincare(
        &dir.stem("map"),
        std::slice::from_ref(&map),
        &axes,
        None,
        FigureSize::default(),
    )
    .unwrap();
    assert_written(&w, (1000, 750));
    assert!(!svg_texts(&w.svg).iter().any(|t| t.contains("enlargement")));

    let zoom = Zoom::new((1.2, 1.5), (-0.2, 0.2));
    let w = poincare(
        &dir.stem("zoom"),
        &[map],
        &axes,
        Some(zoom),
        FigureSize::new(1600, 700),
    )
    .unwrap();
    assert_written(&w, (1600, 700));
    let texts = svg_texts(&w.svg);
    assert!(
        texts.iter().any(|t| t == "partial enlargement"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "Poincaré map"));
    // Ticks of the enlarged view lie in the zoom window, off the full view's grid of 0.5
    // (or coarser): e.g. 1.2 or 1.4.
    let numbers = svg_numbers(&w.svg);
    assert!(
        numbers
            .iter()
            .any(|v| *v >= 1.2 && *v < 1.5 && (*v * 10.0).round() % 5.0 != 0.0),
        "{numbers:?}"
    );
}

#[test]
fn phase_plane_time_history_and_spectrum_write_files() {
    let dir = TestDir::new("lines");
    let t: Vec<f64> = (0..3000).map(|i| i as f64 * 0.01).collect();
    let x: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let v: Vec<f64> = t.iter().map(|t| t.cos()).collect();
    let axes = Axes::new("Phase plane", "x₁", "x₁′");
    let w = phase_plane(
        &dir.stem("phase"),
        &[Series::new("", x.clone(), v)],
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    assert_written(&w, (1000, 750));
    assert!(svg_texts(&w.svg).iter().any(|t| t == "x₁′"));

    let axes = Axes::new("Time history", "t / s", "x₁ / mm");
    let series = [
        Series::new("x₁", t.clone(), x.clone()),
        Series::new("x₂", t, x.iter().map(|x| 0.5 * x).collect()),
    ];
    let w = time_history(
        &dir.stem("time"),
        &series,
        &axes,
        FigureSize::new(1200, 400),
    )
    .unwrap();
    assert_written(&w, (1200, 400));
    let texts = svg_texts(&w.svg);
    assert!(
        texts.iter().any(|t| t == "x₂"),
        "legend entry missing: {texts:?}"
    );

    let f: Vec<f64> = (0..1000).map(|i| i as f64 * 0.05).collect();
    let a = f
        .iter()
        .map(|f| 1.0 / (1.0 + 40.0 * (f - 12.5) * (f - 12.5)))
        .collect();
    let axes = Axes::new("Amplitude spectrum", "ω / Hz", "amplitude");
    let peaks = [(12.5, 1.0), (37.25, 0.01)];
    let w = spectrum(
        &dir.stem("spec"),
        &Series::new("", f, a),
        &peaks,
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    assert_written(&w, (1000, 750));
    let texts = svg_texts(&w.svg);
    assert!(
        texts.iter().any(|t| t == "12.5") && texts.iter().any(|t| t == "37.25"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "ω / Hz"));
    // Amplitude axis starts at zero.
    assert!(texts.iter().any(|t| t == "0.0"), "{texts:?}");
}

#[test]
fn panel_draws_four_charts_in_one_figure() {
    let dir = TestDir::new("panel");
    let map = ring(3000);
    let time = sine(2000);
    let phase = Series::new(
        "",
        time.y.clone(),
        time.x.iter().map(|t| 2.0 * (2.0 * t).cos()).collect(),
    );
    let spec = Series::new(
        "",
        (0..100).map(f64::from).collect(),
        (0..100)
            .map(|i| (-(f64::from(i) - 30.0).powi(2)).exp())
            .collect(),
    );
    let axes: Vec<Axes> = [
        "(a) Poincaré map",
        "(b) spectrum",
        "(c) time history",
        "(d) phase plane",
    ]
    .iter()
    .map(|t| Axes::new(*t, "x", "y"))
    .collect();
    let charts = [
        Panel::Poincare {
            series: std::slice::from_ref(&map),
            axes: &axes[0],
        },
        Panel::Spectrum {
            series: &spec,
            peaks: &[(30.0, 1.0)],
            axes: &axes[1],
        },
        Panel::TimeHistory {
            series: std::slice::from_ref(&time),
            axes: &axes[2],
        },
        Panel::PhasePlane {
            series: std::slice::from_ref(&phase),
            axes: &axes[3],
        },
    ];
    let w = panel(
        &dir.stem("case"),
        "Case μ = 0.25",
        &charts,
        FigureSize::new(1400, 1050),
    )
    .unwrap();
    assert_written(&w, (1400, 1050));
    let texts = svg_texts(&w.svg);
    for t in [
        "Case μ = 0.25",
        "(a) Poincaré map",
        "(b) spectrum",
        "(c) time history",
        "(d) phase plane",
        "30",
    ] {
        assert!(texts.iter().any(|x| x == t), "missing {t:?}");
    }

    // A 1 × 3 row and a bifurcation panel work too.
    let bif = logistic(50, 20);
    let charts = [
        Panel::Bifurcation {
            series: std::slice::from_ref(&bif),
            axes: &axes[0],
        },
        Panel::TimeHistory {
            series: std::slice::from_ref(&time),
            axes: &axes[2],
        },
        Panel::PhasePlane {
            series: std::slice::from_ref(&phase),
            axes: &axes[3],
        },
    ];
    let w = panel(&dir.stem("row"), "", &charts, FigureSize::new(1500, 500)).unwrap();
    assert_written(&w, (1500, 500));
}

#[test]
fn axis_ticks_follow_the_data_range() {
    let dir = TestDir::new("range");
    // x spans 100..200, y spans -0.03..0.03: the two axes' ticks are told apart by size.
    let s = Series::from_points(
        "",
        (0..=100).map(|i| (100.0 + f64::from(i), 0.03 * (f64::from(i) * 0.2).sin())),
    );
    let w = poincare(
        &dir.stem("r"),
        std::slice::from_ref(&s),
        &Axes::new("", "x", "y"),
        None,
        FigureSize::default(),
    )
    .unwrap();
    let numbers = svg_numbers(&w.svg);
    let xs: Vec<f64> = numbers.iter().copied().filter(|v| *v > 50.0).collect();
    let ys: Vec<f64> = numbers.iter().copied().filter(|v| v.abs() < 1.0).collect();
    let (x0, x1) = data_range(s.x.iter().copied()).unwrap();
    let (y0, y1) = data_range(s.y.iter().copied()).unwrap();
    let (xmin, xmax) = (
        xs.iter().copied().fold(f64::MAX, f64::min),
        xs.iter().copied().fold(f64::MIN, f64::max),
    );
    let (ymin, ymax) = (
        ys.iter().copied().fold(f64::MAX, f64::min),
        ys.iter().copied().fold(f64::MIN, f64::max),
    );
    assert!(xs.len() >= 3 && ys.len() >= 3, "{numbers:?}");
    assert!(
        x0 <= xmin && xmin <= 110.0 && 190.0 <= xmax && xmax <= x1,
        "x ticks {xs:?} for range {x0}..{x1}"
    );
    assert!(
        y0 <= ymin && ymin <= -0.02 && 0.02 <= ymax && ymax <= y1,
        "y ticks {ys:?} for range {y0}..{y1}"
    );

    // A given range wins over the data.
    let axes = Axes::new("", "x", "y").with_x_range(0.0, 1000.0);
    let w = poincare(&dir.stem("given"), &[s], &axes, None, FigureSize::default()).unwrap();
    let numbers = svg_numbers(&w.svg);
    assert!(
        numbers.contains(&0.0) && numbers.contains(&1000.0),
        "{numbers:?}"
    );
}

#[test]
fn degenerate_data_get_a_usable_span() {
    let dir = TestDir::new("degenerate");
    // A period-1 orbit: one section point, repeated.
    let s = Series::new("", vec![2.0; 50], vec![-1.0; 50]);
    let w = poincare(
        &dir.stem("p1"),
        &[s],
        &Axes::new("", "x", "y"),
        None,
        FigureSize::default(),
    )
    .unwrap();
    let numbers = svg_numbers(&w.svg);
    assert!(
        numbers.iter().any(|v| (1.8..2.0).contains(v))
            && numbers.iter().any(|v| (-1.1..-1.0).contains(v)),
        "{numbers:?}"
    );
    let one = Series::new("", vec![0.0], vec![0.0]);
    time_history(
        &dir.stem("one"),
        &[one],
        &Axes::default(),
        FigureSize::default(),
    )
    .unwrap();
}

#[test]
fn two_runs_give_identical_files() {
    let dir = TestDir::new("determinism");
    let series = [logistic(100, 30), ring(1000)];
    let axes = Axes::new("Bifurcation", "μ", "x₁");
    let a = bifurcation(&dir.stem("a"), &series, &axes, FigureSize::default()).unwrap();
    let b = bifurcation(&dir.stem("b"), &series, &axes, FigureSize::default()).unwrap();
    assert_eq!(
        std::fs::read(&a.png).unwrap(),
        std::fs::read(&b.png).unwrap()
    );
    assert_eq!(
        std::fs::read(&a.svg).unwrap(),
        std::fs::read(&b.svg).unwrap()
    );
    // Rewriting the same stem replaces the files in place.
    let again = bifurcation(&dir.stem("a"), &series, &axes, FigureSize::default()).unwrap();
    assert_eq!(
        std::fs::read(&again.png).unwrap(),
        std::fs::read(&b.png).unwrap()
    );
    assert_eq!(dir.file_names(), ["a.png", "a.svg", "b.png", "b.svg"]);
}

#[test]
fn empty_data_is_an_error_naming_the_figure() {
    let dir = TestDir::new("empty");
    let stem = dir.stem("empty");
    let axes = Axes::default();
    let size = FigureSize::default();
    let nan = Series::new("", vec![f64::NAN, 1.0], vec![0.0, f64::INFINITY]);
    let cases: Vec<(&str, Result<_, _>)> = vec![
        ("bifurcation diagram", bifurcation(&stem, &[], &axes, size)),
        (
            "Poincaré map",
            poincare(&stem, &[Series::default()], &axes, None, size),
        ),
        (
            "phase plane",
            phase_plane(&stem, std::slice::from_ref(&nan), &axes, size),
        ),
        ("time history", time_history(&stem, &[], &axes, size)),
        (
            "amplitude spectrum",
            spectrum(&stem, &Series::default(), &[(1.0, 1.0)], &axes, size),
        ),
    ];
    for (figure, result) in cases {
        let err = result.unwrap_err();
        assert!(
            matches!(err, PlotError::EmptyData { .. }),
            "{figure}: {err:?}"
        );
        let msg = err.to_string();
        assert!(
            msg.contains(figure) && msg.contains("empty") && msg.contains("no finite data"),
            "{msg}"
        );
    }
    let charts = [
        Panel::TimeHistory {
            series: &[sine(10)],
            axes: &axes,
        },
        Panel::PhasePlane {
            series: &[nan],
            axes: &axes,
        },
    ];
    let msg = panel(&stem, "", &charts, size).unwrap_err().to_string();
    assert!(msg.contains("panel 2 (phase plane)"), "{msg}");
    assert!(matches!(
        panel(&stem, "", &[], size),
        Err(PlotError::NoPanels { .. })
    ));
    assert!(dir.file_names().is_empty(), "{:?}", dir.file_names());
}

#[test]
fn invalid_zoom_range_size_and_lengths_are_errors() {
    let dir = TestDir::new("invalid");
    let stem = dir.stem("bad");
    let map = [ring(100)];
    let axes = Axes::new("", "x", "y");
    let size = FigureSize::default();
    for zoom in [
        Zoom::new((1.0, 1.0), (0.0, 1.0)),
        Zoom::new((2.0, 1.0), (0.0, 1.0)),
        Zoom::new((0.0, 1.0), (0.5, f64::NAN)),
        Zoom::new((f64::NEG_INFINITY, 1.0), (0.0, 1.0)),
    ] {
        let err = poincare(&stem, &map, &axes, Some(zoom), size).unwrap_err();
        assert!(matches!(err, PlotError::InvalidZoom { .. }), "{err:?}");
        assert!(err.to_string().contains("zoom window"));
    }
    let err = poincare(
        &stem,
        &map,
        &axes.clone().with_y_range(1.0, -1.0),
        None,
        size,
    )
    .unwrap_err();
    assert!(
        matches!(err, PlotError::InvalidRange { axis: "y", .. }),
        "{err:?}"
    );
    let err = time_history(
        &stem,
        &[Series::new("x₁", vec![1.0, 2.0], vec![1.0])],
        &axes,
        size,
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("\"x₁\" has 2 x values but 1 y values"),
        "{err}"
    );
    let err = phase_plane(&stem, &map, &axes, FigureSize::new(0, 100)).unwrap_err();
    assert!(matches!(err, PlotError::InvalidSize { .. }), "{err:?}");
    let err = phase_plane(Path::new(""), &map, &axes, size).unwrap_err();
    assert!(matches!(err, PlotError::InvalidStem { .. }), "{err:?}");
    assert!(dir.file_names().is_empty());
}

#[test]
fn non_finite_points_are_skipped_and_counted() {
    let dir = TestDir::new("nonfinite");
    let mut s = sine(500);
    s.y[10] = f64::NAN;
    s.x[20] = f64::INFINITY;
    s.y[30] = f64::NEG_INFINITY;
    let w = time_history(
        &dir.stem("t"),
        std::slice::from_ref(&s),
        &Axes::new("", "t", "x"),
        FigureSize::default(),
    )
    .unwrap();
    assert_eq!(w.non_finite, 3);
    // The range ignores them: ticks stay within the finite data (|x| <= 1, t < 5).
    assert!(svg_numbers(&w.svg).iter().all(|v| v.abs() <= 5.0));
    // A gap splits the line: three NaN breaks give four polylines.
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    assert_eq!(series_lines(&svg).count(), 4);

    let w = poincare(
        &dir.stem("p"),
        &[s],
        &Axes::default(),
        None,
        FigureSize::default(),
    )
    .unwrap();
    assert_eq!(w.non_finite, 3);
    let w = spectrum(
        &dir.stem("s"),
        &sine(100),
        &[(f64::NAN, 1.0), (0.5, 0.5)],
        &Axes::default(),
        FigureSize::default(),
    )
    .unwrap();
    assert_eq!(w.non_finite, 1);
}

#[test]
fn pixel_deduplication_keeps_svg_small_and_picture_unchanged() {
    let dir = TestDir::new("dedup");
    // 200 000 points on a closed curve: without de-duplication about 18 MB of <circle>.
    let big = ring(200_000);
    let axes = Axes::new("Poincaré map", "x₁", "ẋ₁");
    let w = poincare(
        &dir.stem("big"),
        std::slice::from_ref(&big),
        &axes,
        None,
        FigureSize::default(),
    )
    .unwrap();
    let svg_len = std::fs::metadata(&w.svg).unwrap().len();
    assert!(svg_len < 2_000_000, "SVG is {svg_len} bytes");
    let circles = std::fs::read_to_string(&w.svg)
        .unwrap()
        .matches("<circle")
        .count();
    assert!(circles > 1000 && circles < 20_000, "{circles} circles");

    // Repeating every point changes nothing: the figure is byte-identical.
    let mut twice = big.clone();
    twice.x.extend_from_slice(&big.x);
    twice.y.extend_from_slice(&big.y);
    let w2 = poincare(
        &dir.stem("twice"),
        &[twice],
        &axes,
        None,
        FigureSize::default(),
    )
    .unwrap();
    assert_eq!(
        std::fs::read(&w.png).unwrap(),
        std::fs::read(&w2.png).unwrap()
    );
    assert_eq!(
        std::fs::read(&w.svg).unwrap(),
        std::fs::read(&w2.svg).unwrap()
    );

    // Lines drop consecutive points on one pixel: 200 000 samples of a slow sine.
    let t: Vec<f64> = (0..200_000).map(|i| f64::from(i) * 1e-4).collect();
    let x = t.iter().map(|t| t.sin()).collect();
    let w = time_history(
        &dir.stem("line"),
        &[Series::new("", t, x)],
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    let svg_len = std::fs::metadata(&w.svg).unwrap().len();
    assert!(svg_len < 100_000, "SVG is {svg_len} bytes");
}

#[test]
fn lines_are_clipped_to_a_given_range() {
    let dir = TestDir::new("clip");
    let axes = Axes::new("", "t", "x")
        .with_x_range(2.0, 8.0)
        .with_y_range(-0.5, 0.5);
    let w = time_history(
        &dir.stem("clip"),
        &[sine(1000)],
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    // The plot frame is the one unfilled black rectangle.
    let frame = svg
        .lines()
        .find(|l| l.starts_with("<rect") && l.contains("fill=\"none\" stroke=\"#000000\""))
        .unwrap();
    let attr = |line: &str, name: &str| -> f64 {
        let start = line.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        line[start..].split('"').next().unwrap().parse().unwrap()
    };
    let (fx, fy) = (attr(frame, "x"), attr(frame, "y"));
    let (fw, fh) = (attr(frame, "width"), attr(frame, "height"));
    let mut n = 0;
    for line in series_lines(&svg) {
        let points = line
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        for p in points.split_whitespace() {
            let (x, y) = p.split_once(',').unwrap();
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!(
                x >= fx && x <= fx + fw && y >= fy && y <= fy + fh,
                "({x}, {y}) outside the frame"
            );
            n += 1;
        }
    }
    assert!(n > 30, "{n} points");
    // sin 2t crosses zero at t = π, 3π/2, 2π, 5π/2 in 2..8: one piece each.
    assert_eq!(series_lines(&svg).count(), 4);
}

#[test]
fn files_are_written_atomically() {
    let dir = TestDir::new("atomic");
    let axes = Axes::default();
    let size = FigureSize::default();
    // A missing directory is an I/O error naming the path, and leaves nothing behind.
    let err = time_history(&dir.stem("missing/fig"), &[sine(10)], &axes, size).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("missing"), "{err}");
    assert!(dir.file_names().is_empty());

    // The SVG cannot replace a directory: the error names it, no temporary file remains.
    std::fs::create_dir(dir.stem("fig.svg")).unwrap();
    let err = time_history(&dir.stem("fig"), &[sine(10)], &axes, size).unwrap_err();
    assert!(
        matches!(&err, PlotError::Io { path, .. } if path.ends_with("fig.svg")),
        "{err:?}"
    );
    assert!(
        dir.file_names().iter().all(|n| !n.contains("tmp")),
        "{:?}",
        dir.file_names()
    );

    // A stem with a dot keeps it: the extension is appended.
    let w = time_history(&dir.stem("mu0.25"), &[sine(10)], &axes, size).unwrap();
    assert!(w.png.ends_with("mu0.25.png") && w.svg.ends_with("mu0.25.svg"));
}

#[test]
fn labels_are_escaped_in_svg() {
    let dir = TestDir::new("escape");
    let axes = Axes::new("a < b & c", "ω", "\"x\"");
    let w = phase_plane(&dir.stem("e"), &[sine(100)], &axes, FigureSize::default()).unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    assert!(svg.contains("a &lt; b &amp; c") && svg.contains("&quot;x&quot;"));
}

/// The font sizes (pixels) of an SVG's texts.
fn svg_font_sizes(path: &Path) -> Vec<f64> {
    let svg = std::fs::read_to_string(path).unwrap();
    svg.split("font-size=\"")
        .skip(1)
        .filter_map(|r| r.split('"').next()?.parse().ok())
        .collect()
}

/// At one journal column (85 mm) every text of every kind of figure is at least 8 pt, for
/// small and large pixel sizes alike.
#[test]
fn text_is_at_least_8_pt_at_one_column() {
    use wheelrail_plot::{MIN_TEXT_PT, PRINT_WIDTH_MM, pixels_per_point};
    let dir = TestDir::new("print");
    for size in [
        FigureSize::new(600, 450),
        FigureSize::new(1000, 750),
        FigureSize::new(1800, 1200),
    ] {
        let min_px = MIN_TEXT_PT * pixels_per_point(size.width);
        // 8 pt = 2.82 mm: the pixel height of 8 pt text is 2.82/85 of the width.
        assert!(
            (min_px / f64::from(size.width) - 8.0 * 25.4 / 72.0 / PRINT_WIDTH_MM).abs() < 1e-12
        );
        let ax = Axes::new("title", "x", "y");
        let written = [
            bifurcation(&dir.stem("b"), &[logistic(50, 20)], &ax, size).unwrap(),
            spectrum(
                &dir.stem("s"),
                &sine(500),
                &[(1.0, 0.5)],
                &ax.clone().with_y_log(),
                size,
            )
            .unwrap(),
            panel(
                &dir.stem("p"),
                "a panel",
                &[
                    Panel::Poincare {
                        series: &[ring(300)],
                        axes: &ax,
                    },
                    Panel::TimeHistory {
                        series: &[sine(300)],
                        axes: &ax,
                    },
                    Panel::PhasePlane {
                        series: &[ring(300)],
                        axes: &ax,
                    },
                    Panel::Bifurcation {
                        series: &[logistic(20, 10)],
                        axes: &ax,
                    },
                ],
                size,
            )
            .unwrap(),
        ];
        for w in written {
            let sizes = svg_font_sizes(&w.svg);
            assert!(!sizes.is_empty());
            for s in sizes {
                assert!(
                    s >= min_px - 1e-9,
                    "{}: {s} px < {min_px} px\n{}",
                    w.svg.display(),
                    std::fs::read_to_string(&w.svg)
                        .unwrap()
                        .lines()
                        .filter(|l| l.contains(&format!("font-size=\"{s}\"")))
                        .collect::<Vec<_>>()
                        .join("\n")
                );
            }
        }
    }
}

/// A logarithmic spectrum labels its decades as powers of ten.
#[test]
fn log_axis_labels_decades() {
    let dir = TestDir::new("log");
    let f: Vec<f64> = (0..400).map(|i| i as f64 * 0.05).collect();
    let a: Vec<f64> = f
        .iter()
        .map(|f| {
            1e-4 + 1.0 / (1.0 + 100.0 * (f - 5.0) * (f - 5.0))
                + 1e-2 / (1.0 + 100.0 * (f - 12.0).powi(2))
        })
        .collect();
    let axes = Axes::new("", "ω", "amplitude").with_y_log();
    let w = spectrum(
        &dir.stem("s"),
        &Series::new("", f, a),
        &[(5.0, 1.0), (12.0, 0.01)],
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    let texts = svg_texts(&w.svg);
    for decade in ["10⁰", "10⁻²", "10⁻⁴"] {
        assert!(texts.iter().any(|t| t == decade), "{decade} in {texts:?}");
    }
}

/// The secondary scale along the top shows its label and its own ticks.
#[test]
fn secondary_axis_shows_the_mapped_scale() {
    let dir = TestDir::new("secondary");
    let s = Series::new("", vec![1.08, 1.1, 1.15], vec![1.0, 1.1, 1.2]);
    let axes = Axes::new("", "ω", "ẋ₁").with_x_secondary("v (km/h)", 227.9, 0.0);
    let w = bifurcation(
        &dir.stem("b"),
        std::slice::from_ref(&s),
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    let texts = svg_texts(&w.svg);
    assert!(texts.iter().any(|t| t == "v (km/h)"), "{texts:?}");
    let numbers = svg_numbers(&w.svg);
    // 227.9 × [1.08, 1.15] = [246.1, 262.1]: ticks such as 250 and 260 appear.
    assert!(
        numbers
            .iter()
            .any(|v| (248.0..=262.0).contains(v) && v.fract() == 0.0),
        "{numbers:?}"
    );
    let bad = Axes::new("", "ω", "ẋ₁").with_x_secondary("v", 0.0, 0.0);
    let e = bifurcation(&dir.stem("bad"), &[s], &bad, FigureSize::default()).unwrap_err();
    assert!(matches!(e, PlotError::InvalidSecondaryAxis { .. }), "{e}");
}

/// The hook for continuation branches, on synthetic data: the logistic map's fixed point
/// x = 1 − 1/μ, stable below its period doubling at μ = 3 and unstable above, and the
/// stable 2-cycle born there. The stable parts are one solid line each, the unstable part
/// is dashed (many short pieces), and the doubling point is a labelled diamond.
#[test]
fn continuation_branches_are_drawn_solid_dashed_and_marked() {
    use wheelrail_plot::{Branch, bifurcation_with_branches};
    let dir = TestDir::new("branches");
    let mu: Vec<f64> = (0..=200).map(|i| 2.6 + i as f64 * 0.004).collect();
    let fixed = Branch {
        label: "fixed point".into(),
        points: mu.iter().map(|&m| (m, 1.0 - 1.0 / m, m <= 3.0)).collect(),
        marks: vec![(3.0, 2.0 / 3.0, "PD".into())],
    };
    // The 2-cycle x± = (μ + 1 ± sqrt((μ + 1)(μ − 3))) / (2μ), stable up to 1 + √6.
    let cycle = |sign: f64| Branch {
        label: String::new(),
        points: mu
            .iter()
            .filter(|&&m| m >= 3.0)
            .map(|&m| {
                (
                    m,
                    (m + 1.0 + sign * ((m + 1.0) * (m - 3.0)).sqrt()) / (2.0 * m),
                    true,
                )
            })
            .collect(),
        marks: Vec::new(),
    };
    let branches = [fixed, cycle(1.0), cycle(-1.0)];
    let scatter = logistic(100, 30);
    let axes = Axes::new("", "μ", "x");
    let w = bifurcation_with_branches(
        &dir.stem("b"),
        &[scatter],
        &branches,
        &axes,
        FigureSize::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    let black: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#000000\""))
        .collect();
    // Dashes: the unstable part (μ from 3 to 3.4) is cut into many pieces; the stable
    // parts (below 3, and each half of the cycle) are one line each.
    let long: Vec<&&str> = black
        .iter()
        .filter(|l| l.matches(',').count() > 30)
        .collect();
    assert!(long.len() >= 3, "{} long black polylines", long.len());
    assert!(
        black.len() >= long.len() + 10,
        "{} black polylines: the unstable part is not dashed",
        black.len()
    );
    assert!(svg_texts(&w.svg).iter().any(|t| t == "PD"));
    // The legend names every style drawn: the branch with its dashed unstable part, and the
    // diamond with its mark's words.
    let texts = svg_texts(&w.svg);
    assert!(
        texts.iter().any(|t| t == "fixed point (dashed: unstable)"),
        "legend entry of the branch: {texts:?}"
    );
    assert!(
        texts.iter().any(|t| t == "PD period doubling"),
        "legend entry of the mark: {texts:?}"
    );
    assert!(svg.contains("<polygon"), "the diamond of the marked point");
    assert!(w.png.exists());
}

/// The attributes `name` of the SVG elements `tag`, as numbers.
fn svg_elements(svg: &str, tag: &str, names: &[&str]) -> Vec<Vec<f64>> {
    svg.split(&format!("<{tag} "))
        .skip(1)
        .map(|e| {
            let e = &e[..e.find('>').unwrap_or(e.len())];
            names
                .iter()
                .map(|n| {
                    let key = format!(" {n}=\"");
                    let start = format!(" {e}")
                        .find(&key)
                        .map(|i| i + key.len() - 1)
                        .unwrap();
                    let rest = &e[start..];
                    rest[..rest.find('"').unwrap()].parse().unwrap()
                })
                .collect()
        })
        .collect()
}

/// Padded axes: the markers of a periodic orbit's few section points (the largest markers)
/// lie inside the frame, clear of its edges.
#[test]
fn sparse_markers_stay_off_the_frame() {
    let dir = TestDir::new("padding");
    // Two points, each repeated 200 times up to rounding (a 2/2 orbit's section).
    let (x, y): (Vec<f64>, Vec<f64>) = (0..400)
        .map(|i| {
            let e = 1e-12 * i as f64;
            if i % 2 == 0 {
                (0.0975 + e, -0.2)
            } else {
                (0.133, 0.21 - e)
            }
        })
        .unzip();
    let two = Series::new("", x, y);
    let w = poincare(
        &dir.stem("p"),
        &[two],
        &Axes::new("", "x₂", "ẋ₂"),
        None,
        FigureSize::new(1000, 330),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    // The frame: the largest unfilled rectangle (the background is filled).
    let unfilled: String = svg
        .split("<rect ")
        .skip(1)
        .filter(|e| e[..e.find('>').unwrap()].contains("fill=\"none\""))
        .map(|e| format!("<rect {e}"))
        .collect();
    let frame = svg_elements(&unfilled, "rect", &["x", "y", "width", "height"])
        .into_iter()
        .max_by(|a, b| (a[2] * a[3]).total_cmp(&(b[2] * b[3])))
        .unwrap();
    let circles = svg_elements(&svg, "circle", &["cx", "cy", "r"]);
    assert!(!circles.is_empty() && circles.len() <= 4, "{circles:?}");
    for c in circles {
        let (x, y, r) = (c[0], c[1], c[2]);
        assert!(
            x - r > frame[0] + r && x + r < frame[0] + frame[2] - r,
            "x {c:?} in {frame:?}"
        );
        assert!(
            y - r > frame[1] + r && y + r < frame[1] + frame[3] - r,
            "y {c:?} in {frame:?}"
        );
    }
}

/// A labelled spectrum draws each peak's own text (its combination), not its frequency,
/// and drops peaks outside the axis range together with their labels.
#[test]
fn labelled_spectrum_draws_the_given_labels() {
    let dir = TestDir::new("labelled-spectrum");
    let spec = Series::new(
        "",
        (0..100).map(f64::from).collect(),
        (0..100)
            .map(|i| {
                (-(f64::from(i) - 30.0).powi(2)).exp()
                    + 0.5 * (-(f64::from(i) - 60.0).powi(2)).exp()
            })
            .collect(),
    );
    let axes = Axes::new("(b) spectrum, bin 1e-3", "x", "y").with_x_range(0.0, 80.0);
    let peaks = [
        (30.0, 1.0, "ω₀".to_string()),
        (60.0, 0.5, "2ω₀ − ω₂".to_string()),
        (90.0, 0.2, "outside".to_string()),
    ];
    let charts = [Panel::LabelledSpectrum {
        series: &spec,
        peaks: &peaks,
        axes: &axes,
    }];
    let w = panel(&dir.stem("spec"), "", &charts, FigureSize::new(700, 500)).unwrap();
    let texts = svg_texts(&w.svg);
    for t in ["ω₀", "2ω₀ − ω₂", "(b) spectrum, bin 1e-3"] {
        assert!(texts.iter().any(|s| s == t), "{t} missing from {texts:?}");
    }
    // No numeric peak label: "30" is no tick, "60" only the tick.
    assert!(
        !texts.iter().any(|s| s == "outside" || s == "30"),
        "{texts:?}"
    );
    assert_eq!(texts.iter().filter(|s| *s == "60").count(), 1, "{texts:?}");
}
