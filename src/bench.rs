//! Speed measurements behind `capsim bench`: medians over repeated runs, never
//! asserted in tests (the machines are shared and noisy).

use std::fmt::Write;
use std::time::Instant;

use crate::error::SceneError;
use crate::ode::{OutputGrid, simulate};
use crate::scene::load;

/// Median and spread of `repeats` timings of `f`, in seconds.
pub fn time_median(repeats: usize, mut f: impl FnMut()) -> (f64, f64, f64) {
    f(); // warm-up
    let mut t: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0], t[t.len() - 1])
}

/// The ODE solver alone on 100 forcing periods of `paper-fig6-rho0.9` at
/// rtol 1e-10: once with no output but the final state, once sampling the
/// trace at the scene's output interval (still no I/O).
pub fn ode_solver(repeats: usize) -> Result<String, SceneError> {
    let model =
        load("paper-fig6-rho0.9", &["ode.rtol=1e-10".into(), "run.duration_periods=100".into()])?;
    let mut out = String::new();
    let none = OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
    let info = simulate(&model, model.duration_tau, none, &mut |_| {}).expect("bench scene runs");
    let (med, lo, hi) = time_median(repeats, || {
        simulate(&model, model.duration_tau, none, &mut |_| {}).expect("bench scene runs");
    });
    let evals = info.stats.rhs_evals as f64;
    let _ = writeln!(
        out,
        "ode solver, paper-fig6-rho0.9, 100 periods, rtol 1e-10 (median of {repeats}):\n  {:.3} ms (min {:.3}, max {:.3}); {} RHS evals, {} steps, {} switches; {:.1} M RHS evals/s",
        med * 1e3,
        lo * 1e3,
        hi * 1e3,
        info.stats.rhs_evals,
        info.stats.accepted,
        info.switches.len(),
        evals / med / 1e6
    );
    let (med_t, _, _) = time_median(repeats, || {
        crate::ode::run(&model).expect("bench scene runs");
    });
    let _ = writeln!(
        out,
        "  with the trace sampled every {:.3} s (no I/O): {:.3} ms",
        model.scale.t_s(model.output_interval_tau),
        med_t * 1e3
    );
    Ok(out)
}

/// The rapier engine on 10 s of `paper-fig6-rho0.9` at its default settings:
/// steps per second and the real-time factor.
pub fn rapier_steps(repeats: usize, sets: &[String]) -> Result<String, SceneError> {
    let mut all = vec!["run.duration_s=10".to_string()];
    all.extend_from_slice(sets);
    let model = load("paper-fig6-rho0.9", &all)?;
    let steps = (model.scale.t_s(model.duration_tau) / model.engine.dt_s).round();
    let (med, lo, hi) = time_median(repeats, || {
        crate::rigid::run(&model).expect("bench scene runs");
    });
    Ok(format!(
        "rapier, paper-fig6-rho0.9, 10 s at dt = {:e} s, {} substep(s) (median of {repeats}):\n  {:.3} s (min {:.3}, max {:.3}); {:.0} steps/s; real-time factor {:.1}\n",
        model.engine.dt_s,
        model.engine.substeps,
        med,
        lo,
        hi,
        steps / med,
        10.0 / med
    ))
}
