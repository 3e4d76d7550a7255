//! The half car of `wheelrail::vehicle` (10 degrees of freedom, four wheels with the Hertz
//! contact, the weld-joint forcing delayed axle by axle) through the toolkit: a run from
//! rest labelled by the periodicity test, its period-1 orbit by shooting with its 20
//! Floquet multipliers, the orbit continued in ω with its bifurcations located, and a sweep
//! in ω of independent runs from rest, each labelled q = p/n.
//!
//! ```sh
//! cargo run --release -p wheelrail --example vehicle                      # the summary
//! cargo run --release -p wheelrail --example vehicle -- --figures docs/gallery
//! ```
//!
//! With `--figures DIR` it also draws `DIR/vehicle_bifurcation.png` (the sweep's
//! stroboscopic wheel-1 displacements against ω, the continued branch over them) and
//! `DIR/vehicle_forces.png` (the four wheel-rail forces over two periods of the orbit), each
//! with its SVG.
//!
//! The sweep is the core's generic `analysis::param_sweep::sweep` (independent points on the
//! worker pool, each labelled q = p/n by the periodicity test).

use std::path::PathBuf;
use wheelrail::analysis::param_sweep::{self, SweepOptions};
use wheelrail::analysis::{PeriodicityOptions, detect_period};
use wheelrail::model::PhysicalInputs;
use wheelrail::section::Recorder;
use wheelrail::stability::{
    BranchSpec, ContinuationOptions, Direction, MapOptions, NewtonOptions, continue_orbit_watched,
    find_orbit,
};
use wheelrail::system::Forced;
use wheelrail::vehicle::{HalfCar, STATE, VehicleParam, VehicleParams, WHEELS};
use wheelrail::{Solver, SolverOptions};

/// ω of the run, the orbit and the continuation's start.
const OMEGA: f64 = 0.9;
/// The range of the continuation and of the sweep.
const OMEGA_RANGE: (f64, f64) = (0.85, 1.25);
/// The upper end of the continuation.
const CONTINUE_TO: f64 = 1.08;
/// Sweep points, forcing periods of transient and of record per point.
const SWEEP_POINTS: usize = 41;
const TRANSIENT: usize = 200;
const RECORD: usize = 64;

/// ω of the figure of the wheel forces.
const FORCES_OMEGA: f64 = 1.05;

/// One point of the sweep: its ω, its label q = p/n, its stroboscopic wheel-1
/// displacements and the time and state at the end of its run.
struct Point {
    omega: f64,
    q: String,
    x1: Vec<f64>,
    end: Option<(f64, [f64; STATE])>,
}

/// The stroboscopic states and impact times of a run from `y0` over `transient + record`
/// periods, recorded over the last `record`, and the state at its end.
struct Run {
    strobe: Vec<[f64; STATE]>,
    strobe_t0: f64,
    impacts: Vec<f64>,
    end: [f64; STATE],
}

fn run(car: &HalfCar, y0: [f64; STATE]) -> Result<Run, wheelrail::IntegrationError> {
    let f = car.forcing();
    let period = f.period();
    let from = TRANSIENT as f64 * period;
    let mut rec = Recorder::<STATE, u8>::new(f.omega, f.tau, from)
        .with_impacts(0)
        .with_strobe_phase(f.tau);
    let mut solver = Solver::new(car, 0.0, y0, SolverOptions::default())?;
    solver.integrate_to(from + RECORD as f64 * period, &mut rec)?;
    Ok(Run {
        strobe_t0: rec.strobe.first().map_or(from, |p| p.t),
        strobe: rec.strobe.iter().map(|p| p.state).collect(),
        impacts: rec.impacts.iter().map(|p| p.t).collect(),
        end: solver.state(),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut figures: Option<PathBuf> = None;
    let mut params = VehicleParams::default();
    params.wheel.omega = OMEGA;
    let mut only_run = false;
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> Result<f64, Box<dyn std::error::Error>> {
            Ok(args
                .next()
                .ok_or(format!("{name} needs a value"))?
                .parse()?)
        };
        match a.as_str() {
            "--figures" => figures = Some(args.next().ok_or("--figures needs a folder")?.into()),
            "--omega" => params.wheel.omega = value("--omega")?,
            "--forcing" => params.wheel.forcing = value("--forcing")?,
            "--gravity" => params.gravity = value("--gravity")?,
            "--zeta" => params.wheel.zeta = value("--zeta")?,
            "--only-run" => only_run = true,
            other => {
                return Err(format!(
                    "unknown argument {other:?} (known: --figures DIR, --omega W, --forcing F, \
                     --gravity G, --only-run)"
                )
                .into());
            }
        }
    }
    let start = std::time::Instant::now();
    let car = HalfCar::new(params)?;
    let period = car.forcing().period();
    let delays = params.delays();
    println!(
        "half car: 10 DOF, 20 states; axles at {:?} m, excitation wavelength {:.3} m, \
         forcing delays {:.3?} rad",
        params.axle_positions(),
        params.wavelength,
        delays
    );

    // 1. A run from rest, labelled by the periodicity test.
    let popts = PeriodicityOptions::default();
    let rest = car.static_equilibrium().unwrap_or([0.0; STATE]);
    let first = run(&car, rest)?;
    let q = detect_period(
        &first.strobe,
        first.strobe_t0,
        period,
        &first.impacts,
        popts,
    );
    println!(
        "ω = {}: from the static equilibrium after {TRANSIENT} periods: q = {} (wheel 1's impacts), \
         mismatch {:.1e}",
        params.wheel.omega,
        q.q(),
        q.mismatch.unwrap_or(f64::NAN)
    );
    if only_run {
        let last = first.strobe.last().copied().unwrap_or(first.end);
        println!(
            "  impacts recorded {}, forces at the last strobe {:.3?}, x at the last strobe {:.3?}",
            first.impacts.len(),
            car.wheel_forces(&last),
            (0..10).map(|k| last[2 * k]).collect::<Vec<_>>()
        );
        return Ok(());
    }

    // 2. The period-1 orbit by shooting, its multipliers.
    // The map's tolerance well below Newton's: the states are about 66 (the bogies hang
    // that far below the spring-free position under their weight), so at the default
    // rtol 1e-9 the map's own error, about 7e-8, is as large as Newton's tolerance
    // 1e-10 (1 + |x|) and the corrector stalls once the wheels strike the rail.
    let mut map = MapOptions::default();
    map.solver.tol = wheelrail::Tolerances::new(1e-11, 1e-13)?;
    let newton = NewtonOptions::default();
    let orbit = find_orbit(&car, first.end, car.forcing().tau, 1, &newton, &map)?;
    let lead = orbit.floquet.leading();
    println!(
        "period-1 orbit: q = {}, residual {:.1e} after {} Newton iterations, {} \
         multipliers outside the unit circle, largest |μ| = {:.6} ({:.6}{:+.6}i), det = {:.6e}",
        orbit.q(),
        orbit.residual,
        orbit.iterations,
        orbit.floquet.unstable,
        lead.modulus,
        lead.re,
        lead.im,
        orbit.floquet.determinant
    );

    // 3. The orbit continued in ω both ways, bifurcations located.
    let spec = BranchSpec {
        param: VehicleParam::Omega,
        from: OMEGA_RANGE.0,
        to: CONTINUE_TO,
        phase: car.forcing().tau,
        periods: 1,
    };
    // The states are large beside ω (the bogies hang 65 length units below the spring-free
    // position under their weight), so the arclength steps are wider than the default's.
    let copts = ContinuationOptions {
        direction: Direction::Both,
        step: 0.5,
        step_max: 2.0,
        max_points: 40,
        ..ContinuationOptions::default()
    };
    println!("  ({:.1} s)", start.elapsed().as_secs_f64());
    let seen = std::cell::Cell::new(0usize);
    let branch = continue_orbit_watched(&car, orbit.state, &spec, &copts, &map, &|p| {
        seen.set(seen.get() + 1);
        if seen.get().is_multiple_of(10) {
            eprintln!(
                "  continuation: {} points, ω = {:.4} ({:.1} s)",
                seen.get(),
                p.param,
                start.elapsed().as_secs_f64()
            );
        }
        true
    })?;
    let (lo, hi) = branch
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.param), b.max(p.param))
        });
    println!(
        "branch: {} points over ω in [{lo:.4}, {hi:.4}]; it ended {}{}",
        branch.points.len(),
        branch.end,
        branch
            .start_end
            .as_ref()
            .map_or(String::new(), |e| format!(" (from its start: {e})"))
    );
    for b in &branch.bifurcations {
        println!(
            "  {} at ω = {:.6} (± {:.1e}), leading |μ| = {:.4}",
            b.kind.name(),
            b.param,
            b.uncertainty.unwrap_or(b.bracket),
            b.floquet.leading().modulus
        );
    }

    println!("  ({:.1} s)", start.elapsed().as_secs_f64());
    // 4. A sweep in ω: independent runs from rest, each labelled q = p/n.
    let omegas: Vec<f64> = (0..SWEEP_POINTS)
        .map(|i| {
            OMEGA_RANGE.0 + (OMEGA_RANGE.1 - OMEGA_RANGE.0) * i as f64 / (SWEEP_POINTS - 1) as f64
        })
        .collect();
    let opts = SweepOptions {
        transient: TRANSIENT as u64,
        record: RECORD as u64,
        ..SweepOptions::default()
    };
    let sweep: Vec<Point> = param_sweep::sweep(&car, VehicleParam::Omega, &omegas, rest, &opts)?
        .into_iter()
        .map(|p| match p.outcome {
            Ok(d) => Point {
                omega: p.value,
                q: d.periodicity.q(),
                x1: d.section.iter().map(|s| s.state[0]).collect(),
                end: Some((d.final_time, d.final_state)),
            },
            Err(e) => Point {
                omega: p.value,
                q: format!("failed: {e}"),
                x1: Vec::new(),
                end: None,
            },
        })
        .collect();
    let mut regimes: Vec<(f64, f64, String)> = Vec::new();
    for p in &sweep {
        match regimes.last_mut() {
            Some(last) if last.2 == p.q => last.1 = p.omega,
            _ => regimes.push((p.omega, p.omega, p.q.clone())),
        }
    }
    println!(
        "sweep: {SWEEP_POINTS} points in ω from the static equilibrium ({TRANSIENT} + {RECORD} periods each):"
    );
    for (a, b, q) in &regimes {
        println!("  ω in [{a:.3}, {b:.3}]: {q}");
    }

    if let Some(dir) = figures {
        // The forces where the wheels leave the rail and strike it again: the sweep's point
        // nearest ω = FORCES_OMEGA, from the end of its run.
        let near = sweep
            .iter()
            .filter(|p| p.end.is_some())
            .min_by(|a, b| {
                (a.omega - FORCES_OMEGA)
                    .abs()
                    .total_cmp(&(b.omega - FORCES_OMEGA).abs())
            })
            .ok_or("no sweep point finished")?;
        let sys = car.with_param(VehicleParam::Omega, near.omega)?;
        let (t0, end) = near.end.expect("filtered");
        figures::draw(&dir, &sys, t0, &end, &branch, &sweep)?;
        println!("figures written to {}", dir.display());
    }
    println!("total {:.1} s", start.elapsed().as_secs_f64());
    Ok(())
}

mod figures {
    use super::*;
    use wheelrail::stability::Branch;
    use wheelrail_plot::{Axes, Branch as PlotBranch, FigureSize, Series};

    /// The bifurcation diagram and the wheel forces, in physical units: X = x L (mm),
    /// T = t √(M1/K1) (ms), F = f K1 L (kN), with Table 2's K1, M1 and L = √(δ1² + δ2²).
    /// The forces are those of `car` over two forcing periods from `y0` at time `t0`.
    pub fn draw(
        dir: &std::path::Path,
        car: &HalfCar,
        t0: f64,
        y0: &[f64; STATE],
        branch: &Branch<STATE>,
        sweep: &[Point],
    ) -> Result<(), Box<dyn std::error::Error>> {
        std::fs::create_dir_all(dir)?;
        let phys = PhysicalInputs::default();
        let length = phys.hertz()?.length_scale;
        let mm = length * 1e3;
        let (a_v, _) = wheelrail::model::speed::empirical_fit();
        let scatter = Series::from_points(
            "sweep, runs from the rest state",
            sweep
                .iter()
                .flat_map(|p| p.x1.iter().map(move |x| (p.omega, x * mm))),
        );
        let mut marks = Vec::new();
        for b in &branch.bifurcations {
            let label = match b.kind.name() {
                "period-doubling" => "PD",
                "neimark-sacker" => "NS",
                "fold" => "LP",
                "grazing" => "G",
                _ => "BP",
            };
            marks.push((b.param, b.state[0] * mm, label.to_string()));
        }
        let line = PlotBranch {
            label: "period-1 branch".into(),
            points: branch
                .points
                .iter()
                .map(|p| (p.param, p.state[0] * mm, p.stable()))
                .collect(),
            marks,
        };
        // Head room above the data for the legend.
        let axes = Axes::new("", "ω", "wheel 1, stroboscopic X₁ (mm)")
            .with_x_secondary("v (km/h)", a_v, 0.0)
            .with_y_range(-0.45, 1.05);
        wheelrail_plot::bifurcation_with_branches(
            &dir.join("vehicle_bifurcation"),
            &[scatter],
            &[line],
            &axes,
            FigureSize::default(),
        )?;

        // The forces over two forcing periods, sampled finely, the time from t0.
        let f = car.forcing();
        let t_scale = (phys.m1 / phys.k1).sqrt() * 1e3;
        let kn = phys.k1 * length * 1e-3;
        let mut rec =
            Recorder::<STATE, u8>::new(f.omega, f.tau, t0).with_samples(f.period() / 800.0);
        let mut solver = Solver::new(car, t0, *y0, SolverOptions::default())?;
        solver.integrate_to(t0 + 2.0 * f.period(), &mut rec)?;
        let series: Vec<Series> = (0..WHEELS)
            .map(|j| {
                Series::from_points(
                    format!("wheel {}", j + 1),
                    rec.samples
                        .iter()
                        .map(|(t, y)| ((t - t0) * t_scale, car.wheel_force(j, y) * kn)),
                )
            })
            .collect();
        let axes = Axes::new(
            "",
            format!("time T (ms) at ω = {:.3}", f.omega),
            "wheel-rail force (kN)",
        )
        .with_y_range(-5.0, 235.0);
        wheelrail_plot::time_history(
            &dir.join("vehicle_forces"),
            &series,
            &axes,
            FigureSize::default(),
        )?;
        Ok(())
    }
}
