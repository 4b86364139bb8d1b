//! The profile-optimisation study behind `capsim optimize`: each tracking
//! model's best profile (ODE in the loop) and the rapier cross-check of the
//! start and the optimum.

use serde::Serialize;

use super::StudyError;
use crate::analysis::optimize::{Candidate, Goal, OptimizeResult, optimize, with_profile};
use crate::analysis::tracking::cycle_metrics;
use crate::model::Model;

/// What was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OptimizeSettings {
    /// Bound on |T|, N m.
    pub torque_limit_nm: f64,
    /// What to maximise.
    pub goal: Goal,
    /// With [`Goal::Travel`]: the bound on ∫|Tθ̇| dt per cycle, J.
    pub energy_limit_j: f64,
    /// Nelder–Mead iterations.
    pub iters: u64,
}

impl OptimizeSettings {
    /// Range checks of the user's numbers (the error names the flag).
    pub fn validate(&self) -> Result<(), StudyError> {
        let bad = |flag: &str, v: f64, rule: &str| {
            Err(StudyError::Input(format!("--{flag} {}: {rule}", crate::error::num(v))))
        };
        let (min, max) = (crate::scene::load::MIN_MAGNITUDE, crate::scene::load::MAX_MAGNITUDE);
        // The bounds on every number a scene takes (1e-320 printed as 320
        // digits in the report).
        let rule = format!("must be a number from {min:e} to {max:e}");
        let ok = |v: f64| v.is_finite() && (min..=max).contains(&v);
        if !ok(self.torque_limit_nm) {
            return bad("torque-limit-nm", self.torque_limit_nm, &rule);
        }
        if !ok(self.energy_limit_j) {
            return bad("energy-limit-j", self.energy_limit_j, &rule);
        }
        if !(1..=100_000).contains(&self.iters) {
            // The count as given (as an f64, 2^64 - 1 read 1.8446744073709552e19).
            return Err(StudyError::Input(format!(
                "--iters {}: must be a whole number from 1 to 100000",
                self.iters
            )));
        }
        Ok(())
    }
}

/// One model's optimisation.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizedScene {
    /// Scene name.
    pub scene: String,
    /// Start (the scene's own profile) and optimum.
    pub result: OptimizeResult,
    /// Travel of cycle 2 on rapier with the start profile, cm.
    pub rapier_start_cm: f64,
    /// … and with the optimum, cm.
    pub rapier_best_cm: f64,
    /// Travel per cycle below which the report says there is none, m:
    /// [`NO_TRAVEL_PER_LENGTH`] of the pendulum's length.
    pub no_travel_m: f64,
}

/// Travel per cycle that counts as none, per metre of the pendulum's
/// length: 3 µm for l = 0.3 m, far above a frictionless run's travel, which
/// is integration error (6e-12 and -3e-10 m at `--set params.mu=0`), and
/// far below any travel a profile is chosen for (centimetres). Relative,
/// so that a robot ten times smaller is judged alike.
pub const NO_TRAVEL_PER_LENGTH: f64 = 1e-5;

/// The study: one entry per model.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeStudy {
    /// Scene names as given on the command line (for the regenerate line).
    pub scenes: Vec<String>,
    /// The settings used.
    pub settings: OptimizeSettings,
    /// Results, in the order of the models.
    pub results: Vec<OptimizedScene>,
}

/// Travel of cycle 2 on the rapier engine, cm.
fn rapier_cycle_cm(base: &Model, c: &Candidate) -> Result<f64, StudyError> {
    let m = with_profile(base, c.theta0_rad, c.p2_over_p1, c.t_s).ok_or_else(|| {
        StudyError::Numerics(format!("`{}`: the profile does not build", base.name()))
    })?;
    let t = crate::rigid::run(&m)
        .map_err(|e| StudyError::sim(format!("rapier on the profile of `{}`", base.name()), e))?;
    let cm = cycle_metrics(&m, &t);
    Ok(cm.get(2).map_or(f64::NAN, |c| c.displacement_m * 100.0))
}

/// Optimise each model's profile and cross-check start and optimum on rapier.
pub fn optimize_study(
    models: &[Model],
    settings: OptimizeSettings,
) -> Result<OptimizeStudy, StudyError> {
    settings.validate()?;
    let mut results = vec![];
    for base in models {
        super::tracking::check_tracking_model(base)?;
        let s = &settings;
        let result = optimize(base, s.torque_limit_nm, s.goal, s.energy_limit_j, s.iters)
            .map_err(|e| StudyError::Numerics(format!("{}: {e}", base.name())))?;
        results.push(OptimizedScene {
            scene: base.name().to_string(),
            rapier_start_cm: rapier_cycle_cm(base, &result.start)?,
            rapier_best_cm: rapier_cycle_cm(base, &result.best)?,
            no_travel_m: NO_TRAVEL_PER_LENGTH * base.scale().l_m,
            result,
        });
    }
    Ok(OptimizeStudy {
        scenes: models.iter().map(|m| m.name().to_string()).collect(),
        settings,
        results,
    })
}
