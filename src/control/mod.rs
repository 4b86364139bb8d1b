//! Inputs at the pivot: what the motor does. The integrators only call
//! [`Input::torque`], so new inputs (a tracking controller) plug in here.

use crate::model::Mode;

/// The motor torque law, dimensionless (units of m g l, time τ).
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// T = h cos(ωτ), the paper's eq. (4).
    Harmonic { h: f64, omega: f64 },
}

/// The engine's state as an input law sees it (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputState {
    pub theta: f64,
    pub theta_d: f64,
    pub x: f64,
    pub x_d: f64,
    pub mode: Mode,
}

impl Input {
    /// Torque at time `tau` for the engine state `s`.
    #[inline]
    pub fn torque(&self, tau: f64, _s: &InputState) -> f64 {
        match *self {
            Input::Harmonic { h, omega } => h * (omega * tau).cos(),
        }
    }

    /// The input's period in τ, if it has one (used for `duration_periods`
    /// and Poincaré sections).
    pub fn period(&self) -> Option<f64> {
        match *self {
            Input::Harmonic { omega, .. } if omega > 0.0 => {
                Some(2.0 * std::f64::consts::PI / omega)
            }
            Input::Harmonic { .. } => None,
        }
    }
}
