//! `wheelrail rerun`: repeats a `simulate` run from its `run.json`, and with `--check`
//! proves that the new files equal the recorded ones byte for byte.
//!
//! `run.json` holds the complete run specification (every parameter, the solver options,
//! the section, the initial state, the time-series step) and the command's own options, with
//! every number in the shortest form that reads back to the same `f64`. The integration is
//! deterministic, so the same specification gives the same bits.

use crate::config::{ModelArgs, RunArgs};
use crate::simulate::SimulateArgs;
use anyhow::{Context, Result, anyhow, bail};
use serde_json::Value;
use std::path::{Path, PathBuf};
use wheelrail::tangent::TangentErrorControl;

/// Options of `wheelrail rerun`.
#[derive(Debug, Clone, clap::Args)]
pub struct RerunArgs {
    /// The run.json that `simulate` wrote.
    #[arg(value_name = "RUN_JSON")]
    pub record: PathBuf,
    /// Output folder [default: `rerun` beside the run.json].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Compare the new files with the recorded ones, byte for byte, and every field of
    /// run.json but the timing, and fail when any differs.
    #[arg(long)]
    pub check: bool,
}

/// The fields of run.json that are not results of the computation: the wall-clock time.
/// Every other field, present in either record, is compared.
const TIMING_FIELDS: [&str; 1] = ["elapsed_s"];

/// The top-level fields of run.json that differ between two records (a field missing from
/// one of them differs), in the order of the recorded file, then the new one, timings left
/// out.
pub fn differing_fields(recorded: &Value, new: &Value) -> Vec<String> {
    let empty = serde_json::Map::new();
    let old = recorded.as_object().unwrap_or(&empty);
    let new = new.as_object().unwrap_or(&empty);
    let mut keys: Vec<&String> = old.keys().collect();
    keys.extend(new.keys().filter(|k| !old.contains_key(*k)));
    keys.into_iter()
        .filter(|k| !TIMING_FIELDS.contains(&k.as_str()))
        .filter(|k| old.get(*k) != new.get(*k))
        .map(|k| k.to_string())
        .collect()
}

fn read_json(path: &Path) -> Result<Value> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the run record `{}`", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("the run record `{}` is not valid JSON", path.display()))
}

/// The simulate options that repeat the recorded run into `out`.
fn simulate_args(record: &Value, path: &Path, out: PathBuf) -> Result<SimulateArgs> {
    let options = &record["options"];
    let text = |key: &str, default: &str| -> Result<String> {
        match &options[key] {
            Value::Null => Ok(default.to_string()),
            Value::String(s) => Ok(s.clone()),
            other => Err(anyhow!(
                "the run record `{}`: options.{key} is {other}, not a string",
                path.display()
            )),
        }
    };
    Ok(SimulateArgs {
        model: ModelArgs {
            config: Some(path.to_path_buf()),
            ..ModelArgs::default()
        },
        run: RunArgs::default(),
        dt: None,
        out,
        plot: options["plot"].as_bool().unwrap_or(false),
        poincare_x: text("poincare_x", "phase")?,
        poincare_y: text("poincare_y", "v1")?,
        lyapunov: options["lyapunov"].as_bool().unwrap_or(false),
        lyapunov_d0: options["lyapunov_d0"].as_f64(),
        lyapunov_spectrum: options["lyapunov_spectrum"].as_bool().unwrap_or(false),
        spectrum_error_control: match options["spectrum_error_control"].as_str() {
            Some(name) => Some(TangentErrorControl::parse(name).with_context(|| {
                format!(
                    "{}: unknown spectrum_error_control `{name}`",
                    path.display()
                )
            })?),
            None => None,
        },
        zero_one: options["zero_one"].as_bool().unwrap_or(false),
    })
}

/// Runs the command.
pub fn run(args: &RerunArgs) -> Result<()> {
    let record = read_json(&args.record)?;
    let from = args
        .record
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let out = args.out.clone().unwrap_or_else(|| from.join("rerun"));
    if same_folder(&out, &from) {
        bail!(
            "`--out {}` is the folder of the recorded run: the rerun would overwrite the files \
             it is compared with; choose another folder",
            out.display()
        );
    }
    let sim = simulate_args(&record, &args.record, out.clone())?;
    crate::simulate::run(&sim)?;
    if !args.check {
        return Ok(());
    }
    let files: Vec<String> = record["files"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|f| f.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let mut differ = Vec::new();
    let mut same = Vec::new();
    for f in files.iter().filter(|f| f.as_str() != "run.json") {
        let old = std::fs::read(from.join(f))
            .with_context(|| format!("cannot read the recorded `{}`", from.join(f).display()))?;
        let new = std::fs::read(out.join(f))
            .with_context(|| format!("cannot read the new `{}`", out.join(f).display()))?;
        if old == new {
            same.push(f.clone());
        } else {
            differ.push(f.clone());
        }
    }
    let new_record = read_json(&out.join("run.json"))?;
    let fields = differing_fields(&record, &new_record);
    differ.extend(fields.iter().map(|key| format!("run.json `{key}`")));
    if !differ.is_empty() {
        bail!(
            "the rerun in `{}` differs from the recorded run in: {}",
            out.display(),
            differ.join(", ")
        );
    }
    println!(
        "rerun identical to the record, bit for bit: {} and every field of run.json but the \
         timing ({})",
        same.join(", "),
        TIMING_FIELDS.join(", ")
    );
    Ok(())
}

fn same_folder(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        std::fs::canonicalize(p).ok()
    };
    match (canon(a), canon(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}
