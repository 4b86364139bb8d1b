//! The per-run numbers of `summary.json`, computed from a [`Trace`] alone so
//! that they mean the same for every engine.

use serde::Serialize;

use super::{Status, Trace};
use crate::model::Mode;

#[derive(Debug, Clone, Serialize)]
#[allow(non_snake_case)]
pub struct Summary {
    pub scene: String,
    pub engine: String,
    pub status: Status,
    pub duration_s: f64,
    pub final_x_m: f64,
    pub final_X: f64,
    pub final_theta_rad: f64,
    /// (x(T) − x(0.8 T)) / (0.2 T), from the samples.
    pub avg_velocity_m_s: f64,
    pub stick_time_s: f64,
    pub n_stick_phases: usize,
    /// Changes of sliding direction between successive slip phases.
    pub n_reversals: usize,
    pub n_switches: usize,
    /// Over the samples.
    pub min_normal_force_n: f64,
    pub liftoff_t_s: Option<f64>,
    /// ∫ T θ̇ dt.
    pub energy_input_j: f64,
    /// ∫ |T θ̇| dt.
    pub abs_energy_input_j: f64,
    pub damper_loss_j: f64,
    pub friction_loss_j: f64,
    /// |W − ΔE − D − F| / max(∫|Tθ̇|, D + F, |ΔE|).
    pub energy_residual_rel: f64,
    pub engine_stats: serde_json::Value,
}

impl Summary {
    pub fn of(trace: &Trace) -> Summary {
        let first = trace.samples.first().copied().unwrap_or_else(|| panic!("empty trace"));
        let last = *trace.last().unwrap_or(&first);
        let duration = last.t_s - first.t_s;
        let t80 = first.t_s + 0.8 * duration;
        let k = trace.samples.partition_point(|s| s.t_s < t80).min(trace.samples.len() - 1);
        let s80 = trace.samples[k];
        let avg_velocity =
            if last.t_s > s80.t_s { (last.x_m - s80.x_m) / (last.t_s - s80.t_s) } else { 0.0 };

        let phases = trace.phases();
        let stick: Vec<_> = phases.iter().filter(|p| p.2 == Mode::Stick && p.1 >= p.0).collect();
        let stick_time = stick.iter().fold(0.0, |acc, p| acc + (p.1 - p.0));
        let slip_signs: Vec<f64> =
            phases.iter().filter(|p| p.2 != Mode::Stick).map(|p| p.2.sign()).collect();
        let n_reversals = slip_signs.windows(2).filter(|w| w[0] != w[1]).count();

        let d_energy = last.mechanical_energy_j() - first.mechanical_energy_j();
        let losses = last.damper_loss_j + last.friction_loss_j;
        let imbalance = last.motor_work_j - d_energy - losses;
        let denom = last.abs_motor_work_j.max(losses).max(d_energy.abs()).max(f64::MIN_POSITIVE);
        Summary {
            scene: trace.scene.clone(),
            engine: trace.engine.clone(),
            status: trace.status,
            duration_s: duration,
            final_x_m: last.x_m,
            final_X: last.x_dimless,
            final_theta_rad: last.theta_rad,
            avg_velocity_m_s: avg_velocity,
            stick_time_s: stick_time,
            n_stick_phases: stick.len(),
            n_reversals,
            n_switches: trace.switches.len(),
            min_normal_force_n: trace
                .samples
                .iter()
                .map(|s| s.normal_force_n)
                .fold(f64::INFINITY, f64::min),
            liftoff_t_s: trace.liftoff_t_s,
            energy_input_j: last.motor_work_j,
            abs_energy_input_j: last.abs_motor_work_j,
            damper_loss_j: last.damper_loss_j,
            friction_loss_j: last.friction_loss_j,
            energy_residual_rel: imbalance.abs() / denom,
            engine_stats: trace.engine_stats.clone(),
        }
    }

    /// A few lines for the terminal.
    pub fn human(&self) -> String {
        let mut s = format!(
            "{} [{}]: {} after {:.4} s\n  x = {:.6e} m, theta = {:.6} rad, avg velocity (last 20%) = {:.6e} m/s\n  stick {:.4} s in {} phases, {} reversals, min N = {:.6} N\n  energy in {:.6e} J, balance residual {:.2e}",
            self.scene,
            self.engine,
            match self.status {
                Status::Ok => "ok",
                Status::Liftoff => "LIFT-OFF",
            },
            self.duration_s,
            self.final_x_m,
            self.final_theta_rad,
            self.avg_velocity_m_s,
            self.stick_time_s,
            self.n_stick_phases,
            self.n_reversals,
            self.min_normal_force_n,
            self.energy_input_j,
            self.energy_residual_rel
        );
        if let Some(t) = self.liftoff_t_s {
            s.push_str(&format!("\n  lift-off at t = {t:.9} s"));
        }
        s
    }
}
