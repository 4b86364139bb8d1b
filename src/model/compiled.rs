//! The validated, immutable description of one simulation: what a scene file
//! compiles to (MuJoCo's model/data split: engines take `&Model` and own their
//! state, so any number of runs can share one).

use serde::Serialize;

use super::equations::{Equations, NormalForce};
use super::friction::Friction;
use super::params::{Dimensionless, Physical, Scale};
use crate::control::Input;
use crate::rigid::EngineSettings;

/// Initial state, dimensionless (θ, θ', X, X').
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Initial {
    pub theta: f64,
    pub theta_d: f64,
    pub x: f64,
    pub x_d: f64,
}

/// ODE solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OdeSettings {
    pub rtol: f64,
    pub atol: f64,
    /// Largest step in τ.
    pub max_step: f64,
}

impl Default for OdeSettings {
    fn default() -> Self {
        Self { rtol: 1e-10, atol: 1e-12, max_step: 0.25 }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    pub description: String,
    pub params: Dimensionless,
    pub scale: Scale,
    pub normal_force: NormalForce,
    pub friction: Friction,
    pub input: Input,
    pub initial: Initial,
    /// Run length in τ.
    pub duration_tau: f64,
    /// Trace sampling interval in τ.
    pub output_interval_tau: f64,
    pub ode: OdeSettings,
    pub engine: EngineSettings,
    /// The scene's `[sweep]` defaults, if any: (param, from, to, steps).
    pub sweep: Option<(String, f64, f64, usize)>,
}

impl Model {
    pub fn equations(&self) -> Equations {
        Equations { p: self.params, normal_force: self.normal_force, friction: self.friction }
    }

    pub fn physical(&self) -> Physical {
        self.params.to_physical(&self.scale)
    }
}
