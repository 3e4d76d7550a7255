//! From command-line options and an optional TOML file to a checked run specification.
//!
//! Precedence, lowest first: the preset; a `[physical]` table (Eq 9 from physical inputs);
//! a `[params]` table; `--set NAME=VALUE`; `--speed`. Run options (tolerances, method,
//! periods, section, …) come from the file unless given on the command line.

use anyhow::{Context, Result, anyhow, bail};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use wheelrail::analysis::PeriodicityOptions;
use wheelrail::model::{self, PhysicalInputs, SpeedMapping};
use wheelrail::run::{RunSpec, SettleOptions};
use wheelrail::section::{PlaneDirection, SectionSpec};
use wheelrail::{ContactLaw, Method, Param, SolverOptions, Tolerances, WheelRailParams};

/// Options that define the model.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ModelArgs {
    /// Parameter preset: paper (default), paper-b0055, table2, table2-recomputed.
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Set one parameter, e.g. `--set omega=1.1`; repeatable. Names: omega, tau, b, zeta,
    /// mu_m, mu_c2, mu_c3, mu_k21, mu_k22, mu_k3, p2, restitution, forcing.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// TOML configuration file (see the README for its keys).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Contact law: one-sided (default), always-on, rigid.
    #[arg(long, value_name = "LAW")]
    pub contact: Option<String>,
    /// Vehicle speed in km/h; sets ω through the speed mapping.
    #[arg(long, value_name = "KMH", allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Speed ↔ ω mapping: empirical (default), eq9-printed, eq9-consistent.
    #[arg(long = "speed-map", value_name = "NAME")]
    pub speed_map: Option<String>,
}

/// Options of one trajectory.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RunArgs {
    /// Forcing periods integrated before recording [default: 500].
    #[arg(long, value_name = "N")]
    pub transient: Option<u64>,
    /// Forcing periods recorded [default: 100].
    #[arg(long, value_name = "N")]
    pub record: Option<u64>,
    /// Relative tolerance [default: 1e-9].
    #[arg(long, allow_hyphen_values = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance [default: 1e-12].
    #[arg(long, allow_hyphen_values = true)]
    pub atol: Option<f64>,
    /// Integration method: dp5 (default), dop853, rk4.
    #[arg(long, value_name = "NAME")]
    pub method: Option<String>,
    /// Poincaré section: impact (default; x1 = b with x1' > 0), strobe, plane.
    #[arg(long, value_name = "KIND")]
    pub section: Option<String>,
    /// Phase φ0 (rad) of the stroboscopic section ωt + τ ≡ φ0 [default: τ].
    #[arg(long = "strobe-phase", value_name = "RAD", allow_hyphen_values = true)]
    pub strobe_phase: Option<f64>,
    /// Normal of the plane section, four comma-separated numbers (x1,v1,x2,v2 weights).
    #[arg(
        long = "plane-normal",
        value_name = "A,B,C,D",
        allow_hyphen_values = true
    )]
    pub plane_normal: Option<String>,
    /// Offset c of the plane section normal·y = c [default: 0].
    #[arg(long = "plane-offset", value_name = "C", allow_hyphen_values = true)]
    pub plane_offset: Option<f64>,
    /// Crossing direction of the plane section: rising (default), falling, both.
    #[arg(long = "plane-direction", value_name = "DIR")]
    pub plane_direction: Option<String>,
    /// Initial state x1,v1,x2,v2 at t = 0 [default: rest, 0,0,0,0].
    #[arg(long, value_name = "X1,V1,X2,V2", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Relative tolerance of the periodicity test [default: 1e-6].
    #[arg(long = "periodicity-tol", allow_hyphen_values = true)]
    pub periodicity_tol: Option<f64>,
    /// Largest period n tried by the periodicity test [default: 64].
    #[arg(long = "n-max", value_name = "N")]
    pub n_max: Option<usize>,
    /// Most step attempts per integration [default: 1e8].
    #[arg(long = "max-steps", value_name = "N")]
    pub max_steps: Option<u64>,
    /// Interior dense-output samples per step for event detection [default: 0].
    #[arg(long = "interior-samples", value_name = "N")]
    pub interior_samples: Option<usize>,
    /// End the transient early once the stroboscopic points repeat to the periodicity
    /// tolerance over a window (after a minimum transient).
    #[arg(long)]
    pub settle: bool,
    /// Window of `--settle`, in forcing periods [default: 32].
    #[arg(long = "settle-window", value_name = "N")]
    pub settle_window: Option<u64>,
    /// Periods always integrated before `--settle` may end the transient [default: 100].
    #[arg(long = "settle-min", value_name = "N")]
    pub settle_min: Option<u64>,
}

/// The `[params]` table: any subset of the parameters.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamsTable {
    omega: Option<f64>,
    tau: Option<f64>,
    b: Option<f64>,
    zeta: Option<f64>,
    mu_m: Option<f64>,
    mu_c2: Option<f64>,
    mu_c3: Option<f64>,
    mu_k21: Option<f64>,
    mu_k22: Option<f64>,
    mu_k3: Option<f64>,
    p2: Option<f64>,
    restitution: Option<f64>,
    forcing: Option<f64>,
}

impl ParamsTable {
    fn entries(&self) -> [(Param, Option<f64>); 13] {
        [
            (Param::Omega, self.omega),
            (Param::Tau, self.tau),
            (Param::B, self.b),
            (Param::Zeta, self.zeta),
            (Param::MuM, self.mu_m),
            (Param::MuC2, self.mu_c2),
            (Param::MuC3, self.mu_c3),
            (Param::MuK21, self.mu_k21),
            (Param::MuK22, self.mu_k22),
            (Param::MuK3, self.mu_k3),
            (Param::P2, self.p2),
            (Param::Restitution, self.restitution),
            (Param::Forcing, self.forcing),
        ]
    }
}

/// A configuration file. Every key is optional; unknown keys are errors.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    preset: Option<String>,
    contact: Option<String>,
    speed: Option<f64>,
    speed_map: Option<String>,
    method: Option<String>,
    rtol: Option<f64>,
    atol: Option<f64>,
    transient: Option<u64>,
    record: Option<u64>,
    section: Option<String>,
    strobe_phase: Option<f64>,
    plane_normal: Option<[f64; 4]>,
    plane_offset: Option<f64>,
    plane_direction: Option<String>,
    dt: Option<f64>,
    initial: Option<[f64; 4]>,
    periodicity_tol: Option<f64>,
    n_max: Option<usize>,
    max_steps: Option<u64>,
    interior_samples: Option<usize>,
    settle: Option<bool>,
    settle_window: Option<u64>,
    settle_min: Option<u64>,
    params: Option<ParamsTable>,
    physical: Option<PhysicalInputs>,
}

impl ConfigFile {
    /// Reads and parses a TOML file; parse errors name the line and the key.
    pub fn read(path: &Path) -> Result<ConfigFile> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config file `{}`", path.display()))?;
        toml::from_str(&text).map_err(|e| anyhow!("invalid config file `{}`: {e}", path.display()))
    }

    /// The time-series step, if set.
    pub fn dt(&self) -> Option<f64> {
        self.dt
    }
}

/// The resolved model and run options.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The run specification (without time series: set `sample_dt` separately).
    pub spec: RunSpec,
    /// Name of the preset the parameters started from.
    pub preset: String,
    /// Whether a `[physical]` table replaced the preset's parameters.
    pub from_physical: bool,
    /// The configuration file, if one was read.
    pub file: ConfigFile,
}

/// Parses `a,b,c,d` into four finite numbers.
pub fn parse_four(name: &str, text: &str) -> Result<[f64; 4]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 4 {
        bail!("`{name}` needs four comma-separated numbers, got `{text}`");
    }
    let mut out = [0.0; 4];
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p
            .parse()
            .map_err(|_| anyhow!("`{name}`: `{p}` is not a number"))?;
        if !v.is_finite() {
            bail!(
                "`{name}`: component {} is {v}; it must be a finite number",
                i + 1
            );
        }
        out[i] = v;
    }
    Ok(out)
}

/// Parses `NAME=VALUE`.
pub fn parse_assignment(text: &str) -> Result<(Param, f64)> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| anyhow!("`--set {text}`: expected NAME=VALUE"))?;
    let param = Param::parse(name.trim())?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| anyhow!("`--set {text}`: `{}` is not a number", value.trim()))?;
    Ok((param, value))
}

/// Applies the model options to `params`; returns the preset name and whether a
/// `[physical]` table was used.
fn resolve_params(model: &ModelArgs, file: &ConfigFile) -> Result<(WheelRailParams, String, bool)> {
    let preset = model
        .preset
        .clone()
        .or_else(|| file.preset.clone())
        .unwrap_or_else(|| "paper".to_string());
    let mut params = model::preset(&preset)?;
    let mut from_physical = false;
    if let Some(phys) = &file.physical {
        let d = phys.derive()?;
        let (omega, tau) = (params.omega, params.tau);
        params = d.params;
        params.omega = omega;
        params.tau = tau;
        from_physical = true;
    }
    if let Some(table) = &file.params {
        for (p, v) in table.entries() {
            if let Some(v) = v {
                params.set(p, v)?;
            }
        }
    }
    for s in &model.set {
        let (p, v) = parse_assignment(s)?;
        params.set(p, v)?;
    }
    let speed = model.speed.or(file.speed);
    if let Some(v) = speed {
        if model
            .set
            .iter()
            .any(|s| s.trim_start().starts_with("omega"))
        {
            bail!("give either `--speed` or `--set omega=…`, not both");
        }
        let map_name = model
            .speed_map
            .clone()
            .or_else(|| file.speed_map.clone())
            .unwrap_or_else(|| "empirical".to_string());
        let map = SpeedMapping::parse(&map_name)?;
        let phys = file.physical.unwrap_or_default();
        params.omega = map.omega_from_speed(v, phys.m1, phys.k1)?;
        params.validate()?;
    }
    Ok((params, preset, from_physical))
}

/// Resolves everything into a checked [`RunSpec`].
pub fn resolve(model: &ModelArgs, run: &RunArgs) -> Result<Resolved> {
    let file = match &model.config {
        Some(path) => ConfigFile::read(path)?,
        None => ConfigFile::default(),
    };
    let (params, preset, from_physical) = resolve_params(model, &file)?;
    let contact = ContactLaw::parse(
        model
            .contact
            .as_deref()
            .or(file.contact.as_deref())
            .unwrap_or("one-sided"),
    )?;
    let method_name = run
        .method
        .as_deref()
        .or(file.method.as_deref())
        .unwrap_or(Method::default().name());
    let method = Method::parse(method_name)
        .ok_or_else(|| anyhow!("unknown method `{method_name}`; known: dp5, dop853, rk4"))?;
    let tol = Tolerances::new(
        run.rtol.or(file.rtol).unwrap_or(1e-9),
        run.atol.or(file.atol).unwrap_or(1e-12),
    )?;
    let defaults = SolverOptions::default();
    let solver = SolverOptions {
        method,
        tol,
        max_steps: run
            .max_steps
            .or(file.max_steps)
            .unwrap_or(defaults.max_steps),
        interior_samples: run
            .interior_samples
            .or(file.interior_samples)
            .unwrap_or(defaults.interior_samples),
        ..defaults
    };
    let section_name = run
        .section
        .as_deref()
        .or(file.section.as_deref())
        .unwrap_or("impact");
    let section = match section_name {
        "impact" => SectionSpec::Impact,
        "strobe" => SectionSpec::Strobe {
            phase: run.strobe_phase.or(file.strobe_phase).unwrap_or(params.tau),
        },
        "plane" => {
            let normal = match (&run.plane_normal, file.plane_normal) {
                (Some(text), _) => parse_four("plane-normal", text)?,
                (None, Some(n)) => n,
                (None, None) => bail!("`--section plane` needs `--plane-normal A,B,C,D`"),
            };
            let dir_name = run
                .plane_direction
                .as_deref()
                .or(file.plane_direction.as_deref())
                .unwrap_or("rising");
            let direction = PlaneDirection::parse(dir_name).ok_or_else(|| {
                anyhow!("unknown plane direction `{dir_name}`; known: rising, falling, both")
            })?;
            SectionSpec::Plane {
                normal,
                offset: run.plane_offset.or(file.plane_offset).unwrap_or(0.0),
                direction,
            }
        }
        other => bail!("unknown section `{other}`; known: impact, strobe, plane"),
    };
    let initial = match (&run.initial, file.initial) {
        (Some(text), _) => parse_four("initial", text)?,
        (None, Some(v)) => v,
        (None, None) => [0.0; 4],
    };
    let periodicity = PeriodicityOptions {
        tol: run.periodicity_tol.or(file.periodicity_tol).unwrap_or(1e-6),
        n_max: run.n_max.or(file.n_max).unwrap_or(64),
    };
    if periodicity.n_max == 0 {
        bail!("`n-max` must be >= 1");
    }
    let settle = (run.settle || file.settle == Some(true)).then(|| {
        let default = SettleOptions::default();
        SettleOptions {
            min_transient: run
                .settle_min
                .or(file.settle_min)
                .unwrap_or(default.min_transient),
            window: run
                .settle_window
                .or(file.settle_window)
                .unwrap_or(default.window),
        }
    });
    let spec = RunSpec {
        params,
        contact,
        solver,
        transient_periods: run.transient.or(file.transient).unwrap_or(500),
        record_periods: run.record.or(file.record).unwrap_or(100),
        section,
        sample_dt: None,
        initial,
        periodicity,
        settle,
    };
    spec.validate()?;
    Ok(Resolved {
        spec,
        preset,
        from_physical,
        file,
    })
}
