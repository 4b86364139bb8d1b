//! Building the robot as rapier bodies, in SI units.
//!
//! * floor: a fixed body with a wide flat cuboid, top face at y = 0;
//! * shell: dynamic, rotation locked, free in x and y, resting on the floor;
//!   its cuboid collider is the contact patch (friction μ, restitution 0);
//! * cart: dynamic, rotation locked, no collider, fixed-jointed to the shell;
//!   shell + cart mass = M;
//! * pendulum: dynamic, origin at the pivot, mass m at local (0, l) (explicit
//!   mass properties, tiny rotational inertia), on a revolute joint at the pivot.
//!
//! The spring, damper and motor act as an equal and opposite torque pair
//! between pendulum and cart, so the normal force and the momentum exchange
//! come out of the engine.

use super::rapier::prelude::*;
use super::real::{fe, re, vec2};

use crate::model::Model;
use crate::rigid::EngineSettings;

/// Half height of the shell's contact patch, m.
pub const PATCH_HALF_HEIGHT_M: f64 = 0.02;
/// The floor collider's own friction coefficient (see `build`).
pub const FLOOR_FRICTION: f64 = 1.0e9;
/// Pivot height above the floor, m (the cart's centre coincides with it).
pub const PIVOT_HEIGHT_M: f64 = 2.0 * PATCH_HALF_HEIGHT_M;

/// The rapier world of the robot and the handles the engine reads.
pub struct Robot {
    /// The rapier world: bodies, colliders, joints and pipelines.
    pub world: PhysicsWorld,
    /// The floor's collider (top face at y = 0).
    pub floor_collider: ColliderHandle,
    /// The shell's cuboid collider: the contact patch with the floor.
    pub shell_collider: ColliderHandle,
    /// The shell body (rotation locked; the cart itself for the multibody robot).
    pub shell: RigidBodyHandle,
    /// The cart body, centred on the pivot, carrying the pendulum's joint.
    pub cart: RigidBodyHandle,
    /// The pendulum body: origin at the pivot, mass m at local (0, l).
    pub pendulum: RigidBodyHandle,
    /// The pendulum's multibody joint (`engine.joint = "multibody"`); the
    /// shell and the cart are then one body (`shell == cart`).
    pub multibody: Option<MultibodyJointHandle>,
}

impl Clone for Robot {
    /// A copy of the world's state; the pipelines are workspace only (no
    /// state carries over between steps in them), so the copy gets new ones.
    fn clone(&self) -> Self {
        let w = &self.world;
        let world = PhysicsWorld {
            gravity: w.gravity,
            integration_parameters: w.integration_parameters,
            physics_pipeline: PhysicsPipeline::new(),
            collision_pipeline: CollisionPipeline::new(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: w.ccd_solver.clone(),
        };
        Robot { world, ..*self }
    }
}

/// Variations of the robot used by the engine's own tests (a sliding block,
/// a free spring-damper). The defaults build the robot of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// Gravity g acts downward (off: a weightless world).
    pub gravity: bool,
    /// The shell is a fixed body (the cart cannot move).
    pub fixed_shell: bool,
    /// The pendulum is welded upright to the cart (a rigid block of mass M + m).
    pub weld_pendulum: bool,
}

impl Default for Variant {
    fn default() -> Self {
        Self { gravity: true, fixed_shell: false, weld_pendulum: false }
    }
}

/// The world for `model` at its initial state (positions; velocities are set
/// by the engine).
pub fn build(model: &Model, s: &EngineSettings, variant: Variant) -> Robot {
    if s.joint == crate::rigid::JointKind::Multibody {
        return build_multibody(model, s);
    }
    let p = model.physical();
    let gravity = vec2(0.0, if variant.gravity { -p.g_m_s2 } else { 0.0 });
    let mut world = world_with(s, gravity);
    let x0 = model.scale().length_m(model.initial().x);
    let theta0 = model.initial().theta;
    let floor_collider = insert_floor(&mut world).1;

    if s.one_body {
        return build_one_body(model, s, variant, world, floor_collider);
    }
    let shell_mass = p.big_m_kg * s.shell_mass_fraction;
    let cart_mass = p.big_m_kg - shell_mass;
    let shell_body =
        if variant.fixed_shell { RigidBodyBuilder::fixed() } else { RigidBodyBuilder::dynamic() };
    let (shell, shell_collider) = world.insert(
        shell_body
            .translation(vec2(x0, PATCH_HALF_HEIGHT_M))
            .lock_rotations()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                re(shell_mass.max(1e-9)),
                1.0,
            )),
        contact_patch(model, s),
    );
    let cart = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vec2(x0, PIVOT_HEIGHT_M))
            .lock_rotations()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                re(cart_mass.max(1e-9)),
                1.0,
            )),
    );
    let pendulum = insert_pendulum(&mut world, model, s, x0, theta0);
    let fixed = FixedJointBuilder::new()
        .local_anchor1(vec2(0.0, PIVOT_HEIGHT_M - PATCH_HALF_HEIGHT_M))
        .local_anchor2(Vector::ZERO);
    world.insert_impulse_joint(shell, cart, fixed);
    attach_pendulum(&mut world, model, s, variant, cart, pendulum);

    Robot { world, floor_collider, shell_collider, shell, cart, pendulum, multibody: None }
}

/// The robot with shell and cart as one rigid body of mass M (rotation
/// locked, centred on the pivot, the contact patch below it), the pendulum
/// on a revolute joint (`engine.one_body`).
fn build_one_body(
    model: &Model,
    s: &EngineSettings,
    variant: Variant,
    mut world: PhysicsWorld,
    floor_collider: ColliderHandle,
) -> Robot {
    let p = model.physical();
    let x0 = model.scale().length_m(model.initial().x);
    let body =
        if variant.fixed_shell { RigidBodyBuilder::fixed() } else { RigidBodyBuilder::dynamic() };
    let (cart, shell_collider) = world.insert(
        body.translation(vec2(x0, PIVOT_HEIGHT_M))
            .lock_rotations()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, re(p.big_m_kg), 1.0)),
        contact_patch(model, s).translation(vec2(0.0, PATCH_HALF_HEIGHT_M - PIVOT_HEIGHT_M)),
    );
    let pendulum = insert_pendulum(&mut world, model, s, x0, model.initial().theta);
    attach_pendulum(&mut world, model, s, variant, cart, pendulum);
    Robot { world, floor_collider, shell_collider, shell: cart, cart, pendulum, multibody: None }
}

/// The pendulum: a dynamic body with its origin at the pivot and the point
/// mass at (0, l), turned to `theta0`.
fn insert_pendulum(
    world: &mut PhysicsWorld,
    model: &Model,
    s: &EngineSettings,
    x0: f64,
    theta0: f64,
) -> RigidBodyHandle {
    let p = model.physical();
    world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vec2(x0, PIVOT_HEIGHT_M))
            .rotation(re(theta0))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                vec2(0.0, p.l_m),
                re(p.m_kg),
                re(s.pendulum_inertia_kgm2),
            )),
    )
}

/// The pendulum on the cart: the hinge, or welded (a variant for checks).
fn attach_pendulum(
    world: &mut PhysicsWorld,
    model: &Model,
    s: &EngineSettings,
    variant: Variant,
    cart: RigidBodyHandle,
    pendulum: RigidBodyHandle,
) {
    let softness = SpringCoefficients::new(re(s.joint_hz), re(1.0));
    if variant.weld_pendulum {
        let weld = FixedJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::ZERO)
            .softness(softness);
        world.insert_impulse_joint(cart, pendulum, weld);
    } else {
        world.insert_impulse_joint(cart, pendulum, hinge(model, s, softness));
    }
}

/// The pendulum's revolute impulse joint at the pivot (with the spring and
/// damper as its motor for `engine.spring = "joint-motor"`).
fn hinge(model: &Model, s: &EngineSettings, softness: SpringCoefficients<Real>) -> RevoluteJoint {
    let p = model.physical();
    let mut hinge = RevoluteJointBuilder::new()
        .local_anchor1(Vector::ZERO)
        .local_anchor2(Vector::ZERO)
        .softness(softness);
    if s.spring == crate::rigid::SpringModel::JointMotor {
        hinge = hinge.motor_model(MotorModel::ForceBased).motor_position(
            re(0.0),
            re(p.k_nm_per_rad),
            re(p.c_nms_per_rad),
        );
    }
    hinge.build()
}

/// An empty world with the engine's integration parameters.
fn world_with(s: &EngineSettings, gravity: Vector) -> PhysicsWorld {
    let mut world = PhysicsWorld { gravity, ..Default::default() };
    let ip = &mut world.integration_parameters;
    ip.dt = re(s.dt_s);
    ip.num_solver_iterations = s.substeps;
    ip.num_internal_pgs_iterations = s.solver_iterations;
    ip.num_internal_stabilization_iterations = s.stabilization_iterations;
    ip.warmstart_joints = s.warmstart_joints;
    let contact = SpringCoefficients::new(re(s.contact_hz), re(s.contact_damping_ratio));
    ip.contact_softness = contact;
    ip.static_contact_softness = contact;
    ip.friction_in_bias_pass = s.friction_in_bias_pass;
    // Our shell does not rotate; contact data must never be stale.
    ip.contact_recycling = false;
    ip.max_ccd_substeps = 0;
    world
}

/// The floor: a fixed body whose collider's top face is at y = 0.
fn insert_floor(world: &mut PhysicsWorld) -> (RigidBodyHandle, ColliderHandle) {
    let floor = world.insert_body(RigidBodyBuilder::fixed().translation(vec2(0.0, -0.5)));
    // The pair's friction is min(floor, shell): the floor's is huge, so the
    // shell's coefficient (set by the engine each step) is the pair's.
    let c = ColliderBuilder::cuboid(re(1.0e4), re(0.5))
        .friction(re(FLOOR_FRICTION))
        .friction_combine_rule(CoefficientCombineRule::Min)
        .restitution(0.0)
        .restitution_combine_rule(CoefficientCombineRule::Min);
    (floor, world.insert_collider(c, Some(floor)))
}

/// The reduced-coordinate robot (see [`crate::rigid::JointKind::Multibody`]).
/// Generalized coordinates: the cart's x and y (from its initial pose), then θ.
fn build_multibody(model: &Model, s: &EngineSettings) -> Robot {
    let p = model.physical();
    let mut world = world_with(s, vec2(0.0, -p.g_m_s2));
    let x0 = model.scale().length_m(model.initial().x);
    let (floor, floor_collider) = insert_floor(&mut world);
    let (cart, shell_collider) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(vec2(x0, PIVOT_HEIGHT_M))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, re(p.big_m_kg), 1.0)),
        contact_patch(model, s).translation(vec2(0.0, PATCH_HALF_HEIGHT_M - PIVOT_HEIGHT_M)),
    );
    let pendulum = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vec2(x0, PIVOT_HEIGHT_M))
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                vec2(0.0, p.l_m),
                re(p.m_kg),
                re(s.pendulum_inertia_kgm2),
            )),
    );
    let slide = GenericJointBuilder::new(JointAxesMask::ANG_X)
        .local_anchor1(vec2(x0, PIVOT_HEIGHT_M + 0.5))
        .local_anchor2(Vector::ZERO);
    world.insert_multibody_joint(floor, cart, slide);
    let mut hinge =
        RevoluteJointBuilder::new().local_anchor1(Vector::ZERO).local_anchor2(Vector::ZERO);
    if s.spring == crate::rigid::SpringModel::JointMotor {
        hinge = hinge.motor_model(MotorModel::ForceBased).motor_position(
            re(0.0),
            re(p.k_nm_per_rad),
            re(p.c_nms_per_rad),
        );
    }
    let multibody = world.insert_multibody_joint(cart, pendulum, hinge);
    // Rapier gives every free angular degree of freedom a default damping of
    // 0.1 N m s (for stability); the damper here is c alone.
    if let Some((mb, _)) = multibody.and_then(|h| world.multibody_joints.get_mut(h)) {
        mb.damping_mut().fill(re(0.0));
    }
    let mut r =
        Robot { world, floor_collider, shell_collider, shell: cart, cart, pendulum, multibody };
    displace(&mut r, [0.0, 0.0, model.initial().theta]);
    r
}

/// Where (x, y, θ) sit in the multibody's generalized vectors, and their length.
fn dofs(mb: &Multibody, cart: RigidBodyHandle, pendulum: RigidBodyHandle) -> ([usize; 3], usize) {
    let at = |h: RigidBodyHandle| {
        mb.links().find(|l| l.rigid_body_handle() == h).map_or(0, |l| l.assembly_id())
    };
    let (c, p) = (at(cart), at(pendulum));
    ([c, c + 1, p], mb.ndofs())
}

/// Move the multibody's generalized coordinates by `d` (x, y, θ) and the
/// bodies with them (nothing for the impulse robot).
pub fn displace(r: &mut Robot, d: [f64; 3]) {
    let (cart, pendulum) = (r.cart, r.pendulum);
    let w = &mut r.world;
    if let Some((mb, _)) = r.multibody.and_then(|h| w.multibody_joints.get_mut(h)) {
        mb.forward_kinematics(&w.bodies, false);
        let (ix, n) = dofs(mb, cart, pendulum);
        let mut disp = vec![re(0.0); n];
        for (i, di) in ix.iter().zip(d) {
            disp[*i] = re(di);
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&w.bodies, false);
        mb.update_rigid_bodies(&mut w.bodies, false);
    }
}

/// Set the multibody's generalized velocities (ẋ, ẏ, θ̇).
pub fn set_velocity(r: &mut Robot, v: [f64; 3]) {
    let (cart, pendulum) = (r.cart, r.pendulum);
    let w = &mut r.world;
    if let Some((mb, _)) = r.multibody.and_then(|h| w.multibody_joints.get_mut(h)) {
        let (ix, _) = dofs(mb, cart, pendulum);
        let mut g = mb.generalized_velocity_mut();
        for (i, vi) in ix.iter().zip(v) {
            g[*i] = re(vi);
        }
    }
}

/// The multibody's generalized velocities (ẋ, ẏ, θ̇); zero for the impulse robot.
pub fn velocity(r: &Robot) -> [f64; 3] {
    match r.multibody.and_then(|h| r.world.multibody_joints.get(h)) {
        Some((mb, _)) => {
            let (ix, _) = dofs(mb, r.cart, r.pendulum);
            let g = mb.generalized_velocity();
            ix.map(|i| fe(g[i]))
        }
        None => [0.0; 3],
    }
}

/// The shell's flat contact patch: massless, the friction coefficient the
/// engine sets each step (pair rule Min with the floor's huge value), no
/// restitution.
fn contact_patch(model: &Model, s: &EngineSettings) -> ColliderBuilder {
    ColliderBuilder::cuboid(re(s.patch_half_width_m), re(PATCH_HALF_HEIGHT_M))
        .density(0.0)
        .friction(re(model.friction().static_fwd))
        .friction_combine_rule(CoefficientCombineRule::Min)
        .restitution(0.0)
        .restitution_combine_rule(CoefficientCombineRule::Min)
}
