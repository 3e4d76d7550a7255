//! `wheelrail continue`: pseudo-arclength continuation of a periodic orbit in one parameter,
//! with its bifurcation points located, optional branch switching at period doublings and
//! two-parameter curves of the located points.

use crate::config::{ModelArgs, RunArgs, resolve_with};
use crate::orbit::{OrbitArgs, describe_multiplier, start_orbit};
use crate::output::{prepare_dir, write_atomic, write_json, write_row};
use anyhow::{Context, Result, bail};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wheelrail::Param;
use wheelrail::error::format_number as num;
use wheelrail::options::OptionsGiven;
use wheelrail::stability::{
    Bifurcation, BifurcationCurve, BifurcationKind, Branch, ContinuationOptions, ContinueSpec,
    Direction, continue_from_orbit,
};

/// Options of `wheelrail continue`.
#[derive(Debug, Clone, clap::Args)]
pub struct ContinueArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub orbit: OrbitArgs,
    /// The continuation parameter.
    #[arg(long, value_name = "NAME")]
    pub param: String,
    /// Start value: the start orbit is found there.
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    /// End value.
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// forward (toward --to, the default) or both (also away from it, within the range).
    #[arg(long, default_value = "forward")]
    pub direction: String,
    /// First arclength step, in units of the range width [default: 0.02].
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Smallest step [default: 1e-9].
    #[arg(long = "step-min", allow_hyphen_values = true)]
    pub step_min: Option<f64>,
    /// Largest step [default: 0.05].
    #[arg(long = "step-max", allow_hyphen_values = true)]
    pub step_max: Option<f64>,
    /// Most points per branch [default: 2000].
    #[arg(long = "max-points", value_name = "N")]
    pub max_points: Option<usize>,
    /// Switch at every period doubling of the branch onto the branch of twice the period,
    /// and continue that too.
    #[arg(long)]
    pub switch: bool,
    /// A second parameter: continue every located fold, period doubling and
    /// Neimark-Sacker point in the plane (--param, --second), with the second starting
    /// at its model value.
    #[arg(long, value_name = "NAME")]
    pub second: Option<String>,
    /// One end of the second parameter's range.
    #[arg(long = "second-from", allow_hyphen_values = true)]
    pub second_from: Option<f64>,
    /// The other end; curves start toward it.
    #[arg(long = "second-to", allow_hyphen_values = true)]
    pub second_to: Option<f64>,
    /// Draw the branches (branch.png and .svg): stable parts solid, unstable dashed, the
    /// located bifurcations marked (LP fold, BP branch point, PD, NS, G grazing).
    #[arg(long)]
    pub plot: bool,
    /// State coordinate on the plot's ordinate, at the orbit's impacts (the impact section
    /// of `sweep`): v1 (the default), x1, x2 or v2.
    #[arg(long, default_value = "v1")]
    pub ordinate: String,
    /// A `sweep` output folder over the same parameter, whose sweep.csv is drawn under the
    /// branches (needs --plot; the sweep's default impact section).
    #[arg(long, value_name = "SWEEP_DIR")]
    pub overlay: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/continue")]
    pub out: PathBuf,
}

impl ContinueArgs {
    fn options(&self) -> Result<ContinuationOptions> {
        let mut o = ContinuationOptions {
            direction: match self.direction.as_str() {
                "forward" => Direction::Forward,
                "both" => Direction::Both,
                other => bail!("invalid direction `{other}`: must be forward or both"),
            },
            ..ContinuationOptions::default()
        };
        if let Some(s) = self.step {
            o.step = s;
        }
        if let Some(s) = self.step_min {
            o.step_min = s;
        }
        if let Some(s) = self.step_max {
            o.step_max = s;
        }
        if let Some(n) = self.max_points {
            o.max_points = n;
        }
        o.newton.tol = self.orbit.newton()?.tol;
        o.validate()?;
        Ok(o)
    }
}

/// The header of branch.csv for parameter `param`.
fn branch_header(param: &str) -> String {
    let mut h = format!("branch,{param},x1,v1,x2,v2,periods,impacts,stable,unstable");
    for i in 1..=4 {
        h.push_str(&format!(",mu{i}_re,mu{i}_im,mu{i}_abs"));
    }
    h.push_str(",test_fold,test_pd,test_ns,test_grazing,arclength");
    h
}

fn write_branches(path: &Path, param: &str, branches: &[(String, &Branch<4>)]) -> Result<()> {
    let header = branch_header(param);
    write_atomic(path, |w| {
        writeln!(w, "{header}")?;
        for (name, b) in branches {
            for i in 0..b.points.len() {
                write!(w, "{name},")?;
                write_row(w, &b.row(i))?;
            }
        }
        Ok(())
    })
}

fn write_bifurcations(path: &Path, param: &str, rows: &[(String, &Bifurcation<4>)]) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "branch,type,{param},uncertainty,bracket,x1,v1,x2,v2,argument,rotation_number,impacts_before,impacts_after,multipliers"
        )?;
        for (name, b) in rows {
            let (argument, rotation) = match b.kind {
                BifurcationKind::NeimarkSacker {
                    argument,
                    rotation_number,
                } => (argument, rotation_number),
                _ => (f64::NAN, f64::NAN),
            };
            let (before, after) = match b.kind {
                BifurcationKind::Grazing {
                    impacts_before,
                    impacts_after,
                } => (
                    impacts_before.to_string(),
                    impacts_after.map_or("end".to_string(), |a| a.to_string()),
                ),
                _ => (String::new(), String::new()),
            };
            let mults: Vec<String> = b
                .floquet
                .multipliers
                .iter()
                .map(|m| format!("{}{:+}i", m.re, m.im))
                .collect();
            // An empty uncertainty: the relocation at the tight tolerance failed.
            let uncertainty = b.uncertainty.map_or(String::new(), |u| u.to_string());
            write!(w, "{name},{},{},{uncertainty},", b.kind.name(), b.param)?;
            let mut row = vec![b.bracket];
            row.extend(b.state);
            row.extend([argument, rotation]);
            let mut text = String::new();
            for v in &row {
                text.push_str(&format!("{v},"));
            }
            writeln!(w, "{text}{before},{after},{}", mults.join(" "))?;
        }
        Ok(())
    })
}

fn write_curves(path: &Path, first: &str, second: &str, curves: &[BifurcationCurve]) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "curve,type,{first},{second},x1,v1,x2,v2,impacts,argument"
        )?;
        for (k, c) in curves.iter().enumerate() {
            for p in &c.points {
                write!(w, "{},{},", k + 1, c.kind.name())?;
                let mut row = vec![p.first, p.second];
                row.extend(p.state.iter().copied());
                row.extend([p.impacts as f64, p.argument.unwrap_or(f64::NAN)]);
                write_row(w, &row)?;
            }
        }
        Ok(())
    })
}

fn describe(b: &Bifurcation<4>, param: &str) -> String {
    let what = match b.kind {
        BifurcationKind::Fold => "fold: a real multiplier through +1, the branch turns".to_string(),
        BifurcationKind::BranchPoint => {
            "branch point: a real multiplier through +1, the branch goes on".to_string()
        }
        BifurcationKind::PeriodDoubling => {
            "period doubling: a real multiplier through −1".to_string()
        }
        BifurcationKind::NeimarkSacker {
            argument,
            rotation_number,
        } => format!(
            "Neimark-Sacker: a complex pair through the unit circle at arg μ = ±{argument:.6} rad (rotation number {rotation_number:.6})"
        ),
        BifurcationKind::Grazing {
            impacts_before,
            impacts_after,
        } => match impacts_after {
            Some(a) => {
                let jump = b.jump.as_ref().map_or(String::new(), |j| {
                    let (m0, m1) = (j.before.leading(), j.after.leading());
                    format!(
                        "; the multipliers jump (a discontinuity-induced bifurcation), leading μ {:.4}{:+.4}i → {:.4}{:+.4}i",
                        m0.re, m0.im, m1.re, m1.im
                    )
                });
                format!("grazing: impacts per period {impacts_before} → {a}{jump}")
            }
            None => format!(
                "grazing: the branch ends touching the surface ({impacts_before} impacts per period before)"
            ),
        },
    };
    let uncertainty = b
        .uncertainty
        .map_or("? (the relocation failed)".to_string(), |u| {
            format!("{u:.1e}")
        });
    format!(
        "{param} = {:.10} (± {uncertainty}, bracket {:.1e}): {what}",
        b.param, b.bracket
    )
}

/// Why a branch or a curve ended, in words (not the Rust value).
pub fn describe_end(end: &wheelrail::stability::BranchEnd) -> String {
    use wheelrail::stability::BranchEnd;
    match end {
        BranchEnd::Bound { value } => format!("at the end of the range, {}", num(*value)),
        BranchEnd::MaxPoints => "at the most points allowed (--max-points)".to_string(),
        BranchEnd::StepTooSmall { param, error } => format!(
            "the corrector failed at {} even at the smallest step ({error})",
            num(*param)
        ),
        BranchEnd::Stopped { param } => format!("stopped by the user at {}", num(*param)),
    }
}

/// Runs the command.
pub fn run(args: &ContinueArgs) -> Result<()> {
    let param = Param::parse(&args.param)?;
    let given = OptionsGiven {
        swept: Some(param),
        second: args.second.as_deref().map(Param::parse).transpose()?,
        ..OptionsGiven::default()
    };
    let mut resolved = resolve_with(&args.model, &args.run, given)?;
    resolved.spec.params.set(param, args.from)?;
    let opts = args.options()?;
    let map = args.orbit.map_options()?;
    let second = match (&args.second, args.second_from, args.second_to) {
        (None, None, None) => None,
        (Some(name), Some(a), Some(b)) => Some((Param::parse(name)?, a, b)),
        _ => bail!("--second needs --second-from and --second-to, and they need --second"),
    };
    if args.overlay.is_some() && !args.plot {
        bail!("--overlay draws under the branch plot: it needs --plot");
    }
    let ordinate = plot_ordinate(&args.ordinate)?;
    let overlay = args
        .overlay
        .as_deref()
        .map(|dir| overlay_points(dir, param, &args.ordinate))
        .transpose()?;
    prepare_dir(&args.out)?;
    let started = Instant::now();
    let activity = crate::progress::activity("wheelrail continue");
    let (orbit, start_q) = start_orbit(&resolved, &args.orbit)?;
    let continue_spec = ContinueSpec {
        param,
        from: args.from,
        to: args.to,
        options: opts,
        map,
        switch: args.switch,
        second,
    };
    let continued = continue_from_orbit(&resolved.spec, &orbit, &continue_spec, &|_| true)
        .context("the continuation failed to start")?;
    for (at, e) in &continued.switch_failures {
        eprintln!("warning: no switch at the period doubling at {at}: {e}");
    }
    for f in &continued.curve_failures {
        eprintln!(
            "warning: the {} curve from {} failed: {}",
            f.kind.name(),
            f.param,
            f.error
        );
    }
    let spec = continued.spec;
    let curves = &continued.curves;
    let elapsed = started.elapsed().as_secs_f64();
    let name = param.name();
    let branches: Vec<(String, &Branch<4>)> = continued
        .branches
        .iter()
        .map(|b| (b.name.clone(), &b.branch))
        .collect();
    write_branches(&args.out.join("branch.csv"), name, &branches)?;
    let bifs: Vec<(String, &Bifurcation<4>)> = branches
        .iter()
        .flat_map(|(n, b)| b.bifurcations.iter().map(move |x| (n.clone(), x)))
        .collect();
    write_bifurcations(&args.out.join("bifurcations.csv"), name, &bifs)?;
    if let Some((second, _, _)) = second {
        write_curves(&args.out.join("curves.csv"), name, second.name(), curves)?;
    }
    write_json(
        &args.out.join("run.json"),
        &json!({
            "tool": "wheelrail",
            "version": env!("CARGO_PKG_VERSION"),
            "command": "continue",
            "preset": resolved.preset,
            "spec": resolved.spec,
            "branch_spec": spec,
            "continuation": opts,
            "map": map,
            "start_q": start_q,
            "start_orbit": { "state": orbit.state, "q": orbit.q(), "residual": orbit.residual },
            "branches": branches.iter().map(|(n, b)| json!({
                "name": n, "periods": b.periods, "points": b.points.len(),
                "end": b.end, "start_end": b.start_end, "bifurcations": b.bifurcations,
            })).collect::<Vec<_>>(),
            "curves": curves,
            "elapsed_s": elapsed,
        }),
    )?;
    activity.finish_and_clear();
    if args.plot {
        let w = plot_branch_diagram(
            &args.out.join("branch"),
            &branches,
            name,
            (&args.ordinate, ordinate),
            overlay,
        )?;
        println!("  plot: {}", w.png.display());
    }
    let p = &resolved.spec.params;
    println!(
        "wheelrail continue: {name} from {} to {}, preset {}, ω = {}, ζ = {}, μk22 = {}, contact {}",
        args.from,
        args.to,
        resolved.preset,
        p.omega,
        p.zeta,
        p.mu_k22,
        resolved.spec.contact.name()
    );
    println!(
        "  start orbit q = {} (residual {:.1e}){}",
        orbit.q(),
        orbit.residual,
        start_q.map_or(String::new(), |q| format!(", from a run that gave q = {q}"))
    );
    for (n, b) in &branches {
        println!(
            "  branch {n} (period {}): {} points, ends: {}",
            b.periods,
            b.points.len(),
            describe_end(&b.end)
        );
        for x in &b.bifurcations {
            println!("    {}", describe(x, name));
            for (i, m) in x.floquet.multipliers.iter().enumerate() {
                println!("      μ{} = {}", i + 1, describe_multiplier(m));
            }
        }
    }
    for (k, c) in curves.iter().enumerate() {
        let (a, b) = (c.points.first(), c.points.last());
        if let (Some(a), Some(b)) = (a, b) {
            println!(
                "  curve {} ({}) in ({}, {}): {} points from ({:.6}, {:.6}) to ({:.6}, {:.6}); ends: {:?}",
                k + 1,
                c.kind.name(),
                c.first,
                c.second,
                c.points.len(),
                a.first,
                a.second,
                b.first,
                b.second,
                describe_end(&c.end)
            );
        }
    }
    println!(
        "  wrote {}/{{branch.csv, bifurcations.csv{}, run.json}} in {elapsed:.2} s",
        args.out.display(),
        if curves.is_empty() {
            ""
        } else {
            ", curves.csv"
        }
    );
    Ok(())
}

/// The state index (0..4) of a plot ordinate.
fn plot_ordinate(name: &str) -> Result<usize> {
    match name {
        "x1" => Ok(0),
        "v1" => Ok(1),
        "x2" => Ok(2),
        "v2" => Ok(3),
        other => bail!("invalid --ordinate `{other}`: must be a state coordinate x1, v1, x2 or v2"),
    }
}

/// The (parameter, ordinate) points of a sweep folder's sweep.csv, checked to sweep `param`.
fn overlay_points(dir: &Path, param: Param, ordinate: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let path = dir.join("sweep.csv");
    let table = crate::plot::Table::read(&path)
        .with_context(|| format!("--overlay `{}` is not a sweep output folder", dir.display()))?;
    table.column(param.name()).with_context(|| {
        format!(
            "--overlay: `{}` is not a sweep over {} (its first column names the swept parameter)",
            path.display(),
            param.name()
        )
    })?;
    crate::plot::finite_pairs(&table, param.name(), ordinate)
}

/// Draws the branches over the optional sweep points.
fn plot_branch_diagram(
    stem: &Path,
    branches: &[(String, &Branch<4>)],
    param: &str,
    ordinate: (&str, usize),
    overlay: Option<(Vec<f64>, Vec<f64>)>,
) -> Result<wheelrail_plot::Written> {
    let lines: Vec<wheelrail_plot::Branch> = branches
        .iter()
        .flat_map(|(name, b)| {
            let label = format!("{name} ({})", crate::figures::branch_q(b));
            crate::figures::plot_branches(b, true, ordinate.1, &label)
        })
        .collect();
    let series: Vec<wheelrail_plot::Series> = overlay
        .map(|(x, y)| vec![wheelrail_plot::Series::new("sweep", x, y)])
        .unwrap_or_default();
    let axes = wheelrail_plot::Axes::new(
        format!(
            "Continuation: {} at impact over {}",
            crate::figures::symbol(ordinate.0),
            crate::figures::symbol(param)
        ),
        crate::figures::symbol(param),
        crate::figures::symbol(ordinate.0),
    );
    wheelrail_plot::bifurcation_with_branches(
        stem,
        &series,
        &lines,
        &axes,
        wheelrail_plot::FigureSize::new(1000, 750),
    )
    .map_err(|e| anyhow::anyhow!("{e}"))
}
