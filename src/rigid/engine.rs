//! Stepping the rapier robot and reading its state back into a [`Trace`].
//!
//! Rapier integrates with symplectic Euler: velocities live at half steps,
//! positions at whole steps. The joint angle θ is read as the relative
//! rotation of pendulum and cart (unwrapped); rates are differenced positions
//! (the bodies' `angvel` after the position-correction pass is not the rate
//! of the joint angle), extrapolated to whole steps where a value at t_n is
//! needed.

use super::rapier::prelude::*;
use super::real::{fe, re, vec2};

use super::settings::{EngineSettings, TorqueEval};
use super::world::{self, Robot, Variant};
use crate::control::InputState;
use crate::error::SimError;
use crate::model::{Mode, Model};
use crate::trace::{ModeSwitch, Sample, Status, Trace};

/// Contact force on the shell from the floor (normal, friction along +x), N,
/// from the contact manifold's impulses of the last step.
fn contact_force(r: &Robot, dt: f64) -> (f64, f64) {
    let Some(pair) = r.world.narrow_phase.contact_pair(r.floor_collider, r.shell_collider) else {
        return (0.0, 0.0);
    };
    // Impulses are reported as applied to collider 1's body; flip for the shell.
    let sign = if pair.collider1 == r.shell_collider { 1.0 } else { -1.0 };
    let mut j = Vector::ZERO;
    for m in pair.solver_manifolds() {
        let n = m.data.normal;
        let t = Vector::new(-n.y, n.x);
        for pt in &m.points {
            j += n * pt.data.impulse + t * pt.data.tangent_impulse.x;
        }
    }
    let (fx, fy) = (fe(j.x) * sign / dt, fe(j.y) * sign / dt);
    // The floor pushes the shell up: orient so that the normal part is positive.
    if fy < 0.0 { (-fy, -fx) } else { (fy, fx) }
}

/// Velocities at t = 0: the cart at ẋ0, the ball moving with the rod.
fn set_initial_velocities(r: &mut Robot, theta: f64, theta_dot: f64, x_dot: f64, l: f64) {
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
fn settle(r: &mut Robot, s: &EngineSettings, theta0: f64, x0: f64) {
    let steps = (SETTLE_S / s.dt_s).ceil().max(1.0) as usize;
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

/// The first step as leapfrog starts: a half kick (a rapier step of dt/2
/// from the state at t = 0 gives the velocities at t = dt/2, with the
/// friction direction taken from the real initial velocities), then a full
/// drift x1 = x0 + dt v(dt/2). Rapier's own first step would land on
/// v0 + a0 dt, an O(dt) phase error that never goes away.
fn leapfrog_start(r: &mut Robot, dt: f64) {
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

fn wrap_pi(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

/// The instants the rapier engine samples: every `k` steps over `n` steps.
pub fn sampling(model: &Model) -> (f64, u64, u64) {
    let dt = model.engine().dt_s;
    let n_steps = (model.scale().t_s(model.duration_tau()) / dt).round().max(1.0) as u64;
    let every = (model.scale().t_s(model.output_interval_tau()) / dt).round().max(1.0) as u64;
    (dt, every, n_steps)
}

/// Run `model` on the rigid-body engine.
pub fn run(model: &Model) -> Result<Trace, SimError> {
    run_variant(model, Variant::default(), 0.0)
}

/// Run a variation of the robot (see [`Variant`]) with a constant horizontal
/// force `push_n` on the shell; used by the engine's tests.
pub fn run_variant(model: &Model, variant: Variant, push_n: f64) -> Result<Trace, SimError> {
    let s: EngineSettings = *model.engine();
    let p = model.physical();
    let sc = model.scale();
    let mgl = p.m_kg * p.g_m_s2 * p.l_m;
    let (dt, every, n_steps) = sampling(model);

    let mut r = world::build(model, &s, variant);
    let (theta0, x0) = (model.initial().theta, sc.length_m(model.initial().x));
    settle(&mut r, &s, theta0, x0);
    let (w0, v0) = (sc.rate(model.initial().theta_d), sc.velocity_m_s(model.initial().x_d));
    set_initial_velocities(&mut r, theta0, w0, v0, p.l_m);

    // Joint state at t_n, and the rates of the last two steps.
    let (mut theta, mut x) = (theta0, x0);
    let (mut raw_prev, mut x_body_prev) = (fe(r.world.bodies[r.pendulum].rotation().angle()), x0);
    let (mut w_half, mut w_half_prev, mut v_half, mut v_half_prev) = (w0, w0, v0, v0);
    let (mut work, mut abs_work, mut damper, mut friction_loss) = (0.0, 0.0, 0.0, 0.0);
    let eq = model.equations();
    let mut samples: Vec<Sample> = Vec::with_capacity((n_steps / every) as usize + 2);
    let mut switches = Vec::new();
    let mut mode = if v0 > 0.0 {
        Mode::SlipPos
    } else if v0 < 0.0 {
        Mode::SlipNeg
    } else {
        Mode::Stick
    };
    let mut initial_mode = mode;
    let mut status = Status::Ok;
    let mut liftoff = None;
    let mut forces = (0.0, 0.0);
    let fr = model.friction();
    let mut mu_prev = fr.static_fwd.max(fr.static_bwd);
    let mut was_at_rest = false;

    let torque_at = |t_s: f64, th: f64, w: f64, xx: f64, xd: f64, m: Mode| {
        let st = InputState {
            theta: th,
            theta_d: w / sc.omega_n(),
            x: sc.length_dimless(xx),
            x_d: xd / (sc.l_m * sc.omega_n()),
            mode: m,
        };
        model.torque(sc.tau(t_s), &st) * mgl
    };
    let sample =
        |t_s: f64, th: f64, w: f64, xx: f64, xd: f64, m: Mode, f: (f64, f64), e: [f64; 4]| {
            let torque = torque_at(t_s, th, w, xx, xd, m);
            let (kin, pot, spring) =
                eq.energies(th, w / sc.omega_n(), xd / (sc.l_m * sc.omega_n()));
            Sample {
                t_s,
                tau: sc.tau(t_s),
                theta_rad: th,
                theta_dot_rad_s: w,
                x_m: xx,
                x_dot_m_s: xd,
                x_dimless: sc.length_dimless(xx),
                mode: m,
                normal_force_n: f.0,
                friction_force_n: f.1,
                torque_nm: torque,
                power_w: torque * w,
                kinetic_energy_j: sc.energy_j(kin),
                potential_energy_j: sc.energy_j(pot),
                spring_energy_j: sc.energy_j(spring),
                motor_work_j: e[0],
                damper_loss_j: e[1],
                friction_loss_j: e[2],
                abs_motor_work_j: e[3],
            }
        };

    for n in 0..n_steps {
        let t = n as f64 * dt;
        // Rates at t_n: the last step's, or extrapolated half a step on.
        let (w_n, v_n) = if n >= 1 {
            (1.5 * w_half - 0.5 * w_half_prev, 1.5 * v_half - 0.5 * v_half_prev)
        } else {
            (w_half, v_half)
        };
        let (t_eval, th_eval, w_eval) = match s.torque {
            TorqueEval::Explicit => (t, theta, w_half),
            TorqueEval::Leapfrog => (t, theta, w_n),
            TorqueEval::Midstep => (t + 0.5 * dt, theta + 0.5 * dt * w_half, w_half),
        };
        // Rapier has one friction coefficient per contact: set the shell's to
        // the law's value for the current state. Sliding: kinetic, by the
        // direction. At rest: static, for the direction the last friction
        // force resisted; but if that force was already at the static limit
        // the capsule is breaking away, and kinetic friction acts.
        let mu_now = if v_half.abs() >= s.stick_speed_m_s {
            fr.kinetic(Mode::slip(v_half))
        } else if forces.1 != 0.0 {
            let dir = Mode::slip(-forces.1);
            let mu_s = if dir == Mode::SlipPos { fr.static_fwd } else { fr.static_bwd };
            if forces.1.abs() >= mu_prev * forces.0 * (1.0 - 1e-6) && mu_prev >= mu_s {
                fr.kinetic(dir)
            } else {
                mu_s
            }
        } else {
            fr.static_fwd.max(fr.static_bwd)
        };
        mu_prev = mu_now;
        r.world.colliders[r.shell_collider].set_friction(re(mu_now));
        let motor = torque_at(t_eval, th_eval, w_eval, x, v_n, mode);
        let joint = match s.spring {
            super::SpringModel::Torque => {
                motor - p.k_nm_per_rad * th_eval - p.c_nms_per_rad * w_eval
            }
            // The joint's own motor is the spring and damper.
            super::SpringModel::JointMotor => motor,
        };
        for (h, tq) in [(r.pendulum, joint), (r.cart, -joint)] {
            let b = &mut r.world.bodies[h];
            b.reset_torques(false);
            b.add_torque(re(tq), true);
        }
        if push_n != 0.0 {
            let b = &mut r.world.bodies[r.shell];
            b.reset_forces(false);
            b.add_force(vec2(push_n, 0.0), true);
        }

        let dt_step = if n == 0 { 0.5 * dt } else { dt };
        if n == 0 {
            leapfrog_start(&mut r, dt);
        } else {
            r.world.step();
        }

        let raw = fe(r.world.bodies[r.pendulum].rotation().angle());
        let d_theta = wrap_pi(raw - raw_prev);
        raw_prev = raw;
        let x_body = fe(r.world.bodies[r.shell].translation().x);
        let dx = x_body - x_body_prev;
        x_body_prev = x_body;
        if !(d_theta.is_finite() && dx.is_finite()) {
            return Err(SimError::NonFinite { tau: sc.tau(t) });
        }
        theta += d_theta;
        x += dx;
        w_half_prev = w_half;
        v_half_prev = v_half;
        w_half = d_theta / dt;
        v_half = dx / dt;
        if n == 0 {
            // Rates at −dt/2, for the extrapolation to t = dt.
            w_half_prev = 2.0 * w0 - w_half;
            v_half_prev = 2.0 * v0 - v_half;
        }
        let f = contact_force(&r, dt_step);
        work += motor * d_theta;
        abs_work += (motor * d_theta).abs();
        damper += p.c_nms_per_rad * w_eval * d_theta;
        friction_loss -= f.1 * dx;
        let first_forces = n == 0;
        forces = f;

        let t1 = (n + 1) as f64 * dt;
        // Stuck: at rest and the friction inside the cone, for two steps in a
        // row (a slip reversal passes through rest for one step). Sliding: the
        // direction that the saturated friction opposes (the velocity's sign
        // flickers for a step when the solver stops the shell).
        let cone = mu_now * f.0;
        let saturated = f.1.abs() >= cone * (1.0 - 1e-6);
        let at_rest = v_half.abs() < s.stick_speed_m_s && !saturated;
        let stuck = at_rest && (was_at_rest || n == 0);
        was_at_rest = at_rest;
        let new_mode = if stuck {
            Mode::Stick
        } else if saturated && f.1 != 0.0 {
            Mode::slip(-f.1)
        } else if v_half != 0.0 {
            Mode::slip(v_half)
        } else {
            mode
        };
        if n == 0 {
            // The mode at t = 0 is what the first step shows.
            initial_mode = new_mode;
            mode = new_mode;
        }
        if new_mode != mode {
            switches.push(ModeSwitch { t_s: t + 0.5 * dt, from: mode, to: new_mode });
            mode = new_mode;
        }
        if first_forces {
            // The forces at t = 0 are those of the first step.
            samples.push(sample(0.0, theta0, w0, x0, v0, initial_mode, f, [0.0; 4]));
        }
        let (w1, v1) = (1.5 * w_half - 0.5 * w_half_prev, 1.5 * v_half - 0.5 * v_half_prev);
        let e = [work, damper, friction_loss, abs_work];
        if f.0 <= 0.0 && !variant.fixed_shell {
            status = Status::Liftoff;
            liftoff = Some(t1);
            samples.push(sample(t1, theta, w1, x, v1, mode, f, e));
            break;
        }
        if (n + 1) % every == 0 || n + 1 == n_steps {
            samples.push(sample(t1, theta, w1, x, v1, mode, f, e));
        }
    }

    Ok(Trace {
        engine: "rapier".into(),
        scene: model.name().to_string(),
        status,
        liftoff_t_s: liftoff,
        initial_mode,
        samples,
        switches,
        engine_stats: serde_json::json!({
            "dt_s": dt,
            "steps": n_steps,
            "substeps": s.substeps,
            "joint": s.joint,
            "torque": s.torque,
            "contact_hz": s.contact_hz,
        }),
        exact: Default::default(),
    })
}
