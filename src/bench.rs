//! Speed measurements behind `capsim bench`: medians over repeated runs, never
//! asserted in tests (the machines are shared and noisy).

use std::fmt::Write;
use std::time::Instant;

use crate::cpu_time::cpu_seconds;
use crate::ode::{OutputGrid, simulate};
use crate::scene::load;
use crate::study::StudyError;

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
pub fn ode_solver(repeats: usize, sets: &[String]) -> Result<String, StudyError> {
    let mut all = vec!["ode.rtol=1e-10".to_string(), "run.duration_periods=100".to_string()];
    all.extend_from_slice(sets);
    let model = load("paper-fig6-rho0.9", &all)?;
    // As `run` checks it: --set may ask for a run that would not end, or a
    // sampled trace (kept in memory here) that would not fit.
    crate::plan::check_in_memory(&model, &[crate::engine::Engine::Ode])?;
    let periods = model.period_tau().map_or(f64::NAN, |p| model.duration_tau() / p);
    let mut out = String::new();
    let none = OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
    let info = simulate(&model, model.duration_tau(), none, &mut |_| {})
        .map_err(|e| StudyError::sim("paper-fig6-rho0.9", e))?;
    let (med, lo, hi) = time_median(repeats, || {
        let _ = simulate(&model, model.duration_tau(), none, &mut |_| {});
    });
    let evals = info.stats.rhs_evals as f64;
    let _ = writeln!(
        out,
        "ode solver, paper-fig6-rho0.9, {} periods, rtol {:e} (median of {repeats}):\n  {:.3} ms (min {:.3}, max {:.3}); {} RHS evals, {} steps, {} switches; {:.1} M RHS evals/s",
        // Six decimals at most: 100, or 0.572459 for a run of 0.37 s.
        crate::error::num((periods * 1e6).round() / 1e6),
        model.ode().rtol,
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
pub fn rapier_steps(repeats: usize, sets: &[String]) -> Result<String, StudyError> {
    let mut all = vec!["run.duration_s=10".to_string()];
    all.extend_from_slice(sets);
    let model = load("paper-fig6-rho0.9", &all)?;
    crate::plan::check_in_memory(&model, &[crate::engine::Engine::Rapier])?;
    let duration_s = model.scale().t_s(model.duration_tau());
    let steps = (duration_s / model.engine().dt_s).round();
    crate::rigid::run(&model).map_err(|e| StudyError::sim("paper-fig6-rho0.9 on rapier", e))?;
    let (med, lo, hi) = time_median(repeats, || {
        let _ = crate::rigid::run(&model);
    });
    Ok(format!(
        "rapier, paper-fig6-rho0.9, {} s at dt = {:e} s, {} substep(s) (median of {repeats}):\n  {:.3} s (min {:.3}, max {:.3}); {:.0} steps/s; real-time factor {:.1}\n",
        crate::error::num((duration_s * 1e6).round() / 1e6),
        model.engine().dt_s,
        model.engine().substeps,
        med,
        lo,
        hi,
        steps / med,
        duration_s / med
    ))
}

/// A 1000-point rho sweep of `paper-fig3` (rho 0.1..5.1, 100 transient and 50
/// recorded periods) on the ODE engine, on all cores; and rapier's points/s.
pub fn sweep(repeats: usize, rapier_points: usize) -> Result<String, StudyError> {
    use crate::analysis::poincare::SectionSettings;
    use crate::analysis::sweep::{linspace, run};
    use crate::engine::Engine;
    let never = std::sync::atomic::AtomicBool::new(false);
    let settings = SectionSettings::default();
    let spec = fig3_rho(linspace(0.1, 5.1, 1000), Engine::Ode, settings)?;
    let threads = rayon::current_num_threads();
    let (med, lo, hi) = time_median(repeats, || {
        run(&spec, 0..1000, 0, &never, &|| {});
    });
    let mut out = format!(
        "sweep, paper-fig3, 1000 rho values, 100 + 50 periods, ODE, {threads} threads (median of {repeats}):\n  {med:.3} s (min {lo:.3}, max {hi:.3}); {:.0} points/s\n",
        1000.0 / med
    );
    if rapier_points > 0 {
        let spec = fig3_rho(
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

/// A sweep of `paper-fig3` over ρ = `values`, the scene every sweep
/// benchmark runs.
fn fig3_rho(
    values: Vec<f64>,
    engine: crate::engine::Engine,
    settings: crate::analysis::poincare::SectionSettings,
) -> Result<crate::analysis::sweep::SweepSpec, crate::error::SceneError> {
    crate::analysis::sweep::SweepSpec::new(
        "paper-fig3",
        &[],
        "params.rho",
        values,
        engine,
        settings,
    )
}

/// A `size` × `size` (ρ, v) regime map of `paper-fig3` (ρ 0.1..5.1, v
/// 0.2..2.0, `record` recorded periods) on all cores: with `--transient
/// auto` (median of `repeats`) and with the fixed 100-period transient (one
/// run: it is the slow one).
pub fn map(repeats: usize, size: usize, record: usize) -> Result<String, StudyError> {
    use crate::analysis::poincare::{AUTO_TRANSIENT_CAP, SectionSettings};
    use crate::analysis::sweep::{SweepSpec, linspace, run_indices};
    use crate::engine::Engine;
    let never = std::sync::atomic::AtomicBool::new(false);
    let spec = |auto: bool| -> Result<SweepSpec, StudyError> {
        let settings = SectionSettings {
            transient_periods: if auto { AUTO_TRANSIENT_CAP } else { 100 },
            record_periods: record,
            auto_transient: auto,
            ..SectionSettings::default()
        };
        let s = fig3_rho(linspace(0.1, 5.1, size), Engine::Ode, settings)?;
        Ok(s.with_second("params.v", linspace(0.2, 2.0, size))?)
    };
    let (auto, fixed) = (spec(true)?, spec(false)?);
    let idx: Vec<usize> = (0..auto.len()).collect();
    let threads = rayon::current_num_threads();
    let pts = run_indices(&auto, &idx, 0, &never, &|| {})?;
    let mean_t = pts.iter().map(|p| p.section.transient_periods as f64).sum::<f64>()
        / pts.len().max(1) as f64;
    let capped = pts.iter().filter(|p| p.section.transient_periods >= AUTO_TRANSIENT_CAP).count();
    let cpu0 = cpu_seconds();
    let (med, lo, hi) = time_median(repeats, || {
        let _ = run_indices(&auto, &idx, 0, &never, &|| {});
    });
    let cpu1 = cpu_seconds();
    let start = Instant::now();
    run_indices(&fixed, &idx, 0, &never, &|| {})?;
    let t_fixed = start.elapsed().as_secs_f64();
    let cpu2 = cpu_seconds();
    // time_median runs repeats + 1 times (one warm-up).
    let cpu = |a: Option<f64>, b: Option<f64>, runs: usize| match (a, b) {
        (Some(a), Some(b)) => format!("; CPU {:.2} s per run", (b - a) / runs as f64),
        _ => String::new(),
    };
    let (cpu_auto, cpu_fixed) = (cpu(cpu0, cpu1, repeats + 1), cpu(cpu1, cpu2, 1));
    let n = size * size;
    Ok(format!(
        "map, paper-fig3, {size} x {size} (rho 0.1..5.1, v 0.2..2.0), {record} recorded periods, ODE, {threads} threads:\n  \
         --transient auto (tol 1e-6, cap {AUTO_TRANSIENT_CAP}): {med:.2} s median of {repeats} (min {lo:.2}, max {hi:.2}); {:.0} points/s{cpu_auto}; mean transient {mean_t:.1} periods, {capped} points at the cap\n  \
         --transient 100: {t_fixed:.2} s (1 run); {:.0} points/s{cpu_fixed}\n",
        n as f64 / med,
        n as f64 / t_fixed
    ))
}
