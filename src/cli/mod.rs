//! Command-line interface: argument definitions and one module per
//! subcommand. The work happens in the library.

mod basins;
mod bench;
mod bench_run;
mod claims;
mod completions;
mod continue_cmd;
pub mod error;
mod interrupt;
mod list;
mod optimize;
mod output;
mod plot;
mod run;
mod sweep;
mod sweep_check;
mod track;
mod validate;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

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
    #[command(after_help = "Examples:\n  capsim list")]
    List,
    /// Run a scene and write DIR/<engine>/trace.csv and summary.json.
    #[command(
        after_help = "Examples:\n  capsim run paper-fig6-rho0.9\n  capsim run paper-fig6-rho0.9 --engine both --html      # DIR/report.html: the robot animated\n  capsim run scenes/table1-si.toml --set params.mu=0.2 --out out/mu0.2"
    )]
    Run(run::RunArgs),
    /// Measure solver speed (median wall time over repeats).
    #[command(after_help = "Examples:\n  capsim bench ode\n  capsim bench all")]
    Bench(bench::BenchArgs),
    /// Cross-check rapier against the ODE model; convergence study; reports.
    #[command(
        after_help = "Examples:\n  capsim validate paper-fig6-rho0.9\n  capsim validate --all --out out/validation      # also out/validation/index.html\n  capsim validate --all --ci\n  capsim validate --convergence paper-fig6-rho0.9"
    )]
    Validate(validate::ValidateArgs),
    /// Poincaré sections over a parameter range; bifurcation diagrams.
    #[command(
        after_help = "Examples:\n  capsim sweep paper-fig3 --out out/fig3\n  capsim sweep paper-fig6-rho0.9 --param params.rho --range 0.1:5.1 --steps 200 --out out/rho\n  capsim sweep paper-fig3 --param params.rho --range 0.5:1.5 --steps 100 --param2 params.v --range2 0.2:2 --steps2 100 --transient auto --out out/map\n  capsim sweep merge shards/* --out out/rho"
    )]
    Sweep(Box<sweep::SweepArgs>),
    /// Time histories, phase portraits and Poincaré points of one scene (SVG).
    #[command(
        after_help = "Examples:\n  capsim plot paper-fig6-rho0.9\n  capsim plot paper-fig7-rho0.5 --engine both --out out/fig7"
    )]
    Plot(plot::PlotArgs),
    /// The paper's Sec. 3 claims next to what capsim finds (both variants).
    #[command(
        after_help = "Examples:\n  capsim claims\n  capsim claims --out validation/PAPER_CLAIMS.md"
    )]
    Claims(claims::ClaimsArgs),
    /// Tracking scenes: per-cycle metrics, constraint margins, Fig. 14, the paper's claims.
    #[command(
        after_help = "Examples:\n  capsim track\n  capsim track table1-tracking --out out/tracking --report out/TRACKING.md"
    )]
    Track(track::TrackArgs),
    /// Optimise a tracking scene's profile: travel per unit energy under the contact constraints.
    #[command(
        after_help = "Examples:\n  capsim optimize\n  capsim optimize table1-tracking --goal travel --report out/OPTIMIZE.md"
    )]
    Optimize(optimize::OptimizeArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    #[command(
        after_help = "Examples:\n  capsim completions bash > ~/.local/share/bash-completion/completions/capsim\n  capsim completions zsh > ~/.zfunc/_capsim          # with fpath+=(~/.zfunc) in ~/.zshrc\n  capsim completions fish > ~/.config/fish/completions/capsim.fish"
    )]
    Completions(completions::CompletionsArgs),
    /// Man pages (clap_mangen): print capsim.1, or write every page into --out DIR.
    #[command(
        after_help = "Examples:\n  capsim man | man -l -\n  capsim man --out target/man && man -l target/man/capsim-run.1"
    )]
    Man(completions::ManArgs),
    /// Continue a periodic orbit in a parameter: Floquet multipliers, folds, period doublings, tori, grazing.
    #[command(
        after_help = "Examples:\n  capsim continue paper-fig3 --param params.rho --from 0.77 --to 0.80 --out out/cont\n  capsim continue paper-fig3 --param params.rho --from 1.5 --to 0.95 --set model.normal_force=paper --out out/cont-paper"
    )]
    Continue(continue_cmd::ContinueArgs),
    /// Basins of attraction over a grid of initial (theta, theta_dot).
    #[command(
        after_help = "Examples:\n  capsim basins paper-fig3 --grid theta_rad=-1.5:1.5:30 --grid theta_dot_rad_s=-6:6:30 --out out/basins"
    )]
    Basins(basins::BasinsArgs),
}

/// The clap definition of the whole CLI (parser, completions and man pages),
/// with the example of the nested `sweep merge`.
fn command() -> clap::Command {
    Cli::command().mut_subcommand("sweep", |s| {
        s.mut_subcommand("merge", |m| {
            m.after_help("Examples:\n  capsim sweep merge shards/* --out sweep-rho")
        })
    })
}

pub fn main() -> ExitCode {
    let cli = match Cli::from_arg_matches(&command().get_matches()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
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
        Command::Completions(a) => completions::completions(a),
        Command::Man(a) => completions::man(a),
        Command::Continue(a) => continue_cmd::continue_cmd(a),
        Command::Basins(a) => basins::basins_cmd(a),
    };
    error::report(result)
}
