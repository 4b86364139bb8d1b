use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

use capsim::trace::csv::write_atomic;

#[derive(Args)]
pub struct OptimizeArgs {
    /// Tracking scenes (default: table1-tracking pdc-tracking, each given the
    /// profile best suited to it).
    pub scenes: Vec<String>,
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Bound on |T|, N m (default: the paper's PDC maximum, 0.5037).
    #[arg(long, default_value_t = 0.5037)]
    pub torque_limit_nm: f64,
    #[arg(long, value_enum, default_value = "travel-per-energy")]
    pub goal: capsim::analysis::optimize::Goal,
    /// With --goal travel: the bound on ∫|Tθ̇| dt per cycle, J (default: the
    /// paper's 0.5525 J over five cycles).
    #[arg(long, default_value_t = 0.5525 / 5.0)]
    pub energy_limit_j: f64,
    /// Nelder–Mead iterations.
    #[arg(long, default_value_t = 300)]
    pub iters: u64,
    /// Write the Markdown report here (e.g. validation/OPTIMIZE.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

pub fn optimize_cmd(a: OptimizeArgs) -> Result<ExitCode, CliError> {
    let scenes = if a.scenes.is_empty() {
        vec!["table1-tracking".to_string(), "pdc-tracking".to_string()]
    } else {
        a.scenes.clone()
    };
    let s = capsim::report::optimize::optimize_report(
        &scenes,
        &a.set,
        a.torque_limit_nm,
        a.goal,
        a.energy_limit_j,
        a.iters,
    )
    .map_err(|e| CliError::Failed(e.to_string()))?;
    match &a.report {
        Some(p) => {
            write_atomic(p, s.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{s}"),
    }
    Ok(ExitCode::SUCCESS)
}
