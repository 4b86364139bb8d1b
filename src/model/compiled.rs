//! The validated, read-only description of one simulation: what a scene file
//! compiles to (MuJoCo's model/data split: engines take `&Model` and own their
//! state, so any number of runs can share one).
//!
//! Fields are private: a `Model` is made only by the scene compiler
//! ([`crate::scene`]) and changed only through the `with_*` builders, each of
//! which returns a new model whose derived values agree with the change.
//! There is one source for every number: μ lives in the friction law, h and ω
//! in the parameters (the harmonic input reads them), the tracking controller
//! reads the model's equations at every call.

use serde::{Deserialize, Serialize};

use super::equations::{Equations, NormalForce};
use super::friction::Friction;
use super::params::{Dimensionless, Physical, Scale};
use crate::control::Input;
use crate::rigid::EngineSettings;

/// Initial state, dimensionless (θ, θ', X, X').
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Initial {
    /// θ(0), rad.
    pub theta: f64,
    /// θ'(0) = dθ/dτ.
    pub theta_d: f64,
    /// X(0) = x(0)/l.
    pub x: f64,
    /// X'(0) = dX/dτ.
    pub x_d: f64,
}

/// ODE solver settings: every knob of the analytic engine, in one place
/// (the `[ode]` table of a scene; missing keys take these defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OdeSettings {
    /// Relative tolerance of DOP853. Default 1e-10 (energy residual ~1e-11).
    pub rtol: f64,
    /// Absolute tolerance. Default 1e-12.
    pub atol: f64,
    /// Largest step in τ (the event sampling assumes steps resolve the
    /// motion). Default 0.25.
    pub max_step: f64,
}

impl Default for OdeSettings {
    fn default() -> Self {
        Self { rtol: 1e-10, atol: 1e-12, max_step: 0.25 }
    }
}

impl OdeSettings {
    /// Range checks; the error names the key and what would be valid.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let bad = |k, v: f64, rule: &str| Err((k, format!("{} {rule}", crate::error::num(v))));
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol < 1.0) {
            return bad("rtol", self.rtol, "must be in (0, 1)");
        }
        if self.rtol < 1e-15 {
            return bad("rtol", self.rtol, "must be >= 1e-15 (below f64 resolution)");
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return bad("atol", self.atol, "must be a finite number > 0");
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return bad("max_step", self.max_step, "must be a finite number > 0");
        }
        Ok(())
    }

    /// The same settings at another relative tolerance (atol = rtol / 100).
    pub fn at_rtol(self, rtol: f64) -> Self {
        Self { rtol, atol: rtol * 1e-2, ..self }
    }
}

/// The scene's `[sweep]` defaults for `capsim sweep`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepDefaults {
    /// Dotted scene key, e.g. `params.rho`.
    pub param: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
}

/// Everything the scene compiler decides; [`Model::compile`] turns it into a
/// read-only model.
#[derive(Debug, Clone)]
pub struct ModelParts {
    /// Scene name (a safe identifier).
    pub name: String,
    /// One line for `capsim list`.
    pub description: String,
    /// λ, ρ, v, h, ω.
    pub params: Dimensionless,
    /// The units (m, l, g).
    pub scale: Scale,
    /// Which normal force the friction law sees.
    pub normal_force: NormalForce,
    /// The friction law (the only μ).
    pub friction: Friction,
    /// The motor torque law.
    pub input: Input,
    /// Initial state.
    pub initial: Initial,
    /// Run length in τ.
    pub duration_tau: f64,
    /// Trace sampling interval in τ.
    pub output_interval_tau: f64,
    /// ODE engine settings.
    pub ode: OdeSettings,
    /// Rigid-body engine settings.
    pub engine: EngineSettings,
    /// `[sweep]` defaults, if any.
    pub sweep: Option<SweepDefaults>,
}

/// A compiled scene: parameters, inputs and engine settings, read-only.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    description: String,
    params: Dimensionless,
    scale: Scale,
    normal_force: NormalForce,
    friction: Friction,
    input: Input,
    initial: Initial,
    duration_tau: f64,
    output_interval_tau: f64,
    ode: OdeSettings,
    engine: EngineSettings,
    sweep: Option<SweepDefaults>,
}

impl Model {
    /// The model of already validated parts (the scene compiler's last step).
    pub fn compile(p: ModelParts) -> Model {
        Model {
            name: p.name,
            description: p.description,
            params: p.params,
            scale: p.scale,
            normal_force: p.normal_force,
            friction: p.friction,
            input: p.input,
            initial: p.initial,
            duration_tau: p.duration_tau,
            output_interval_tau: p.output_interval_tau,
            ode: p.ode,
            engine: p.engine,
            sweep: p.sweep,
        }
    }

    /// Scene name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The scene's description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Dimensionless parameters λ, ρ, v, h, ω.
    pub fn params(&self) -> &Dimensionless {
        &self.params
    }
    /// For a run whose state overflowed: the largest dimensionless number
    /// when it is large enough to be the likely cause (`params.v = 4e5`
    /// ended at τ = 0 with no key named), as words to follow the error;
    /// else empty.
    pub fn overflow_cause(&self) -> String {
        let d = &self.params;
        let all =
            [("lambda", d.lambda), ("rho", d.rho), ("v", d.v), ("h", d.h), ("omega", d.omega)];
        match all.into_iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())) {
            Some((key, value)) if value.abs() >= 1e3 => format!(
                " (the scene's largest dimensionless number, {key} = {}, from params.{key} or \
                 the SI keys it comes from, is the likely cause: lower it)",
                crate::error::num(value)
            ),
            _ => String::new(),
        }
    }
    /// The units of the dimensionless model.
    pub fn scale(&self) -> &Scale {
        &self.scale
    }
    /// The normal-force variant.
    pub fn normal_force(&self) -> NormalForce {
        self.normal_force
    }
    /// The friction law.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }
    /// The motor torque law.
    pub fn input(&self) -> &Input {
        &self.input
    }
    /// Initial state (dimensionless).
    pub fn initial(&self) -> &Initial {
        &self.initial
    }
    /// Run length in τ.
    pub fn duration_tau(&self) -> f64 {
        self.duration_tau
    }
    /// Run length in s.
    pub fn duration_s(&self) -> f64 {
        self.scale.t_s(self.duration_tau)
    }
    /// Trace sampling interval in τ.
    pub fn output_interval_tau(&self) -> f64 {
        self.output_interval_tau
    }
    /// ODE settings.
    pub fn ode(&self) -> &OdeSettings {
        &self.ode
    }
    /// Rigid-body engine settings.
    pub fn engine(&self) -> &EngineSettings {
        &self.engine
    }
    /// The scene's `[sweep]` defaults.
    pub fn sweep(&self) -> Option<&SweepDefaults> {
        self.sweep.as_ref()
    }

    /// The equations of motion (parameters, normal force, friction law).
    pub fn equations(&self) -> Equations {
        Equations { p: self.params, normal_force: self.normal_force, friction: self.friction }
    }

    /// The robot in SI units.
    pub fn physical(&self) -> Physical {
        self.params.to_physical(&self.scale)
    }

    /// The input's period in τ, if it has one.
    pub fn period_tau(&self) -> Option<f64> {
        self.input.period(&self.params)
    }

    /// The motor torque at `tau` for engine state `s` (dimensionless).
    #[inline]
    pub fn torque(&self, tau: f64, s: &crate::control::InputState) -> f64 {
        self.input.torque(&self.equations(), tau, s)
    }

    /// The resolved description of this model, for `summary.json`: the
    /// parameters in SI and dimensionless form, the friction law, the
    /// initial state in SI, the run and both engines' settings.
    pub fn resolved(&self) -> serde_json::Value {
        let sc = &self.scale;
        let input = match &self.input {
            Input::Harmonic => serde_json::json!({
                "kind": "harmonic", "h": self.params.h, "omega": self.params.omega,
            }),
            Input::Tracking(t) => serde_json::json!({"kind": "tracking", "tracking": t}),
        };
        serde_json::json!({
            "scene": self.name,
            "params_dimensionless": self.params,
            "params_si": self.physical(),
            "scale": self.scale,
            "friction": self.friction,
            "normal_force": self.normal_force,
            "input": input,
            "initial": {
                "theta_rad": self.initial.theta,
                "theta_dot_rad_s": sc.rate(self.initial.theta_d),
                "x_m": sc.length_m(self.initial.x),
                "x_dot_m_s": sc.velocity_m_s(self.initial.x_d),
            },
            "duration_s": self.duration_s(),
            "output_interval_s": sc.t_s(self.output_interval_tau),
            "ode": self.ode,
            "engine": self.engine,
        })
    }

    /// The same model with the other normal-force variant.
    pub fn with_normal_force(&self, nf: NormalForce) -> Model {
        Model { normal_force: nf, ..self.clone() }
    }
    /// The same model run for `tau` (dimensionless time).
    pub fn with_duration_tau(&self, tau: f64) -> Model {
        Model { duration_tau: tau, ..self.clone() }
    }
    /// The same model sampled every `tau`.
    pub fn with_output_interval_tau(&self, tau: f64) -> Model {
        Model { output_interval_tau: tau, ..self.clone() }
    }
    /// The same model with other ODE settings.
    pub fn with_ode(&self, ode: OdeSettings) -> Model {
        Model { ode, ..self.clone() }
    }
    /// The same model with other rigid-body settings.
    pub fn with_engine(&self, engine: EngineSettings) -> Model {
        Model { engine, ..self.clone() }
    }
    /// The same model from another initial state.
    pub fn with_initial(&self, initial: Initial) -> Model {
        Model { initial, ..self.clone() }
    }
    /// The same model with another input law.
    pub fn with_input(&self, input: Input) -> Model {
        Model { input, ..self.clone() }
    }
    /// The same model with other dimensionless parameters (the harmonic
    /// input follows h and ω; the friction law and scale stay).
    pub fn with_params(&self, params: Dimensionless) -> Model {
        Model { params, ..self.clone() }
    }
    /// The same model with another friction law.
    pub fn with_friction(&self, friction: Friction) -> Model {
        Model { friction, ..self.clone() }
    }
}
