use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;

use super::{CliError, interrupt};
use capsim::engine::Engine;
use capsim::model::Model;
use capsim::scene::load;
use capsim::trace::recorder::Recorder;
use capsim::trace::run_dir::RunDir;
use capsim::trace::{Status, Summary, csv::write_atomic};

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

/// A progress bar over simulated time, drawn only on a terminal.
fn progress_bar(model: &Model, engine: Engine, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let total_ms = (model.duration_s() * 1e3).max(1.0) as u64;
    let bar = indicatif::ProgressBar::new(total_ms);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{} {{bar:40}} {{percent}}% of simulated time  {{elapsed}} < {{eta}}",
            engine.name()
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// What `summary.json` records about how it was made.
fn provenance(model: &Model) -> serde_json::Value {
    serde_json::json!({
        "capsim_version": env!("CARGO_PKG_VERSION"),
        "command_line": std::env::args().collect::<Vec<_>>(),
        "resolved": model.resolved(),
    })
}

/// Run one engine into `dir` (inside the run's private directory).
fn run_engine(model: &Model, engine: Engine, dir: &Path, quiet: bool) -> Result<Summary, CliError> {
    let bar = progress_bar(model, engine, quiet);
    let tick = |t_s: f64| bar.set_position((t_s * 1e3) as u64);
    let mut rec = Recorder::create(model, dir, &tick)?;
    let meta = engine.run_streaming(model, &mut rec).map_err(|source| CliError::Sim {
        context: format!("{} engine on scene `{}`", engine.name(), model.name()),
        source,
    })?;
    bar.finish_and_clear();
    let mut summary = rec.finish(model.name(), &meta)?;
    summary.provenance = Some(provenance(model));
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(capsim::error::OutputError::encode("summary.json"))?;
    write_atomic(&dir.join("summary.json"), &json)?;
    Ok(summary)
}

pub fn run(a: RunArgs) -> Result<ExitCode, CliError> {
    let (quiet, a) = (a.quiet, a.scene);
    let model = load(&a.scene, &a.set)?;
    let out = out_dir(a.out.as_deref(), model.name());
    let engines = a.engine.expand();
    let plan = capsim::plan::plan(&model, &engines, &out)?;
    if !quiet {
        for w in &plan.warnings {
            eprintln!("{w}");
        }
    }
    interrupt::install();
    let unit = RunDir::begin(&out)?;
    interrupt::remove_on_signal(unit.tmp_path().to_path_buf());
    let mut summaries = vec![];
    for &engine in &engines {
        let dir = unit.part(engine.name())?;
        summaries.push((engine, run_engine(&model, engine, &dir, quiet)?));
    }
    let names: Vec<&str> = engines.iter().map(|e| e.name()).collect();
    {
        let mut held = interrupt::hold();
        let tmp = unit.tmp_path().to_path_buf();
        unit.commit(&names)?;
        held.retain(|p| *p != tmp);
    }
    let mut code = ExitCode::SUCCESS;
    for (engine, summary) in &summaries {
        if !quiet {
            println!("{}\n  wrote {}", summary.human(), out.join(engine.name()).display());
        }
        if summary.status == Status::Liftoff {
            warn_liftoff(summary.liftoff_t_s);
            code = ExitCode::from(super::EXIT_LIFTOFF);
        }
    }
    Ok(code)
}

/// `--out`, or `out/<scene name>` (the name is checked to be a safe single
/// path component when the scene is compiled).
pub fn out_dir(out: Option<&Path>, scene_name: &str) -> PathBuf {
    out.map_or_else(|| PathBuf::from("out").join(scene_name), |p| p.to_path_buf())
}

/// The lift-off message on stderr (exit status 3 follows).
pub fn warn_liftoff(t_s: Option<f64>) {
    eprintln!(
        "lift-off: the normal force reached zero at t = {:.9} s; the model does not hold beyond it, the trace stops there",
        t_s.unwrap_or(f64::NAN)
    );
}
