//! `wheelrail simulate`: one trajectory, its sections, time series and summary.

use crate::config::{ModelArgs, Resolved, RunArgs, resolve};
use crate::output::{prepare_dir, write_csv, write_json};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use wheelrail::run::{RunOutput, simulate};
use wheelrail::section::SectionPoint;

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
}

/// Column header of section-point files.
pub const SECTION_HEADER: &str = "t,phase,x1,v1,x2,v2";

fn section_rows(points: &[SectionPoint<4>]) -> impl Iterator<Item = [f64; 6]> + '_ {
    points
        .iter()
        .map(|p| [p.t, p.phase, p.state[0], p.state[1], p.state[2], p.state[3]])
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let mut resolved = resolve(&args.model, &args.run)?;
    let period = resolved.spec.params.forcing_period();
    let dt = args.dt.or(resolved.file.dt()).unwrap_or(period / 64.0);
    resolved.spec.sample_dt = Some(dt);
    resolved.spec.validate()?;
    prepare_dir(&args.out)?;
    let started = Instant::now();
    let out = simulate(&resolved.spec).context("integration failed")?;
    let elapsed = started.elapsed().as_secs_f64();
    write_outputs(args, &resolved, &out, dt, elapsed)?;
    print_summary(args, &resolved, &out, elapsed);
    Ok(())
}

fn write_outputs(
    args: &SimulateArgs,
    resolved: &Resolved,
    out: &RunOutput,
    dt: f64,
    elapsed: f64,
) -> Result<()> {
    let dir = &args.out;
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
    let p = &resolved.spec.params;
    let phase = |t: f64| (p.omega * t + p.tau).rem_euclid(std::f64::consts::TAU);
    write_csv(
        &dir.join("timeseries.csv"),
        SECTION_HEADER,
        out.samples
            .iter()
            .map(|(t, y)| [*t, phase(*t), y[0], y[1], y[2], y[3]]),
    )?;
    let record = run_record(resolved, out, elapsed);
    let mut record = record;
    record["sample_dt"] = json!(dt);
    record["files"] = json!(["impacts.csv", "section.csv", "timeseries.csv", "run.json"]);
    write_json(&dir.join("run.json"), &record)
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

fn print_summary(args: &SimulateArgs, resolved: &Resolved, out: &RunOutput, elapsed: f64) {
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
        p.omega,
        p.b,
        p.zeta,
        p.mu_k22,
        s.contact.name(),
        s.solver.method.name(),
        s.solver.tol,
    );
    println!(
        "  integrated {} forcing periods ({} transient + {} recorded) in {:.3} s: {} steps ({} rejected), {} f-evals, {} switches, {} resets",
        s.transient_periods + s.record_periods,
        s.transient_periods,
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
    match per.label {
        wheelrail::analysis::MotionLabel::Periodic => println!(
            "  stroboscopic points repeat after n = {} periods (mismatch {:.2e} <= tol {:.1e}): q = p/n = {} (periodic)",
            per.n,
            per.mismatch,
            per.tol_abs,
            per.q()
        ),
        wheelrail::analysis::MotionLabel::Aperiodic => println!(
            "  no period n <= {} within tol {:.1e} (closest mismatch {:.2e}): aperiodic (quasi-periodic, chaotic or unsettled)",
            s.periodicity.n_max, per.tol_abs, per.mismatch
        ),
    }
    println!(
        "  wrote {}/{{impacts.csv, section.csv, timeseries.csv, run.json}}",
        args.out.display()
    );
}
