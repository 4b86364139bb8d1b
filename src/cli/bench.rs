use super::CliError;
use super::sweep_check::count;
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
    /// A 100 x 100 (rho, v) regime map: --transient auto against a fixed transient.
    Map,
    /// A whole `capsim run` process (100 periods, trace.csv written) against the solve inside it.
    Run,
    All,
}

#[derive(Args)]
pub struct BenchArgs {
    #[arg(value_enum, default_value = "all")]
    pub what: What,
    /// Repeats per measurement (the median is reported; 1 to 1000; at most 5
    /// for rapier and map, 3 for sweep, at least 5 for run).
    #[arg(long, default_value = "11")]
    pub repeats: String,
    /// Grid size of `bench map` (N x N points, 2 to 1000; default 100).
    #[arg(long)]
    pub size: Option<String>,
    /// Recorded periods per point of `bench map` (1 to 1000; default 20).
    #[arg(long)]
    pub record: Option<String>,
    /// Scene overrides for the measured scene of `bench ode` and `bench
    /// rapier` (e.g. engine.dt_s=1e-3); sweep, map and run measure fixed problems.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn bench(a: BenchArgs) -> Result<ExitCode, CliError> {
    let repeats = count("--repeats", &a.repeats, 1, 1000)?;
    let size = count("--size", a.size.as_deref().unwrap_or("100"), 2, 1000)?;
    let record = count("--record", a.record.as_deref().unwrap_or("20"), 1, 1000)?;
    if a.what != What::Map
        && let Some(flag) = [("--size", &a.size), ("--record", &a.record)]
            .iter()
            .find_map(|(f, v)| v.as_ref().map(|_| f))
    {
        return Err(CliError::usage(format!(
            "{flag} sets the grid of `bench map` only; the other benches measure fixed problems"
        )));
    }
    if matches!(a.what, What::Sweep | What::Map | What::Run) && !a.set.is_empty() {
        return Err(CliError::usage(format!(
            "--set {}: only bench ode and bench rapier take overrides (sweep, map and run \
             measure fixed problems)",
            a.set[0]
        )));
    }
    if matches!(a.what, What::Ode | What::All) {
        print!("{}", capsim::bench::ode_solver(repeats, &a.set)?);
    }
    if matches!(a.what, What::Rapier | What::All) {
        print!("{}", capsim::bench::rapier_steps(repeats.min(5), &a.set)?);
    }
    if matches!(a.what, What::Sweep | What::All) {
        print!("{}", capsim::bench::sweep(repeats.min(3), 4)?);
    }
    if matches!(a.what, What::Run | What::All) {
        print!("{}", super::bench_run::process_vs_solve(repeats.max(5))?);
    }
    if matches!(a.what, What::Map) {
        print!("{}", capsim::bench::map(repeats.min(5), size, record)?);
    }
    Ok(ExitCode::SUCCESS)
}
