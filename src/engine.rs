//! The engines behind one call: a validated model in, a trace out.

use clap::ValueEnum;
use serde::Serialize;

use crate::error::SimError;
use crate::model::Model;
use crate::trace::{RunMeta, Trace, TraceObserver};

/// The two engines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The analytic ODE model with exact stick-slip switching.
    Ode,
    /// The rigid-body model in rapier.
    Rapier,
}

impl Engine {
    /// `ode` or `rapier` (directory and column names).
    pub fn name(self) -> &'static str {
        match self {
            Engine::Ode => "ode",
            Engine::Rapier => "rapier",
        }
    }

    /// Run `model`, collecting the trace in memory.
    pub fn run(self, model: &Model) -> Result<Trace, SimError> {
        match self {
            Engine::Ode => crate::ode::run(model),
            Engine::Rapier => crate::rigid::run(model),
        }
    }

    /// Run `model`, streaming samples and switches to `out` as they are made.
    pub fn run_streaming(
        self,
        model: &Model,
        out: &mut dyn TraceObserver,
    ) -> Result<RunMeta, SimError> {
        match self {
            Engine::Ode => crate::ode::run::run_streaming(model, model.output_interval_tau(), out),
            Engine::Rapier => crate::rigid::engine::run_streaming(model, out),
        }
    }
}
