//! Inputs at the pivot: what the motor does. The integrators only call
//! [`Input::torque`], so new inputs plug in here.

pub mod profile;
pub mod tracking;

use crate::model::{Dimensionless, Equations, Mode};
pub use profile::Profile;
pub use tracking::Tracking;

/// The motor torque law, dimensionless (units of m g l, time τ).
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// T = h cos(ωτ), the paper's eq. (4), with h and ω of the model's
    /// parameters (read at every call: there is no second copy).
    Harmonic,
    /// Computed torque + PD tracking of a motion profile (paper Secs. 4–5).
    Tracking(Box<Tracking>),
}

/// The engine's state as an input law sees it (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputState {
    /// θ, rad.
    pub theta: f64,
    /// θ' = dθ/dτ.
    pub theta_d: f64,
    /// X = x/l.
    pub x: f64,
    /// X' = dX/dτ.
    pub x_d: f64,
    /// The contact mode.
    pub mode: Mode,
}

impl Input {
    /// Torque at time `tau` for the engine state `s`, under the model's
    /// equations `eq` (its parameters give h and ω; the tracking law's
    /// inverse dynamics use them).
    #[inline]
    pub fn torque(&self, eq: &Equations, tau: f64, s: &InputState) -> f64 {
        match self {
            Input::Harmonic => eq.p.h * (eq.p.omega * tau).cos(),
            Input::Tracking(c) => c.torque(eq, tau, s),
        }
    }

    /// The input's period in τ, if it has one (used for `duration_periods`
    /// and Poincaré sections).
    pub fn period(&self, p: &Dimensionless) -> Option<f64> {
        match self {
            Input::Harmonic if p.omega > 0.0 => Some(2.0 * std::f64::consts::PI / p.omega),
            Input::Harmonic => None,
            Input::Tracking(c) => Some(c.profile.period()),
        }
    }
}
