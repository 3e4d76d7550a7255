//! `wheelrail orbit`: a periodic orbit by shooting, from the end of a run or from a given
//! state, with its Floquet multipliers and stability, written to orbit.json.

use crate::config::{ModelArgs, Resolved, RunArgs, parse_four, resolve};
use crate::output::{prepare_dir, write_json};
use anyhow::{Context, Result, bail};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use wheelrail::model::WheelRail;
use wheelrail::stability::{
    Floquet, MapOptions, MultiplierKind, NewtonOptions, PeriodicOrbit, find_orbit,
    stability_map_options,
};
use wheelrail::{Method, Tolerances};

/// The longest orbit period (in forcing periods) `--period` accepts.
pub const MAX_PERIOD: usize = 10_000;

/// How orbits are computed: the integrator of the map, Newton's tolerance, the start.
#[derive(Debug, Clone, clap::Args)]
pub struct OrbitArgs {
    /// Forcing periods per period of the orbit (the n of q = p/n) [default: the n the
    /// start run's periodicity test finds, else 1].
    #[arg(long, value_name = "N")]
    pub period: Option<usize>,
    /// Start from this state on the stroboscopic section instead of the end of a run.
    #[arg(
        long = "start-state",
        value_name = "X1,V1,X2,V2",
        allow_hyphen_values = true
    )]
    pub start_state: Option<String>,
    /// Integration method of the Poincaré map [default: dop853].
    #[arg(long = "map-method", value_name = "NAME")]
    pub map_method: Option<String>,
    /// Relative tolerance of the Poincaré map [default: 1e-11].
    #[arg(long = "map-rtol", allow_hyphen_values = true)]
    pub map_rtol: Option<f64>,
    /// Newton's tolerance on |Pⁿ(x) − x|∞ relative to 1 + |x|∞ [default: 1e-10].
    #[arg(long = "newton-tol", allow_hyphen_values = true)]
    pub newton_tol: Option<f64>,
}

impl OrbitArgs {
    /// The map options.
    pub fn map_options(&self) -> Result<MapOptions> {
        let mut map = stability_map_options();
        if let Some(name) = &self.map_method {
            map.solver.method = Method::parse(name).with_context(|| {
                let known: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
                format!("unknown map method `{name}`; known: {}", known.join(", "))
            })?;
        }
        if let Some(rtol) = self.map_rtol {
            map.solver.tol = Tolerances::new(rtol, rtol * 1e-3)?;
        }
        Ok(map)
    }

    /// Newton's options.
    pub fn newton(&self) -> Result<NewtonOptions> {
        let mut n = NewtonOptions::default();
        if let Some(tol) = self.newton_tol {
            n.tol = tol;
        }
        n.validate()?;
        Ok(n)
    }
}

/// Options of `wheelrail orbit`.
#[derive(Debug, Clone, clap::Args)]
pub struct OrbitCommand {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub orbit: OrbitArgs,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/orbit")]
    pub out: PathBuf,
}

/// The orbit of the resolved model from the start the options name, with the start's q
/// when it came from a run.
pub fn start_orbit(
    resolved: &Resolved,
    args: &OrbitArgs,
) -> Result<(PeriodicOrbit<4, wheelrail::ContactMode>, Option<String>)> {
    let (newton, map) = (args.newton()?, args.map_options()?);
    let spec = &resolved.spec;
    if let Some(n) = args.period.filter(|n| *n > MAX_PERIOD) {
        bail!(
            "invalid value {n} for `period`: must be at most {MAX_PERIOD}: shooting integrates \
             the tangent dynamics over the whole period, whose monodromy matrix (products of \
             {n} one-period factors) over- or underflows long before"
        );
    }
    if let Some(text) = &args.start_state {
        let state = parse_four("start-state", text)?;
        let sys = WheelRail::new(spec.params, spec.contact)?;
        let n = args.period.unwrap_or(1);
        if n == 0 {
            bail!("invalid value 0 for `period`: must be >= 1");
        }
        let orbit = find_orbit(&sys, state, spec.params.tau, n, &newton, &map)
            .context("no periodic orbit found from --start-state")?;
        return Ok((orbit, None));
    }
    let (orbit, run) = wheelrail::stability::orbit_from_run(spec, args.period, &newton, &map)
        .context("no periodic orbit found from the end of the run (try --transient, --period or --start-state)")?;
    Ok((orbit, Some(run.periodicity.q())))
}

/// A multiplier as text: its value, modulus and type.
pub fn describe_multiplier(m: &wheelrail::stability::Multiplier) -> String {
    match m.kind {
        MultiplierKind::ComplexPair { argument } => format!(
            "{:+.8} {} {:.8}i  |μ| = {:.8}  complex pair, arg = {:.6} rad",
            m.re,
            if m.im >= 0.0 { "+" } else { "−" },
            m.im.abs(),
            m.modulus,
            argument
        ),
        MultiplierKind::RealPositive => {
            format!("{:+.8}  |μ| = {:.8}  real positive", m.re, m.modulus)
        }
        MultiplierKind::RealNegative => {
            format!("{:+.8}  |μ| = {:.8}  real negative", m.re, m.modulus)
        }
    }
}

/// The multipliers as JSON.
pub fn floquet_json(f: &Floquet) -> serde_json::Value {
    json!({
        "multipliers": f.multipliers,
        "stable": f.is_stable(),
        "unstable": f.unstable,
        "determinant": f.determinant,
    })
}

/// Runs the command.
pub fn run(args: &OrbitCommand) -> Result<()> {
    let resolved = resolve(&args.model, &args.run)?;
    prepare_dir(&args.out)?;
    let started = Instant::now();
    let activity = crate::progress::activity("wheelrail orbit");
    let (orbit, start_q) = start_orbit(&resolved, &args.orbit)?;
    activity.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let image = &orbit.image;
    let det = orbit.floquet.determinant;
    let liouville = (image.trace_integral + image.log_det_saltation).exp();
    let p = &resolved.spec.params;
    println!(
        "wheelrail orbit: preset {}, ω = {}, b = {}, ζ = {}, μk22 = {}, contact {}",
        resolved.preset,
        p.omega,
        p.b,
        p.zeta,
        p.mu_k22,
        resolved.spec.contact.name()
    );
    match &start_q {
        Some(q) => println!(
            "  start: the end of a run of {} + {} periods (q = {q} there)",
            resolved.spec.transient_periods, resolved.spec.record_periods
        ),
        None => println!("  start: --start-state"),
    }
    let [x1, v1, x2, v2] = orbit.state;
    println!(
        "  periodic orbit q = {} on the stroboscopic section at phase {}: x1 = {x1:.12}, v1 = {v1:.12}, x2 = {x2:.12}, v2 = {v2:.12}",
        orbit.q(),
        orbit.phase
    );
    println!(
        "  Newton: {} iterations, residual |Pⁿ(x) − x|∞ = {:.2e} (history {})",
        orbit.iterations,
        orbit.residual,
        orbit
            .residual_history
            .iter()
            .map(|r| format!("{r:.1e}"))
            .collect::<Vec<_>>()
            .join(" → ")
    );
    println!("  Floquet multipliers (largest modulus first):");
    for (i, m) in orbit.floquet.multipliers.iter().enumerate() {
        println!("    μ{} = {}", i + 1, describe_multiplier(m));
    }
    println!(
        "  {}: {} multiplier(s) outside the unit circle; det = {det:.10e}, Liouville exp(∫tr J dt + Σ ln|det S|) = {liouville:.10e}",
        if orbit.floquet.is_stable() {
            "stable"
        } else {
            "unstable"
        },
        orbit.floquet.unstable
    );
    let record = json!({
        "tool": "wheelrail",
        "version": env!("CARGO_PKG_VERSION"),
        "command": "orbit",
        "preset": resolved.preset,
        "spec": resolved.spec,
        "map": args.orbit.map_options()?,
        "newton": args.orbit.newton()?,
        "start": if start_q.is_some() { "run" } else { "start-state" },
        "start_q": start_q,
        "state": orbit.state,
        "phase": orbit.phase,
        "periods": orbit.periods,
        "minimal_periods": orbit.minimal_periods,
        "impacts": image.impacts,
        "q": orbit.q(),
        "residual": orbit.residual,
        "iterations": orbit.iterations,
        "residual_history": orbit.residual_history,
        "floquet": floquet_json(&orbit.floquet),
        "monodromy": image.jacobian,
        "liouville": {
            "trace_integral": image.trace_integral,
            "log_det_saltation": image.log_det_saltation,
            "product": liouville,
        },
        "impact_states": image.crossings.iter().filter(|c| c.direction == wheelrail::system::CrossingDirection::Rising).map(|c| c.state_before).collect::<Vec<_>>(),
        "elapsed_s": elapsed,
    });
    write_json(&args.out.join("orbit.json"), &record)?;
    println!("  wrote {}/orbit.json ({elapsed:.3} s)", args.out.display());
    Ok(())
}
