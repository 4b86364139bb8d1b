use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;

use super::stages::Stages;
use super::{CliError, interrupt};
use capsim::engine::Engine;
use capsim::model::Model;
use capsim::scene::load;
use capsim::trace::recorder::Recorder;
use capsim::trace::run_dir::Part;
use capsim::trace::{Status, Summary, csv::write_private};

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

// Which scene, with what overrides, on which engines, written where: shared
// by `run` and `plot`. (A `///` comment here would become the about text of
// both once clap builds them deferred.)
#[derive(Args)]
pub struct SceneArgs {
    /// A built-in scene name (see `capsim list`) or a path to a scene file.
    #[arg(value_parser = super::error::scene_text())]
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
    /// Print on stderr the wall time of each stage of the run (arguments,
    /// scene, output directory, solve, trace.csv's end, summary, commit),
    /// then the CPU time of the main and the trace writer's threads.
    #[arg(long)]
    pub timings: bool,
}

/// What an engine's directory holds: the run's two files and the figures
/// `capsim plot` puts beside them. A run replaces such a directory whole,
/// and refuses one that holds anything else (the user's).
const ENGINE_FILES: [&str; 2 + FIGURES.len()] = {
    let mut all = [""; 2 + FIGURES.len()];
    (all[0], all[1]) = ("trace.csv", "summary.json");
    let mut i = 0;
    while i < FIGURES.len() {
        all[2 + i] = FIGURES[i];
        i += 1;
    }
    all
};
const FIGURES: &[&str] = &capsim::report::figures::SCENE_FIGURES;

/// Most samples of a run kept in memory for the HTML page (the trace is
/// thinned evenly to this; the page's animation takes 30 frames per second
/// of robot time from it).
pub const HTML_MAX_SAMPLES: f64 = 20_000.0;

/// Most mode switches kept for the HTML page. A run with more has its
/// mode bands drawn from its kept samples instead (a switch wherever two
/// kept samples differ in mode), which the page cannot tell apart at its
/// resolution: memory flat in the run's length (1e7 periods switch 4e7
/// times).
pub const HTML_MAX_SWITCHES: usize = 40_000;

/// Sends samples to the recorder and keeps an evenly thinned copy (with the
/// last sample) for the HTML page.
struct Tee<'a, 'b> {
    rec: &'a mut Recorder<'b>,
    keep: Option<(&'a mut capsim::trace::Trace, u64)>,
    n: u64,
    last: Option<capsim::trace::Sample>,
    /// Past [`HTML_MAX_SWITCHES`]: the kept switches are the kept samples'.
    sampled_switches: bool,
}

/// Keep `s` in `t`, with the switch from the last kept sample's mode when
/// the switches are the samples'.
fn keep_sample(t: &mut capsim::trace::Trace, s: &capsim::trace::Sample, sampled_switches: bool) {
    if sampled_switches
        && let Some(prev) = t.samples.last()
        && prev.mode != s.mode
    {
        t.switches.push(capsim::trace::ModeSwitch { t_s: s.t_s, from: prev.mode, to: s.mode });
    }
    t.samples.push(*s);
}

impl capsim::trace::TraceObserver for Tee<'_, '_> {
    fn sample(&mut self, s: &capsim::trace::Sample) {
        self.rec.sample(s);
        if let Some((t, every)) = &mut self.keep {
            if self.n.is_multiple_of(*every) {
                keep_sample(t, s, self.sampled_switches);
                self.last = None;
            } else {
                self.last = Some(*s);
            }
        }
        self.n += 1;
    }
    fn switch(&mut self, s: &capsim::trace::ModeSwitch) {
        self.rec.switch(s);
        let Some((t, _)) = &mut self.keep else { return };
        if self.sampled_switches {
            return;
        }
        if t.switches.len() < HTML_MAX_SWITCHES {
            t.switches.push(*s);
            return;
        }
        // Too many: from here on, and for the samples kept so far, the
        // switches are the kept samples'.
        self.sampled_switches = true;
        let kept = std::mem::take(&mut t.samples);
        t.switches.clear();
        for k in &kept {
            keep_sample(t, k, true);
        }
    }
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

/// Run one engine into `dir` (inside the run's private directory); with
/// `keep`, also a thinned copy of the trace for the HTML page.
fn run_engine(
    model: &Model,
    engine: Engine,
    dir: &Path,
    quiet: bool,
    keep: Option<&mut capsim::trace::Trace>,
    stages: &mut Stages,
) -> Result<Summary, CliError> {
    let bar = progress_bar(model, engine, quiet);
    // The bar moves in steps of 0.1 % of the run: telling it every sample
    // cost 6 % of a 100-period run's CPU time even when it is hidden.
    let (step_ms, next) = (bar.length().unwrap_or(1).div_ceil(1000), std::cell::Cell::new(0));
    let tick = |t_s: f64| {
        let ms = (t_s * 1e3) as u64;
        if !quiet && ms >= next.get() {
            bar.set_position(ms);
            next.set(ms + step_ms);
        }
    };
    let mut rec = Recorder::create(model, dir, &tick)?;
    stages.mark(&format!("{}: trace.csv created, its writer thread started", engine.name()));
    let every = (capsim::plan::trace_rows(model, engine) / HTML_MAX_SAMPLES).ceil().max(1.0);
    let mut tee = Tee {
        rec: &mut rec,
        keep: keep.map(|t| (t, every as u64)),
        n: 0,
        last: None,
        sampled_switches: false,
    };
    let meta = engine.run_streaming(model, &mut tee).map_err(|source| CliError::Sim {
        context: format!("{} engine on scene `{}`", engine.name(), model.name()),
        source,
    })?;
    if let (Some((t, _)), last) = (tee.keep, tee.last) {
        if let Some(last) = last {
            keep_sample(t, &last, tee.sampled_switches);
        }
        let kept = std::mem::replace(t, capsim::trace::Trace::collect(model.name(), engine.name()));
        *t = kept.finish(meta.clone());
    }
    stages.mark(&format!(
        "{}: solved, samples streamed (formatted and written on the writer thread meanwhile)",
        engine.name()
    ));
    bar.finish_and_clear();
    // summary.json is written while the writer thread ends trace.csv.
    let (mut summary, closing) = rec.finish(model.name(), &meta);
    // `args_os`: an --out that is not UTF-8 is a valid path, kept as near as
    // a string can (`args` would panic on it).
    let argv: Vec<String> = std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect();
    summary.provenance = Some(capsim::trace::summary::provenance(model, &argv));
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(capsim::error::OutputError::encode("summary.json"))?;
    let written = write_private(&dir.join("summary.json"), &json);
    stages.mark(&format!("{}: summary.json written and synced", engine.name()));
    let split = closing.split();
    // trace.csv's error first: a full disk fails its writer before this file.
    let writer = closing.wait()?;
    written?;
    stages.mark(&format!("{}: trace.csv's last rows formatted, written, synced", engine.name()));
    stages.cpu(&format!("{}: trace.csv's writer thread", engine.name()), writer.cpu_s);
    stages.note(|| {
        format!(
            "{}: {} of trace.csv's {} batches formatted on the engine's thread (the writer thread behind, or the last); the writer thread stepped off the engine's processor {} times",
            engine.name(),
            split.by_engine,
            split.batches,
            writer.moves
        )
    });
    Ok(summary)
}

pub fn run(a: RunArgs) -> Result<ExitCode, CliError> {
    let mut stages = Stages::new(a.timings);
    let (quiet, a_html, a) = (a.quiet, a.html, a.scene);
    let model = load(&a.scene, &a.set)?;
    stages.mark("scene loaded and checked");
    let out = out_dir(a.out.as_deref(), model.name());
    let engines = a.engine.expand();
    let plan = capsim::plan::plan(&model, &engines, &out)?;
    if !quiet {
        for w in &plan.warnings {
            errln!("{w}");
        }
    }
    let mut parts: Vec<(&str, Part)> =
        engines.iter().map(|e| (e.name(), Part::Dir(&ENGINE_FILES))).collect();
    if a_html {
        parts.push(("report.html", Part::File));
    }
    interrupt::install();
    stages.mark("run planned, signal handler installed");
    // Checks the parts before any work; the commit checks again, under the lock.
    let unit = super::output::begin(&out, &parts)?;
    stages.mark("output directory locked, private directory made");
    let mut summaries = vec![];
    let mut traces = vec![];
    for &engine in &engines {
        let dir = unit.part(engine.name())?;
        let mut kept = capsim::trace::Trace::collect(model.name(), engine.name());
        let summary =
            run_engine(&model, engine, &dir, quiet, a_html.then_some(&mut kept), &mut stages)?;
        traces.push((engine.name(), kept, summary.clone()));
        summaries.push((engine, summary));
    }
    if a_html {
        write_html(&unit.tmp_path().join("report.html"), &model, &traces)?;
    }
    super::output::commit(unit, &parts)?;
    stages.mark("results committed (moved into place together)");
    stages.cpu("the main thread (from the start of the process)", capsim::cpu_time::thread_cpu_s());
    stages.note(|| {
        let off = if capsim::trace::sync::on() { "" } else { " (--no-fsync)" };
        format!("{} files synced before the commit{off}", capsim::trace::sync::count())
    });
    stages.print();
    let mut code = ExitCode::SUCCESS;
    if a_html && !quiet {
        outln!("wrote {}", super::console::path(&out.join("report.html")));
    }
    for (engine, summary) in &summaries {
        if !quiet {
            outln!(
                "{}\n  wrote {}",
                summary.human(),
                super::console::path(&out.join(engine.name()))
            );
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
    errln!(
        "lift-off: the normal force reached zero at t = {:.9} s; the model does not hold beyond it, the trace stops there",
        t_s.unwrap_or(f64::NAN)
    );
}

/// The HTML page of the runs (thinned traces) at `path`.
fn write_html(
    path: &Path,
    model: &Model,
    runs: &[(&str, capsim::trace::Trace, Summary)],
) -> Result<(), CliError> {
    use capsim::report::html;
    let views: Vec<html::RunView> = runs
        .iter()
        .map(|(label, trace, summary)| html::RunView { label, trace, summary })
        .collect();
    let robot = model.card();
    let page = html::RunPage {
        title: &format!("capsim run {}", model.name()),
        runs: &views,
        robot: &robot,
        figures: &[],
        tables: &[],
        back: None,
    };
    write_private(path, html::run_page(&page).as_bytes())?;
    Ok(())
}
