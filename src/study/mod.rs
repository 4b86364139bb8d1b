//! Studies: functions from models loaded once to typed, serialisable
//! results (hyperfine's `Scheduler`). Nothing here prints or renders; the
//! renderers in [`crate::report`] take these results.

use crate::error::{OutputError, SceneError, SimError};

/// Why a study could not produce its result.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A scene or override that does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A run inside the study failed; `context` names the run.
    #[error("{context}: {source}")]
    Sim {
        /// Which run (scene, case, parameter values).
        context: String,
        /// Why it failed.
        source: SimError,
    },
    /// The study was given something it cannot work with (a scene that is
    /// not a tracking scene, an unknown metric name, a bad range).
    #[error("{0}")]
    Input(String),
    /// The study's own numerics failed (no convergence, an optimiser error).
    #[error("{0}")]
    Numerics(String),
    /// Reading or writing files the study works from.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The normal force reaches zero where the study needs contact (exit 3,
    /// as a run that lifts off).
    #[error("{0}")]
    Liftoff(String),
}

impl StudyError {
    /// True when the user's input is at fault (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        match self {
            StudyError::Scene(_) | StudyError::Input(_) => true,
            StudyError::Output(e) => e.is_bad_input(),
            _ => false,
        }
    }

    /// A failed run, with what it was.
    pub fn sim(context: impl Into<String>, source: SimError) -> StudyError {
        StudyError::Sim { context: context.into(), source }
    }
}

pub mod claims;
pub mod figures;
pub mod optimize;
pub mod tracking;
