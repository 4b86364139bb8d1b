//! The trajectory schema every engine writes: SI samples at the output
//! interval, the located mode switches, and how the run ended. Reports, plots
//! and tests read only this.

pub mod csv;
pub mod summary;

use serde::Serialize;

use crate::model::Mode;

pub use summary::Summary;

/// One sampled instant, SI units (energies in J, relative to θ = 0, x = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    pub t_s: f64,
    /// Dimensionless time τ = ω_n t.
    pub tau: f64,
    pub theta_rad: f64,
    pub theta_dot_rad_s: f64,
    pub x_m: f64,
    pub x_dot_m_s: f64,
    /// Dimensionless displacement X = x / l.
    pub x_dimless: f64,
    pub mode: Mode,
    pub normal_force_n: f64,
    /// Friction on the capsule along +x.
    pub friction_force_n: f64,
    pub torque_nm: f64,
    /// Motor power T θ̇.
    pub power_w: f64,
    pub kinetic_energy_j: f64,
    /// m g l cos θ.
    pub potential_energy_j: f64,
    pub spring_energy_j: f64,
    /// ∫ T θ̇ dt since t = 0.
    pub motor_work_j: f64,
    /// ∫ c θ̇² dt.
    pub damper_loss_j: f64,
    /// ∫ −F ẋ dt.
    pub friction_loss_j: f64,
    /// ∫ |T θ̇| dt.
    pub abs_motor_work_j: f64,
}

impl Sample {
    pub fn mechanical_energy_j(&self) -> f64 {
        self.kinetic_energy_j + self.potential_energy_j + self.spring_energy_j
    }
}

/// A change of contact mode at `t_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeSwitch {
    pub t_s: f64,
    pub from: Mode,
    pub to: Mode,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    /// The normal force reached zero; the run stopped there.
    Liftoff,
}

/// A whole run of one engine.
#[derive(Debug, Clone, Serialize)]
pub struct Trace {
    pub engine: String,
    pub scene: String,
    pub status: Status,
    pub liftoff_t_s: Option<f64>,
    pub initial_mode: Mode,
    pub samples: Vec<Sample>,
    pub switches: Vec<ModeSwitch>,
    /// Engine-specific counters (RHS evaluations, steps, ...).
    pub engine_stats: serde_json::Value,
}

impl Trace {
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }

    /// Contact phases as (start_s, end_s, mode), from the switch list.
    pub fn phases(&self) -> Vec<(f64, f64, Mode)> {
        let end = self.last().map_or(0.0, |s| s.t_s);
        let mut out = Vec::with_capacity(self.switches.len() + 1);
        let (mut start, mut mode) =
            (self.samples.first().map_or(0.0, |s| s.t_s), self.initial_mode);
        for sw in &self.switches {
            out.push((start, sw.t_s, mode));
            start = sw.t_s;
            mode = sw.to;
        }
        out.push((start, end, mode));
        out
    }
}
