//! `wheelrail`: the command-line front end of the wheel-rail vibro-impact toolkit.

mod config;
mod continuation;
mod figures;
mod irregularity;
mod orbit;
mod output;
mod params;
mod plot;
mod report;
mod reproduce;
mod simulate;
mod sweep;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Nonlinear dynamics of the railway wheel-rail vibro-impact system (Jin, Li & Zhang).
#[derive(Debug, Parser)]
#[command(name = "wheelrail", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Integrate one trajectory and write its impacts, section, time series and run.json.
    Simulate(Box<simulate::SimulateArgs>),
    /// Print the dimensionless parameters, their Eq 9 derivation, K3, C3 and speed ↔ ω.
    Params(Box<params::ParamsArgs>),
    /// Write a weld-joint irregularity profile (Eq 1) as CSV.
    Irregularity(irregularity::IrregularityArgs),
    /// Sweep one parameter (bifurcation diagram), in parallel and resumable.
    Sweep(Box<sweep::SweepArgs>),
    /// Draw a diagram from the CSV files of simulate or sweep.
    Plot(Box<plot::PlotArgs>),
    /// Find a periodic orbit by shooting and print its Floquet multipliers and stability.
    Orbit(Box<orbit::OrbitCommand>),
    /// Continue a periodic orbit in one parameter and locate its bifurcations.
    Continue(Box<continuation::ContinueArgs>),
    /// Regenerate the paper's section 5 (Figs 9–25) and REPORT.md, claim by claim.
    Reproduce(Box<reproduce::ReproduceArgs>),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Params(a) => params::run(a),
        Command::Irregularity(a) => irregularity::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Orbit(a) => orbit::run(a),
        Command::Continue(a) => continuation::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::FAILURE
        }
    }
}
