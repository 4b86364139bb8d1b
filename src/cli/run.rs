use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

use capsim::engine::Engine;

use capsim::scene::load;
use capsim::trace::{Status, Summary, csv::write_run};

/// `--engine`: one engine, or both on the same scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EngineChoice {
    Ode,
    Rapier,
    Both,
}

impl EngineChoice {
    pub fn expand(self) -> Vec<Engine> {
        match self {
            EngineChoice::Ode => vec![Engine::Ode],
            EngineChoice::Rapier => vec![Engine::Rapier],
            EngineChoice::Both => vec![Engine::Ode, Engine::Rapier],
        }
    }
}

/// Which scene, with what overrides, on which engines, written where: shared
/// by `run` and `plot`.
#[derive(Args)]
pub struct SceneArgs {
    /// A built-in scene name (see `capsim list`) or a path to a scene file.
    pub scene: String,
    /// Output directory (default: out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scene key, e.g. --set params.rho=1.5 (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    #[arg(long, value_enum, default_value = "ode")]
    pub engine: EngineChoice,
}

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Also write DIR/report.html: one self-contained page with the robot's
    /// animation, synchronised plots, the summary and the parameters.
    #[arg(long)]
    pub html: bool,
}

pub fn run(a: RunArgs) -> Result<ExitCode, CliError> {
    let (quiet, html, a) = (a.quiet, a.html, a.scene);
    let model = load(&a.scene, &a.set)?;
    let out = a.out.unwrap_or_else(|| PathBuf::from("out").join(model.name()));
    let mut code = ExitCode::SUCCESS;
    let engines = a.engine.expand();
    let mut for_html = vec![];
    for engine in engines {
        let trace = engine.run(&model).map_err(|source| CliError::Sim {
            context: format!("{} engine on scene `{}`", engine.name(), model.name()),
            source,
        })?;
        let summary = Summary::of(&trace);
        let dir = out.join(engine.name());
        write_run(&dir, &trace, &summary)?;
        if !quiet {
            println!("{}\n  wrote {}", summary.human(), dir.display());
        }
        if trace.status == Status::Liftoff {
            eprintln!(
                "lift-off: the normal force reached zero at t = {:.9} s; the model does not hold beyond it, the trace stops there",
                trace.liftoff_t_s.unwrap_or(f64::NAN)
            );
            code = ExitCode::from(super::EXIT_LIFTOFF);
        }
        if html {
            for_html.push((engine.name(), trace, summary));
        }
    }
    if html {
        write_html(&out, &model, &for_html, quiet)?;
    }
    Ok(code)
}

/// `DIR/report.html` from the runs the engines returned.
fn write_html(
    out: &std::path::Path,
    model: &capsim::model::Model,
    runs: &[(&str, capsim::trace::Trace, Summary)],
    quiet: bool,
) -> Result<(), CliError> {
    use capsim::report::html;
    let views: Vec<html::RunView> = runs
        .iter()
        .map(|(label, trace, summary)| html::RunView { label, trace, summary })
        .collect();
    let robot = html::Robot::of(model);
    let page = html::RunPage {
        title: &format!("capsim run {}", model.name()),
        runs: &views,
        robot: &robot,
        figures: &[],
        tables: &[],
        back: None,
    };
    let path = out.join("report.html");
    capsim::trace::csv::write_atomic(&path, html::run_page(&page).as_bytes())?;
    if !quiet {
        println!("wrote {}", path.display());
    }
    Ok(())
}
