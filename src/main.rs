use std::process::ExitCode;

fn main() -> ExitCode {
    capsim_cli::main()
}

#[path = "cli/mod.rs"]
mod capsim_cli;
