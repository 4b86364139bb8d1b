//! Command-line interface: argument definitions and one module per
//! subcommand. The work happens in the library.

mod bench;
mod claims;
pub mod error;
mod list;
mod optimize;
mod plot;
mod run;
mod sweep;
mod sweep_check;
mod track;
mod validate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use error::{CliError, EXIT_LIFTOFF};

#[derive(Parser)]
#[command(
    name = "capsim",
    version,
    about = "Simulate and cross-check a self-propelled capsule robot"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in scenes.
    List,
    /// Run a scene and write DIR/<engine>/trace.csv and summary.json.
    Run(run::RunArgs),
    /// Measure solver speed (median wall time over repeats).
    Bench(bench::BenchArgs),
    /// Cross-check rapier against the ODE model; convergence study; reports.
    Validate(validate::ValidateArgs),
    /// Poincaré sections over a parameter range; bifurcation diagrams.
    Sweep(Box<sweep::SweepArgs>),
    /// Time histories, phase portraits and Poincaré points of one scene (SVG).
    Plot(plot::PlotArgs),
    /// The paper's Sec. 3 claims next to what capsim finds (both variants).
    Claims(claims::ClaimsArgs),
    /// Tracking scenes: per-cycle metrics, constraint margins, Fig. 14, the paper's claims.
    Track(track::TrackArgs),
    /// Optimise a tracking scene's profile: travel per unit energy under the contact constraints.
    Optimize(optimize::OptimizeArgs),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List => list::list(),
        Command::Run(a) => run::run(a),
        Command::Bench(a) => bench::bench(a),
        Command::Validate(a) => validate::validate(a),
        Command::Sweep(a) => sweep::sweep_cmd(*a),
        Command::Plot(a) => plot::plot_cmd(a),
        Command::Claims(a) => claims::claims_cmd(a),
        Command::Track(a) => track::track_cmd(a),
        Command::Optimize(a) => optimize::optimize_cmd(a),
    };
    error::report(result)
}
