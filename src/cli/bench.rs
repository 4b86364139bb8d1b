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
    /// Repeats per measurement, the median reported: 1 to 1000 (default 11);
    /// bench rapier and map take 1 to 5 (default 5), sweep 1 to 3 (default
    /// 3), run 5 to 1000; `all` uses the nearest of those for each.
    #[arg(long, allow_negative_numbers = true)]
    pub repeats: Option<String>,
    /// Grid size of `bench map` (N x N points, 2 to 1000; default 100).
    #[arg(long, allow_negative_numbers = true)]
    pub size: Option<String>,
    /// Recorded periods per point of `bench map` (1 to 1000; default 20).
    #[arg(long, allow_negative_numbers = true)]
    pub record: Option<String>,
    /// Scene overrides for the measured scene of `bench ode` and `bench
    /// rapier` (e.g. engine.dt_s=1e-3); sweep, map and run measure fixed problems.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

/// The repeats a bench takes (what `--repeats` may be for it alone).
fn repeats_range(what: What) -> (usize, usize) {
    match what {
        What::Rapier | What::Map => (1, 5),
        What::Sweep => (1, 3),
        What::Run => (5, 1000),
        What::Ode | What::All => (1, 1000),
    }
}

pub fn bench(a: BenchArgs) -> Result<ExitCode, CliError> {
    let repeats = count("--repeats", a.repeats.as_deref().unwrap_or("11"), 1, 1000)?;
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
    // One bench named: its own range, refused outside it (`all` takes each
    // bench's nearest count, as `--help` says).
    if a.what != What::All
        && a.repeats.is_some()
        && let (lo, hi) = repeats_range(a.what)
        && !(lo..=hi).contains(&repeats)
    {
        return Err(CliError::usage(format!(
            "--repeats {repeats}: bench {} takes {lo} to {hi}",
            a.what.to_possible_value().map_or("?".into(), |v| v.get_name().to_string())
        )));
    }
    let n = |what| {
        let (lo, hi) = repeats_range(what);
        repeats.clamp(lo, hi)
    };
    if matches!(a.what, What::Sweep | What::Map | What::Run) && !a.set.is_empty() {
        return Err(CliError::usage(format!(
            "--set {}: only bench ode and bench rapier take overrides (sweep, map and run \
             measure fixed problems)",
            a.set[0]
        )));
    }
    if matches!(a.what, What::Ode | What::All) {
        super::console::out_bytes(capsim::bench::ode_solver(n(What::Ode), &a.set)?.as_bytes());
    }
    if matches!(a.what, What::Rapier | What::All) {
        super::console::out_bytes(capsim::bench::rapier_steps(n(What::Rapier), &a.set)?.as_bytes());
    }
    if matches!(a.what, What::Sweep | What::All) {
        super::console::out_bytes(capsim::bench::sweep(n(What::Sweep), 4)?.as_bytes());
    }
    if matches!(a.what, What::Run | What::All) {
        super::console::out_bytes(super::bench_run::process_vs_solve(n(What::Run))?.as_bytes());
    }
    if matches!(a.what, What::Map) {
        super::console::out_bytes(capsim::bench::map(n(What::Map), size, record)?.as_bytes());
    }
    Ok(ExitCode::SUCCESS)
}
