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

/// `engine.rate_compensation`: how much of the joint rate that rapier's
/// velocity projection takes each step is given back (docs/rigid.md, "Why θ
/// was first order").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateCompensation {
    /// `"auto"`: none without a relax pass (`stabilization_iterations = 0`)
    /// or on the multibody joint, which has no projection; else the bob's
    /// share of the hinge's radial correction, m_c / (m + m_c), m_c the mass
    /// the hinge holds the bob to (the cart, or shell and cart with
    /// `one_body`).
    Auto,
    /// This share k of m l² θ̇ (1/cos Δθ − 1) per step, in [0, 2] (0: off).
    Share(f64),
}

impl RateCompensation {
    /// The share k under settings `s` for a bob of mass `m_kg` held to a
    /// body of `m_c_kg`.
    pub fn share(self, s: &EngineSettings, m_kg: f64, m_c_kg: f64) -> f64 {
        match self {
            RateCompensation::Share(k) => k,
            RateCompensation::Auto
                if s.joint == JointKind::Multibody || s.stabilization_iterations == 0 =>
            {
                0.0
            }
            RateCompensation::Auto => m_c_kg / (m_kg + m_c_kg),
        }
    }
}

impl Serialize for RateCompensation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RateCompensation::Auto => s.serialize_str("auto"),
            RateCompensation::Share(k) => s.serialize_f64(*k),
        }
    }
}

impl<'de> Deserialize<'de> for RateCompensation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = RateCompensation;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"auto\" or a number in [0, 2]")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                match v {
                    "auto" => Ok(RateCompensation::Auto),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(RateCompensation::Share(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(RateCompensation::Share(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(RateCompensation::Share(v as f64))
            }
        }
        d.deserialize_any(V)
    }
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
    /// integrated (rapier's `num_internal_stabilization_iterations`). Default
    /// 0: the relax pass re-projects the bob's velocity onto the rod as it is
    /// after the step, which takes θ̇ a share of order Δθ² each step, a
    /// first-order error of θ and of x with it (docs/rigid.md).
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
    /// the test variant's pendulum weld; damping ratio 1), Hz. Default 1e9:
    /// rapier's own 1e6 is soft enough that the pendulum's tiny own inertia
    /// lets the bob lag its joint angle (docs/rigid.md).
    pub joint_hz: f64,
    /// Also solve friction in rapier's biased pass. Default true.
    pub friction_in_bias_pass: bool,
    /// Shell and cart are one rigid body of mass M carrying the contact patch
    /// (no weld between them; `shell_mass_fraction` is then unused). Default
    /// true: the weld, solved once per step beside the hinge and the
    /// contact, rings the contact (docs/rigid.md).
    pub one_body: bool,
    /// Share of M carried by the shell; the cart carries the rest. Default 0.5.
    pub shell_mass_fraction: f64,
    /// Rotational inertia of the pendulum bob about its centre, kg m²
    /// (a massless rod with a point mass has 0; the solver needs > 0). Default 1e-9.
    pub pendulum_inertia_kgm2: f64,
    /// Gives back the joint rate that rapier's relax pass takes each step, as
    /// a torque on the pendulum (docs/rigid.md): a share k of
    /// m l² θ̇ (1/cos Δθ − 1) per step. Default `auto`: none without a relax
    /// pass (the default), else the bob's share of the hinge's correction,
    /// m_c / (m + m_c).
    pub rate_compensation: RateCompensation,
    /// In the step in which a sliding capsule stops and turns (a reversal
    /// through rest, predicted from the last two rates), give the contact the
    /// friction impulse of the exact step: the old direction's kinetic
    /// friction up to the zero crossing, the new one's after (docs/rigid.md,
    /// "The reversal step"). Default true.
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
            stabilization_iterations: 0,
            warmstart_joints: false,
            joint: JointKind::Impulse,
            torque: TorqueEval::Leapfrog,
            spring: SpringModel::Torque,
            contact_hz: 1000.0,
            contact_damping_ratio: 1.0,
            joint_hz: 1.0e9,
            friction_in_bias_pass: true,
            one_body: true,
            shell_mass_fraction: 0.5,
            pendulum_inertia_kgm2: 1e-9,
            rate_compensation: RateCompensation::Auto,
            reversal_friction: true,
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
                return Err((k, format!("{} must be a finite number > 0", crate::error::num(v))));
            }
        }
        if let RateCompensation::Share(k) = self.rate_compensation
            && !(k.is_finite() && (0.0..=2.0).contains(&k))
        {
            return Err((
                "rate_compensation",
                format!("{} must be \"auto\" or a number in [0, 2]", crate::error::num(k)),
            ));
        }
        if self.substeps == 0 || self.substeps > MAX_ITERATIONS {
            return Err((
                "substeps",
                format!("{} must be a whole number from 1 to {MAX_ITERATIONS}", self.substeps),
            ));
        }
        if self.solver_iterations == 0 || self.solver_iterations > MAX_ITERATIONS {
            return Err((
                "solver_iterations",
                format!(
                    "{} must be a whole number from 1 to {MAX_ITERATIONS}",
                    self.solver_iterations
                ),
            ));
        }
        if !(self.shell_mass_fraction > 0.0 && self.shell_mass_fraction < 1.0) {
            return Err((
                "shell_mass_fraction",
                format!(
                    "{} must be strictly between 0 and 1",
                    crate::error::num(self.shell_mass_fraction)
                ),
            ));
        }
        if self.stabilization_iterations > MAX_ITERATIONS {
            return Err((
                "stabilization_iterations",
                format!(
                    "{} must be a whole number from 0 to {MAX_ITERATIONS}",
                    self.stabilization_iterations
                ),
            ));
        }
        Ok(())
    }
}

/// Upper bound on substeps and PGS iterations (more is never useful here and
/// a typo like 1000000 would run for hours).
pub const MAX_ITERATIONS: usize = 1000;
