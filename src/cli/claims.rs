use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;
use capsim::study::claims::{ClaimsInputs, claims};

#[derive(Args)]
pub struct ClaimsArgs {
    /// Where to write the Markdown (default: print it).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn claims_cmd(a: ClaimsArgs) -> Result<ExitCode, CliError> {
    let _made = a.out.as_deref().map(|p| super::output::check_file("--out", p)).transpose()?;
    let inputs = ClaimsInputs::load()?;
    let study = claims(&inputs)?;
    let text = capsim::report::claims::markdown(&study);
    super::output::print_or_write(a.out.as_deref(), &text)?;
    Ok(ExitCode::SUCCESS)
}
