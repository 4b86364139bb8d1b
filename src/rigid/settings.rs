//! Every numerical knob of the rigid-body engine, in one documented struct
//! (after rapier's own `IntegrationParameters`). Set from a scene's `[engine]`
//! table or `--set engine.KEY=VALUE`.

use serde::{Deserialize, Serialize};

/// How the pendulum is attached to the cart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// A revolute impulse joint between two plain rigid bodies.
    Impulse,
    /// A reduced-coordinate multibody chain: fixed root (the floor), the
    /// cart (shell and cart as one body) on a rotation-locked joint, the
    /// pendulum on a revolute joint whose implicit motor is the spring and
    /// damper (stiffness k, damping c, target 0); the drive torque acts on
    /// the revolute degree of freedom.
    Multibody,
}

/// How the spring, damper and motor torques enter each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TorqueEval {
    /// At t_n with θ_n and the last step's rate θ̇_{n−½}.
    Explicit,
    /// At t_n with θ_n and the rate extrapolated to t_n (the force time of
    /// rapier's symplectic Euler, whose velocities live at half steps).
    Leapfrog,
    /// At t_n + dt/2 with θ predicted there and the last step's rate.
    Midstep,
}

/// How the torsional spring and damper are realised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpringModel {
    /// Part of the torque pair applied each step (see `torque`).
    Torque,
    /// Rapier's implicit joint motor (ForceBased, target angle 0, stiffness
    /// k, damping c). Kept for comparison: it acts through the pendulum's
    /// rotational inertia about its centre only, so with a point mass it
    /// applies far too little torque (validation/REPORT.md, issue notes).
    JointMotor,
}

/// The `[engine]` table of a scene: missing keys take the defaults,
/// unknown keys are errors, [`EngineSettings::validate`] checks ranges.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EngineSettings {
    /// Time step, s. Default 1e-4 (the convergence study's choice).
    pub dt_s: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`). Default 1.
    pub substeps: usize,
    /// Projected Gauss–Seidel iterations per substep (rapier's
    /// `num_internal_pgs_iterations`). Default 1.
    pub solver_iterations: usize,
    /// Unbiased (relax) iterations per substep, after the positions are
    /// integrated (rapier's `num_internal_stabilization_iterations`). Default 1.
    pub stabilization_iterations: usize,
    /// Warm-start the joints' impulses from the previous step (rapier's
    /// `warmstart_joints`). Default false.
    pub warmstart_joints: bool,
    /// How the pendulum is attached. Default `impulse`.
    pub joint: JointKind,
    /// When the spring, damper and motor torques are evaluated. Default `leapfrog`.
    pub torque: TorqueEval,
    /// How the spring and damper are realised. Default `torque`.
    pub spring: SpringModel,
    /// Natural frequency of the floor contact constraint, Hz. Rapier's default is
    /// 30–60 Hz; a stiffer contact keeps the shell from bobbing. Default 1000.
    pub contact_hz: f64,
    /// Damping ratio of the floor contact constraint. Default 1.
    pub contact_damping_ratio: f64,
    /// Natural frequency of the pendulum hinge's constraint softness (and of
    /// the test variant's pendulum weld; damping ratio 1), Hz.
    /// Rapier's default is 1e6, soft enough that the pendulum's tiny own
    /// inertia lets the bob lag its joint angle (docs/rigid.md). Default 1e6.
    pub joint_hz: f64,
    /// Also solve friction in rapier's biased pass. Default true.
    pub friction_in_bias_pass: bool,
    /// Shell and cart are one rigid body of mass M carrying the contact patch
    /// (no weld between them; `shell_mass_fraction` is then unused). Default false.
    pub one_body: bool,
    /// Share of M carried by the shell; the cart carries the rest. Default 0.5.
    pub shell_mass_fraction: f64,
    /// Rotational inertia of the pendulum bob about its centre, kg m²
    /// (a massless rod with a point mass has 0; the solver needs > 0). Default 1e-9.
    pub pendulum_inertia_kgm2: f64,
    /// Gives back the joint rate that rapier's velocity projection takes
    /// each step, as a torque on the pendulum (docs/rigid.md): the share k
    /// of 1 − cos Δθ the step's θ̇ loses (0: off). Default 2/3 (measured).
    pub rate_compensation: f64,
    /// In the step in which a sliding capsule stops and turns (a reversal
    /// through rest, predicted from the last two rates), give the contact the
    /// friction impulse of the exact step: the old direction's kinetic
    /// friction up to the zero crossing, the new one's after (docs/rigid.md,
    /// "The reversal step"). Default false.
    pub reversal_friction: bool,
    /// Half width of the flat contact patch, m. Default 0.05.
    pub patch_half_width_m: f64,
    /// Below this |ẋ| the capsule is at rest: the next step is decided by the
    /// friction that holding it requires (stick inside the static cone, else
    /// break away; docs/rigid.md), m/s. Default 1e-6.
    pub stick_speed_m_s: f64,
}

impl Default for EngineSettings {
    fn default() -> Self {
        Self {
            dt_s: 1e-4,
            substeps: 1,
            solver_iterations: 1,
            stabilization_iterations: 1,
            warmstart_joints: false,
            joint: JointKind::Impulse,
            torque: TorqueEval::Leapfrog,
            spring: SpringModel::Torque,
            contact_hz: 1000.0,
            contact_damping_ratio: 1.0,
            joint_hz: 1.0e6,
            friction_in_bias_pass: true,
            one_body: false,
            shell_mass_fraction: 0.5,
            pendulum_inertia_kgm2: 1e-9,
            rate_compensation: 2.0 / 3.0,
            reversal_friction: false,
            patch_half_width_m: 0.05,
            stick_speed_m_s: 1e-6,
        }
    }
}

impl EngineSettings {
    /// Range checks after deserialising; the error names the key (without
    /// the `engine.` prefix) and what would be valid.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let positive = [
            ("dt_s", self.dt_s),
            ("contact_hz", self.contact_hz),
            ("contact_damping_ratio", self.contact_damping_ratio),
            ("joint_hz", self.joint_hz),
            ("pendulum_inertia_kgm2", self.pendulum_inertia_kgm2),
            ("patch_half_width_m", self.patch_half_width_m),
            ("stick_speed_m_s", self.stick_speed_m_s),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((k, format!("{v} must be a finite number > 0")));
            }
        }
        if !(self.rate_compensation.is_finite() && (0.0..=2.0).contains(&self.rate_compensation)) {
            return Err((
                "rate_compensation",
                format!("{} must be a number in [0, 2]", self.rate_compensation),
            ));
        }
        if self.substeps == 0 || self.substeps > MAX_ITERATIONS {
            return Err(("substeps", format!("{} must be in 1..={MAX_ITERATIONS}", self.substeps)));
        }
        if self.solver_iterations == 0 || self.solver_iterations > MAX_ITERATIONS {
            return Err((
                "solver_iterations",
                format!("{} must be in 1..={MAX_ITERATIONS}", self.solver_iterations),
            ));
        }
        if !(self.shell_mass_fraction > 0.0 && self.shell_mass_fraction < 1.0) {
            return Err((
                "shell_mass_fraction",
                format!("{} must be strictly between 0 and 1", self.shell_mass_fraction),
            ));
        }
        if self.stabilization_iterations > MAX_ITERATIONS {
            return Err((
                "stabilization_iterations",
                format!("{} must be in 0..={MAX_ITERATIONS}", self.stabilization_iterations),
            ));
        }
        Ok(())
    }
}

/// Upper bound on substeps and PGS iterations (more is never useful here and
/// a typo like 1000000 would run for hours).
pub const MAX_ITERATIONS: usize = 1000;
