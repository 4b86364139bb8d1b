use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use clap::{Args, Subcommand};

use capsim::analysis::locate::{Feature, locate_until};
use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{self, Manifest, SweepPoint, SweepSpec, linspace};
use capsim::analysis::sweep_read::CheckedPoints;
use capsim::analysis::sweep_store::{
    Staging, check_earlier, manifest_grid, partial_path, read_manifest,
};
use capsim::analysis::sweep_stream::{SectionDots, SweepWriter, Written};
use capsim::engine::Engine;
use capsim::error::OutputError;
use capsim::report::sweep::{MapCells, SweepOutput, bifurcation_stride};

use super::CliError;
use super::sweep_check as check;
use capsim::trace::csv::write_atomic;

#[derive(Subcommand)]
pub enum SweepCommand {
    /// Join the shards of one sweep (checked by their manifest.json) into one.
    // Its examples sit here, not in `EXAMPLES`: `sweep`'s subcommands exist
    // only once its deferred arguments are built.
    #[command(after_help = "Examples:\n  capsim sweep merge shards/* --out sweep-rho")]
    Merge {
        /// Shard output directories.
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Merge even when shards are missing or incomplete (the gaps are reported).
        #[arg(long)]
        allow_gaps: bool,
    },
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// A built-in scene or scene file (its [sweep] table gives the defaults).
    #[arg(value_parser = super::error::scene_text())]
    pub scene: Option<String>,
    /// The swept scene key, e.g. params.rho.
    #[arg(long)]
    pub param: Option<String>,
    /// FROM:TO, inclusive (a negative FROM works too: --range -1:1).
    #[arg(long, allow_hyphen_values = true)]
    pub range: Option<String>,
    /// Number of values (1 to 1000000).
    #[arg(long, allow_hyphen_values = true)]
    pub steps: Option<String>,
    /// The second key of a regime map (writes map.csv and heat maps).
    #[arg(long, requires_all = ["range2", "steps2"])]
    pub param2: Option<String>,
    /// FROM:TO of the second key, inclusive.
    #[arg(long, allow_hyphen_values = true, requires = "param2")]
    pub range2: Option<String>,
    /// Number of values of the second key.
    #[arg(long, allow_hyphen_values = true, requires = "param2")]
    pub steps2: Option<String>,
    #[arg(long, value_enum, default_value = "ode")]
    pub engine: Engine,
    /// Forcing periods dropped before recording (0 to 1000000), or `auto`
    /// (until the section points settle on a cycle, at most 1000 periods) or
    /// `auto:CAP`.
    #[arg(long, default_value = "100", allow_hyphen_values = true)]
    pub transient: String,
    /// Forcing periods recorded after the transient (1 to 100000): K periods
    /// give K+1 section points.
    #[arg(long, default_value = "50", allow_hyphen_values = true)]
    pub record: String,
    /// Section points closer than this (dimensionless) are the same point
    /// (default 1e-6 for the ODE, 1e-4 for rapier).
    #[arg(long, allow_hyphen_values = true)]
    pub period_tol: Option<String>,
    /// Worker threads (0 = all cores, at most 1024).
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub threads: String,
    /// Override a scene key, e.g. --set params.h=1.5 (repeatable; not the
    /// swept keys, which each point sets).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory (default: out/sweep-NAME, NAME the scene's name).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only slice I of N (0-based), e.g. 3/10, for job arrays.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Continue the sweep in --out: compute only the points it is missing.
    #[arg(long)]
    pub resume: bool,
    /// Bisect between neighbours where this changes, to 1e-4 in the parameter.
    #[arg(long, value_enum)]
    pub locate: Vec<Feature>,
}

/// A sweep with every number checked.
struct Plan {
    spec: SweepSpec,
    manifest: Manifest,
    indices: std::ops::Range<usize>,
    threads: usize,
    out: PathBuf,
}

fn axis(
    flag: (&str, &str),
    range: Option<&String>,
    steps: Option<&String>,
    default: Option<((f64, f64), usize)>,
) -> Result<((f64, f64), usize), CliError> {
    let r = match range {
        Some(r) => check::range(flag.0, r)?,
        None => default
            .map(|d| d.0)
            .ok_or_else(|| CliError::usage(format!("give {} FROM:TO", flag.0)))?,
    };
    let n = match steps {
        Some(s) => check::count(flag.1, s, 1, check::MAX_STEPS)?,
        None => {
            let n =
                default.map(|d| d.1).ok_or_else(|| CliError::usage(format!("give {}", flag.1)))?;
            check::count(flag.1, &n.to_string(), 1, check::MAX_STEPS)?
        }
    };
    // Equal ends, or ends closer than n doubles, would compute points again.
    if let Some(why) = capsim::analysis::sweep::repeated_values(r.0, r.1, n, flag.1) {
        let (from, to) = (capsim::error::num(r.0), capsim::error::num(r.1));
        return Err(CliError::usage(format!("{} {from}:{to} with {} {n}: {why}", flag.0, flag.1)));
    }
    Ok((r, n))
}

fn plan(a: &SweepArgs, scene: &str) -> Result<Plan, CliError> {
    let base = capsim::scene::load(scene, &a.set)?;
    let defaults = base.sweep();
    let param = a
        .param
        .clone()
        .or(defaults.as_ref().map(|d| d.param.clone()))
        .ok_or_else(|| CliError::usage("give --param (the scene has no [sweep] table)"))?;
    // Read as --set reads a key (" params.rho " is params.rho), and so written.
    let param = param.trim().to_string();
    let d = defaults.as_ref().map(|d| ((d.from, d.to), d.steps));
    let ((from, to), steps) = axis(("--range", "--steps"), a.range.as_ref(), a.steps.as_ref(), d)?;
    let first = if a.param.is_some() { "--param" } else { "the scene's [sweep] param" };
    let swept = [(first, Some(param.as_str())), ("--param2", a.param2.as_deref())];
    for (flag, key) in swept.iter().filter_map(|(f, k)| k.map(|k| (*f, k))) {
        let parts: Vec<&str> = key.trim().split('.').collect();
        if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
            return Err(CliError::usage(format!(
                "{flag} {key:?}: give the swept key as SECTION.KEY, e.g. params.rho"
            )));
        }
        capsim::analysis::sweep::check_param(key)
            .map_err(|m| CliError::usage(format!("{flag} {m}")))?;
        // The sweep sets it at every point: an override would be lost.
        if let Some(s) = capsim::scene::Override::first_setting(&a.set, key) {
            return Err(CliError::usage(format!(
                "--set {}: {flag} {key} sets it at every point; drop this --set",
                capsim::error::echo(s)
            )));
        }
    }
    if a.param2.as_deref().is_some_and(|q| q.trim() == param.trim()) {
        return Err(CliError::usage(format!(
            "--param2 {param}: the same key as --param; give a second, different key"
        )));
    }
    let sweeps_omega = [Some(param.as_str()), a.param2.as_deref()]
        .iter()
        .any(|k| k.is_some_and(|k| k.trim() == "params.omega"));
    if base.period_tau().is_none() && !sweeps_omega {
        return Err(super::error::no_period(
            scene,
            "every point's Poincare section",
            ", or sweep params.omega",
        ));
    }
    let second = match &a.param2 {
        Some(q) => Some((
            q.trim().to_string(),
            axis(("--range2", "--steps2"), a.range2.as_ref(), a.steps2.as_ref(), None)?,
        )),
        None => None,
    };
    let n_points = steps * second.as_ref().map_or(1, |s| s.1.1);
    if n_points > check::MAX_MAP_POINTS {
        return Err(CliError::usage(format!(
            "--steps {steps} x --steps2 {}: {n_points} points; at most {}",
            n_points / steps,
            check::MAX_MAP_POINTS
        )));
    }
    let (transient, auto) = check::transient(&a.transient)?;
    if auto && a.engine != Engine::Ode {
        return Err(CliError::usage("--transient auto: only with --engine ode"));
    }
    let record = check::count("--record", &a.record, 1, check::MAX_RECORD)?;
    let period_tol = match &a.period_tol {
        Some(t) => check::period_tol(t)?,
        None if a.engine == Engine::Ode => 1e-6,
        None => 1e-4,
    };
    let threads = check::count("--threads", &a.threads, 0, sweep::MAX_THREADS).map_err(|_| {
        CliError::usage(format!(
            "--threads {}: must be 0 (all cores) to {}",
            a.threads,
            sweep::MAX_THREADS
        ))
    })?;
    let ((shard_i, shard_n), indices) = match &a.shard {
        Some(s) => check::shard(s, n_points)?,
        None => ((0, 1), 0..n_points),
    };
    let settings = SectionSettings {
        transient_periods: transient,
        record_periods: record,
        period_tol,
        auto_transient: auto,
        ..SectionSettings::default()
    };
    let mut spec =
        SweepSpec::new(scene, &a.set, &param, linspace(from, to, steps), a.engine, settings)?;
    if let Some((q, ((f2, t2), n2))) = &second {
        spec = spec.with_second(q, linspace(*f2, *t2, *n2))?;
    }
    spec.check_cost()?;
    let manifest = Manifest {
        capsim_version: env!("CARGO_PKG_VERSION").to_string(),
        scene: base.name().to_string(),
        params_hash: sweep::params_hash(&spec)?,
        param: param.clone(),
        range: [from, to],
        steps,
        param2: second.as_ref().map(|s| s.0.clone()),
        range2: second.as_ref().map(|s| [s.1.0.0, s.1.0.1]),
        steps2: second.as_ref().map(|s| s.1.1),
        engine: format!("{:?}", a.engine).to_lowercase(),
        transient: if auto { format!("auto:{transient}") } else { transient.to_string() },
        record,
        period_tol,
        shard: [shard_i, shard_n],
        points: [indices.start, indices.end],
        done: 0,
        complete: false,
    };
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{}", base.name())));
    let out = capsim::analysis::sweep_store::follow_out_link(&out)?;
    Ok(Plan { spec, manifest, indices, threads, out })
}

/// The points an earlier run of the same sweep (and shard) left in `--out`
/// (or `--out.partial`): what `--resume` does not recompute. They are read
/// and checked here, keeping their indices only, and read again as the
/// sweep writes its result.
fn earlier_points(p: &Plan) -> Result<CheckedPoints, CliError> {
    let partial = partial_path(&p.out);
    let dir = if partial.is_dir() { partial } else { p.out.clone() };
    let Some(m) = read_manifest(&dir)? else {
        if dir.join("sweep.csv").exists() {
            return Err(CliError::usage(format!(
                "--resume: {} has no manifest.json (written by an older capsim?); rerun without --resume",
                dir.display()
            )));
        }
        return Ok(CheckedPoints::default());
    };
    if let Some(why) = p.manifest.mismatch(&m, true) {
        return Err(CliError::usage(format!(
            "--resume: {} holds a different sweep ({why}); use another --out or drop --resume",
            dir.display()
        )));
    }
    Ok(check_earlier(&dir, &m)?)
}

/// Without `--resume`: refuse to start again over an unfinished run's points
/// (in `--out.partial`, or in `--out` itself when nothing complete was
/// there), which the new run would replace.
fn refuse_unfinished(p: &Plan) -> Result<(), CliError> {
    for dir in [partial_path(&p.out), p.out.clone()] {
        let Some(m) = read_manifest(&dir)? else { continue };
        if m.complete {
            continue;
        }
        let wanted = m.points[1].saturating_sub(m.points[0]);
        let same = p.manifest.mismatch(&m, true).is_none();
        return Err(CliError::usage(format!(
            "--out {}: {} holds {} of {wanted} points of an unfinished {}sweep, which this run would replace: {}",
            p.out.display(),
            dir.display(),
            m.done,
            if same { "run of this " } else { "other " },
            if same {
                "continue it with --resume, or remove it to start again"
            } else {
                "remove it, or give another --out"
            }
        )));
    }
    Ok(())
}

/// Install SIGINT / SIGTERM / SIGHUP flags (a closed terminal ends the
/// sweep as SIGTERM does): `cancel` is set by any, `code` says which (130,
/// 143 or 129).
fn signals() -> (Arc<AtomicBool>, Arc<AtomicUsize>) {
    let cancel = Arc::new(AtomicBool::new(false));
    let code = Arc::new(AtomicUsize::new(0));
    // Not those it was started with ignored (`nohup`: see `caught`).
    for sig in super::interrupt::caught() {
        let c = usize::from(super::error::exit_interrupted(sig));
        let ok = signal_hook::flag::register_usize(sig, code.clone(), c)
            .and_then(|_| signal_hook::flag::register(sig, cancel.clone()));
        if let Err(e) = ok {
            errln!("warning: cannot catch signal {sig} ({e}); it will end the sweep unsaved");
        }
    }
    (cancel, code)
}

/// The exit code of the signal that came, if one did (read again at each
/// step: a signal may come at any of them).
fn signalled(cancel: &AtomicBool, code: &AtomicUsize) -> Option<u8> {
    match code.load(Ordering::Relaxed) {
        0 if cancel.load(Ordering::Relaxed) => {
            Some(super::error::exit_interrupted(signal_hook::consts::SIGINT))
        }
        0 => None,
        // One of the codes `signals` registers: 130, 143 or 129.
        c => Some(c as u8),
    }
}

fn merge_cmd(dirs: &[PathBuf], out: &Path, allow_gaps: bool) -> Result<ExitCode, CliError> {
    let out = &capsim::analysis::sweep_store::follow_out_link(out)?;
    capsim::analysis::sweep_store::check_out_path(out)?;
    // A signal before the commit leaves --out as it was, and nothing
    // beside it (the staging directory and the lock go with `staging`).
    let (cancel, code) = signals();
    let stopped = |what: &str| {
        signalled(&cancel, &code).map(|c| {
            errln!("interrupted {what}: nothing merged; {} is unchanged", out.display());
            ExitCode::from(c)
        })
    };
    let read = capsim::analysis::sweep_store::merge_shards(dirs, out, allow_gaps, &cancel)?;
    if let Some(c) = stopped("while the shards were read") {
        return Ok(c);
    }
    // (Stopped only by the flag, which `stopped` has just seen.)
    let Some((merged, points, m)) = read else {
        return Ok(ExitCode::from(super::error::exit_interrupted(signal_hook::consts::SIGINT)));
    };
    let (v1, v2) = manifest_grid(&merged);
    let grid = merged.param2.as_ref().map(|_| (v1.as_slice(), v2.as_slice()));
    let staging = Staging::begin(out)?;
    let mut writer = SweepWriter::create(staging.dir(), &merged, grid.is_some())?;
    let mut kept = Kept::new(grid);
    let mut points = points.stream();
    while let Some(q) = points.next_before(None)? {
        kept.add(writer.push(q)?);
        if cancel.load(Ordering::Relaxed) {
            break;
        }
    }
    drop(points);
    if let Some(c) = stopped("while the points were written") {
        return Ok(c);
    }
    let written = writer.finish()?;
    close(
        &staging,
        SweepOutput { manifest: &merged, points: &kept.points, grid },
        &written,
        &kept,
    )?;
    if let Some(c) = stopped("before the commit") {
        return Ok(c);
    }
    let committed = staging.commit(out);
    if let Some(c) = signalled(&cancel, &code) {
        match committed {
            Ok(()) => errln!(
                "interrupted after the merge: {} holds all {} points it merged",
                out.display(),
                m.points
            ),
            // The signal's code still ends it (the error says what is where).
            Err(e) => errln!("error: {e}"),
        }
        return Ok(ExitCode::from(c));
    }
    committed?;
    let gaps =
        if m.missing > 0 { format!(", {} points missing", m.missing) } else { String::new() };
    let shards = if m.shards == 1 { "shard" } else { "shards" };
    outln!(
        "merged {} {shards} ({} points{gaps}) -> {}",
        m.shards,
        m.points,
        super::console::path(out)
    );
    warn_if_none_ran(&written);
    Ok(ExitCode::SUCCESS)
}

/// Data, not a failure (a region of lift-off is a result), but worth
/// saying, of a sweep or a merge: the figures have nothing to draw.
fn warn_if_none_ran(written: &capsim::analysis::sweep_stream::Written) {
    if written.ok == 0 && written.points > 0 {
        errln!(
            "warning: no point ran to its end; the outcome column of sweep.csv says why (lift-off or error)"
        );
    }
}

/// Add to a staging directory whose CSVs are written its manifest and (a
/// complete sweep) plots, the bifurcation diagram's dots read back from its
/// `poincare.csv`.
fn close(
    staging: &Staging,
    out: SweepOutput,
    written: &Written,
    kept: &Kept,
) -> Result<(), CliError> {
    let dots = if out.draws_bifurcation() {
        SectionDots::read(staging.dir(), bifurcation_stride(written.section_rows))?
    } else {
        SectionDots::default()
    };
    capsim::trace::csv::write_files(staging.dir(), &out.closing(&dots, kept.cells.as_ref())?)?;
    Ok(())
}

/// What a sweep keeps of its points once their rows are written: every
/// point of a 1-D sweep (its plots and `--locate` use them), of a regime map
/// only the cells its heat maps draw (memory flat in the number of points).
struct Kept {
    points: Vec<SweepPoint>,
    cells: Option<MapCells>,
}

impl Kept {
    fn new(grid: Option<(&[f64], &[f64])>) -> Kept {
        Kept { points: vec![], cells: grid.map(|(v1, v2)| MapCells::new((v1.len(), v2.len()))) }
    }

    fn add(&mut self, p: SweepPoint) {
        match &mut self.cells {
            Some(cells) => cells.add(p),
            None => self.points.push(p),
        }
    }
}

pub fn sweep_cmd(a: SweepArgs) -> Result<ExitCode, CliError> {
    if let Some(SweepCommand::Merge { dirs, out, allow_gaps }) = &a.command {
        return merge_cmd(dirs, out, *allow_gaps);
    }
    let scene =
        a.scene.clone().ok_or_else(|| CliError::usage("give a scene (or `sweep merge`)"))?;
    let mut p = plan(&a, &scene)?;
    // A shard sees its own points only: a change between two shards was
    // never located, and merge has no located.csv to join.
    if a.shard.is_some() && !a.locate.is_empty() {
        return Err(CliError::usage(
            "--locate needs the whole sweep, and a shard holds a slice of it: run the sweep \
             without --shard to locate (or drop --locate)",
        ));
    }
    if p.spec.second.is_some() && !a.locate.is_empty() {
        return Err(CliError::usage(
            "--locate works on 1-D sweeps only (drop --param2 or --locate)",
        ));
    }
    // Before refuse_unfinished reads `--out.partial`.
    capsim::analysis::sweep_store::check_out_path(&p.out)?;
    if !a.resume {
        refuse_unfinished(&p)?;
    }
    let staging = Staging::begin(&p.out)?;
    let earlier = if a.resume { earlier_points(&p)? } else { CheckedPoints::default() };
    let todo: Vec<usize> = p.indices.clone().filter(|&i| !earlier.contains(i)).collect();
    if let Some(note) = p.spec.estimate_note(&todo, p.threads) {
        errln!("{note}");
    }
    let (cancel, code) = signals();
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points  {elapsed} < {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let grid = p.spec.second.as_ref().map(|s| (p.spec.values.as_slice(), s.values.as_slice()));
    // Each point's rows go to the staging directory as soon as it and the
    // ones before it are done, the earlier run's points (`--resume`) among
    // them in index order.
    let mut writer = SweepWriter::create(staging.dir(), &p.manifest, grid.is_some())?;
    let mut kept = Kept::new(grid);
    let mut earlier = earlier.stream();
    sweep::run_ordered(&p.spec, &todo, p.threads, &cancel, &|| bar.inc(1), &mut |q| {
        while let Some(e) = earlier.next_before(Some(q.index))? {
            kept.add(writer.push(e)?);
        }
        kept.add(writer.push(q)?);
        Ok(())
    })?;
    bar.finish_and_clear();
    while let Some(e) = earlier.next_before(None)? {
        kept.add(writer.push(e)?);
    }
    drop(earlier);
    let written = writer.finish()?;
    let points = &kept.points;
    let n_wanted = p.indices.len();
    p.manifest.done = written.points;
    p.manifest.complete = written.points == n_wanted;
    let signalled = || signalled(&cancel, &code);

    // --locate computes more points: not after a signal, and what a signal
    // cut short is dropped.
    let located = if p.manifest.complete && signalled().is_none() && !a.locate.is_empty() {
        let l = located_csv(&p.spec, points, &a.locate, &p.manifest.param, &cancel)?;
        signalled().is_none().then_some(l)
    } else {
        None
    };
    close(&staging, SweepOutput { manifest: &p.manifest, points, grid }, &written, &kept)?;
    if let Some(bytes) = &located {
        write_atomic(&staging.dir().join("located.csv"), bytes)?;
    }
    let earlier_complete = read_manifest(&p.out).ok().flatten().is_some_and(|m| m.complete);
    let partial = partial_path(&p.out);
    let dest =
        if !p.manifest.complete && earlier_complete { partial.clone() } else { p.out.clone() };
    let committed = staging.commit(&dest);
    let interrupted = signalled();
    if let (Err(e), Some(c)) = (&committed, interrupted) {
        // Set aside (the error says where): the signal's code still ends it.
        errln!("error: {e}");
        return Ok(ExitCode::from(c));
    }
    committed?;
    if dest == p.out && partial.is_dir() {
        // The points it held are in --out now; anything else in it is not
        // ours to remove.
        match capsim::analysis::sweep_store::foreign_to_a_sweep(&partial) {
            Ok(f) if f.is_empty() => std::fs::remove_dir_all(&partial)
                .map_err(|source| OutputError::Io { path: partial.clone(), source })?,
            Ok(f) => errln!(
                "warning: kept {}: it holds {}, which a sweep does not write (its points are in {})",
                partial.display(),
                f.join(", "),
                p.out.display()
            ),
            Err(source) => return Err(OutputError::Io { path: partial.clone(), source }.into()),
        }
    }
    // A signal ends the process with its code even when the last point was
    // done before it came (the results are then complete, and say so).
    if let Some(c) = interrupted {
        if p.manifest.complete {
            let skipped =
                if located.is_none() && !a.locate.is_empty() { " (--locate not run)" } else { "" };
            errln!(
                "interrupted after the last point: all {n_wanted} points are in {}{skipped}",
                dest.display()
            );
        } else {
            errln!(
                "interrupted: {} of {n_wanted} points written to {}; continue with --resume",
                written.points,
                dest.display()
            );
        }
        return Ok(ExitCode::from(c));
    }
    outln!("{} points ({} ok) -> {}", written.points, written.ok, super::console::path(&p.out));
    warn_if_none_ran(&written);
    Ok(ExitCode::SUCCESS)
}

fn located_csv(
    spec: &SweepSpec,
    points: &[SweepPoint],
    features: &[Feature],
    param: &str,
    cancel: &AtomicBool,
) -> Result<Vec<u8>, CliError> {
    let mut w = csv::Writer::from_writer(vec![]);
    let enc = |e: csv::Error| OutputError::encode("located.csv")(e);
    w.write_record(["feature", "value", "lo", "hi", "from", "to", "evaluations"]).map_err(enc)?;
    for f in features {
        for l in locate_until(spec, points, *f, 1e-4, cancel) {
            outln!(
                "{}: {param} = {:.5} ({} -> {}), bracket [{:.6}, {:.6}]",
                l.feature.name(),
                l.value,
                l.from,
                l.to,
                l.lo,
                l.hi
            );
            w.write_record([
                l.feature.name().to_string(),
                capsim::trace::csv::number(l.value),
                capsim::trace::csv::number(l.lo),
                capsim::trace::csv::number(l.hi),
                l.from,
                l.to,
                l.evaluations.to_string(),
            ])
            .map_err(enc)?;
        }
    }
    Ok(w.into_inner().map_err(OutputError::encode("located.csv"))?)
}
