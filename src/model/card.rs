//! The robot as reports show it: the compiled model's names, parameters,
//! friction law and normal-force variant as plain data, so that a report
//! renders it without touching a [`Model`].

use serde::Serialize;

use super::{Dimensionless, Friction, Model, Physical};

/// The robot as the report needs it: SI and dimensionless parameters, the
/// friction law and the normal-force variant (resolved from the scene).
#[derive(Debug, Clone, Serialize)]
pub struct ModelCard {
    /// Scene name.
    pub scene: String,
    /// The scene's description.
    pub description: String,
    /// The robot in SI units (the rod length l is the drawn length).
    pub physical: Physical,
    /// λ, ρ, v, h, ω.
    pub params: Dimensionless,
    /// The friction law (μ lives only here).
    pub friction: Friction,
    /// `rigid` or `paper`.
    pub normal_force: String,
    /// The input's period in s, if it has one.
    pub period_s: Option<f64>,
}

impl Model {
    /// This model's card.
    pub fn card(&self) -> ModelCard {
        ModelCard {
            scene: self.name().to_string(),
            description: self.description().to_string(),
            physical: self.physical(),
            params: *self.params(),
            friction: *self.friction(),
            normal_force: self.normal_force().name().into(),
            period_s: self.period_tau().map(|p| self.scale().t_s(p)),
        }
    }
}
