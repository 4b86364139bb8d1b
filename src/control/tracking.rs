//! The tracking controller: computed torque from the model's inverse
//! dynamics for the current contact mode, plus PD feedback. The same law
//! drives the ODE engine and the rapier engine (it reads each engine's state).

use serde::Serialize;

use super::InputState;
use super::profile::Profile;
use crate::model::Equations;

#[derive(Debug, Clone, PartialEq, Serialize)]
/// Computed-torque plus PD controller that makes θ follow a [`Profile`].
pub struct Tracking {
    /// The desired trajectory, in τ.
    pub profile: Profile,
    /// Proportional gain, 1/τ².
    pub kp: f64,
    /// Derivative gain, 1/τ.
    pub kd: f64,
    /// |T| limit (units of m g l), if any.
    pub limit: Option<f64>,
}

impl Tracking {
    /// Computed torque for the model's equations `eq` (passed in, so that a
    /// model with another normal force or friction law is tracked with its
    /// own inverse dynamics).
    #[inline]
    pub fn torque(&self, eq: &Equations, tau: f64, s: &InputState) -> f64 {
        let (th, w, a) = self.profile.eval(tau);
        let cmd = a + self.kd * (w - s.theta_d) + self.kp * (th - s.theta);
        let t = eq.inverse_torque(s.mode, s.theta, s.theta_d, cmd);
        match self.limit {
            Some(l) => t.clamp(-l, l),
            None => t,
        }
    }
}
