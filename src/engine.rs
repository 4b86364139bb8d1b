//! The engines behind one call: a validated model in, a trace out.

use clap::ValueEnum;
use serde::Serialize;

use crate::error::SimError;
use crate::model::Model;
use crate::trace::Trace;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The analytic ODE model with exact stick-slip switching.
    Ode,
    /// The rigid-body model in rapier.
    Rapier,
}

impl Engine {
    pub fn name(self) -> &'static str {
        match self {
            Engine::Ode => "ode",
            Engine::Rapier => "rapier",
        }
    }

    pub fn run(self, model: &Model) -> Result<Trace, SimError> {
        match self {
            Engine::Ode => crate::ode::run(model),
            Engine::Rapier => crate::rigid::run(model),
        }
    }
}
