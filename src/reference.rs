//! Canonical problems with known solutions, shared by the tests, the
//! validation harness and the benchmarks (diffsol's `test_models` idea).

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
