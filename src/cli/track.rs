use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

use capsim::trace::csv::write_atomic;

#[derive(Args)]
pub struct TrackArgs {
    /// Tracking scenes (default: table1-tracking pdc-tracking).
    pub scenes: Vec<String>,
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Plots and track.json (default: out/tracking).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the Markdown report here (e.g. validation/TRACKING.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

pub fn track_cmd(a: TrackArgs) -> Result<ExitCode, CliError> {
    let scenes = if a.scenes.is_empty() {
        vec!["table1-tracking".to_string(), "pdc-tracking".to_string()]
    } else {
        a.scenes.clone()
    };
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/tracking"));
    let md = capsim::report::tracking::tracking_report(&scenes, &a.set, &out)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    match &a.report {
        Some(p) => {
            write_atomic(p, md.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{md}"),
    }
    Ok(ExitCode::SUCCESS)
}
