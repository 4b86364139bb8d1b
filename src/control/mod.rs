//! Inputs at the pivot: what the motor does. The integrators only call
//! [`Input::torque`], so new inputs plug in here.

pub mod profile;
pub mod tracking;

use crate::model::Mode;
pub use profile::Profile;
pub use tracking::Tracking;

/// The motor torque law, dimensionless (units of m g l, time τ).
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// T = h cos(ωτ), the paper's eq. (4).
    Harmonic { h: f64, omega: f64 },
    /// Computed torque + PD tracking of a motion profile (paper Secs. 4–5).
    Tracking(Box<Tracking>),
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
    pub fn torque(&self, tau: f64, s: &InputState) -> f64 {
        match self {
            Input::Harmonic { h, omega } => h * (omega * tau).cos(),
            Input::Tracking(c) => c.torque(tau, s),
        }
    }

    /// The input's period in τ, if it has one (used for `duration_periods`
    /// and Poincaré sections).
    pub fn period(&self) -> Option<f64> {
        match self {
            Input::Harmonic { omega, .. } if *omega > 0.0 => {
                Some(2.0 * std::f64::consts::PI / omega)
            }
            Input::Harmonic { .. } => None,
            Input::Tracking(c) => Some(c.profile.period()),
        }
    }
}
