use std::process::ExitCode;

use clap::Args;

#[derive(Args)]
pub struct BenchArgs {
    /// Repeats per measurement (the median is reported).
    #[arg(long, default_value_t = 21)]
    pub repeats: usize,
}

pub fn bench(a: BenchArgs) -> anyhow::Result<ExitCode> {
    let report = capsim::bench::ode_solver(a.repeats)?;
    println!("{report}");
    Ok(ExitCode::SUCCESS)
}
