use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;
use capsim::study::tracking::{check_tracking_model, tracking};

#[derive(Args)]
pub struct TrackArgs {
    /// Tracking scenes (default: table1-tracking pdc-tracking).
    #[arg(value_parser = super::error::scene_text())]
    pub scenes: Vec<String>,
    /// Override a key of every scene, e.g. --set params.mu=0.02 (repeatable;
    /// not model.normal_force: each scene runs with rigid and with paper).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Plots and track.json (default: out/tracking).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the Markdown report here (e.g. validation/TRACKING.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

/// The default tracking scenes: the paper's system and the PDC system.
/// A scene named twice is refused: its rows would repeat in every table.
pub fn default_tracking_scenes(scenes: &[String]) -> Result<Vec<String>, CliError> {
    if let Some((i, s)) = scenes.iter().enumerate().find(|(i, s)| scenes[..*i].contains(s)) {
        return Err(CliError::usage(format!(
            "scene `{s}` is given twice (as scene {} and {}): give each scene once",
            scenes.iter().position(|x| x == s).map_or(0, |p| p + 1),
            i + 1
        )));
    }
    Ok(if scenes.is_empty() {
        vec!["table1-tracking".to_string(), "pdc-tracking".to_string()]
    } else {
        scenes.to_vec()
    })
}

pub fn track_cmd(a: TrackArgs) -> Result<ExitCode, CliError> {
    // Each scene runs with both normal-force variants: an override of it
    // was lost (the later setting below won).
    if let Some(s) = capsim::scene::Override::first_setting(&a.set, "model.normal_force") {
        return Err(CliError::usage(format!(
            "--set {}: track runs each scene with model.normal_force = rigid and = paper; drop \
             this --set",
            capsim::error::echo(s)
        )));
    }
    let mut models = vec![];
    for scene in default_tracking_scenes(&a.scenes)? {
        for nf in ["rigid", "paper"] {
            let mut sets = a.set.clone();
            sets.push(format!("model.normal_force={nf}"));
            let m = capsim::scene::load(&scene, &sets)?;
            check_tracking_model(&m)?;
            models.push(m);
        }
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/tracking"));
    let _made =
        a.report.as_deref().map(|p| super::output::check_file("--report", p)).transpose()?;
    let _out = super::output::prepare("--out", &out)?;
    let cases: Vec<_> = models.iter().map(|m| (m.name(), m.normal_force())).collect();
    let names = capsim::report::tracking::file_names(&cases);
    capsim::trace::csv::check_places(&out, names.iter().map(String::as_str))?;
    // The report is not one of --out's files (it overwrote track.json), nor
    // --out itself (found after the whole study).
    if let Some(report) = a.report.as_deref() {
        let places: Vec<&str> = names.iter().map(String::as_str).collect();
        super::output::check_report_outside(report, &out, &places)?;
    }
    if let Some(note) = capsim::plan::runs_note(
        &models,
        &[capsim::engine::Engine::Ode, capsim::engine::Engine::Rapier],
    ) {
        errln!("{note}");
    }
    let study = tracking(&models)?;
    super::output::write_files(&out, &capsim::report::tracking::files(&study)?)?;
    let md = capsim::report::tracking::markdown(&study);
    super::output::print_or_write(a.report.as_deref(), &md)?;
    // As `run` does: the results are written, and the exit status says
    // that some of them stop short.
    let lifted = study.liftoffs();
    for (scene, nf, engine, t) in &lifted {
        errln!(
            "lift-off: `{scene}` ({}, {} engine): the normal force reached zero at t = {t:.9} s; the model does not hold beyond it, the run stops there",
            nf.name(),
            engine.name()
        );
    }
    Ok(if lifted.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(super::EXIT_LIFTOFF) })
}
