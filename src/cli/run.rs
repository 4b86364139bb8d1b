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
}

pub fn run(a: RunArgs) -> Result<ExitCode, CliError> {
    let (quiet, a) = (a.quiet, a.scene);
    let model = load(&a.scene, &a.set)?;
    let out = out_dir(a.out.as_deref(), model.name());
    let mut code = ExitCode::SUCCESS;
    let engines = a.engine.expand();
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
            warn_liftoff(trace.liftoff_t_s);
            code = ExitCode::from(super::EXIT_LIFTOFF);
        }
    }
    Ok(code)
}

/// `--out`, or `out/<scene name>` (the name is checked to be a safe single
/// path component when the scene is compiled).
pub fn out_dir(out: Option<&std::path::Path>, scene_name: &str) -> PathBuf {
    out.map_or_else(|| PathBuf::from("out").join(scene_name), |p| p.to_path_buf())
}

/// The lift-off message on stderr (exit status 3 follows).
pub fn warn_liftoff(t_s: Option<f64>) {
    eprintln!(
        "lift-off: the normal force reached zero at t = {:.9} s; the model does not hold beyond it, the trace stops there",
        t_s.unwrap_or(f64::NAN)
    );
}
