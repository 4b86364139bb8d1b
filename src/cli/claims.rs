use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;
use capsim::study::claims::{ClaimsInputs, claims};
use capsim::trace::csv::write_atomic;

#[derive(Args)]
pub struct ClaimsArgs {
    /// Where to write the Markdown (default: print it).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn claims_cmd(a: ClaimsArgs) -> Result<ExitCode, CliError> {
    let inputs = ClaimsInputs::load()?;
    let study = claims(&inputs)?;
    let text = capsim::report::claims::markdown(&study);
    match a.out {
        Some(p) => {
            write_atomic(&p, text.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
