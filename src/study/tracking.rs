//! The tracking study behind `capsim track` (paper Secs. 4–5, Fig. 14):
//! every tracking model on both engines, per-cycle metrics, the contact
//! constraints along the profile and the data of the Fig. 14 plots.

use serde::Serialize;

use super::StudyError;
use crate::analysis::tracking::profile_of;
use crate::analysis::tracking::{ConstraintCheck, CycleMetrics, check_constraints, cycle_metrics};
use crate::engine::Engine;
use crate::model::{Model, NormalForce};
use crate::trace::Summary;

/// Samples of the constraint check per cycle.
pub const CONSTRAINT_SAMPLES: usize = 4000;

/// One engine's run of one tracking model.
#[derive(Debug, Clone, Serialize)]
pub struct TrackingRun {
    /// Which engine.
    pub engine: Engine,
    /// Cycle 0 is the whole run, then 1, 2, ….
    pub cycles: Vec<CycleMetrics>,
    /// The run's energy-balance residual.
    pub energy_residual_rel: f64,
    /// When the normal force reached zero (s), where the run stopped: the
    /// cycles are the whole ones before it. `None`: no lift-off.
    pub liftoff_t_s: Option<f64>,
}

impl TrackingRun {
    /// Metrics over the whole run.
    pub fn total(&self) -> Option<&CycleMetrics> {
        self.cycles.first()
    }
}

/// The time series of the paper's Fig. 14 (ODE, one model).
#[derive(Debug, Clone, Serialize)]
pub struct Fig14 {
    /// The profile's period, s.
    pub period_s: f64,
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// Capsule displacement, m.
    pub x_m: Vec<f64>,
    /// Motor torque, N m.
    pub torque_nm: Vec<f64>,
    /// Pendulum angle, rad.
    pub theta_rad: Vec<f64>,
    /// The profile's angle at the same instants, rad.
    pub theta_profile_rad: Vec<f64>,
}

/// One scene in one normal-force variant.
#[derive(Debug, Clone, Serialize)]
pub struct TrackingCase {
    /// Scene name.
    pub scene: String,
    /// Normal-force variant.
    pub normal_force: NormalForce,
    /// Constraints (9) and (11) along the desired profile.
    pub constraints: ConstraintCheck,
    /// ODE then rapier.
    pub runs: Vec<TrackingRun>,
    /// Fig. 14 data (ODE run of this case).
    pub fig14: Fig14,
}

impl TrackingCase {
    /// The run of `engine`, if made.
    fn of_engine(&self, engine: Engine) -> Option<&TrackingRun> {
        self.runs.iter().find(|r| r.engine == engine)
    }

    /// The ODE engine's run, if made (what the reports compare against).
    pub fn ode(&self) -> Option<&TrackingRun> {
        self.of_engine(Engine::Ode)
    }

    /// The rigid-body engine's run, if made.
    pub fn rapier(&self) -> Option<&TrackingRun> {
        self.of_engine(Engine::Rapier)
    }
}

/// The whole study, in the order the models were given.
#[derive(Debug, Clone, Serialize)]
pub struct TrackingStudy {
    /// One entry per model.
    pub cases: Vec<TrackingCase>,
}

impl TrackingStudy {
    /// The runs that lifted off: (scene, normal force, engine, time s).
    pub fn liftoffs(&self) -> Vec<(&str, NormalForce, Engine, f64)> {
        let mut out = vec![];
        for c in &self.cases {
            for r in &c.runs {
                if let Some(t) = r.liftoff_t_s {
                    out.push((c.scene.as_str(), c.normal_force, r.engine, t));
                }
            }
        }
        out
    }
}

/// A model fit for the study: a tracking scene (a `[control]` table).
pub fn check_tracking_model(model: &Model) -> Result<(), StudyError> {
    match profile_of(model) {
        Some(_) => Ok(()),
        None => Err(StudyError::Input(format!(
            "`{}` has no [control] table: not a tracking scene (try table1-tracking or pdc-tracking)",
            model.name()
        ))),
    }
}

fn fig14(model: &Model, trace: &crate::trace::Trace) -> Fig14 {
    let period_s = profile_of(model).map_or(f64::NAN, |p| model.scale().t_s(p.period()));
    let col = |f: fn(&crate::trace::Sample) -> f64| trace.samples.iter().map(f).collect();
    let theta_profile_rad = match profile_of(model) {
        Some(p) => trace.samples.iter().map(|s| p.eval(s.tau).0).collect(),
        None => vec![],
    };
    Fig14 {
        period_s,
        t_s: col(|s| s.t_s),
        x_m: col(|s| s.x_m),
        torque_nm: col(|s| s.torque_nm),
        theta_rad: col(|s| s.theta_rad),
        theta_profile_rad,
    }
}

/// Run every model on both engines.
pub fn tracking(models: &[Model]) -> Result<TrackingStudy, StudyError> {
    let mut cases = vec![];
    for model in models {
        check_tracking_model(model)?;
        // Both engines' traces are kept in memory for the report.
        crate::plan::check_in_memory(model, &[Engine::Ode, Engine::Rapier])?;
        let constraints = check_constraints(model, CONSTRAINT_SAMPLES)
            .ok_or_else(|| StudyError::Input(format!("`{}`: no profile", model.name())))?;
        let run = |engine: Engine| {
            engine.run(model).map_err(|e| {
                StudyError::sim(format!("{} engine on `{}`", engine.name(), model.name()), e)
            })
        };
        let summarise = |engine: Engine, trace: &crate::trace::Trace| {
            let summary = Summary::of(trace);
            TrackingRun {
                engine,
                cycles: cycle_metrics(model, trace),
                energy_residual_rel: summary.energy_residual_rel,
                liftoff_t_s: summary.liftoff_t_s,
            }
        };
        let ode = run(Engine::Ode)?;
        let rapier = run(Engine::Rapier)?;
        cases.push(TrackingCase {
            scene: model.name().to_string(),
            normal_force: model.normal_force(),
            constraints,
            runs: vec![summarise(Engine::Ode, &ode), summarise(Engine::Rapier, &rapier)],
            fig14: fig14(model, &ode),
        });
    }
    Ok(TrackingStudy { cases })
}
