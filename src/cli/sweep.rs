use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Subcommand};

use capsim::analysis::locate::{Feature, locate};
use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{self, SweepSpec, linspace};
use capsim::engine::Engine;
use capsim::error::OutputError;

use super::CliError;
use capsim::trace::csv::write_atomic;

#[derive(Subcommand)]
pub enum SweepCommand {
    /// Join the sweep.csv/poincare.csv of shards into one sweep.
    Merge {
        /// Shard output directories.
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// A built-in scene or scene file (its [sweep] table gives the defaults).
    pub scene: Option<String>,
    /// The swept scene key, e.g. params.rho.
    #[arg(long)]
    pub param: Option<String>,
    /// FROM:TO, inclusive.
    #[arg(long)]
    pub range: Option<String>,
    /// Number of values.
    #[arg(long)]
    pub steps: Option<usize>,
    #[arg(long, value_enum, default_value = "ode")]
    pub engine: Engine,
    /// Forcing periods dropped before recording.
    #[arg(long, default_value_t = 100)]
    pub transient: usize,
    /// Forcing periods recorded on the section.
    #[arg(long, default_value_t = 50)]
    pub record: usize,
    /// Section points closer than this (dimensionless) are the same point
    /// (default 1e-6 for the ODE, 1e-4 for rapier).
    #[arg(long)]
    pub period_tol: Option<f64>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only slice I of N (0-based), e.g. 3/10, for job arrays.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Bisect between neighbours where this changes, to 1e-4 in the parameter.
    #[arg(long, value_enum)]
    pub locate: Vec<Feature>,
}

fn parse_range(s: &str) -> Result<(f64, f64), CliError> {
    let usage = |m: String| CliError::usage(format!("--range {s}: {m}"));
    let (a, b) = s.split_once(':').ok_or_else(|| usage("takes FROM:TO, e.g. 0.1:5.1".into()))?;
    let num = |v: &str| -> Result<f64, CliError> {
        v.trim().parse::<f64>().map_err(|_| usage(format!("`{v}` is not a number")))
    };
    let (a, b) = (num(a)?, num(b)?);
    if !(a.is_finite() && b.is_finite()) {
        return Err(usage("FROM and TO must be finite".into()));
    }
    Ok((a, b))
}

fn parse_shard(s: &str, n_values: usize) -> Result<std::ops::Range<usize>, CliError> {
    let usage = |m: &str| CliError::usage(format!("--shard {s}: {m}"));
    let (i, n) = s.split_once('/').ok_or_else(|| usage("takes I/N, e.g. 0/10"))?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| usage("I must be a whole number >= 0"))?,
        n.trim().parse().map_err(|_| usage("N must be a whole number >= 1"))?,
    );
    if n == 0 || i >= n {
        return Err(usage("need 0 <= I < N"));
    }
    Ok(i * n_values / n..(i + 1) * n_values / n)
}

pub fn sweep_cmd(a: SweepArgs) -> Result<ExitCode, CliError> {
    if let Some(SweepCommand::Merge { dirs, out }) = a.command {
        capsim::report::sweep::merge_shards(&dirs, &out)
            .map_err(|e| CliError::Failed(e.to_string()))?;
        println!("merged {} shards -> {}", dirs.len(), out.display());
        return Ok(ExitCode::SUCCESS);
    }
    let scene =
        a.scene.clone().ok_or_else(|| CliError::usage("give a scene (or `sweep merge`)"))?;
    let base = capsim::scene::load(&scene, &a.set)?;
    let defaults = base.sweep();
    let param = a
        .param
        .clone()
        .or(defaults.as_ref().map(|d| d.param.clone()))
        .ok_or_else(|| CliError::usage("give --param (the scene has no [sweep] table)"))?;
    let (from, to) = match &a.range {
        Some(r) => parse_range(r)?,
        None => defaults
            .as_ref()
            .map(|d| (d.from, d.to))
            .ok_or_else(|| CliError::usage("give --range FROM:TO"))?,
    };
    let steps = a
        .steps
        .or(defaults.as_ref().map(|d| d.steps))
        .ok_or_else(|| CliError::usage("give --steps"))?;
    let settings = SectionSettings {
        transient_periods: a.transient,
        record_periods: a.record,
        period_tol: a.period_tol.unwrap_or(if a.engine == Engine::Ode { 1e-6 } else { 1e-4 }),
        ..SectionSettings::default()
    };
    let spec =
        SweepSpec::new(&scene, &a.set, &param, linspace(from, to, steps), a.engine, settings)?;
    let indices = match &a.shard {
        Some(s) => parse_shard(s, steps)?,
        None => 0..steps,
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{}", base.name())));

    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::Relaxed));
    }
    let bar = indicatif::ProgressBar::new(indices.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points  {elapsed} < {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let n_wanted = indices.len();
    let points = sweep::run(&spec, indices, a.threads, &cancel, &|| bar.inc(1));
    bar.finish_and_clear();
    let interrupted = cancel.load(Ordering::Relaxed);

    std::fs::create_dir_all(&out)
        .map_err(|source| OutputError::Io { path: out.clone(), source })?;
    write_atomic(
        &out.join("sweep.csv"),
        &sweep::sweep_csv(&points, &param).map_err(OutputError::encode("sweep.csv"))?,
    )?;
    write_atomic(
        &out.join("poincare.csv"),
        &sweep::poincare_csv(&points).map_err(OutputError::encode("poincare.csv"))?,
    )?;
    if interrupted {
        eprintln!(
            "interrupted: {} of {n_wanted} points written to {}",
            points.len(),
            out.display()
        );
        return Ok(ExitCode::from(130));
    }
    capsim::report::sweep::sweep_plots(&out, &points, &param)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let ok = points.iter().filter(|p| p.section.outcome.label() == "ok").count();
    println!("{} points ({ok} ok) -> {}", points.len(), out.display());

    if !a.locate.is_empty() {
        let mut w = csv::Writer::from_writer(vec![]);
        let enc = |e: csv::Error| OutputError::encode("located.csv")(e);
        w.write_record(["feature", "value", "lo", "hi", "from", "to", "evaluations"])
            .map_err(enc)?;
        for f in &a.locate {
            for l in locate(&spec, &points, *f, 1e-4) {
                println!(
                    "{:?}: {param} = {:.5} ({} -> {}), bracket [{:.6}, {:.6}]",
                    l.feature, l.value, l.from, l.to, l.lo, l.hi
                );
                w.write_record([
                    format!("{:?}", l.feature),
                    l.value.to_string(),
                    l.lo.to_string(),
                    l.hi.to_string(),
                    l.from,
                    l.to,
                    l.evaluations.to_string(),
                ])
                .map_err(enc)?;
            }
        }
        write_atomic(
            &out.join("located.csv"),
            &w.into_inner().map_err(OutputError::encode("located.csv"))?,
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
