//! The numbers behind `capsim plot`: one run of the scene and its Poincaré
//! section, computed once and handed to [`crate::report::figures`].

use serde::Serialize;

use super::StudyError;
use crate::analysis::poincare::{Section, SectionSettings, section};
use crate::engine::Engine;
use crate::model::Model;
use crate::trace::Trace;

/// A run and its section.
#[derive(Debug, Clone, Serialize)]
pub struct SceneFigures {
    /// The engine's trace at the scene's output interval.
    pub trace: Trace,
    /// The section after `transient` forcing periods (None if the input has
    /// no period).
    pub section: Option<Section>,
    /// Forcing periods dropped before the section's points.
    pub transient: usize,
}

/// What [`scene_figures`] checks before its work (the caller may check it
/// before touching the output): the run's cost, its trace in memory, and
/// `transient` below the run's forcing periods, whose number it returns.
pub fn check(model: &Model, engine: Engine, transient: Option<usize>) -> Result<usize, StudyError> {
    // The trace is kept in memory for the plots.
    crate::plan::check_in_memory(model, &[engine])?;
    let periods = model.period_tau().map_or(0, |t| (model.duration_tau() / t).floor() as usize);
    if let Some(t) = transient
        && t >= periods
        && periods > 0
    {
        return Err(StudyError::Input(format!(
            "--transient {t}: the run has {periods} whole forcing period{}; give {} (the default is half: {})",
            if periods == 1 { "" } else { "s" },
            if periods == 1 { "0".to_string() } else { format!("0 to {}", periods - 1) },
            periods / 2
        )));
    }
    Ok(periods)
}

/// Run `model` on `engine` and take the section after `transient` periods
/// (default: half the run). The ODE's section comes from its dense output;
/// rapier's from a run sampled every 1 ms (the output grid beats with the
/// forcing period and would scatter interpolated points).
pub fn scene_figures(
    model: &Model,
    engine: Engine,
    transient: Option<usize>,
) -> Result<SceneFigures, StudyError> {
    let periods = check(model, engine, transient)?;
    let trace = engine.run(model).map_err(|e| {
        StudyError::sim(format!("{} engine on `{}`", engine.name(), model.name()), e)
    })?;
    let transient = transient.unwrap_or(periods / 2).min(periods);
    let settings = SectionSettings {
        transient_periods: transient,
        record_periods: periods - transient,
        ..Default::default()
    };
    let section = model.period_tau().map(|_| match engine {
        Engine::Ode => section(model, engine, &settings),
        Engine::Rapier => section(model, engine, &SectionSettings { period_tol: 1e-4, ..settings }),
    });
    Ok(SceneFigures { trace, section, transient })
}
