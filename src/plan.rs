//! Checks of a run before any work: the output's size against documented
//! limits and the free disk, the rigid-body step against the forcing period
//! and the run length, and the cost of the run. Every refusal says what was
//! asked, what the numbers are and what would be valid.

use std::path::Path;

use crate::engine::Engine;
use crate::error::OutputError;
use crate::model::Model;
use crate::study::StudyError;

/// Most rows a trace.csv may have (about 35 GB).
pub const MAX_TRACE_ROWS: f64 = 1e8;
/// Bytes per trace.csv row, an upper estimate (19 columns of shortest-form f64).
pub const BYTES_PER_ROW: f64 = 350.0;
/// Most rigid-body steps a run may take (about 2 hours at 300 k steps/s).
pub const MAX_RIGID_STEPS: f64 = 2e9;
/// The rigid-body step must resolve the forcing: dt ≤ period / this.
pub const STEPS_PER_PERIOD_MIN: f64 = 20.0;
/// Rigid-body steps per second on one core, for the cost estimate.
pub const RIGID_STEPS_PER_S: f64 = 3e5;
/// A run longer than this (estimated) prints its estimate first.
pub const WARN_SECONDS: f64 = 60.0;
/// Longest ODE integration one run or one study point may ask for, in τ =
/// ω_n t (about 3 hours at [`ODE_TAU_PER_S`]).
pub const MAX_ODE_TAU: f64 = 1e9;
/// τ the ODE engine solves per second on one core here, for estimates:
/// 1.8e5 for `bench ode`'s run, 1e5 for a `paper-fig3` sweep point.
pub const ODE_TAU_PER_S: f64 = 1e5;
/// Most steps one ODE run may need, forced by `ode.max_step`, a fast
/// forcing or a stiff scene (about half an hour at [`ODE_STEPS_PER_S`]).
pub const MAX_ODE_STEPS: f64 = 2e9;
/// Steps the ODE engine takes per second on one core, for estimates of a
/// run whose steps rather than its length set the pace (`ode.max_step`,
/// a fast forcing, a stiff scene).
pub const ODE_STEPS_PER_S: f64 = 1.2e6;
/// Most samples of a trace kept in memory (Python's `run`, the validation
/// cross-check): about 3 GB at ~300 bytes a sample with its arrays.
pub const MAX_MEMORY_ROWS: f64 = 1e7;
/// Bytes a sample kept in memory takes, with its Python arrays (an upper
/// estimate).
pub const BYTES_PER_SAMPLE: f64 = 300.0;

/// What a run will produce and cost.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Rows of trace.csv per engine (in the order asked).
    pub rows: Vec<(Engine, f64)>,
    /// Estimated bytes written.
    pub bytes: f64,
    /// Estimated wall time of the solves, s.
    pub seconds: f64,
    /// Lines to print before starting (cost estimates).
    pub warnings: Vec<String>,
}

/// A number as the user would write it (the shorter of plain and exponent form).
fn q(v: f64) -> String {
    let (a, b) = (format!("{v}"), format!("{v:e}"));
    if b.len() < a.len() { b } else { a }
}

/// A duration as a message shows it: to the microsecond in the range a run
/// has, else in exponent form (`0.000000 s` for 1e-9 s, 300 digits for
/// the run of a forcing at 1e-300 rad/s).
fn secs(v: f64) -> String {
    if (1e-3..1e9).contains(&v.abs()) { format!("{v:.6}") } else { format!("{v:.6e}") }
}

/// A duration estimate in hours as a message shows it (`59.8 h`, `3.7e297 h`).
pub fn hours(seconds: f64) -> String {
    let h = seconds / 3600.0;
    if h < 1e6 { format!("{h:.1} h") } else { format!("{h:.1e} h") }
}

fn input(msg: String) -> StudyError {
    StudyError::Input(msg)
}

/// Check the rigid-body step of `model`.
pub fn check_rigid_step(model: &Model) -> Result<f64, StudyError> {
    let dt = model.engine().dt_s;
    let dur = model.duration_s();
    if dt > dur {
        return Err(input(format!(
            "engine.dt_s = {} s is longer than the run ({} s): give a step below the run length (the default is 1e-4 s)",
            q(dt),
            secs(dur)
        )));
    }
    if let Some(p) = model.period_tau().map(|t| model.scale().t_s(t)) {
        let limit = p / STEPS_PER_PERIOD_MIN;
        if dt > limit {
            return Err(input(format!(
                "engine.dt_s = {} s does not resolve the forcing period ({} s): use at most {limit:.3e} s (1/{STEPS_PER_PERIOD_MIN} of the period; the default is 1e-4 s)",
                q(dt),
                secs(p)
            )));
        }
    }
    let steps = (dur / dt).round();
    if steps > MAX_RIGID_STEPS {
        return Err(input(format!(
            "engine.dt_s = {} s over {} s is {steps:.3e} rigid-body steps (about {}); the limit is {MAX_RIGID_STEPS:e} steps: raise engine.dt_s or shorten the run",
            q(dt),
            secs(dur),
            hours(steps / RIGID_STEPS_PER_S)
        )));
    }
    let work = steps * passes_per_step(model);
    if work > MAX_RIGID_STEPS {
        let e = model.engine();
        let (sub, iters, stab) = (e.substeps, e.solver_iterations, e.stabilization_iterations);
        return Err(input(format!(
            "engine.substeps = {sub} × (engine.solver_iterations = {iters} + engine.stabilization_iterations = {stab}) over {steps:.3e} steps is {work:.3e} step-iterations (about {}); the limit is {MAX_RIGID_STEPS:e}: lower them (the defaults are 1, 1 and 0), raise engine.dt_s or shorten the run",
            hours(work / RIGID_STEPS_PER_S)
        )));
    }
    Ok(steps)
}

/// Passes over the constraints per rigid-body step: each substep is a whole
/// step, and each solver or stabilization iteration a pass (a run with
/// 1000 stabilization iterations took 30× the default's time and was
/// costed as the default).
fn passes_per_step(model: &Model) -> f64 {
    let e = model.engine();
    (e.substeps * (e.solver_iterations + e.stabilization_iterations)) as f64
}

/// Check, before any work, that one run of `model` on `engine` over its
/// duration ends in a bounded time: the ODE's length in τ and the steps it
/// must take (those `ode.max_step` forces, those a fast forcing needs, those
/// a stiff scene's stability needs: `OdeSteps`), or the rigid-body steps.
pub fn check_cost(model: &Model, engine: Engine) -> Result<(), StudyError> {
    if engine == Engine::Rapier {
        return check_rigid_step(model).map(|_| ());
    }
    let tau = model.duration_tau();
    if tau > MAX_ODE_TAU {
        let period = period_advice(model, true);
        return Err(input(format!(
            "{:.6e} s of robot time is {tau:.3e} τ (ω_n t) of integration (about {}); the limit is {MAX_ODE_TAU:e} τ: shorten the run (run.duration_s, run.duration_periods or a study's periods), or {period} if the forcing period is what makes it long",
            model.duration_s(),
            hours(tau / ODE_TAU_PER_S)
        )));
    }
    let n = OdeSteps::of(model, tau);
    if n.forced > MAX_ODE_STEPS {
        return Err(input(format!(
            "ode.max_step = {} over {tau:.3e} τ forces at least {:.3e} steps; the limit is {MAX_ODE_STEPS:e}: raise ode.max_step (the default is 0.25) or shorten the run",
            q(model.ode().max_step),
            n.forced
        )));
    }
    if n.resolved > MAX_ODE_STEPS {
        let shorter = period_advice(model, false);
        return Err(input(format!(
            "{:.6e} s of robot time holds {:.3e} forcing periods, each at least {} steps of the integrator: {:.3e} steps (about {}); the limit is {MAX_ODE_STEPS:e}: shorten the run, or {shorter}",
            model.duration_s(),
            n.periods,
            crate::ode::MIN_STEPS_PER_PERIOD,
            n.resolved,
            hours(n.resolved / ODE_STEPS_PER_S)
        )));
    }
    if n.stable > MAX_ODE_STEPS {
        return Err(input(format!(
            "the dynamics' fastest rate at the start is {:.3e} per τ (a stiff scene), so a stable step is at most {:.3e} τ and {tau:.3e} τ need at least {:.3e} steps (about {}); the limit is {MAX_ODE_STEPS:e}: shorten the run, or lower what makes the scene stiff (a large damping, gain or starting speed){}",
            n.rate,
            crate::ode::STABLE_STEP_RATE / n.rate,
            n.stable,
            hours(n.stable / ODE_STEPS_PER_S),
            model.overflow_cause()
        )));
    }
    Ok(())
}

/// How to make `model`'s forcing period shorter (`shorter`) or longer, as
/// a message advises it: by ω, or by the tracking profile's t7.
fn period_advice(model: &Model, shorter: bool) -> &'static str {
    match (model.input(), shorter) {
        (crate::control::Input::Harmonic, true) => {
            "raise params.omega (params.Omega_rad_s in an SI scene)"
        }
        (crate::control::Input::Harmonic, false) => {
            "lower params.omega (params.Omega_rad_s in an SI scene)"
        }
        (crate::control::Input::Tracking(_), true) => "shorten control.t_s (t7 is the period)",
        (crate::control::Input::Tracking(_), false) => "lengthen control.t_s (t7 is the period)",
    }
}

/// The fewest steps an ODE integration of a model over `tau` takes, by
/// what forces them (for the cost check and the estimates alike).
struct OdeSteps {
    /// Those `ode.max_step` forces.
    forced: f64,
    /// The dynamics' fastest rate at the start (1/τ, `ode::fastest_rate`).
    rate: f64,
    /// Those its stability needs: `ode::STABLE_STEP_RATE` / rate each (a
    /// tracked run: `ode::TRACKED_STEPS_PER_RATE` per τ and unit of rate).
    stable: f64,
    /// Forcing periods over `tau`.
    periods: f64,
    /// Those the forcing needs: `ode::MIN_STEPS_PER_PERIOD` a period.
    resolved: f64,
}

impl OdeSteps {
    fn of(model: &Model, tau: f64) -> OdeSteps {
        let rate = crate::ode::fastest_rate(model);
        let periods = model.period_tau().map_or(0.0, |t| tau / t);
        // A tracked run's fast mode is excited throughout (see the constant).
        let per_rate = match model.input() {
            crate::control::Input::Tracking(_) => crate::ode::TRACKED_STEPS_PER_RATE,
            _ => 1.0 / crate::ode::STABLE_STEP_RATE,
        };
        OdeSteps {
            forced: tau / model.ode().max_step,
            rate,
            stable: tau * rate * per_rate,
            periods,
            resolved: periods * crate::ode::MIN_STEPS_PER_PERIOD,
        }
    }
}

/// Estimated seconds of one ODE integration of `model` over `tau`: at the
/// slowest of four paces, the dynamics' ([`ODE_TAU_PER_S`]), the steps a
/// small `ode.max_step` forces, those a stiff scene's stability needs
/// (`ode::fastest_rate`: `params.v = 1e6` runs 10 periods in 8 s, not 0.4 ms)
/// and those a fast forcing needs (`ode::MIN_STEPS_PER_PERIOD` a period).
pub fn ode_seconds(model: &Model, tau: f64) -> f64 {
    ode_pace(model, tau).0
}

/// [`ode_seconds`], and what sets that pace as a note says it.
fn ode_pace(model: &Model, tau: f64) -> (f64, String) {
    let n = OdeSteps::of(model, tau);
    let steps = n.forced.max(n.stable).max(n.resolved);
    let (by_tau, by_steps) = (tau / ODE_TAU_PER_S, steps / ODE_STEPS_PER_S);
    let at = format!("steps of ODE integration at ~{ODE_STEPS_PER_S:e}/s");
    let text = if by_tau >= by_steps {
        format!("{tau:.3e} τ of ODE integration at ~{ODE_TAU_PER_S:e} τ/s")
    } else if n.resolved >= steps {
        format!("{:.3e} {at} ({:.3e} forcing periods)", n.resolved, n.periods)
    } else if n.stable >= n.forced {
        format!("{:.3e} {at} (a stiff scene: its fastest rate is {:.3e} per τ)", n.stable, n.rate)
    } else {
        format!("{:.3e} {at} (ode.max_step = {})", n.forced, q(model.ode().max_step))
    };
    (by_tau.max(by_steps), text)
}

/// Estimated seconds of solving for `points` runs like `model` (its
/// duration each) on `engine`, shared by `threads` cores: for the note a
/// long study prints before it starts.
pub fn study_seconds(model: &Model, engine: Engine, points: usize, threads: usize) -> f64 {
    let one = match engine {
        Engine::Ode => ode_seconds(model, model.duration_tau()),
        Engine::Rapier => {
            (model.duration_s() / model.engine().dt_s) * passes_per_step(model) / RIGID_STEPS_PER_S
        }
    };
    one * points as f64 / threads.max(1) as f64
}

/// The note a study of `seconds` (estimated) prints before it starts, if
/// it is longer than [`WARN_SECONDS`].
pub fn study_note(seconds: f64, what: &str) -> Option<String> {
    study_note_within(seconds, what, 2)
}

/// [`study_note`] for an estimate good to within `factor`.
pub fn study_note_within(seconds: f64, what: &str, factor: u32) -> Option<String> {
    (seconds > WARN_SECONDS).then(|| {
        let t = duration_text(seconds);
        format!("note: about {t} of solving ({what}; estimated, within a factor of {factor})")
    })
}

/// An estimate as a note shows it: `3 min` below an hour, else hours.
pub fn duration_text(seconds: f64) -> String {
    if seconds < 3600.0 { format!("{:.0} min", seconds / 60.0) } else { hours(seconds) }
}

/// Check, before any work, that the traces of `model` on `engines` fit in
/// memory when they are kept there rather than streamed to trace.csv.
pub fn check_in_memory(model: &Model, engines: &[Engine]) -> Result<(), StudyError> {
    for &e in engines {
        check_cost(model, e)?;
        let what = format!("samples on {}, kept in memory", e.name());
        let hint = " (`capsim run` streams longer traces to trace.csv)";
        bounded_rows(model, e, MAX_MEMORY_ROWS, BYTES_PER_SAMPLE, &what, hint)?;
    }
    Ok(())
}

/// The rows `engine` makes for `model` (`what`, of `bytes` each), refused
/// beyond `limit` with what would be valid (`hint` ends the message).
fn bounded_rows(
    model: &Model,
    engine: Engine,
    limit: f64,
    bytes: f64,
    what: &str,
    hint: &str,
) -> Result<f64, StudyError> {
    let r = trace_rows(model, engine);
    if r > limit {
        let interval = model.scale().t_s(model.output_interval_tau());
        return Err(input(format!(
            "run.output_interval_s = {} s over {} s gives {r:.3e} {what} (about {}); the limit is {limit:e}: raise run.output_interval_s or shorten the run{hint}",
            q(interval),
            secs(model.duration_s()),
            size_text(r * bytes)
        )));
    }
    Ok(r)
}

/// The rows an engine writes for `model`.
pub fn trace_rows(model: &Model, engine: Engine) -> f64 {
    let dur = model.duration_s();
    let interval = model.scale().t_s(model.output_interval_tau());
    match engine {
        Engine::Ode => (dur / interval).floor() + 2.0,
        Engine::Rapier => {
            let (_, every, n_steps) = crate::rigid::sampling(model);
            (n_steps / every) as f64 + 2.0
        }
    }
}

/// The free space where `out` will be written (its nearest existing ancestor).
fn free_bytes(out: &Path) -> Option<u64> {
    let mut p = Some(out);
    while let Some(d) = p {
        if d.exists() {
            return fs4::available_space(d).ok();
        }
        p = d.parent().filter(|x| !x.as_os_str().is_empty());
    }
    fs4::available_space(".").ok()
}

/// `bytes` as a message shows it: `0 bytes`, `512 bytes`, `2.2 MB`, `1.3 GB`.
fn size_text(bytes: f64) -> String {
    // Each unit up to where its rounded figure would reach 1000.
    match bytes {
        b if b < 999.5 => format!("{b:.0} bytes"),
        b if b < 999.95e3 => format!("{:.1} kB", b / 1e3),
        b if b < 999.95e6 => format!("{:.1} MB", b / 1e6),
        b if b < 1e15 => format!("{:.1} GB", b / 1e9),
        b => format!("{:.1e} GB", b / 1e9),
    }
}

/// Plan a run of `model` on `engines` into `out`.
pub fn plan(model: &Model, engines: &[Engine], out: &Path) -> Result<RunPlan, StudyError> {
    let mut rows = vec![];
    let mut seconds = 0.0;
    for &e in engines {
        check_cost(model, e)?;
        seconds += study_seconds(model, e, 1, 1);
        let r = bounded_rows(model, e, MAX_TRACE_ROWS, BYTES_PER_ROW, "rows of trace.csv", "")?;
        rows.push((e, r));
    }
    let bytes: f64 = rows.iter().map(|r| r.1 * BYTES_PER_ROW).sum();
    if let Some(free) = free_bytes(out)
        && bytes > 0.9 * free as f64
    {
        return Err(StudyError::Output(OutputError::TooLarge(format!(
            "--out {}: the trace would take about {} ({:.0} rows) and the file system there has {} free (capsim keeps a tenth of it spare): give --out a directory with room, raise run.output_interval_s or shorten the run",
            out.display(),
            size_text(bytes),
            rows.iter().map(|r| r.1).sum::<f64>(),
            size_text(free as f64)
        ))));
    }
    let warnings = run_note(model, engines).into_iter().collect();
    Ok(RunPlan { rows, bytes, seconds, warnings })
}

/// The note a run of `model` on `engines` prints before it starts (the CLI
/// on stderr, Python as a `CostWarning`), if it is estimated to take longer
/// than [`WARN_SECONDS`]: the estimate and what sets its pace.
pub fn run_note(model: &Model, engines: &[Engine]) -> Option<String> {
    let seconds: f64 = engines.iter().map(|&e| study_seconds(model, e, 1, 1)).sum();
    if seconds <= WARN_SECONDS {
        return None;
    }
    let what = match engines {
        [Engine::Rapier] => format!(
            "{:.3e} rigid-body step-iterations at ~{RIGID_STEPS_PER_S:e}/s",
            seconds * RIGID_STEPS_PER_S
        ),
        _ => format!(
            "{}{}",
            ode_pace(model, model.duration_tau()).1,
            if engines.contains(&Engine::Rapier) { ", and the rigid-body steps" } else { "" }
        ),
    };
    study_note(seconds, &what)
}

/// [`run_note`] for a study of several models, each run on `engines`
/// (`capsim track`): their estimates summed, the costliest one's pace said.
pub fn runs_note(models: &[Model], engines: &[Engine]) -> Option<String> {
    let cost = |m: &Model| engines.iter().map(|&e| study_seconds(m, e, 1, 1)).sum::<f64>();
    let seconds: f64 = models.iter().map(cost).sum();
    let costliest = models.iter().max_by(|a, b| cost(a).total_cmp(&cost(b)))?;
    let runs = models.len() * engines.len();
    let pace = ode_pace(costliest, costliest.duration_tau()).1;
    study_note(seconds, &format!("{runs} runs, the longest `{}`: {pace}", costliest.name()))
}

#[cfg(test)]
mod tests {
    #[test]
    fn sizes_read_in_the_unit_their_rounded_figure_fits() {
        let cases = [
            (0.0, "0 bytes"),
            (999.0, "999 bytes"),
            (999.6, "1.0 kB"),
            (2.2e6, "2.2 MB"),
            (999.96e3, "1.0 MB"),
            (999.96e6, "1.0 GB"),
            (3.5e12, "3500.0 GB"),
            (3.4e304, "3.4e295 GB"),
        ];
        for (b, want) in cases {
            assert_eq!(super::size_text(b), want, "{b}");
        }
    }

    /// An ODE run estimated to take more than a minute says so before it
    /// starts (it said nothing however long it would take); a short one
    /// does not.
    #[test]
    fn a_long_ode_run_prints_its_estimate_first() {
        use crate::engine::Engine;
        let load = |periods: &str| {
            let sets =
                [format!("run.duration_periods={periods}"), "run.output_interval_s=100".into()];
            crate::scene::load("paper-fig6-rho0.9", &sets).unwrap()
        };
        let out = std::env::temp_dir();
        let long = super::plan(&load("1e7"), &[Engine::Ode], &out).unwrap();
        assert!(long.seconds > 60.0, "{}", long.seconds);
        let [note] = long.warnings.as_slice() else { panic!("{:?}", long.warnings) };
        assert!(note.contains("min of solving") && note.contains("τ of ODE integration"), "{note}");
        let short = super::plan(&load("100"), &[Engine::Ode], &out).unwrap();
        assert!(short.warnings.is_empty(), "{:?}", short.warnings);
        // The steps a small ode.max_step forces set the pace then.
        let sets = ["run.duration_periods=1e4".into(), "ode.max_step=1e-4".into()];
        let forced = crate::scene::load("paper-fig6-rho0.9", &sets).unwrap();
        let forced = super::plan(&forced, &[Engine::Ode], &out).unwrap();
        assert!(forced.seconds > 60.0 && forced.warnings.len() == 1, "{}", forced.seconds);
    }
}
