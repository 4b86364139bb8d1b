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

/// What a run will produce and cost.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Rows of trace.csv per engine (in the order asked).
    pub rows: Vec<(Engine, f64)>,
    /// Estimated bytes written.
    pub bytes: f64,
    /// Estimated wall time, s (rigid-body steps; the ODE is fast).
    pub seconds: f64,
    /// Lines to print before starting (cost estimates).
    pub warnings: Vec<String>,
}

/// A number as the user would write it (the shorter of plain and exponent form).
fn q(v: f64) -> String {
    let (a, b) = (format!("{v}"), format!("{v:e}"));
    if b.len() < a.len() { b } else { a }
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
            "engine.dt_s = {} s is longer than the run ({dur:.6} s): give a step below the run length (the default is 1e-4 s)",
            q(dt)
        )));
    }
    if let Some(p) = model.period_tau().map(|t| model.scale().t_s(t)) {
        let limit = p / STEPS_PER_PERIOD_MIN;
        if dt > limit {
            return Err(input(format!(
                "engine.dt_s = {} s does not resolve the forcing period ({p:.6} s): use at most {limit:.3e} s (1/{STEPS_PER_PERIOD_MIN} of the period; the default is 1e-4 s)",
                q(dt)
            )));
        }
    }
    let steps = (dur / dt).round();
    if steps > MAX_RIGID_STEPS {
        return Err(input(format!(
            "engine.dt_s = {} s over {dur:.6} s is {steps:.3e} rigid-body steps (about {:.1} h); the limit is {MAX_RIGID_STEPS:e} steps: raise engine.dt_s or shorten the run",
            q(dt),
            steps / RIGID_STEPS_PER_S / 3600.0
        )));
    }
    Ok(steps)
}

/// The rows an engine writes for `model`.
pub fn trace_rows(model: &Model, engine: Engine) -> f64 {
    let dur = model.duration_s();
    let interval = model.scale().t_s(model.output_interval_tau());
    match engine {
        Engine::Ode => (dur / interval).floor() + 2.0,
        Engine::Rapier => {
            let dt = model.engine().dt_s;
            let every = (interval / dt).round().max(1.0);
            ((dur / dt).round() / every).floor() + 2.0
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
        b => format!("{:.1} GB", b / 1e9),
    }
}

/// Plan a run of `model` on `engines` into `out`.
pub fn plan(model: &Model, engines: &[Engine], out: &Path) -> Result<RunPlan, StudyError> {
    let mut rows = vec![];
    let mut seconds = 0.0;
    for &e in engines {
        if e == Engine::Rapier {
            seconds += check_rigid_step(model)? / RIGID_STEPS_PER_S;
        }
        let r = trace_rows(model, e);
        if r > MAX_TRACE_ROWS {
            let interval = model.scale().t_s(model.output_interval_tau());
            return Err(input(format!(
                "run.output_interval_s = {} s over {:.6} s gives {r:.3e} rows of trace.csv ({:.1} GB); the limit is {MAX_TRACE_ROWS:e} rows: raise run.output_interval_s or shorten the run",
                q(interval),
                model.duration_s(),
                r * BYTES_PER_ROW / 1e9
            )));
        }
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
    let mut warnings = vec![];
    if seconds > WARN_SECONDS {
        warnings.push(format!(
            "note: about {:.0} s of rigid-body stepping ({:.3e} steps at ~{RIGID_STEPS_PER_S:e} steps/s)",
            seconds,
            seconds * RIGID_STEPS_PER_S
        ));
    }
    Ok(RunPlan { rows, bytes, seconds, warnings })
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
        ];
        for (b, want) in cases {
            assert_eq!(super::size_text(b), want, "{b}");
        }
    }
}
