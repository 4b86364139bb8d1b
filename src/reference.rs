//! Canonical problems with known solutions, shared by the tests, the
//! validation harness and the benchmarks (diffsol's `test_models` idea):
//!
//! * [`CoulombBlock`]: a block pushed along a floor with Coulomb friction
//!   (rests below the break-away force, slides with constant acceleration
//!   above it);
//! * [`DampedOscillator`]: the spring-damper free decay (gravity off, cart
//!   held, no motor), in closed form;
//! * [`forced_pendulum`]: the pendulum with the cart held (μ large), by an
//!   independent integration;
//! * [`horizontal_momentum`], [`centre_of_mass`]: the invariants of μ = 0.

use crate::model::Model;
use crate::ode::dop853::{Dop853, Tolerances};

/// The pendulum on a cart that never moves: θ'' = T(τ) + sin θ − ρθ − vθ'.
/// Returns θ at the given instants τ (ascending), integrated on its own.
pub fn forced_pendulum(model: &Model, taus: &[f64], rtol: f64) -> Vec<f64> {
    let p = *model.params();
    let eq = model.equations();
    let input = model.input().clone();
    let mut rhs = move |tau: f64, y: &[f64; 2]| {
        let s = crate::control::InputState {
            theta: y[0],
            theta_d: y[1],
            x: 0.0,
            x_d: 0.0,
            mode: crate::model::Mode::Stick,
        };
        [y[1], input.torque(&eq, tau, &s) + y[0].sin() - p.rho * y[0] - p.v * y[1]]
    };
    let tol = Tolerances { rtol, atol: rtol * 1e-2, max_step: 0.25 };
    let y0 = [model.initial().theta, model.initial().theta_d];
    let mut st = Dop853::new(&mut rhs, 0.0, y0, tol, 2);
    let mut out = Vec::with_capacity(taus.len());
    let mut i = 0;
    while i < taus.len() && taus[i] <= st.t {
        out.push(y0[0]);
        i += 1;
    }
    let end = taus.last().copied().unwrap_or(0.0);
    while i < taus.len() {
        st.step(&mut rhs, end).expect("forced pendulum integrates");
        let d = st.dense(&mut rhs);
        while i < taus.len() && taus[i] <= st.t {
            out.push(d.eval(taus[i])[0]);
            i += 1;
        }
    }
    out
}

/// Horizontal momentum of the whole robot in units of m l ω_n:
/// (λ+1) X' − θ' cos θ. Conserved when μ = 0.
pub fn horizontal_momentum(lambda: f64, theta: f64, theta_d: f64, x_d: f64) -> f64 {
    (lambda + 1.0) * x_d - theta_d * theta.cos()
}

/// Centre of mass of cart and ball along x, in units of l: X − sin θ/(λ+1).
pub fn centre_of_mass(lambda: f64, theta: f64, x: f64) -> f64 {
    x - theta.sin() / (lambda + 1.0)
}

/// A block of mass `mass_kg` on a floor with friction coefficient `mu` under
/// gravity `g`, pushed by a constant horizontal force `push_n` from rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombBlock {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Friction coefficient (static = kinetic).
    pub mu: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Horizontal push, N.
    pub push_n: f64,
}

impl CoulombBlock {
    /// The acceleration, m/s²: 0 while the push is within μ m g.
    pub fn acceleration(&self) -> f64 {
        let limit = self.mu * self.mass_kg * self.g;
        if self.push_n.abs() <= limit {
            0.0
        } else {
            (self.push_n - limit * self.push_n.signum()) / self.mass_kg
        }
    }

    /// Displacement at `t_s`, m.
    pub fn x(&self, t_s: f64) -> f64 {
        0.5 * self.acceleration() * t_s * t_s
    }
}

/// I θ̈ + c θ̇ + k θ = 0 from θ(0) = θ0, θ̇(0) = 0 (underdamped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedOscillator {
    /// Rotational inertia about the pivot, kg m².
    pub inertia_kgm2: f64,
    /// Stiffness, N m/rad.
    pub k_nm_per_rad: f64,
    /// Damping, N m s/rad.
    pub c_nms_per_rad: f64,
    /// Initial angle, rad.
    pub theta0_rad: f64,
}

impl DampedOscillator {
    /// θ at `t_s`, rad.
    pub fn theta(&self, t_s: f64) -> f64 {
        let w0 = (self.k_nm_per_rad / self.inertia_kgm2).sqrt();
        let zeta = self.c_nms_per_rad / (2.0 * (self.k_nm_per_rad * self.inertia_kgm2).sqrt());
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        self.theta0_rad
            * (-zeta * w0 * t_s).exp()
            * ((wd * t_s).cos() + zeta * w0 / wd * (wd * t_s).sin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_block_rests_below_and_slides_above_the_break_away_force() {
        let b = CoulombBlock { mass_kg: 2.0, mu: 0.1, g: 10.0, push_n: 1.9 };
        assert_eq!(b.x(3.0), 0.0);
        let b = CoulombBlock { push_n: 2.4, ..b };
        assert!((b.acceleration() - 0.2).abs() < 1e-15 && (b.x(2.0) - 0.4).abs() < 1e-15);
    }

    #[test]
    fn the_oscillator_solves_its_equation() {
        let o = DampedOscillator {
            inertia_kgm2: 0.2,
            k_nm_per_rad: 3.0,
            c_nms_per_rad: 0.1,
            theta0_rad: 0.3,
        };
        let h = 1e-4;
        for i in 1..50 {
            let t = 0.1 * i as f64;
            let (a, b, c) = (o.theta(t - h), o.theta(t), o.theta(t + h));
            let (v, acc) = ((c - a) / (2.0 * h), (a - 2.0 * b + c) / (h * h));
            let r = o.inertia_kgm2 * acc + o.c_nms_per_rad * v + o.k_nm_per_rad * b;
            assert!(r.abs() < 1e-5, "residual {r} at {t}");
        }
        assert_eq!(o.theta(0.0), 0.3);
    }
}
