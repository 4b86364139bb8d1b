//! The rigid engine's state as data: a [`RigidState`] owns the rapier world
//! and everything read back from it, and is stepped by a short sequence of
//! named stages (after rapier's own `PhysicsPipeline::step`):
//!
//! friction law → drive torque → step world → read back → energy → mode.
//!
//! Rapier integrates with symplectic Euler: velocities live at half steps,
//! positions at whole steps. The joint angle θ is read as the relative
//! rotation of pendulum and cart (unwrapped); rates are differenced positions
//! (the bodies' `angvel` after the position-correction pass is not the rate
//! of the joint angle), extrapolated to whole steps where a value at t_n is
//! needed.

use super::rapier::prelude::*;
use super::real::{fe, re, vec2};

use super::settings::{EngineSettings, SpringModel, TorqueEval};
use super::start;
use super::world::{self, Robot, Variant};
use crate::control::InputState;
use crate::error::SimError;
use crate::model::{Mode, Model, Physical};
use crate::trace::{ModeSwitch, Sample};

/// Joint angle, cart position and their rates at one instant (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Joint angle θ, rad.
    pub theta_rad: f64,
    /// Joint rate θ̇, rad/s.
    pub theta_dot_rad_s: f64,
    /// Cart position x, m.
    pub x_m: f64,
    /// Cart velocity ẋ, m/s.
    pub x_dot_m_s: f64,
}

/// Energy accumulated since t = 0, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energies {
    /// Work done by the motor.
    pub motor_work_j: f64,
    /// Sum of |work| done by the motor.
    pub abs_motor_work_j: f64,
    /// Energy dissipated by the joint damper.
    pub damper_loss_j: f64,
    /// Energy dissipated by floor friction.
    pub friction_loss_j: f64,
}

/// The floor's force on the shell in the last step, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Normal part (positive when the floor pushes up).
    pub normal_n: f64,
    /// Friction along +x.
    pub friction_n: f64,
}

/// The drive torque of the current step and the rates it was evaluated with.
#[derive(Debug, Clone, Copy, Default)]
struct Drive {
    motor_nm: f64,
    /// The joint's whole torque on the pendulum: motor, spring and damper.
    joint_nm: f64,
    w_eval: f64,
    /// θ̇ at t_n.
    w_n: f64,
}

/// The rigid engine at one instant t_n = n dt: the rapier world and the
/// state read back from it. Step it with [`RigidState::step`], inspect it
/// with the accessors, copy it with `clone`.
#[derive(Clone)]
pub struct RigidState {
    robot: Robot,
    s: EngineSettings,
    p: Physical,
    /// m g l, N m: the torque scale.
    mgl: f64,
    variant: Variant,
    push_n: f64,
    /// Steps taken.
    n: u64,
    /// The state at t = 0.
    start: Kinematics,
    theta: f64,
    x: f64,
    /// The pendulum's absolute angle and the shell's x after the last step.
    raw_prev: f64,
    x_body_prev: f64,
    /// Rates of the last two steps (at t_{n−½} and t_{n−3/2}).
    w_half: f64,
    w_half_prev: f64,
    v_half: f64,
    v_half_prev: f64,
    /// Increments of the last step.
    d_theta: f64,
    dx: f64,
    drive: Drive,
    energy: Energies,
    forces: ContactForce,
    /// The friction coefficient set on the contact for the last step.
    mu: f64,
    /// The capsule was at rest when the step began (the step is decided by
    /// the holding solve) …
    resting: bool,
    /// … and the holding solve kept it (the step is a stick step).
    held: bool,
    /// The step is a reversal through rest (`engine.reversal_friction`):
    /// the direction of travel after it …
    reversal: Option<Mode>,
    /// … and the part of its friction (along +x, N) applied as a force on
    /// the shell because the contact cannot give it.
    extra_friction_n: f64,
    mode: Mode,
    initial_mode: Mode,
    /// The share k of the projection's loss given back (`rate_compensation`).
    comp_share: f64,
    /// The drive (the friction holding needs, against) and the normal force
    /// of the last step, if it was a held resting step (for the break-away
    /// step's friction, [`breakaway_mu`]).
    last_hold: Option<(f64, f64)>,
}

impl RigidState {
    /// The robot of `model` (a `variant` of it, with a constant horizontal
    /// push on the shell, N) at t = 0, after the contact has settled.
    pub fn new(model: &Model, variant: Variant, push_n: f64) -> RigidState {
        let s: EngineSettings = *model.engine();
        let p = model.physical();
        let sc = model.scale();
        let mut robot = world::build(model, &s, variant);
        let (theta0, x0) = (model.initial().theta, sc.length_m(model.initial().x));
        start::settle(&mut robot, &s, theta0, x0);
        let (w0, v0) = (sc.rate(model.initial().theta_d), sc.velocity_m_s(model.initial().x_d));
        start::set_initial_velocities(&mut robot, theta0, w0, v0, p.l_m);
        let raw_prev = fe(robot.world.bodies[robot.pendulum].rotation().angle());
        let mode = if v0 > 0.0 {
            Mode::SlipPos
        } else if v0 < 0.0 {
            Mode::SlipNeg
        } else {
            Mode::Stick
        };
        let fr = model.friction();
        RigidState {
            robot,
            s,
            p,
            mgl: p.m_kg * p.g_m_s2 * p.l_m,
            variant,
            push_n,
            n: 0,
            start: Kinematics { theta_rad: theta0, theta_dot_rad_s: w0, x_m: x0, x_dot_m_s: v0 },
            theta: theta0,
            x: x0,
            raw_prev,
            x_body_prev: x0,
            w_half: w0,
            w_half_prev: w0,
            v_half: v0,
            v_half_prev: v0,
            d_theta: 0.0,
            dx: 0.0,
            drive: Drive::default(),
            energy: Energies::default(),
            forces: ContactForce::default(),
            mu: fr.static_fwd.max(fr.static_bwd),
            mode,
            initial_mode: mode,
            resting: false,
            held: false,
            reversal: None,
            extra_friction_n: 0.0,
            comp_share: s.rate_compensation.share(&s, p.m_kg, hinge_partner_kg(&s, &p)),
            last_hold: None,
        }
    }

    /// One step t_n → t_{n+1}; returns the mode switch it made, if any.
    pub fn step(&mut self, model: &Model) -> Result<Option<ModeSwitch>, SimError> {
        self.friction_law(model);
        self.drive_torque(model);
        self.step_world(model);
        self.read_back(model)?;
        self.energy();
        let switch = self.mode();
        self.n += 1;
        Ok(switch)
    }

    /// Rapier has one friction coefficient per contact; the law sets it for
    /// the coming step. Sliding (|ẋ| ≥ `stick_speed_m_s`): the kinetic
    /// coefficient of the direction of travel. At rest the step is decided
    /// in [`Self::step_world`] by a holding solve (see docs/rigid.md).
    fn friction_law(&mut self, model: &Model) {
        self.resting = self.v_half.abs() < self.s.stick_speed_m_s || self.stopped_by_friction();
        if !self.resting {
            self.mu = model.friction().kinetic(Mode::slip(self.v_half));
        }
    }

    /// The last step slid (kinetic coefficient, no reversal) but its friction
    /// stayed inside the cone: the solver was stopping the shell, and what
    /// is left of its velocity is the solver's residual (with shell and cart
    /// as one body the hinge's impulse comes after the contact's in the
    /// solve and leaves a creep of a few µm/s that would take ~50 steps to
    /// fall under `stick_speed_m_s`). The capsule is at rest: the holding
    /// solve decides the next step, as after any stop.
    fn stopped_by_friction(&self) -> bool {
        let f = self.forces;
        self.n >= 1
            && !self.held
            && self.reversal.is_none()
            && self.mu < HOLD_MU
            && f.normal_n > 0.0
            && f.friction_n.abs() < self.mu * f.normal_n * (1.0 - 1e-6)
    }

    /// The motor torque (and the spring and damper, unless the joint motor
    /// is the spring) as a torque pair on pendulum and cart; the test push.
    fn drive_torque(&mut self, model: &Model) {
        let (dt, t) = (self.s.dt_s, self.t_s());
        // Rates at t_n: the last step's, or extrapolated half a step on.
        let (w_n, v_n) = if self.n >= 1 {
            (1.5 * self.w_half - 0.5 * self.w_half_prev, 1.5 * self.v_half - 0.5 * self.v_half_prev)
        } else {
            (self.w_half, self.v_half)
        };
        let (t_eval, th_eval, w_eval) = match self.s.torque {
            TorqueEval::Explicit => (t, self.theta, self.w_half),
            TorqueEval::Leapfrog => (t, self.theta, w_n),
            TorqueEval::Midstep => (t + 0.5 * dt, self.theta + 0.5 * dt * self.w_half, self.w_half),
        };
        let at =
            Kinematics { theta_rad: th_eval, theta_dot_rad_s: w_eval, x_m: self.x, x_dot_m_s: v_n };
        let motor = motor_torque(model, self.mgl, t_eval, at, self.mode);
        let joint_nm = motor - self.p.k_nm_per_rad * th_eval - self.p.c_nms_per_rad * w_eval;
        self.drive = Drive { motor_nm: motor, joint_nm, w_eval, w_n };
        // With the joint's own motor as the spring and damper (always for
        // the multibody joint), the torque pair is the drive alone.
        let motor_spring = self.s.spring == SpringModel::JointMotor;
        let joint = if motor_spring { motor } else { joint_nm };
        let joint = joint + self.projection_compensation();
        let r = &mut self.robot;
        for (h, tq) in [(r.pendulum, joint), (r.cart, -joint)] {
            let b = &mut r.world.bodies[h];
            b.reset_torques(false);
            b.add_torque(re(tq), true);
        }
        if self.push_n != 0.0 {
            self.shell_force(self.push_n);
        }
    }

    /// The torque that gives back the joint rate rapier's relax pass took in
    /// the last step (docs/rigid.md, "Why θ was first order"; none by
    /// default, which has no relax pass): after the positions are integrated
    /// the unbiased solve keeps the bob's velocity tangent by projecting it
    /// onto the tangent of a rod that has turned by Δθ.
    /// The bob takes the share m_c / (m + m_c) of that correction (the body
    /// it is hinged to, of mass m_c, the rest), which takes
    /// k m l² θ̇ (1/cos Δθ − 1) of the angular momentum about the pivot each
    /// step (k = `comp_share`). Uncorrected this is a damping ∝ θ̇³ dt, the
    /// first-order error of θ. The torque pair returns that angular momentum
    /// (held or sliding alike: the loss is an impulse, θ̇'s share of it
    /// follows from the same inertia the torque acts through).
    fn projection_compensation(&self) -> f64 {
        let k = self.comp_share;
        if k == 0.0 || self.n == 0 || self.variant.weld_pendulum {
            return 0.0;
        }
        let p = &self.p;
        let inertia = p.m_kg * p.l_m * p.l_m + self.s.pendulum_inertia_kgm2;
        k * inertia * self.w_half * (1.0 / self.d_theta.cos() - 1.0) / self.s.dt_s
    }

    /// Rapier's step (the first one as leapfrog's half kick and drift).
    ///
    /// At rest, the friction and normal force that holding the capsule over
    /// this step requires decide it (see [`Self::holding_force`]). Inside the
    /// static cone (per direction) the capsule is held: rapier steps with
    /// friction that cannot saturate. Outside, it breaks away: rapier steps
    /// with the kinetic coefficient of the direction of the drive.
    fn step_world(&mut self, model: &Model) {
        self.held = false;
        let last_hold = self.last_hold.take();
        if self.resting {
            let (friction, normal) = self.holding_force();
            let fr = model.friction();
            self.held = fr.holds(-friction, normal);
            self.mu = if self.held {
                self.last_hold = Some((-friction, normal));
                HOLD_MU
            } else {
                breakaway_mu(fr, -friction, normal, last_hold)
            };
        }
        self.reversal_step(model);
        set_friction(&mut self.robot, self.mu);
        let extra = self.extra_friction_n;
        if extra != 0.0 {
            self.shell_force(self.push_n + extra);
        }
        advance(&mut self.robot, self.n, self.s.dt_s);
        if extra != 0.0 {
            self.shell_force(self.push_n);
        }
    }

    /// Set the external horizontal force on the shell, N.
    fn shell_force(&mut self, f: f64) {
        let r = &mut self.robot;
        let b = &mut r.world.bodies[r.shell];
        b.reset_forces(false);
        b.add_force(vec2(f, 0.0), true);
    }

    /// The reversal step (`engine.reversal_friction`; docs/rigid.md, "The
    /// reversal step"). A sliding capsule whose velocity, extrapolated from
    /// the last two steps, crosses zero in this step at the fraction s of it,
    /// and which the holding requirement at rest would not hold but drive
    /// the other way, gets the exact step's friction impulse:
    /// μ_old N s dt against the old direction, then μ_new N (1 − s) dt
    /// against the new one. Stepped with the old coefficient, rapier stops
    /// the shell at ẋ = 0 and holds it there for the rest of the step (an
    /// O(dt) velocity lost per reversal, a first-order drift of x). The
    /// part against the new direction is the contact's (coefficient
    /// μ_new (1 − s) − μ_old s, saturated since the shell moves the new way
    /// at the end of the step); if that is negative, the contact gets no
    /// friction and the net friction is a force on the shell.
    ///
    /// A crossing that the holding requirement holds is a stop instead: the
    /// capsule is at rest inside the step, as the ODE's stick test asks at
    /// ẋ = 0, so the step is held (stepped with kinetic friction, a shell
    /// whose drive exceeds μ_k N but not μ_s N would slide through zero and
    /// never be at rest at a step's end: on a case with μ_s = 1.5 μ_k the
    /// one-body robot missed 10 of 58 stick phases, X 43 % off).
    fn reversal_step(&mut self, model: &Model) {
        self.reversal = None;
        self.extra_friction_n = 0.0;
        if self.resting || self.n < 2 {
            return;
        }
        let (v, v_next) = (self.v_half, 2.0 * self.v_half - self.v_half_prev);
        if v * v_next >= 0.0 || v_next.abs() < self.s.stick_speed_m_s {
            return;
        }
        let (friction, normal) = self.holding_force();
        let fr = model.friction();
        if fr.holds(-friction, normal) {
            self.held = true;
            self.mu = HOLD_MU;
            self.last_hold = Some((-friction, normal));
            return;
        }
        let new = Mode::slip(v_next);
        if !self.s.reversal_friction || Mode::slip(-friction) != new {
            return;
        }
        let s = v / (v - v_next);
        let (mu_old, mu_new) = (fr.kinetic(Mode::slip(v)), fr.kinetic(new));
        let mu_eff = mu_new * (1.0 - s) - mu_old * s;
        self.reversal = Some(new);
        if mu_eff >= 0.0 {
            self.mu = mu_eff;
        } else {
            // Along the new direction of travel: −sign(v_next) μ_eff N.
            self.mu = 0.0;
            self.extra_friction_n = -v_next.signum() * mu_eff * self.forces.normal_n;
        }
    }

    /// Friction (along +x) and normal force, N, that hold the capsule at t_n
    /// in the rigid-contact limit: cart and shell at rest, the pendulum
    /// about a fixed pivot under this step's joint torque τ and gravity,
    /// m l² θ̈ = τ + m g l sin θ; the floor supplies m a_ball − push
    /// horizontally and (M + m) g + m a_ball,y vertically. Read from rapier's
    /// own contact impulses instead, the requirement rings with the soft
    /// contact for ~2 ms after every start and stop (±50 % at t = 0 on the
    /// issue-12 case) and breaks away where the capsule must stick.
    fn holding_force(&self) -> (f64, f64) {
        let p = &self.p;
        let g = if self.variant.gravity { p.g_m_s2 } else { 0.0 };
        let (a_x, a_y) = if self.variant.weld_pendulum {
            (0.0, 0.0)
        } else {
            let (th, w) = (self.theta, self.drive.w_n);
            let (sin, cos) = th.sin_cos();
            let th_dd = (self.drive.joint_nm + p.m_kg * g * p.l_m * sin) / (p.m_kg * p.l_m * p.l_m);
            (-p.l_m * (cos * th_dd - sin * w * w), -p.l_m * (sin * th_dd + cos * w * w))
        };
        let friction = p.m_kg * a_x - self.push_n;
        let normal = p.m_kg * a_y + (p.big_m_kg + p.m_kg) * g;
        (friction, normal)
    }

    /// The length of the step being taken (the first is half a step).
    fn step_dt(&self) -> f64 {
        if self.n == 0 { 0.5 * self.s.dt_s } else { self.s.dt_s }
    }

    /// θ, x and the half-step rates from the bodies' new positions; the
    /// contact force from the manifold's impulses.
    fn read_back(&mut self, model: &Model) -> Result<(), SimError> {
        let dt = self.s.dt_s;
        let r = &self.robot;
        let raw = fe(r.world.bodies[r.pendulum].rotation().angle());
        let d_theta = start::wrap_pi(raw - self.raw_prev);
        self.raw_prev = raw;
        let x_body = fe(r.world.bodies[r.shell].translation().x);
        let dx = x_body - self.x_body_prev;
        self.x_body_prev = x_body;
        if !(d_theta.is_finite() && dx.is_finite()) {
            let (tau, cause) = (model.scale().tau(self.t_s()), model.overflow_cause());
            return Err(SimError::NonFinite { tau, cause });
        }
        self.theta += d_theta;
        self.x += dx;
        (self.d_theta, self.dx) = (d_theta, dx);
        self.w_half_prev = self.w_half;
        self.v_half_prev = self.v_half;
        self.w_half = d_theta / dt;
        self.v_half = dx / dt;
        if self.n == 0 {
            // Rates at −dt/2, for the extrapolation to t = dt.
            self.w_half_prev = 2.0 * self.start.theta_dot_rad_s - self.w_half;
            self.v_half_prev = 2.0 * self.start.x_dot_m_s - self.v_half;
        }
        self.forces = contact_force(&self.robot, self.step_dt());
        self.forces.friction_n += self.extra_friction_n;

        Ok(())
    }

    /// Motor work, damper and friction losses of the last step.
    fn energy(&mut self) {
        let (motor, d_theta) = (self.drive.motor_nm, self.d_theta);
        let e = &mut self.energy;
        e.motor_work_j += motor * d_theta;
        e.abs_motor_work_j += (motor * d_theta).abs();
        e.damper_loss_j += self.p.c_nms_per_rad * self.drive.w_eval * d_theta;
        e.friction_loss_j -= self.forces.friction_n * self.dx;
    }

    /// The mode read-back rule (docs/rigid.md): a step the holding solve
    /// kept is stick; a step whose friction is saturated slides against it
    /// (the velocity's sign flickers for a step when the solver stops the
    /// shell); a step that ends at rest without holding (the stop itself)
    /// keeps the mode; otherwise the direction of travel.
    fn mode(&mut self) -> Option<ModeSwitch> {
        let f = self.forces;
        let saturated = f.friction_n.abs() >= self.mu * f.normal_n * (1.0 - 1e-6);
        let new_mode = if self.held {
            Mode::Stick
        } else if let Some(m) = self.reversal {
            m
        } else if saturated && f.friction_n != 0.0 {
            Mode::slip(-f.friction_n)
        } else if self.v_half.abs() >= self.s.stick_speed_m_s {
            Mode::slip(self.v_half)
        } else {
            self.mode
        };
        if self.n == 0 {
            // The mode at t = 0 is what the first step shows.
            self.initial_mode = new_mode;
            self.mode = new_mode;
        }
        (new_mode != self.mode).then(|| {
            let t_s = self.t_s() + 0.5 * self.s.dt_s;
            let sw = ModeSwitch { t_s, from: self.mode, to: new_mode };
            self.mode = new_mode;
            sw
        })
    }

    /// The time t_n, s.
    pub fn t_s(&self) -> f64 {
        self.n as f64 * self.s.dt_s
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.n
    }

    /// θ, x and the rates at t_n (rates extrapolated from the half steps).
    pub fn kinematics(&self) -> Kinematics {
        Kinematics {
            theta_rad: self.theta,
            theta_dot_rad_s: 1.5 * self.w_half - 0.5 * self.w_half_prev,
            x_m: self.x,
            x_dot_m_s: 1.5 * self.v_half - 0.5 * self.v_half_prev,
        }
    }

    /// The contact mode now.
    pub fn current_mode(&self) -> Mode {
        self.mode
    }

    /// The contact mode at t = 0 (as the first step shows it).
    pub fn initial_mode(&self) -> Mode {
        self.initial_mode
    }

    /// The floor's force on the shell in the last step.
    pub fn contact(&self) -> ContactForce {
        self.forces
    }

    /// The friction coefficient used in the last step.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// Energies accumulated since t = 0.
    pub fn energies(&self) -> Energies {
        self.energy
    }

    /// The shell has left the floor (never for a fixed shell).
    pub fn lifted_off(&self) -> bool {
        self.forces.normal_n <= 0.0 && !self.variant.fixed_shell
    }

    /// The trace sample at t_n.
    pub fn sample(&self, model: &Model) -> Sample {
        make_sample(
            model,
            self.mgl,
            self.t_s(),
            self.kinematics(),
            self.mode,
            self.forces,
            self.energy,
        )
    }

    /// The trace sample at t = 0 (its forces are those of the first step).
    pub fn initial_sample(&self, model: &Model) -> Sample {
        let e = Energies::default();
        make_sample(model, self.mgl, 0.0, self.start, self.initial_mode, self.forces, e)
    }
}

/// The friction coefficient of a break-away step: the holding requirement
/// `drive` (against `normal`) has left the static cone since the last step,
/// which held with `last` = (drive, normal). The capsule broke away at the
/// fraction σ of the last step where the margin |drive| − μ_s N crossed zero
/// (linear between the two steps), but the held step kept static friction
/// to its end. This step's velocity update spans t_n ± dt/2, so the exact
/// friction impulse over it is μ_s N for (σ − ½) dt and μ_k N for the rest
/// (σ < ½: the held step already kept μ_s N for (½ − σ) dt too long, given
/// back here): μ = μ_k + (μ_s − μ_k)(σ − ½), at least 0. Without it the
/// break-away is half a step late on average, a velocity deficit of
/// (μ_s − μ_k) N dt / (2 M) per start that accumulates over a run with
/// many stick phases (x 2.4e-3 relative on a 50-period case with 99).
fn breakaway_mu(
    fr: &crate::model::Friction,
    drive: f64,
    normal: f64,
    last: Option<(f64, f64)>,
) -> f64 {
    let dir = Mode::slip(drive);
    let (mu_k, sign) = (fr.kinetic(dir), drive.signum());
    let mu_s = if drive > 0.0 { fr.static_fwd } else { fr.static_bwd };
    let Some((d0, n0)) = last else { return mu_k };
    let (m0, m1) = (sign * d0 - mu_s * n0, drive.abs() - mu_s * normal);
    if !(m0 < 0.0 && m1 > 0.0) {
        return mu_k;
    }
    let sigma = m0 / (m0 - m1);
    (mu_k + (mu_s - mu_k) * (sigma - 0.5)).max(0.0)
}

/// The mass the hinge holds the bob to: the cart, or shell and cart as one
/// body (`one_body`, and the multibody chain's cart).
fn hinge_partner_kg(s: &EngineSettings, p: &Physical) -> f64 {
    if s.one_body || s.joint == super::settings::JointKind::Multibody {
        p.big_m_kg
    } else {
        p.big_m_kg * (1.0 - s.shell_mass_fraction)
    }
}

/// The friction coefficient of the holding solve: large enough that the
/// friction impulse never reaches the cone (the floor's own is larger still).
const HOLD_MU: f64 = 1.0e6;

/// Set the coefficient of the shell's contact (the pair's, see `world::build`).
fn set_friction(r: &mut Robot, mu: f64) {
    r.world.colliders[r.shell_collider].set_friction(re(mu));
}

/// One rapier step of the world after `n` steps (the first as leapfrog's start).
fn advance(r: &mut Robot, n: u64, dt: f64) {
    if n == 0 {
        start::leapfrog_start(r, dt);
    } else {
        r.world.step();
    }
}

/// The motor torque, N m, at `t_s` in state `k` and mode `m`.
fn motor_torque(model: &Model, mgl: f64, t_s: f64, k: Kinematics, m: Mode) -> f64 {
    let sc = model.scale();
    let st = InputState {
        theta: k.theta_rad,
        theta_d: k.theta_dot_rad_s / sc.omega_n(),
        x: sc.length_dimless(k.x_m),
        x_d: k.x_dot_m_s / (sc.l_m * sc.omega_n()),
        mode: m,
    };
    model.torque(sc.tau(t_s), &st) * mgl
}

fn make_sample(
    model: &Model,
    mgl: f64,
    t_s: f64,
    k: Kinematics,
    m: Mode,
    f: ContactForce,
    e: Energies,
) -> Sample {
    let sc = model.scale();
    let torque = motor_torque(model, mgl, t_s, k, m);
    let (w, xd) = (k.theta_dot_rad_s, k.x_dot_m_s);
    let (kin, pot, spring) =
        model.equations().energies(k.theta_rad, w / sc.omega_n(), xd / (sc.l_m * sc.omega_n()));
    Sample {
        t_s,
        tau: sc.tau(t_s),
        theta_rad: k.theta_rad,
        theta_dot_rad_s: w,
        x_m: k.x_m,
        x_dot_m_s: xd,
        x_dimless: sc.length_dimless(k.x_m),
        mode: m,
        normal_force_n: f.normal_n,
        friction_force_n: f.friction_n,
        torque_nm: torque,
        power_w: torque * w,
        kinetic_energy_j: sc.energy_j(kin),
        potential_energy_j: sc.energy_j(pot),
        spring_energy_j: sc.energy_j(spring),
        motor_work_j: e.motor_work_j,
        damper_loss_j: e.damper_loss_j,
        friction_loss_j: e.friction_loss_j,
        abs_motor_work_j: e.abs_motor_work_j,
    }
}

/// Contact force on the shell from the floor (normal, friction along +x), N,
/// from the contact manifold's impulses of the last step.
fn contact_force(r: &Robot, dt: f64) -> ContactForce {
    let Some(pair) = r.world.narrow_phase.contact_pair(r.floor_collider, r.shell_collider) else {
        return ContactForce::default();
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
    let (normal_n, friction_n) = if fy < 0.0 { (-fy, -fx) } else { (fy, fx) };
    ContactForce { normal_n, friction_n }
}

#[cfg(test)]
mod tests {
    use super::breakaway_mu;
    use crate::model::Friction;

    const FR: Friction =
        Friction { static_fwd: 0.3, static_bwd: 0.3, kinetic_fwd: 0.1, kinetic_bwd: 0.1 };

    #[test]
    fn the_break_away_step_is_timed_by_the_margin_crossing() {
        // N = 1: the margin |D| − 0.3 goes from −0.1 to +0.1, so the cone was
        // left halfway through the last step: σ = ½, the kinetic coefficient.
        assert!((breakaway_mu(&FR, 0.4, 1.0, Some((0.2, 1.0))) - 0.1).abs() < 1e-15);
        // Left at its very end (σ = 1): half a step more of static friction.
        let late = breakaway_mu(&FR, 0.3 + 1e-12, 1.0, Some((0.2, 1.0)));
        assert!((late - 0.2).abs() < 1e-9, "{late}");
        // Left at its start (σ → 0): half a step of static friction given back.
        let early = breakaway_mu(&FR, 0.5, 1.0, Some((0.3 - 1e-12, 1.0)));
        assert!((early - 0.0).abs() < 1e-9, "{early}");
        // Backwards alike; without a held step before, the kinetic coefficient.
        assert!((breakaway_mu(&FR, -0.4, 1.0, Some((-0.2, 1.0))) - 0.1).abs() < 1e-15);
        assert_eq!(breakaway_mu(&FR, 0.4, 1.0, None), 0.1);
        // Never below 0 (μs > 3 μk and an early crossing).
        let fr = Friction { static_fwd: 0.5, static_bwd: 0.5, kinetic_fwd: 0.1, kinetic_bwd: 0.1 };
        assert_eq!(breakaway_mu(&fr, 0.6, 1.0, Some((0.5 - 1e-12, 1.0))), 0.0);
    }
}
