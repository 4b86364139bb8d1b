//! The ODE engine as the rest of capsim sees it: a [`Model`] in, a [`Trace`] out.

use super::stick_slip::{self, Outcome, OutputGrid, Point};
use crate::error::SimError;
use crate::model::{Equations, Model, Scale};
use crate::trace::{ModeSwitch, Sample, Status, Trace};

/// Convert one dimensionless solution point to the SI sample of the trace.
pub fn to_sample(s: &Scale, eq: &Equations, p: &Point) -> Sample {
    use stick_slip::*;
    let y = &p.y;
    let (kin, pot, spring) = eq.energies(y[THETA], y[THETA_D], y[X_D]);
    Sample {
        t_s: s.t_s(p.tau),
        tau: p.tau,
        theta_rad: y[THETA],
        theta_dot_rad_s: s.rate(y[THETA_D]),
        x_m: s.length_m(y[X]),
        x_dot_m_s: s.velocity_m_s(y[X_D]),
        x_dimless: y[X],
        mode: p.mode,
        normal_force_n: s.force_n(p.dynamics.normal),
        friction_force_n: s.force_n(p.dynamics.friction),
        torque_nm: s.torque_nm(p.torque),
        power_w: s.power_w(p.torque * y[THETA_D]),
        kinetic_energy_j: s.energy_j(kin),
        potential_energy_j: s.energy_j(pot),
        spring_energy_j: s.energy_j(spring),
        motor_work_j: s.energy_j(y[WORK]),
        damper_loss_j: s.energy_j(y[DAMPER]),
        friction_loss_j: s.energy_j(y[FRICTION]),
        abs_motor_work_j: s.energy_j(y[ABS_WORK]),
    }
}

/// Run the scene's ODE model over its duration, sampled at its output interval.
pub fn run(model: &Model) -> Result<Trace, SimError> {
    run_on_grid(model, model.output_interval_tau())
}

/// Run sampled every `step_tau` (e.g. at another engine's sample instants).
pub fn run_on_grid(model: &Model, step_tau: f64) -> Result<Trace, SimError> {
    let (scale, eq) = (model.scale(), model.equations());
    let mut samples = Vec::with_capacity((model.duration_tau() / step_tau) as usize + 2);
    let grid = OutputGrid { start: 0.0, step: step_tau, include_final: true };
    let info = stick_slip::simulate(model, model.duration_tau(), grid, &mut |p| {
        samples.push(to_sample(scale, &eq, p))
    })?;
    let (status, liftoff) = match info.outcome {
        Outcome::Completed => (Status::Ok, None),
        Outcome::Liftoff { tau } => (Status::Liftoff, Some(scale.t_s(tau))),
    };
    Ok(Trace {
        engine: "ode".into(),
        scene: model.name().to_string(),
        status,
        liftoff_t_s: liftoff,
        initial_mode: info.initial_mode,
        samples,
        switches: info
            .switches
            .iter()
            .map(|s| ModeSwitch { t_s: scale.t_s(s.tau), from: s.from, to: s.to })
            .collect(),
        engine_stats: serde_json::json!({
            "normal_force": model.normal_force(),
            "rtol": model.ode().rtol,
            "atol": model.ode().atol,
            "rhs_evals": info.stats.rhs_evals,
            "steps_accepted": info.stats.accepted,
            "steps_rejected": info.stats.rejected,
            "mode_switches": info.switches.len(),
        }),
    })
}
