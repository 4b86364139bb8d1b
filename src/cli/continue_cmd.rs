//! `capsim continue`: a periodic orbit continued in one parameter, with
//! Floquet multipliers and located bifurcations.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;

use clap::Args;

use capsim::analysis::continuation::{EventKind, Problem, Settings};
use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{self, SweepSpec, linspace};
use capsim::engine::Engine;
use capsim::report::continuation as rep;
use capsim::study::StudyError;

use super::CliError;
use super::error::{num, require};

#[derive(Args)]
pub struct ContinueArgs {
    /// A built-in scene or scene file.
    #[arg(value_parser = super::error::scene_text())]
    pub scene: String,
    /// The continued scene key, e.g. params.rho.
    #[arg(long)]
    pub param: String,
    /// Start value (the orbit is the attractor reached there).
    #[arg(long, allow_negative_numbers = true, value_parser = super::error::number)]
    pub from: f64,
    /// End value.
    #[arg(long, allow_negative_numbers = true, value_parser = super::error::number)]
    pub to: f64,
    /// Forcing periods per orbit (2 continues a period-doubled orbit).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 1 to 16"))]
    pub period: usize,
    /// Forcing periods run from the scene's initial state before Newton (0: start Newton there).
    #[arg(long, default_value_t = 300, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 0 to 100000"))]
    pub transient: usize,
    /// Brute-force sweep points drawn under the branch (0: none).
    #[arg(long, default_value_t = 101, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 0 to 10000"))]
    pub sweep_steps: usize,
    /// Override a scene key, e.g. --set model.normal_force=paper (repeatable;
    /// not --param, which each point of the branch sets).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory: branch.csv, events.csv, bifurcation.svg, index.html
    /// (required).
    #[arg(long)]
    pub out: PathBuf,
}

fn validate(a: &ContinueArgs) -> Result<(), CliError> {
    use super::sweep_check::{BOUNDED, bounded};
    require(bounded(a.from), "--from", num(a.from), BOUNDED)?;
    require(bounded(a.to), "--to", num(a.to), BOUNDED)?;
    require(a.to != a.from, "--to", num(a.to), "a value other than --from's")?;
    use capsim::analysis::continuation::{MAX_PERIOD, MAX_TRANSIENT};
    require((1..=MAX_PERIOD).contains(&a.period), "--period", a.period, "1 to 16")?;
    require(a.transient <= MAX_TRANSIENT, "--transient", a.transient, "at most 100000")?;
    require(a.sweep_steps <= 10_000, "--sweep-steps", a.sweep_steps, "at most 10000")
}

pub fn continue_cmd(a: ContinueArgs) -> Result<ExitCode, CliError> {
    validate(&a)?;
    capsim::analysis::continuation::check_param(&a.param)
        .map_err(|m| CliError::usage(format!("--param {m}")))?;
    // The continuation sets it at every point: an override would be lost.
    if let Some(s) = capsim::scene::Override::first_setting(&a.set, &a.param) {
        return Err(CliError::usage(format!(
            "--set {}: --param {} sets it at every point of the branch; drop this --set",
            capsim::error::echo(s),
            a.param
        )));
    }
    let pr = Problem::new(&a.scene, &a.set, &a.param, a.period)?;
    // Both ends must be valid values of the key (exit 2 naming it otherwise).
    let label = format!("--param {}", a.param);
    capsim::analysis::continuation::check_ends(&pr, &label, [("--from", a.from), ("--to", a.to)])?;
    capsim::analysis::continuation::check_moves(&pr, a.from, a.to)?;
    pr.check_start(a.from, a.transient).map_err(StudyError::from)?;
    pr.check_end(a.to).map_err(StudyError::from)?;
    // The brute-force sweep drawn under the branch (a point too long to
    // integrate is an error row there, as it was).
    let spec = SweepSpec::new(
        &a.scene,
        &a.set,
        &a.param,
        linspace(a.from, a.to, a.sweep_steps),
        Engine::Ode,
        SectionSettings::default(),
    )?;
    let cores = rayon::current_num_threads();
    let all: Vec<usize> = (0..a.sweep_steps).collect();
    let seconds = pr.estimate_seconds(a.from, a.to, a.transient)
        + spec.estimate_seconds(&all, cores).unwrap_or(0.0);
    let what = match a.sweep_steps {
        0 => "the branch".to_string(),
        n => format!("the branch, then the sweep's {n} points on {cores} threads"),
    };
    let factor = capsim::analysis::continuation::ESTIMATE_FACTOR;
    if let Some(note) = capsim::plan::study_note_within(seconds, &what, factor) {
        errln!("{note}");
    }
    let unit = super::output::begin(&a.out, &super::output::file_parts(&rep::FILES))?;
    let settings = Settings { transient: a.transient, ..Settings::for_range(a.from, a.to) };
    let branch =
        pr.continue_branch(a.from, a.to, &settings).map_err(|e| match StudyError::from(e) {
            // A scene the range makes invalid stays bad input (exit 2).
            StudyError::Numerics(m) => StudyError::Numerics(format!("continuation failed: {m}")),
            other => other,
        })?;
    let pts = sweep::run(&spec, 0..a.sweep_steps, 0, &AtomicBool::new(false), &|| {});
    let dots: Vec<(f64, f64)> = pts
        .iter()
        .flat_map(|p| p.section.points.iter().map(move |q| (p.value, q.theta_rad)))
        .collect();
    let files = rep::files(&a.scene, &branch, &dots)?;
    super::output::write_and_commit(unit, &files)?;
    for e in &branch.events {
        outln!(
            "{} at {} = {:.9} ({} {:.1e}): {}",
            e.kind.as_str(),
            a.param,
            e.value,
            // Folds (and the turning point a doubled branch grows from) are fitted.
            if e.kind == EventKind::Fold || e.doubled_from.is_some() {
                "fit to"
            } else {
                "bracket"
            },
            e.bracket,
            e.detail()
        );
    }
    if let Some(why) = &branch.stopped {
        errln!("continuation stopped early: {why}");
    } else if let Some(note) = rep::turned_back(&branch, &a.param, a.to, ["--from", "--to"]) {
        errln!("{note}");
    }
    outln!(
        "{} branch points, {} events -> {}",
        branch.points.len(),
        branch.events.len(),
        super::console::path(&a.out)
    );
    Ok(ExitCode::SUCCESS)
}
