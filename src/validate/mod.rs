//! The validation harness: run a scene on both engines, measure how far the
//! rigid-body engine is from the analytic model, check tolerances, and study
//! convergence in dt.

pub mod cases;
pub mod convergence;
pub mod friction;
pub mod metrics;

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::engine::Engine;
use crate::error::SimError;
use crate::model::{Model, ModelCard, NormalForce};
use crate::scene::load;
use crate::study::StudyError;
use crate::trace::{Summary, Trace};
pub use cases::Case;
pub use metrics::{Metrics, compare};

/// Switches of the two engines within this time of each other are partners.
pub const MATCH_WINDOW_S: f64 = 0.05;

/// A metric outside its limit.
#[derive(Debug, Clone, Serialize)]
pub struct Failure {
    /// Name of the metric, as in `metrics.json`.
    pub metric: String,
    /// The measured value.
    pub value: f64,
    /// The limit it breaks.
    pub limit: f64,
    /// "max" (value must be ≤ limit) or "at_least".
    pub kind: &'static str,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rel = if self.kind == "max" { "<=" } else { ">=" };
        write!(f, "{} = {:.4e}, limit {rel} {:.4e}", self.metric, self.value, self.limit)
    }
}

/// The traces of one cross-check: rapier and the ODE in both variants, at the
/// same instants.
pub struct CrossCheck {
    /// The robot that was run, as the report shows it.
    pub card: ModelCard,
    /// The rigid-body (rapier) engine's trace.
    pub rapier: Trace,
    /// The ODE engine's trace with the rigid normal force.
    pub rigid: Trace,
    /// The ODE engine's trace with the paper's normal force.
    pub paper: Trace,
}

/// Run `model` on rapier and on the ODE (both variants) at rapier's sample instants.
pub fn cross_check(model: &Model) -> Result<CrossCheck, SimError> {
    cross_check_until(model, &AtomicBool::new(false))
}

/// [`cross_check`], stopped with [`SimError::Interrupted`] once `cancel` is
/// set (Python's Ctrl-C).
pub fn cross_check_until(model: &Model, cancel: &AtomicBool) -> Result<CrossCheck, SimError> {
    let rapier = crate::rigid::run_until(model, cancel)?;
    let (dt, every, n_steps) = crate::rigid::sampling(model);
    let m = model.with_duration_tau(model.scale().tau(n_steps as f64 * dt));
    let step = model.scale().tau(every as f64 * dt);
    let ode = |n| crate::ode::run::run_on_grid_until(&m.with_normal_force(n), step, cancel);
    let (rigid, paper) = (ode(NormalForce::Rigid)?, ode(NormalForce::Paper)?);
    Ok(CrossCheck { card: model.card(), rapier, rigid, paper })
}

#[derive(Debug, Clone, Serialize)]
/// The outcome of one validation case: metrics of both comparisons, summaries and failures.
pub struct CaseResult {
    /// Name of the case.
    pub case: String,
    /// Scene the case runs.
    pub scene: String,
    /// `--set` overrides applied to the scene.
    pub set: Vec<String>,
    /// Why the case's tolerances are what they are.
    pub why: String,
    /// Rapier measured against the ODE with the rigid normal force (the limits apply to these).
    pub vs_rigid: Metrics,
    /// Rapier measured against the ODE with the paper's normal force.
    pub vs_paper: Metrics,
    /// Summary of the rapier run.
    pub rapier: Summary,
    /// Summary of the ODE run, rigid normal force.
    pub ode_rigid: Summary,
    /// Summary of the ODE run, paper normal force.
    pub ode_paper: Summary,
    /// Metrics outside their limits (empty when the case passes).
    pub failures: Vec<Failure>,
    /// Whether the case's limits applied (see [`Case::checked`]).
    pub checked: bool,
}

impl CaseResult {
    /// Checked and within every limit.
    pub fn passed(&self) -> bool {
        self.checked && self.failures.is_empty()
    }

    /// `pass`, `FAIL` or `unchecked` (no limits apply to this run).
    pub fn status(&self) -> &'static str {
        if !self.checked {
            "unchecked"
        } else if self.failures.is_empty() {
            "pass"
        } else {
            "FAIL"
        }
    }
}

/// The case's scene with its overrides, checked as its run needs it (the
/// cross-check keeps its three traces in memory): what a caller checks of
/// every case before any work or lock.
pub fn load_case(case: &Case) -> Result<Model, StudyError> {
    let model = if case.builtin {
        crate::scene::load::load_builtin(&case.scene, &case.set)?
    } else {
        load(&case.scene, &case.set)?
    };
    crate::plan::check_in_memory(&model, &[Engine::Ode, Engine::Rapier])?;
    Ok(model)
}

/// Run one case; the traces are returned for plotting.
pub fn run_case(case: &Case) -> Result<(CaseResult, CrossCheck), StudyError> {
    run_case_until(case, &AtomicBool::new(false))
}

/// [`run_case`], stopped once `cancel` is set (Python's Ctrl-C): the
/// engine's [`SimError::Interrupted`].
pub fn run_case_until(
    case: &Case,
    cancel: &AtomicBool,
) -> Result<(CaseResult, CrossCheck), StudyError> {
    let model = load_case(case)?;
    let cc = cross_check_until(&model, cancel)
        .map_err(|source| StudyError::sim(format!("case `{}`", case.name), source))?;
    let vs_rigid = compare(&cc.rigid, &cc.rapier, MATCH_WINDOW_S);
    let vs_paper = compare(&cc.paper, &cc.rapier, MATCH_WINDOW_S);
    let mut failures = Vec::new();
    for (kind, limits) in [("max", &case.max), ("at_least", &case.at_least)] {
        for (metric, &limit) in limits {
            let value = vs_rigid.get(metric).ok_or_else(|| {
                StudyError::Input(format!(
                    "case `{}`: unknown metric `{metric}` in its tolerances (valid: the number keys of metrics.json)",
                    case.name
                ))
            })?;
            let ok = if kind == "max" { value <= limit } else { value >= limit };
            if !ok {
                failures.push(Failure { metric: metric.clone(), value, limit, kind });
            }
        }
    }
    let result = CaseResult {
        case: case.name.clone(),
        scene: case.scene.clone(),
        set: case.set.clone(),
        why: case.why.clone(),
        vs_rigid,
        vs_paper,
        rapier: Summary::of(&cc.rapier),
        ode_rigid: Summary::of(&cc.rigid),
        ode_paper: Summary::of(&cc.paper),
        failures,
        checked: case.checked,
    };
    Ok((result, cc))
}
