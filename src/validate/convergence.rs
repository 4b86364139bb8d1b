//! Convergence study: rapier's error against the ODE (`rigid`, rtol 1e-12) as
//! dt, substeps and the torque evaluation change; the ODE's own error against
//! rtol; observed orders of convergence.

use std::time::Instant;

use serde::Serialize;

use super::MATCH_WINDOW_S;
use super::metrics::compare;
use crate::model::NormalForce;
use crate::rigid::{EngineSettings, JointKind, SpringModel, TorqueEval};
use crate::scene::load;
use crate::study::StudyError;

/// One rapier configuration and its error against the ODE reference (rigid
/// normal force, rtol 1e-12).
#[derive(Debug, Clone, Serialize)]
pub struct RapierRow {
    /// Time step, s (`engine.dt_s`).
    pub dt_s: f64,
    /// Substeps per step (`engine.substeps`).
    pub substeps: usize,
    /// PGS iterations per substep (`engine.solver_iterations`).
    pub solver_iterations: usize,
    /// How the joint torque is evaluated over a step (`engine.torque`).
    pub torque: TorqueEval,
    /// How the pendulum is attached (`engine.joint`).
    pub joint: JointKind,
    /// How the spring and damper are realised (`engine.spring`).
    pub spring: SpringModel,
    /// Largest |θ_rapier − θ_ODE| over the common samples, rad.
    pub max_theta_rad: f64,
    /// Largest |x_rapier − x_ODE| over the common samples, m.
    pub max_x_m: f64,
    /// |x_rapier − x_ODE| at the last common sample, m.
    pub final_x_abs_m: f64,
    /// Fraction of samples in the same contact mode as the ODE.
    pub mode_agreement: f64,
    /// Wall-clock time of the rapier run, s.
    pub wall_s: f64,
    /// rapier steps per wall-clock second, 1/s.
    pub steps_per_s: f64,
}

/// The ODE at one rtol, against the ODE at rtol 1e-13.
#[derive(Debug, Clone, Serialize)]
pub struct OdeRow {
    /// Relative tolerance of this run (dimensionless).
    pub rtol: f64,
    /// Largest |θ − θ_(rtol 1e-13)| over the common samples, rad.
    pub max_theta_rad: f64,
    /// |x − x_(rtol 1e-13)| at the last common sample, m.
    pub final_x_abs_m: f64,
    /// Right-hand-side evaluations the integrator made (0 if not reported).
    pub rhs_evals: u64,
}

/// The convergence study's results for one scene.
#[derive(Debug, Clone, Serialize)]
pub struct Study {
    /// Scene name.
    pub scene: String,
    /// Simulated time of each run, s.
    pub duration_s: f64,
    /// One row per rapier configuration tried.
    pub rapier: Vec<RapierRow>,
    /// Least-squares slope of log error against log dt (substeps 1, default torque).
    pub order_theta: f64,
    /// Observed order for max |Δx|: least-squares slope of log error against log dt (same rows).
    pub order_x: f64,
    /// One row per ODE rtol tried (1e-6 … 1e-12).
    pub ode: Vec<OdeRow>,
    /// The ODE reference's own rtol.
    pub reference_rtol: f64,
    /// Index in `rapier` of the row at the scene's own engine settings (the
    /// defaults, unless the scene or `--set` changed them).
    pub settings_row: Option<usize>,
}

/// rapier time steps tried, s.
pub const DTS: [f64; 10] = [1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5];
/// Substep counts tried at every dt.
pub const SUBSTEPS: [usize; 4] = [1, 2, 4, 8];
/// The multibody joint's realisations tried at dt = 1e-3 and 1e-4 (issue 12 §3).
pub const MULTIBODY_SPRINGS: [SpringModel; 2] = [SpringModel::JointMotor, SpringModel::Torque];
/// PGS iterations tried at dt = 1e-3 and 1e-4.
pub const SOLVER_ITERATIONS: [usize; 5] = [1, 2, 4, 8, 12];
const REFERENCE_RTOL: f64 = 1e-12;

fn slope(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> =
        points.iter().filter(|p| p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) =
        (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// One rapier configuration of the study: (dt, substeps, torque, solver
/// iterations, joint, spring).
type Config = (f64, usize, TorqueEval, usize, JointKind, SpringModel);

/// The study's rapier configurations around `base`'s settings.
fn configs(base: &crate::model::Model) -> Vec<Config> {
    let default_torque = base.engine().torque;
    let pgs = base.engine().solver_iterations;
    let (joint0, spring0) = (base.engine().joint, base.engine().spring);
    let mut configs: Vec<Config> = Vec::new();
    for &dt in &DTS {
        for &ss in &SUBSTEPS {
            configs.push((dt, ss, default_torque, pgs, joint0, spring0));
        }
        for t in [TorqueEval::Explicit, TorqueEval::Leapfrog, TorqueEval::Midstep] {
            if t != default_torque {
                configs.push((dt, 1, t, pgs, joint0, spring0));
            }
        }
        if dt == 1e-3 || dt == 1e-4 {
            for it in SOLVER_ITERATIONS {
                if it != pgs {
                    configs.push((dt, 1, default_torque, it, joint0, spring0));
                }
            }
            for sp in MULTIBODY_SPRINGS {
                if (JointKind::Multibody, sp) != (joint0, spring0) {
                    configs.push((dt, 1, default_torque, pgs, JointKind::Multibody, sp));
                }
            }
        }
    }
    configs
}

/// The study's scene with `sets`, over `duration_s`.
fn base_model(
    scene: &str,
    sets: &[String],
    duration_s: f64,
) -> Result<crate::model::Model, StudyError> {
    let mut all = sets.to_vec();
    all.push(format!("run.duration_s={duration_s}"));
    Ok(load(scene, &all)?)
}

/// Shortest study: every step size takes at least this many steps.
const MIN_STEPS: f64 = 10.0;

/// Check the study on `scene` over `duration_s` before any work, as a run
/// is checked (`plan::check_cost`): each step size takes at least
/// `MIN_STEPS` steps (an order from runs shorter than a step meant
/// nothing), the rapier work summed over the configurations and the ODE
/// references stay within the limits of one run. The estimated seconds.
pub fn check(scene: &str, sets: &[String], duration_s: f64) -> Result<f64, StudyError> {
    use crate::plan::{MAX_RIGID_STEPS, RIGID_STEPS_PER_S};
    let base = base_model(scene, sets, duration_s)?;
    let longest = DTS.iter().copied().fold(0.0, f64::max);
    use crate::error::num;
    let bad =
        |m: String| StudyError::Input(format!("--convergence-duration-s {}: {m}", num(duration_s)));
    if duration_s < MIN_STEPS * longest {
        return Err(bad(format!(
            "the study's longest step is {} s; give at least {} s, so that every step size \
             takes {MIN_STEPS} steps or more (the default is 10 s)",
            num(longest),
            num(MIN_STEPS * longest)
        )));
    }
    let work: f64 = configs(&base)
        .iter()
        .map(|&(dt, ss, _, it, ..)| (duration_s / dt).round() * (ss * it) as f64)
        .sum();
    let seconds = work / RIGID_STEPS_PER_S;
    if work > MAX_RIGID_STEPS {
        let most = duration_s * MAX_RIGID_STEPS / work;
        return Err(bad(format!(
            "the study's {} rapier runs take {work:.3e} step-iterations together (about {}); \
             the limit is {MAX_RIGID_STEPS:e}: give at most {most:.3} s (the default is 10 s)",
            configs(&base).len(),
            crate::plan::hours(seconds)
        )));
    }
    // The ODE references: one a configuration, and five of the ODE's own rows.
    let ode = crate::engine::Engine::Ode;
    crate::plan::check_cost(&base, ode)?;
    Ok(seconds + crate::plan::study_seconds(&base, ode, configs(&base).len() + 5, 1))
}

/// Run the study on `scene` (with `sets`), over `duration_s`.
pub fn study(scene: &str, sets: &[String], duration_s: f64) -> Result<Study, StudyError> {
    let base = base_model(scene, sets, duration_s)?;
    let sim = |source| StudyError::sim(format!("convergence study on `{scene}`"), source);
    let default_torque = base.engine().torque;
    let mut rows = Vec::new();
    let pgs = base.engine().solver_iterations;
    let (joint0, spring0) = (base.engine().joint, base.engine().spring);
    let configs = configs(&base);
    for (dt, ss, torque, it, joint, spring) in configs {
        let m = base.with_engine(EngineSettings {
            dt_s: dt,
            substeps: ss,
            torque,
            solver_iterations: it,
            joint,
            spring,
            ..*base.engine()
        });
        let start = Instant::now();
        let rapier = crate::rigid::run(&m).map_err(sim)?;
        let wall = start.elapsed().as_secs_f64();
        let (dt, every, n_steps) = crate::rigid::sampling(&m);
        let reference = crate::ode::run_on_grid(
            &m.with_normal_force(NormalForce::Rigid)
                .with_ode(m.ode().at_rtol(REFERENCE_RTOL))
                .with_duration_tau(m.scale().tau(n_steps as f64 * dt)),
            m.scale().tau(every as f64 * dt),
        )
        .map_err(sim)?;
        let c = compare(&reference, &rapier, MATCH_WINDOW_S);
        rows.push(RapierRow {
            dt_s: dt,
            substeps: ss,
            solver_iterations: it,
            torque,
            joint,
            spring,
            max_theta_rad: c.max_theta_rad,
            max_x_m: c.max_x_m,
            final_x_abs_m: c.final_x_abs_m,
            mode_agreement: c.mode_agreement,
            wall_s: wall,
            steps_per_s: n_steps as f64 / wall,
        });
    }
    let at_settings = |r: &RapierRow| {
        r.substeps == 1
            && r.torque == default_torque
            && r.solver_iterations == pgs
            && (r.joint, r.spring) == (joint0, spring0)
    };
    let settings_row = rows.iter().position(|r| {
        at_settings(r) && r.dt_s == base.engine().dt_s && base.engine().substeps == 1
    });
    let base_rows: Vec<&RapierRow> = rows.iter().filter(|r| at_settings(r)).collect();
    let order_theta =
        slope(&base_rows.iter().map(|r| (r.dt_s, r.max_theta_rad)).collect::<Vec<_>>());
    let order_x = slope(&base_rows.iter().map(|r| (r.dt_s, r.max_x_m)).collect::<Vec<_>>());

    let ode_ref = crate::ode::run(&base.with_ode(base.ode().at_rtol(1e-13))).map_err(sim)?;
    let mut ode = Vec::new();
    for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
        let t = crate::ode::run(&base.with_ode(base.ode().at_rtol(rtol))).map_err(sim)?;
        let c = compare(&ode_ref, &t, MATCH_WINDOW_S);
        ode.push(OdeRow {
            rtol,
            max_theta_rad: c.max_theta_rad,
            final_x_abs_m: c.final_x_abs_m,
            rhs_evals: t.engine_stats["rhs_evals"].as_u64().unwrap_or(0),
        });
    }
    Ok(Study {
        scene: scene.to_string(),
        duration_s,
        rapier: rows,
        order_theta,
        order_x,
        ode,
        reference_rtol: REFERENCE_RTOL,
        settings_row,
    })
}
