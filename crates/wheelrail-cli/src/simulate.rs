//! `wheelrail simulate`: one trajectory, its sections, time series and summary.

use crate::config::{ModelArgs, Resolved, RunArgs, resolve_with};
use crate::output::{prepare_dir, write_csv, write_json};
use anyhow::{Context, Result, bail};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::analysis::classify::{MotionClass, classify};
use wheelrail::analysis::frequency::FrequencyContent;
use wheelrail::analysis::lyapunov_spectrum::{LyapunovSpectrum, SPECTRUM_ERROR_CONTROL};
use wheelrail::analysis::run_summary::{lyapunov_spectrum_after_run_with, zero_one_of_run};
use wheelrail::analysis::zero_one::ZeroOne;
use wheelrail::error::format_number as num;
use wheelrail::options::OptionsGiven;
use wheelrail::run::MAX_SAMPLES;
use wheelrail::run::{RunOutput, simulate_partial};
use wheelrail::section::SectionPoint;
use wheelrail::tangent::TangentErrorControl;

/// The spectra of a run's state coordinates (the library's bundle).
pub use wheelrail::analysis::state_spectra::StateSpectra as Spectra;

/// Writes `omega,x1,v1,x2,v2`: the amplitude spectra of the four coordinates.
pub fn write_spectrum_csv(path: &std::path::Path, s: &Spectra) -> Result<()> {
    let c = &s.coords;
    write_csv(
        path,
        "omega,x1,v1,x2,v2",
        (0..c[0].omega.len()).map(|k| {
            [
                c[0].omega[k],
                c[0].amplitude[k],
                c[1].amplitude[k],
                c[2].amplitude[k],
                c[3].amplitude[k],
            ]
        }),
    )
}

/// One line on the measured frequencies of x1: the record, the resolution, the `lines`
/// strongest lines with their combinations, and the verdict.
pub fn frequency_summary(f: &FrequencyContent, lines: usize) -> String {
    let list: Vec<String> = f
        .lines
        .iter()
        .zip(f.labels())
        .take(lines)
        .map(|(l, label)| match label {
            Some(label) => format!("{:.6} = {label}", l.omega),
            None => format!("{:.6} (?)", l.omega),
        })
        .collect();
    format!(
        "frequencies of x1 (NAFF over T = {:.1}, bin 2π/T = {:.2e}; {} lines): {}{}; {}",
        f.duration,
        f.d_omega,
        f.lines.len(),
        list.join(", "),
        if f.lines.len() > lines { ", …" } else { "" },
        f.verdict.describe()
    )
}

/// Spectra of the samples; `None` with fewer than 8 samples.
pub fn spectra(samples: &[(f64, [f64; 4])], dt: f64) -> Result<Option<Spectra>> {
    Ok(wheelrail::analysis::state_spectra::state_spectra(
        samples, dt,
    )?)
}

/// Options of `wheelrail simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Sampling step of timeseries.csv in dimensionless time [default: period/64].
    #[arg(long, value_name = "STEP", allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/simulate")]
    pub out: PathBuf,
    /// Also draw the Poincaré map, phase planes, time history, spectrum and a 2×2 panel
    /// (PNG and SVG).
    #[arg(long)]
    pub plot: bool,
    /// Section coordinate on the abscissa of the Poincaré map: phase, t, x1, v1, x2, v2.
    #[arg(long = "poincare-x", default_value = "phase")]
    pub poincare_x: String,
    /// Section coordinate on the ordinate of the Poincaré map.
    #[arg(long = "poincare-y", default_value = "v1")]
    pub poincare_y: String,
    /// Also estimate the largest Lyapunov exponent (two-orbit method, renormalised every
    /// forcing period) over --record periods, starting from the final state.
    #[arg(long)]
    pub lyapunov: bool,
    /// Separation d0 of the two orbits of the Lyapunov estimate [default: 1e-6].
    #[arg(long = "lyapunov-d0")]
    pub lyapunov_d0: Option<f64>,
    /// Also compute the whole Lyapunov spectrum from the tangent dynamics (saltation at
    /// every contact switch, QR every forcing period) over --record periods, starting from
    /// the final state, with its Liouville check.
    #[arg(long = "lyapunov-spectrum")]
    pub lyapunov_spectrum: bool,
    /// What the step control of the spectrum's tangent dynamics watches: `full` (the state
    /// and the tangent vectors) or `state-only` (cheaper; its exponents can be wrong once the
    /// motion settles) [default: full].
    #[arg(long = "spectrum-error-control", value_parser = parse_error_control)]
    pub spectrum_error_control: Option<TangentErrorControl>,
    /// Also run the 0-1 test for chaos on the stroboscopic x1 of the recorded window (needs
    /// --record >= 100).
    #[arg(long = "zero-one")]
    pub zero_one: bool,
}

/// The default separation of the two orbits of the Lyapunov estimate.
pub const LYAPUNOV_D0: f64 = 1e-6;

/// Parses `--spectrum-error-control` by the library's names.
pub fn parse_error_control(name: &str) -> Result<TangentErrorControl, String> {
    TangentErrorControl::parse(name).ok_or_else(|| {
        let names: Vec<&str> = TangentErrorControl::ALL.iter().map(|c| c.name()).collect();
        format!(
            "unknown error control `{name}`: one of {}",
            names.join(", ")
        )
    })
}

impl SimulateArgs {
    /// The separation d0 of the Lyapunov estimate.
    pub fn d0(&self) -> f64 {
        self.lyapunov_d0.unwrap_or(LYAPUNOV_D0)
    }
}

/// The largest Lyapunov exponent of the motion from the end of `out`, averaged over
/// `periods` forcing periods (after the default settling periods), renormalised every
/// period.
pub fn lyapunov(
    spec: &wheelrail::run::RunSpec,
    out: &RunOutput,
    periods: u64,
    d0: f64,
) -> Result<wheelrail::analysis::lyapunov::LyapunovEstimate> {
    let opts = wheelrail::analysis::lyapunov::LyapunovOptions {
        d0,
        ..wheelrail::analysis::lyapunov::LyapunovOptions::every_period(out.period, periods)
    };
    Ok(wheelrail::run::largest_exponent_with(spec, out, opts)?)
}

/// Forcing periods at the end of the record drawn in the phase planes of `--plot`.
pub const PLOTTED_PERIODS: u64 = 30;

/// The stability analyses `simulate` may attach, and the class they lead to.
struct Stability {
    lyapunov: Option<wheelrail::analysis::lyapunov::LyapunovEstimate>,
    spectrum: Option<LyapunovSpectrum>,
    zero_one: Option<ZeroOne>,
    class: MotionClass,
}

/// Column header of section-point files.
pub const SECTION_HEADER: &str = "t,phase,x1,v1,x2,v2";

/// Column header of time-series files: the section columns and the contact state (1 in
/// contact with the rail, 0 free).
pub const TIMESERIES_HEADER: &str = "t,phase,x1,v1,x2,v2,contact";

/// Rows [t, phase, x1, v1, x2, v2, contact] of the time samples.
pub fn timeseries_rows(out: &RunOutput, omega: f64, tau: f64) -> Vec<[f64; 7]> {
    sample_rows(out, omega, tau)
        .iter()
        .zip(&out.sample_modes)
        .map(|(r, m)| {
            let contact = f64::from(u8::from(*m == wheelrail::ContactMode::Contact));
            [r[0], r[1], r[2], r[3], r[4], r[5], contact]
        })
        .collect()
}

fn section_rows(points: &[SectionPoint<4>]) -> impl Iterator<Item = [f64; 6]> + '_ {
    points.iter().map(SectionPoint::row)
}

/// The options of `args` with those a run record (`--config run.json`) recorded and the
/// command line did not give, and the names of the options so kept. A flag recorded on
/// stays on; a recorded value is used unless the command line gives one (for the Poincaré
/// axes: unless it gives another than the default).
pub fn keep_recorded(
    args: &SimulateArgs,
    recorded: &crate::config::RecordedOptions,
) -> (SimulateArgs, Vec<&'static str>) {
    let mut a = args.clone();
    let mut kept = Vec::new();
    for (on, given, name) in [
        (recorded.plot, &mut a.plot, "--plot"),
        (recorded.lyapunov, &mut a.lyapunov, "--lyapunov"),
        (
            recorded.lyapunov_spectrum,
            &mut a.lyapunov_spectrum,
            "--lyapunov-spectrum",
        ),
        (recorded.zero_one, &mut a.zero_one, "--zero-one"),
    ] {
        if on && !*given {
            *given = true;
            kept.push(name);
        }
    }
    if a.spectrum_error_control.is_none() && recorded.spectrum_error_control.is_some() {
        a.spectrum_error_control = recorded.spectrum_error_control;
        kept.push("--spectrum-error-control");
    }
    if a.lyapunov_d0.is_none() && recorded.lyapunov_d0.is_some() {
        a.lyapunov_d0 = recorded.lyapunov_d0;
        kept.push("--lyapunov-d0");
    }
    for (value, default, slot, name) in [
        (
            &recorded.poincare_x,
            "phase",
            &mut a.poincare_x,
            "--poincare-x",
        ),
        (
            &recorded.poincare_y,
            "v1",
            &mut a.poincare_y,
            "--poincare-y",
        ),
    ] {
        if let Some(v) = value.as_ref().filter(|v| v.as_str() != default)
            && slot == default
        {
            *slot = v.clone();
            kept.push(name);
        }
    }
    (a, kept)
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let recorded = match &args.model.config {
        Some(path) if path.extension().is_some_and(|e| e == "json") => {
            crate::config::ConfigFile::read(path)?
                .recorded_options()
                .cloned()
        }
        _ => None,
    };
    let merged;
    let args = match &recorded {
        Some(recorded) => {
            let (with_recorded, kept) = keep_recorded(args, recorded);
            if !kept.is_empty() {
                eprintln!("note: the run record keeps its options {}", kept.join(", "));
            }
            merged = with_recorded;
            &merged
        }
        None => args,
    };
    let given = OptionsGiven {
        zero_one: args.zero_one,
        lyapunov: Some(args.lyapunov),
        lyapunov_d0: args.lyapunov_d0,
        lyapunov_spectrum: Some(args.lyapunov_spectrum),
        spectrum_error_control: args.spectrum_error_control.is_some(),
        ..OptionsGiven::default()
    };
    let mut resolved = resolve_with(&args.model, &args.run, given)?;
    let given_dt = args.dt.or(resolved.file.dt());
    let dt = given_dt.unwrap_or(resolved.spec.default_sample_dt());
    let samples = resolved.spec.sample_count(dt);
    if given_dt.is_none() && samples > MAX_SAMPLES {
        // The default step was not the user's choice: the record length was.
        bail!(
            "invalid value {} for `record`: at the default time-series step (period/64) it \
             gives {samples:.3e} samples; at most {MAX_SAMPLES:e} are allowed: record fewer \
             periods, or give a larger `--dt`",
            resolved.spec.record_periods
        );
    }
    resolved.spec.sample_dt = Some(dt);
    resolved.spec.validate()?;
    wheelrail::run::budget::check_step_budget(&resolved.spec)?;
    let px = crate::sweep::ordinate_index(&args.poincare_x)?;
    let py = crate::sweep::ordinate_index(&args.poincare_y)?;
    prepare_dir(&args.out)?;
    let started = Instant::now();
    let activity = crate::progress::activity("wheelrail simulate");
    // Figures draw the phase planes from the resolved trajectory of the last periods.
    let trajectory = args.plot.then_some(wheelrail::run::TrajectoryRequest {
        last_periods: PLOTTED_PERIODS,
        dt: dt / 4.0,
    });
    // A failed run writes what it integrated, marked partial, and the command fails.
    let out = match simulate_partial(&resolved.spec, trajectory) {
        Ok(out) => out,
        Err(failure) => {
            activity.finish_and_clear();
            let elapsed = started.elapsed().as_secs_f64();
            let error = anyhow::Error::new(failure.error.clone()).context("integration failed");
            return match failure.partial {
                Some(partial) => {
                    write_partial(args, &resolved, &partial, dt, elapsed, &failure.error)?;
                    Err(error.context(format!(
                        "the run stopped at t = {}: the partial time series, sections and \
                         run.json (\"partial\": true) are in {}",
                        num(partial.final_time),
                        args.out.display()
                    )))
                }
                None => Err(error),
            };
        }
    };
    let elapsed = started.elapsed().as_secs_f64();
    let spectra = spectra(&out.samples, dt)?;
    let frequencies = wheelrail::analysis::state_spectra::first_frequency_content(
        &out.samples,
        dt,
        Some(resolved.spec.params.omega),
    )?;
    let lyap = if args.lyapunov {
        Some(lyapunov(
            &resolved.spec,
            &out,
            resolved.spec.record_periods,
            args.d0(),
        )?)
    } else {
        None
    };
    let mut stability = Stability {
        lyapunov: lyap,
        class: MotionClass::Unclassified,
        spectrum: if args.lyapunov_spectrum {
            Some(
                lyapunov_spectrum_after_run_with(
                    &resolved.spec,
                    &out,
                    resolved.spec.record_periods,
                    args.spectrum_error_control
                        .unwrap_or(SPECTRUM_ERROR_CONTROL),
                )
                .context("the Lyapunov spectrum failed")?,
            )
        } else {
            None
        },
        zero_one: if args.zero_one {
            Some(zero_one_of_run(&out)?)
        } else {
            None
        },
    };
    // The one labelling rule, with the exponent of the spectrum when there is one.
    let evidence = stability
        .spectrum
        .as_ref()
        .map(|s| s.evidence[0])
        .or(stability.lyapunov.as_ref().map(|l| l.evidence));
    stability.class = classify(&out.periodicity, evidence.as_ref());
    let class = stability.class;
    write_outputs(
        args,
        &resolved,
        &out,
        dt,
        elapsed,
        (spectra.as_ref(), frequencies.as_ref()),
        &stability,
    )?;
    // Every file is written before the first line is printed, so that a closed pipe
    // (`simulate | head -1`) cannot cut the work short.
    let figures = if args.plot {
        Some(draw(
            args,
            &resolved,
            &out,
            spectra.as_ref(),
            frequencies.as_ref(),
            px,
            py,
        )?)
    } else {
        None
    };
    activity.finish_and_clear();
    print_summary(args, &resolved, &out, elapsed, frequencies.as_ref());
    if let Some(l) = &lyap {
        println!(
            "  largest Lyapunov exponent λ1 = {:.5} per unit time (first half {:.5}, second half {:.5}; d0 = {:e})",
            l.exponent,
            l.first_half,
            l.second_half,
            args.d0()
        );
    }
    if let Some(s) = &stability.spectrum {
        let list: Vec<String> = s
            .exponents
            .iter()
            .zip(&s.evidence)
            .map(|(l, e)| format!("{l:.5} ± {:.1e}", e.bound()))
            .collect();
        println!(
            "  Lyapunov spectrum (tangent dynamics, QR every period, over {} periods): {}; sum {:.8} vs Liouville {:.8} (mean tr J {:.8} + mean ln|det S| {:.2e}); Kaplan-Yorke dimension {:.3}",
            resolved.spec.record_periods,
            list.join(", "),
            s.sum(),
            s.liouville_sum(),
            s.trace_average,
            s.saltation_rate,
            s.kaplan_yorke_dimension()
        );
    }
    if let Some(z) = &stability.zero_one {
        println!(
            "  0-1 test on the stroboscopic x1 ({} samples): K = {:.3} (range over frequencies {:.3} … {:.3}; K ≈ 0 regular, K ≈ 1 chaotic)",
            z.samples, z.k, z.k_range.0, z.k_range.1
        );
    }
    println!(
        "  motion: {}{}",
        class.name(),
        match (class, evidence) {
            (MotionClass::Periodic { .. }, _) => " (the stroboscopic points repeat)".to_string(),
            (_, Some(e)) => format!(" (λ1 = {:.5}, bound ε = max(3σ, drift) = {:.2e})", e.exponent, e.bound()),
            (_, None) => " (aperiodic; add --lyapunov or --lyapunov-spectrum to tell quasi-periodic from chaotic)".to_string(),
        }
    );
    if let Some(written) = figures {
        println!(
            "  drew {} figures (PNG and SVG) in {}",
            written,
            args.out.display()
        );
    }
    Ok(())
}

/// Rows [t, phase, x1, v1, x2, v2] of the time samples.
pub fn sample_rows(out: &RunOutput, omega: f64, tau: f64) -> Vec<[f64; 6]> {
    out.samples
        .iter()
        .map(|(t, y)| {
            [
                *t,
                (omega * t + tau).rem_euclid(std::f64::consts::TAU),
                y[0],
                y[1],
                y[2],
                y[3],
            ]
        })
        .collect()
}

fn draw(
    args: &SimulateArgs,
    resolved: &Resolved,
    out: &RunOutput,
    spectra: Option<&Spectra>,
    frequencies: Option<&FrequencyContent>,
    px: usize,
    py: usize,
) -> Result<usize> {
    use crate::figures::{CaseData, case_panel, label};
    use wheelrail_plot::{Axes, FigureSize, Series};
    let p = &resolved.spec.params;
    let names = crate::sweep::COLUMNS;
    let section: Vec<[f64; 6]> = section_rows(&out.section).collect();
    let samples = sample_rows(out, p.omega, p.tau);
    let col = |rows: &[[f64; 6]], c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let size = FigureSize::default();
    let dir = &args.out;
    let map_err = |e: wheelrail_plot::PlotError| anyhow::anyhow!("{e}");
    let title = format!("ω = {}, μk22 = {}, ζ = {}", p.omega, p.mu_k22, p.zeta);
    let mut count = 0;
    if !section.is_empty() {
        wheelrail_plot::poincare(
            &dir.join("poincare"),
            &[Series::new("", col(&section, px), col(&section, py))],
            &Axes::new(
                format!("Poincaré map, {title}"),
                label(names[px]),
                label(names[py]),
            ),
            None,
            size,
        )
        .map_err(map_err)?;
        count += 1;
    }
    for (name, (a, b)) in [("phase_x1", (0, 1)), ("phase_x2", (2, 3))] {
        let (free, contact) = crate::figures::phase_series(&out.trajectory, a, b);
        let series = if contact.x.is_empty() {
            vec![free]
        } else {
            vec![free, contact]
        };
        wheelrail_plot::phase_plane(
            &dir.join(name),
            &series,
            &Axes::new(
                format!("Phase plane, {title}"),
                label(names[a + 2]),
                label(names[b + 2]),
            ),
            size,
        )
        .map_err(map_err)?;
        count += 1;
    }
    wheelrail_plot::time_history(
        &dir.join("time_x1"),
        &[Series::new("", col(&samples, 0), col(&samples, 2))],
        &Axes::new(format!("Time history, {title}"), label("t"), label("x1")),
        size,
    )
    .map_err(map_err)?;
    count += 1;
    let (omega, amp, peaks) = spectra.map_or_else(Default::default, |s| s.first_plot_data(6));
    let omega_max = crate::figures::spectrum_omega_max(p.omega, &omega);
    let labelled = frequencies
        .map(|f| crate::figures::combination_peaks(f, omega_max, 6))
        .unwrap_or_default();
    if !omega.is_empty() {
        wheelrail_plot::spectrum(
            &dir.join("spectrum_x1"),
            &Series::new("", omega.clone(), amp.clone()),
            &peaks,
            &Axes::new(
                format!("Amplitude spectrum of x₁, {title}"),
                "angular frequency (rad per unit t)",
                "amplitude",
            )
            .with_x_range(-0.02 * omega_max, omega_max)
            .with_y_log(),
            size,
        )
        .map_err(map_err)?;
        count += 1;
        case_panel(
            &dir.join("panel"),
            &title,
            &CaseData {
                section: &section,
                samples: &samples,
                trajectory: &out.trajectory,
                spectrum: (&omega, &amp),
                peaks: &peaks,
                labelled_peaks: &labelled,
                resolution: frequencies.map(|f| f.d_omega),
                omega_max,
                log_spectrum: true,
                hertz_per_omega: None,
            },
            px,
            py,
            crate::figures::Style::default(),
        )?;
        count += 1;
    }
    Ok(count)
}

fn write_outputs(
    args: &SimulateArgs,
    resolved: &Resolved,
    out: &RunOutput,
    dt: f64,
    elapsed: f64,
    (spectra, frequencies): (Option<&Spectra>, Option<&FrequencyContent>),
    stability: &Stability,
) -> Result<()> {
    let lyap = stability.lyapunov.as_ref();
    let class = stability.class;
    let dir = &args.out;
    write_trajectory_files(dir, resolved, out)?;
    let mut files = vec!["impacts.csv", "section.csv", "timeseries.csv", "run.json"];
    let mut record = run_record(resolved, out, elapsed);
    record["sample_dt"] = json!(dt);
    if let Some(s) = spectra {
        let c = &s.coords;
        write_spectrum_csv(&dir.join("spectrum.csv"), s)?;
        files.push("spectrum.csv");
        record["spectrum"] = json!({
            "coordinate": "x1",
            "window": c[0].window.name(),
            "samples": c[0].len,
            "d_omega": c[0].d_omega,
            "normalisation": "one-sided amplitude: a sinusoid A sin(w t) gives a peak of height A at w",
            "peaks": s.peaks.iter().take(16).collect::<Vec<_>>(),
            "basis": s.basis,
        });
    }
    if let Some(f) = frequencies {
        record["frequencies"] = json!({
            "coordinate": "x1",
            "method": "NAFF (Hann window, Brent) on the record and its halves; integer combinations of the forcing and base frequencies; one verdict rule (wheelrail::analysis::frequency)",
            "verdict": f.verdict,
            "describe": f.verdict.describe(),
            "labels": f.labels(),
            "content": f,
        });
    }
    if let Some(l) = lyap {
        record["lyapunov"] = json!({"estimate": l, "d0": args.d0(), "method": "two-orbit, renormalised every forcing period"});
    }
    if let Some(s) = &stability.spectrum {
        record["lyapunov_spectrum"] = json!({
            "spectrum": s,
            "sum": s.sum(),
            "liouville_sum": s.liouville_sum(),
            "kaplan_yorke_dimension": s.kaplan_yorke_dimension(),
            "error_control": args.spectrum_error_control.unwrap_or(SPECTRUM_ERROR_CONTROL).name(),
            "method": "tangent dynamics with saltation matrices, Gram-Schmidt QR every forcing period",
        });
    }
    if let Some(z) = &stability.zero_one {
        record["zero_one"] = json!({"result": z, "observable": "stroboscopic x1"});
    }
    record["motion_class"] = json!(class);
    // The command's own options, so that `rerun` repeats the same outputs.
    record["options"] = json!({
        "plot": args.plot,
        "poincare_x": args.poincare_x,
        "poincare_y": args.poincare_y,
        "lyapunov": args.lyapunov,
        "lyapunov_d0": args.lyapunov_d0,
        "lyapunov_spectrum": args.lyapunov_spectrum,
        "spectrum_error_control": args.spectrum_error_control.map(|c| c.name()),
        "zero_one": args.zero_one,
    });
    record["files"] = json!(files);
    write_json(&dir.join("run.json"), &record)
}

/// The outputs of a run that failed: its impacts, section and time series up to the last
/// accepted step, and a run.json marked `"partial": true` with the typed error (no
/// analyses: they need the whole record).
fn write_partial(
    args: &SimulateArgs,
    resolved: &Resolved,
    out: &RunOutput,
    dt: f64,
    elapsed: f64,
    error: &wheelrail::IntegrationError,
) -> Result<()> {
    write_trajectory_files(&args.out, resolved, out)?;
    let mut record = run_record(resolved, out, elapsed);
    record["sample_dt"] = json!(dt);
    record["partial"] = json!(true);
    record["error"] = json!({"message": error.to_string(), "error": error});
    record["files"] = json!(["impacts.csv", "section.csv", "timeseries.csv", "run.json"]);
    write_json(&args.out.join("run.json"), &record)
}

/// The impacts, section and time series of a run (finished or partial) in `dir`.
fn write_trajectory_files(dir: &Path, resolved: &Resolved, out: &RunOutput) -> Result<()> {
    let p = &resolved.spec.params;
    write_csv(
        &dir.join("impacts.csv"),
        SECTION_HEADER,
        section_rows(&out.impacts),
    )?;
    write_csv(
        &dir.join("section.csv"),
        SECTION_HEADER,
        section_rows(&out.section),
    )?;
    write_csv(
        &dir.join("timeseries.csv"),
        TIMESERIES_HEADER,
        timeseries_rows(out, p.omega, p.tau),
    )
}

/// The run description common to `simulate` and `sweep` points: every parameter, the
/// tolerances, the method, the version, the counters and the result summary.
pub fn run_record(resolved: &Resolved, out: &RunOutput, elapsed: f64) -> serde_json::Value {
    json!({
        "tool": "wheelrail",
        "version": env!("CARGO_PKG_VERSION"),
        "command": "simulate",
        "preset": resolved.preset,
        "from_physical_inputs": resolved.from_physical,
        "spec": resolved.spec,
        "forcing_period": out.period,
        "record_start": out.record_start,
        "transient_used": out.transient_used,
        "stats": out.stats,
        "impacts_recorded": out.impacts.len(),
        "section_points": out.section.len(),
        "contact_fraction": out.contact_fraction,
        "periodicity": out.periodicity,
        "q": out.periodicity.q(),
        "final_time": out.final_time,
        "final_state": out.final_state,
        "final_mode": out.final_mode,
        "elapsed_s": elapsed,
    })
}

fn print_summary(
    args: &SimulateArgs,
    resolved: &Resolved,
    out: &RunOutput,
    elapsed: f64,
    frequencies: Option<&FrequencyContent>,
) {
    let s = &resolved.spec;
    let p = &s.params;
    let st = &out.stats;
    let per = out.periodicity;
    println!(
        "wheelrail simulate: preset {}{}, ω = {}, b = {}, ζ = {}, μk22 = {}, contact {}, method {} ({})",
        resolved.preset,
        if resolved.from_physical {
            " + [physical]"
        } else {
            ""
        },
        num(p.omega),
        num(p.b),
        num(p.zeta),
        num(p.mu_k22),
        s.contact.name(),
        s.solver.method.name(),
        s.solver.tol,
    );
    println!(
        "  integrated {} forcing periods ({} transient + {} recorded) in {:.3} s: {} steps ({} rejected), {} f-evals, {} switches, {} resets",
        out.transient_used + s.record_periods,
        out.transient_used,
        s.record_periods,
        elapsed,
        st.accepted_steps,
        st.rejected_steps,
        st.rhs_evals,
        st.switches,
        st.resets,
    );
    println!(
        "  impacts per forcing period: {:.4} ({} impacts recorded; {:.3}% of the time in contact)",
        per.impacts_per_period,
        out.impacts.len(),
        100.0 * out.contact_fraction,
    );
    let mismatch = per
        .mismatch
        .map_or("none (record too short)".to_string(), |m| {
            format!("{m:.2e}")
        });
    match per.label {
        wheelrail::analysis::MotionLabel::Periodic => println!(
            "  stroboscopic points repeat after n = {} periods (mismatch {mismatch} <= tol {:.1e}): q = p/n = {} (periodic)",
            per.n,
            per.tol_abs,
            per.q()
        ),
        wheelrail::analysis::MotionLabel::Aperiodic => println!(
            "  no period n <= {} within tol {:.1e} (closest mismatch {mismatch}): aperiodic (quasi-periodic, chaotic or unsettled)",
            s.periodicity.n_max, per.tol_abs
        ),
    }
    if let Some(f) = frequencies {
        println!("  {}", frequency_summary(f, 8));
    }
    println!(
        "  wrote {}/{{impacts.csv, section.csv, timeseries.csv, spectrum.csv, run.json}}",
        args.out.display()
    );
}
