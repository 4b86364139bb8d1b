use super::CliError;
use std::process::ExitCode;

use capsim::scene::{catalog, load};

pub fn list() -> Result<ExitCode, CliError> {
    for (name, _) in catalog::BUILTIN {
        let model = load(name, &[])?;
        outln!("{name:<22} {}", model.description());
    }
    Ok(ExitCode::SUCCESS)
}
