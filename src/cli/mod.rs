//! Command-line interface: argument definitions and one module per
//! subcommand. The work happens in the library.

/// `println!` that does not panic when standard output cannot be written
/// (see [`console`]).
macro_rules! outln {
    ($($t:tt)*) => { $crate::capsim_cli::console::out(format_args!($($t)*)) };
}

/// `eprintln!` that does not panic when standard error cannot be written.
macro_rules! errln {
    ($($t:tt)*) => { $crate::capsim_cli::console::err(format_args!($($t)*)) };
}

mod basins;
mod bench;
mod bench_run;
mod claims;
mod completions;
mod console;
mod continue_cmd;
pub mod error;
mod interrupt;
mod list;
mod optimize;
mod output;
mod plot;
mod run;
mod stages;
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
    /// Do not force outputs to disk before committing them (~1.1 ms less a
    /// short run on this project's disk: `capsim bench run`). A failed, killed
    /// or concurrent run still leaves earlier results intact; a power loss or
    /// an operating-system crash in the seconds after may leave the new
    /// results short. Give it before the subcommand (`capsim --no-fsync sweep
    /// merge ...`) or after the subcommand's own arguments
    #[arg(long, global = true)]
    no_fsync: bool,
}

/// Each subcommand's arguments are built only when it is the one run
/// (`defer`): building all thirteen was most of the time parsing took.
#[derive(Subcommand)]
#[command(defer = true)]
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
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(completions::CompletionsArgs),
    /// Man pages (clap_mangen): print capsim.1, or write every page into --out DIR.
    Man(completions::ManArgs),
    /// Continue a periodic orbit in a parameter: Floquet multipliers, folds, period doublings, tori, grazing.
    Continue(continue_cmd::ContinueArgs),
    /// Basins of attraction over a grid of initial (theta, theta_dot).
    Basins(basins::BasinsArgs),
}

/// The examples shown after each subcommand's help, one command a line
/// (`sweep merge`'s are on its definition).
const EXAMPLES: &[(&str, &[&str])] = &[
    ("list", &["capsim list"]),
    (
        "run",
        &[
            "capsim run paper-fig6-rho0.9",
            "capsim run paper-fig6-rho0.9 --engine both --html      # DIR/report.html: the robot animated",
            "capsim run scenes/table1-si.toml --set params.mu=0.2 --out out/mu0.2",
        ],
    ),
    ("bench", &["capsim bench ode", "capsim bench all"]),
    (
        "validate",
        &[
            "capsim validate paper-fig6-rho0.9",
            "capsim validate --all --out out/validation      # also out/validation/index.html",
            "capsim validate --all --ci",
            "capsim validate --convergence paper-fig6-rho0.9",
        ],
    ),
    (
        "sweep",
        &[
            "capsim sweep paper-fig3 --out out/fig3",
            "capsim sweep paper-fig6-rho0.9 --param params.rho --range 0.1:5.1 --steps 200 --out out/rho",
            "capsim sweep paper-fig3 --param params.rho --range 0.5:1.5 --steps 100 --param2 params.v --range2 0.2:2 --steps2 100 --transient auto --out out/map",
            "capsim sweep merge shards/* --out out/rho",
        ],
    ),
    (
        "plot",
        &[
            "capsim plot paper-fig6-rho0.9",
            "capsim plot paper-fig7-rho0.5 --engine both --out out/fig7",
        ],
    ),
    ("claims", &["capsim claims", "capsim claims --out validation/PAPER_CLAIMS.md"]),
    (
        "track",
        &[
            "capsim track",
            "capsim track table1-tracking --out out/tracking --report out/TRACKING.md",
        ],
    ),
    (
        "optimize",
        &[
            "capsim optimize",
            "capsim optimize table1-tracking --goal travel --report out/OPTIMIZE.md",
        ],
    ),
    (
        "completions",
        &[
            "capsim completions bash > ~/.local/share/bash-completion/completions/capsim",
            "capsim completions zsh > ~/.zfunc/_capsim          # with fpath+=(~/.zfunc) in ~/.zshrc",
            "capsim completions fish > ~/.config/fish/completions/capsim.fish",
        ],
    ),
    (
        "man",
        &["capsim man | man -l -", "capsim man --out target/man && man -l target/man/capsim-run.1"],
    ),
    (
        "continue",
        &[
            "capsim continue paper-fig3 --param params.rho --from 0.77 --to 0.80 --out out/cont",
            "capsim continue paper-fig3 --param params.rho --from 1.5 --to 0.95 --set model.normal_force=paper --out out/cont-paper",
        ],
    ),
    (
        "basins",
        &[
            "capsim basins paper-fig3 --grid theta_rad=-1.5:1.5:30 --grid theta_dot_rad_s=-6:6:30 --out out/basins",
        ],
    ),
];

/// The clap definition of the whole CLI (parser, completions and man pages),
/// with every subcommand's examples.
fn command() -> clap::Command {
    EXAMPLES.iter().fold(Cli::command(), |cmd, (name, lines)| {
        cmd.mut_subcommand(*name, |c| c.after_help(format!("Examples:\n  {}", lines.join("\n  "))))
    })
}

pub fn main() -> ExitCode {
    stages::start();
    // The examples are for the help text only: a request for help parses
    // again with them (adding them to every parse was a third of its time).
    let parsed = match Cli::command().try_get_matches() {
        Err(e) if error::is_help(&e) && e.kind() != clap::error::ErrorKind::DisplayVersion => {
            command().try_get_matches()
        }
        parsed => parsed,
    };
    let parsed = parsed.and_then(|m| Cli::from_arg_matches(&m));
    let code = match parsed {
        Ok(cli) => run_command(cli),
        Err(e) => error::usage_error(e),
    };
    match console::stdout_failure() {
        // The results are written (the command has ended); what it printed
        // about them was lost: said here, exit 1 unless the command failed.
        Some(e) => {
            errln!(
                "error: standard output cannot be written ({e}): what the command printed was lost"
            );
            if code == ExitCode::SUCCESS { ExitCode::FAILURE } else { code }
        }
        None => code,
    }
}

/// The parsed command run, its exit code.
fn run_command(cli: Cli) -> ExitCode {
    capsim::trace::sync::set(!cli.no_fsync);
    // The commands that write as they go or at the end, without a run
    // directory of their own (run, continue and basins install the handler
    // with it; sweep has its own): an interrupt exits 130/143 with a message.
    if matches!(
        cli.command,
        Command::Plot(_)
            | Command::Man(_)
            | Command::Validate(_)
            | Command::Track(_)
            | Command::Optimize(_)
            | Command::Claims(_)
    ) {
        interrupt::install();
    }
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
