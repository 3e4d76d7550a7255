//! `wheelrail irregularity`: a weld-joint profile (Eq 1) as CSV.

use crate::output::{prepare_dir, write_csv_or_stdout};
use anyhow::{Result, bail};
use std::path::PathBuf;
use wheelrail::model::{JointProfile, JointShape};

/// The most points a profile may have.
const MAX_POINTS: usize = 10_000_000;

/// Options of `wheelrail irregularity`.
#[derive(Debug, Clone, clap::Args)]
pub struct IrregularityArgs {
    /// Shape: convex (default), concave, harmonic.
    #[arg(long, default_value = "convex")]
    pub shape: String,
    /// Long-wave depth δ1 in mm.
    #[arg(long, default_value_t = 0.3)]
    pub delta1: f64,
    /// Short-wave depth δ2 in mm.
    #[arg(long, default_value_t = 0.2)]
    pub delta2: f64,
    /// Short-wave wavelength λ in m.
    #[arg(long, default_value_t = 0.1)]
    pub lambda: f64,
    /// Joint length L in m.
    #[arg(long, default_value_t = 1.0)]
    pub length: f64,
    /// Number of points along the joint (both ends included).
    #[arg(long, default_value_t = 1001, value_parser = crate::config::parse_whole::<usize>)]
    pub points: usize,
    /// Vehicle speed in km/h: adds the time column t_s at which the wheel passes each point.
    #[arg(long, value_name = "KMH")]
    pub speed: Option<f64>,
    /// Output CSV file, or `-` for standard output.
    #[arg(long, default_value = "out/irregularity.csv")]
    pub out: PathBuf,
}

/// Runs the command.
pub fn run(args: &IrregularityArgs) -> Result<()> {
    let profile = JointProfile {
        shape: JointShape::parse(&args.shape)?,
        delta1_mm: args.delta1,
        delta2_mm: args.delta2,
        lambda_m: args.lambda,
        length_m: args.length,
    };
    profile.validate()?;
    if args.points < 2 {
        bail!("invalid value {} for `points`: must be >= 2", args.points);
    }
    if args.points > MAX_POINTS {
        bail!(
            "invalid value {} for `points`: must be at most {MAX_POINTS} (the profile is \
             built in memory)",
            args.points
        );
    }
    if let Some(v) = args.speed {
        wheelrail::error::check_positive("speed", v)?;
    }
    let to_stdout = args.out.as_os_str() == "-";
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        prepare_dir(dir)?;
    }
    if !to_stdout {
        crate::output::check_replaceable(&args.out)?;
    }
    let n = args.points;
    let rows = (0..n).map(|i| {
        let s = profile.length_m * i as f64 / (n - 1) as f64;
        let z = profile.elevation_mm(s);
        match args.speed {
            Some(v) => vec![s, z, s / (v / 3.6)],
            None => vec![s, z],
        }
    });
    let header = if args.speed.is_some() {
        "s_m,elevation_mm,t_s"
    } else {
        "s_m,elevation_mm"
    };
    write_csv_or_stdout(&args.out, header, rows)?;
    if to_stdout {
        return Ok(());
    }
    println!(
        "wrote {} ({} points, {} joint, δ1 = {} mm, δ2 = {} mm, λ = {} m, L = {} m)",
        args.out.display(),
        n,
        profile.shape.name(),
        profile.delta1_mm,
        profile.delta2_mm,
        profile.lambda_m,
        profile.length_m
    );
    Ok(())
}
