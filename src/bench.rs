//! Speed measurements behind `capsim bench`: medians over repeated runs, never
//! asserted in tests (the machines are shared and noisy).

use std::fmt::Write;
use std::time::Instant;

/// Bench failures: a bad scene override or a failed run.
pub type BenchError = Box<dyn std::error::Error + Send + Sync>;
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
pub fn ode_solver(repeats: usize) -> Result<String, BenchError> {
    let model =
        load("paper-fig6-rho0.9", &["ode.rtol=1e-10".into(), "run.duration_periods=100".into()])?;
    let mut out = String::new();
    let none = OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
    let info = simulate(&model, model.duration_tau(), none, &mut |_| {})?;
    let (med, lo, hi) = time_median(repeats, || {
        let _ = simulate(&model, model.duration_tau(), none, &mut |_| {});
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
        let _ = crate::ode::run(&model);
    });
    let _ = writeln!(
        out,
        "  with the trace sampled every {:.3} s (no I/O): {:.3} ms",
        model.scale().t_s(model.output_interval_tau()),
        med_t * 1e3
    );
    Ok(out)
}

/// The rapier engine on 10 s of `paper-fig6-rho0.9` at its default settings:
/// steps per second and the real-time factor.
pub fn rapier_steps(repeats: usize, sets: &[String]) -> Result<String, BenchError> {
    let mut all = vec!["run.duration_s=10".to_string()];
    all.extend_from_slice(sets);
    let model = load("paper-fig6-rho0.9", &all)?;
    let steps = (model.scale().t_s(model.duration_tau()) / model.engine().dt_s).round();
    crate::rigid::run(&model)?;
    let (med, lo, hi) = time_median(repeats, || {
        let _ = crate::rigid::run(&model);
    });
    Ok(format!(
        "rapier, paper-fig6-rho0.9, 10 s at dt = {:e} s, {} substep(s) (median of {repeats}):\n  {:.3} s (min {:.3}, max {:.3}); {:.0} steps/s; real-time factor {:.1}\n",
        model.engine().dt_s,
        model.engine().substeps,
        med,
        lo,
        hi,
        steps / med,
        10.0 / med
    ))
}

/// A 1000-point rho sweep of `paper-fig3` (rho 0.1..5.1, 100 transient and 50
/// recorded periods) on the ODE engine, on all cores; and rapier's points/s.
pub fn sweep(repeats: usize, rapier_points: usize) -> Result<String, BenchError> {
    use crate::analysis::poincare::SectionSettings;
    use crate::analysis::sweep::{SweepSpec, linspace, run};
    use crate::engine::Engine;
    let never = std::sync::atomic::AtomicBool::new(false);
    let settings = SectionSettings::default();
    let spec = SweepSpec::new(
        "paper-fig3",
        &[],
        "params.rho",
        linspace(0.1, 5.1, 1000),
        Engine::Ode,
        settings,
    )?;
    let threads = rayon::current_num_threads();
    let (med, lo, hi) = time_median(repeats, || {
        run(&spec, 0..1000, 0, &never, &|| {});
    });
    let mut out = format!(
        "sweep, paper-fig3, 1000 rho values, 100 + 50 periods, ODE, {threads} threads (median of {repeats}):\n  {med:.3} s (min {lo:.3}, max {hi:.3}); {:.0} points/s\n",
        1000.0 / med
    );
    if rapier_points > 0 {
        let spec = SweepSpec::new(
            "paper-fig3",
            &[],
            "params.rho",
            linspace(0.5, 1.5, rapier_points),
            Engine::Rapier,
            SectionSettings { period_tol: 1e-4, ..settings },
        )?;
        let (med, _, _) = time_median(1, || {
            run(&spec, 0..rapier_points, 0, &never, &|| {});
        });
        out.push_str(&format!(
            "  rapier engine (dt = 1e-4 s): {rapier_points} points in {med:.2} s on {threads} threads; {:.2} points/s\n",
            rapier_points as f64 / med
        ));
    }
    Ok(out)
}
