use super::CliError;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum What {
    /// The ODE solver alone (no I/O), 100 periods at rtol 1e-10.
    Ode,
    /// Rapier steps per second at the default engine settings.
    Rapier,
    /// A 1000-point ODE sweep (and rapier points/s).
    Sweep,
    All,
}

#[derive(Args)]
pub struct BenchArgs {
    #[arg(value_enum, default_value = "all")]
    pub what: What,
    /// Repeats per measurement (the median is reported).
    #[arg(long, default_value_t = 11)]
    pub repeats: usize,
    /// Scene overrides for the measured scene (e.g. engine.dt_s=1e-3).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn bench(a: BenchArgs) -> Result<ExitCode, CliError> {
    if matches!(a.what, What::Ode | What::All) {
        print!(
            "{}",
            capsim::bench::ode_solver(a.repeats).map_err(|e| CliError::Failed(e.to_string()))?
        );
    }
    if matches!(a.what, What::Rapier | What::All) {
        print!(
            "{}",
            capsim::bench::rapier_steps(a.repeats.min(5), &a.set)
                .map_err(|e| CliError::Failed(e.to_string()))?
        );
    }
    if matches!(a.what, What::Sweep | What::All) {
        print!(
            "{}",
            capsim::bench::sweep(a.repeats.min(3), 4)
                .map_err(|e| CliError::Failed(e.to_string()))?
        );
    }
    Ok(ExitCode::SUCCESS)
}
