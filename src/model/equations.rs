//! The equations of motion in the paper's dimensionless form (derivation in
//! `docs/model.md`).
//!
//! Pendulum (eq. 5):  θ'' − cos θ X'' − sin θ + ρθ + vθ' = T
//! Cart:              (λ+1) X'' − cos θ θ'' + sin θ θ'² = f,   f the friction
//! Normal force:      n = (λ+1) − sin θ θ'' − cos θ θ'² − e
//! with e = 0 for the rigid body (Newton's law for the vertical motion of the
//! whole robot) and e = (ρθ + vθ') sin θ for the paper's eq. (6).
//! Primes are d/dτ; forces are in units of m g, torques in m g l.

use serde::{Deserialize, Serialize};

use super::friction::Friction;
use super::mode::Mode;
use super::params::Dimensionless;

/// Which normal force the friction law sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalForce {
    /// N = (M+m) g − m l (sin θ θ̈ + cos θ θ̇²): the internal spring and damper
    /// torques act between pendulum and cart and cancel in the vertical balance.
    #[default]
    Rigid,
    /// Eq. (3)/(6) as printed: an extra −(kθ + cθ̇) sin θ / l.
    Paper,
}

impl NormalForce {
    /// As a scene's `model.normal_force` names it.
    pub fn name(self) -> &'static str {
        match self {
            NormalForce::Rigid => "rigid",
            NormalForce::Paper => "paper",
        }
    }
}

/// Accelerations and contact forces at one instant (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Pendulum angular acceleration θ'' (dimensionless).
    pub theta_dd: f64,
    /// Cart acceleration X'' (dimensionless; zero in stick).
    pub x_dd: f64,
    /// Normal force n = N/(m g).
    pub normal: f64,
    /// Friction force on the cart, f = F/(m g): −μ n sgn(X') in slip, the
    /// force that holds the cart in stick.
    pub friction: f64,
    /// Horizontal force the pendulum puts on a held cart, cos θ θ'' − sin θ θ'²
    /// (stick only; zero in slip). Stick holds while |drive| ≤ μ n.
    pub drive: f64,
    /// Determinant of the slip system (slip only; +∞ in stick). It must stay
    /// positive, else the Coulomb problem has no unique solution (Painlevé).
    pub det: f64,
}

/// The robot's equations for one parameter set and normal-force variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equations {
    /// Dimensionless parameters λ, ρ, v, h, ω.
    pub p: Dimensionless,
    /// Which normal force the friction law sees.
    pub normal_force: NormalForce,
    /// Friction coefficients (kinetic and static, per direction).
    pub friction: Friction,
}

impl Equations {
    /// The term e that the paper adds to the normal force.
    #[inline]
    fn extra(&self, theta: f64, theta_d: f64, sin: f64) -> f64 {
        match self.normal_force {
            NormalForce::Rigid => 0.0,
            NormalForce::Paper => (self.p.rho * theta + self.p.v * theta_d) * sin,
        }
    }

    /// Accelerations in `mode` for pendulum state (θ, θ') under torque `t`.
    #[inline]
    pub fn dynamics(&self, mode: Mode, theta: f64, theta_d: f64, torque: f64) -> Dynamics {
        let p = &self.p;
        let (sin, cos) = theta.sin_cos();
        let l1 = p.lambda + 1.0;
        let w2 = theta_d * theta_d;
        let e = self.extra(theta, theta_d, sin);
        // Right-hand side of the pendulum equation with X'' moved left.
        let f1 = torque + sin - p.rho * theta - p.v * theta_d;
        match mode {
            Mode::Stick => {
                let normal = l1 - sin * f1 - cos * w2 - e;
                let drive = cos * f1 - sin * w2;
                Dynamics {
                    theta_dd: f1,
                    x_dd: 0.0,
                    normal,
                    friction: -drive,
                    drive,
                    det: f64::INFINITY,
                }
            }
            Mode::SlipPos | Mode::SlipNeg => {
                let ms = self.friction.kinetic(mode) * mode.sign();
                // −(cos θ + μs sin θ) θ'' + (λ+1) X'' = f2
                let a = cos + ms * sin;
                let f2 = -sin * w2 + ms * cos * w2 - ms * (l1 - e);
                let det = l1 - cos * a;
                let theta_dd = (l1 * f1 + cos * f2) / det;
                let x_dd = (a * f1 + f2) / det;
                let normal = l1 - sin * theta_dd - cos * w2 - e;
                Dynamics { theta_dd, x_dd, normal, friction: -ms * normal, drive: 0.0, det }
            }
        }
    }

    /// The motor torque that gives the pendulum the acceleration `theta_dd`
    /// in `mode` (inverse dynamics of [`Equations::dynamics`]).
    #[inline]
    pub fn inverse_torque(&self, mode: Mode, theta: f64, theta_d: f64, theta_dd: f64) -> f64 {
        let p = &self.p;
        let (sin, cos) = theta.sin_cos();
        // f1 = T + sin θ − ρθ − vθ' is what the accelerations depend on.
        let f1 = match mode {
            Mode::Stick => theta_dd,
            Mode::SlipPos | Mode::SlipNeg => {
                let l1 = p.lambda + 1.0;
                let w2 = theta_d * theta_d;
                let e = self.extra(theta, theta_d, sin);
                let ms = self.friction.kinetic(mode) * mode.sign();
                let f2 = -sin * w2 + ms * cos * w2 - ms * (l1 - e);
                let det = l1 - cos * (cos + ms * sin);
                (theta_dd * det - cos * f2) / l1
            }
        };
        f1 - sin + p.rho * theta + p.v * theta_d
    }

    /// Guard values of `mode` from its dynamics `d` and the cart's rate
    /// X' (all > 0 while the mode holds; order of [`super::Guard::of`]):
    /// stick μs+ n − D, μs− n + D, n; slip s·X', n, the slip determinant.
    #[inline]
    pub fn guards(&self, mode: Mode, d: &Dynamics, x_d: f64) -> [f64; 3] {
        match mode {
            Mode::Stick => {
                let f = &self.friction;
                [f.static_fwd * d.normal - d.drive, f.static_bwd * d.normal + d.drive, d.normal]
            }
            _ => [mode.sign() * x_d, d.normal, d.det],
        }
    }

    /// The mode a cart at rest takes, from the stick dynamics `d`: stick if
    /// the needed friction is inside the static cone, else slip in the
    /// direction of the push; None on lift-off.
    pub fn mode_at_rest(&self, d: &Dynamics) -> Option<Mode> {
        if d.normal <= 0.0 {
            None
        } else if self.friction.holds(d.drive, d.normal) {
            Some(Mode::Stick)
        } else {
            Some(Mode::slip(d.drive))
        }
    }

    /// Mechanical energy split (kinetic, gravitational, spring), units m g l.
    pub fn energies(&self, theta: f64, theta_d: f64, x_d: f64) -> (f64, f64, f64) {
        let kinetic = 0.5 * (self.p.lambda + 1.0) * x_d * x_d - theta.cos() * x_d * theta_d
            + 0.5 * theta_d * theta_d;
        (kinetic, theta.cos(), 0.5 * self.p.rho * theta * theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 0.01;

    fn eqs(nf: NormalForce) -> Equations {
        let p = Dimensionless::default();
        Equations { p, normal_force: nf, friction: Friction::isotropic(MU) }
    }

    /// The slip accelerations satisfy both equations of motion and Coulomb's law.
    #[test]
    fn slip_solution_satisfies_equations() {
        for nf in [NormalForce::Rigid, NormalForce::Paper] {
            let e = eqs(nf);
            for mode in [Mode::SlipPos, Mode::SlipNeg] {
                let (th, thd, t) = (0.7, -1.3, 0.4);
                let d = e.dynamics(mode, th, thd, t);
                let p = &e.p;
                let r1 = d.theta_dd - th.cos() * d.x_dd - th.sin() + p.rho * th + p.v * thd - t;
                let r2 = (p.lambda + 1.0) * d.x_dd - th.cos() * d.theta_dd + th.sin() * thd * thd
                    - d.friction;
                assert!(r1.abs() < 1e-13 && r2.abs() < 1e-13, "{r1} {r2}");
                assert!((d.friction + MU * mode.sign() * d.normal).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn inverse_dynamics_inverts_dynamics() {
        for nf in [NormalForce::Rigid, NormalForce::Paper] {
            let e = eqs(nf);
            for mode in [Mode::SlipPos, Mode::SlipNeg, Mode::Stick] {
                let t = e.inverse_torque(mode, 0.8, -0.4, 1.7);
                let d = e.dynamics(mode, 0.8, -0.4, t);
                assert!((d.theta_dd - 1.7).abs() < 1e-13, "{mode}: {}", d.theta_dd);
            }
        }
    }

    /// The paper's state-space row for θ'' (A21, A22, B2 of eq. 7) is the
    /// `paper` variant; check it numerically.
    #[test]
    fn paper_row_two_of_eq7_matches_paper_variant() {
        let e = eqs(NormalForce::Paper);
        let p = e.p;
        let (y1, y2, tq) = (0.5_f64, 0.9_f64, -0.3_f64);
        let s = 1.0;
        let (sn, cs) = y1.sin_cos();
        let l1 = p.lambda + 1.0;
        let a21 = -p.rho * l1 + MU * p.rho * sn * s * cs;
        let a22 = -p.v * l1 + (MU * cs * s - sn) * y2 * cs + MU * p.v * sn * s * cs;
        let b2 = -MU * l1 * s * cs + l1 * sn + l1 * tq;
        let det = l1 - cs * (cs + MU * sn * s);
        let paper = (a21 * y1 + a22 * y2 + b2) / det;
        let ours = e.dynamics(Mode::SlipPos, y1, y2, tq).theta_dd;
        assert!((paper - ours).abs() < 1e-14, "{paper} vs {ours}");
    }
}
