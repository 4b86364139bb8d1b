//! How a run starts: the contact settles under gravity, the initial
//! velocities are set, and the first step is leapfrog's half kick.

use super::rapier::prelude::*;
use super::real::{fe, re, vec2};

use super::settings::EngineSettings;
use super::world::{self, Robot};

/// Velocities at t = 0: the cart at ẋ0, the ball moving with the rod.
pub(crate) fn set_initial_velocities(
    r: &mut Robot,
    theta: f64,
    theta_dot: f64,
    x_dot: f64,
    l: f64,
) {
    for h in [r.shell, r.cart] {
        r.world.bodies[h].set_linvel(vec2(x_dot, 0.0), true);
    }
    let pend = &mut r.world.bodies[r.pendulum];
    pend.set_angvel(re(theta_dot), true);
    pend.set_linvel(vec2(x_dot - l * theta.cos() * theta_dot, -l * theta.sin() * theta_dot), true);
}

/// Let the shell settle into its contact under gravity with the pendulum held
/// at θ0 and nothing moving horizontally, so that the run starts without the
/// contact's own vertical transient.
pub(crate) fn settle(r: &mut Robot, s: &EngineSettings, theta0: f64, x0: f64) {
    let steps = (SETTLE_S / s.dt_s).ceil().max(1.0) as usize;
    if r.multibody.is_some() {
        return settle_multibody(r, steps, theta0, x0);
    }
    let pivot_y = |r: &Robot| fe(r.world.bodies[r.cart].translation().y);
    for _ in 0..steps {
        r.world.step();
        let y = pivot_y(r);
        for h in [r.shell, r.cart] {
            let b = &mut r.world.bodies[h];
            let v = b.linvel();
            b.set_linvel(Vector::new(re(0.0), v.y), true);
            let t = b.translation();
            b.set_translation(Vector::new(re(x0), t.y), true);
        }
        let v_cart = r.world.bodies[r.cart].linvel();
        let b = &mut r.world.bodies[r.pendulum];
        b.set_position(Pose::new(vec2(x0, y), re(theta0)), true);
        b.set_angvel(re(0.0), true);
        b.set_linvel(v_cart, true);
    }
    for h in [r.shell, r.cart, r.pendulum] {
        r.world.bodies[h].set_linvel(Vector::ZERO, true);
    }
}

/// [`settle`] for the multibody robot: hold x and θ through the
/// generalized coordinates.
fn settle_multibody(r: &mut Robot, steps: usize, theta0: f64, x0: f64) {
    for _ in 0..steps {
        r.world.step();
        let v = world::velocity(r);
        world::set_velocity(r, [0.0, v[1], 0.0]);
        let (x, th) = coords(r);
        world::displace(r, [x0 - x, 0.0, wrap_pi(theta0 - th)]);
    }
    world::set_velocity(r, [0.0; 3]);
}

/// The cart's x and the pendulum's angle, m and rad.
fn coords(r: &Robot) -> (f64, f64) {
    let x = fe(r.world.bodies[r.cart].translation().x);
    (x, fe(r.world.bodies[r.pendulum].rotation().angle()))
}

/// The first step as leapfrog starts: a half kick (a rapier step of dt/2
/// from the state at t = 0 gives the velocities at t = dt/2, with the
/// friction direction taken from the real initial velocities), then a full
/// drift x1 = x0 + dt v(dt/2). Rapier's own first step would land on
/// v0 + a0 dt, an O(dt) phase error that never goes away.
pub(crate) fn leapfrog_start(r: &mut Robot, dt: f64) {
    if r.multibody.is_some() {
        // The drift doubles the half step's displacement of the coordinates.
        let (x, th) = coords(r);
        let y = fe(r.world.bodies[r.cart].translation().y);
        r.world.integration_parameters.dt = re(0.5 * dt);
        r.world.step();
        r.world.integration_parameters.dt = re(dt);
        let (x1, th1) = coords(r);
        let y1 = fe(r.world.bodies[r.cart].translation().y);
        world::displace(r, [x1 - x, y1 - y, wrap_pi(th1 - th)]);
        return;
    }
    let poses: Vec<Pose> =
        [r.shell, r.cart, r.pendulum].iter().map(|&h| *r.world.bodies[h].position()).collect();
    r.world.integration_parameters.dt = re(0.5 * dt);
    r.world.step();
    r.world.integration_parameters.dt = re(dt);
    for (i, h) in [r.shell, r.cart].into_iter().enumerate() {
        let b = &mut r.world.bodies[h];
        let v = b.linvel();
        b.set_translation(poses[i].translation + v * re(dt), true);
    }
    let pivot = r.world.bodies[r.cart].translation();
    let b = &mut r.world.bodies[r.pendulum];
    let angle = fe(poses[2].rotation.angle()) + fe(b.angvel()) * dt;
    b.set_position(Pose::new(pivot, re(angle)), true);
}

/// How long the contact settles before t = 0, s.
const SETTLE_S: f64 = 0.05;

pub(crate) fn wrap_pi(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}
