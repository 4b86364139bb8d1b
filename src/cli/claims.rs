use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

use capsim::trace::csv::write_atomic;

#[derive(Args)]
pub struct ClaimsArgs {
    /// Where to write the Markdown (default: print it).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn claims_cmd(a: ClaimsArgs) -> Result<ExitCode, CliError> {
    let text = capsim::report::claims::claims()?;
    match a.out {
        Some(p) => {
            write_atomic(&p, text.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
