//! The ODE engine as the rest of capsim sees it: a [`Model`] in, samples of
//! the trace schema out (streamed to an observer, or collected into a
//! [`Trace`]).

use std::sync::atomic::AtomicBool;

use super::stick_slip::{self, Monitor, Observer, Outcome, OutputGrid, Point, Switch};
use crate::error::SimError;
use crate::model::{Equations, Model, Scale};
use crate::trace::{
    ExactFigures, ModeSwitch, RunMeta, Sample, Status, Trace, TraceObserver, Until,
};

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
    run_on_grid_until(model, step_tau, &AtomicBool::new(false))
}

/// [`run_on_grid`], stopped with [`SimError::Interrupted`] once `cancel` is
/// set (from another thread).
pub fn run_on_grid_until(
    model: &Model,
    step_tau: f64,
    cancel: &AtomicBool,
) -> Result<Trace, SimError> {
    // The samples of this grid (as `plan::trace_rows` counts the output's).
    let rows = (model.duration_tau() / step_tau).floor() + 2.0;
    let mut t = Until { inner: Trace::collect_with_room(model.name(), "ode", rows), cancel };
    let meta = run_streaming(model, step_tau, &mut t)?;
    Ok(t.inner.finish(meta))
}

/// Adapts the driver's points and switches to the trace schema.
struct ToTrace<'a> {
    scale: Scale,
    eq: Equations,
    out: &'a mut dyn TraceObserver,
    x80: Option<f64>,
    /// The last three monitor values of n, and the smallest n found.
    recent: [f64; 3],
    min_normal: f64,
}

/// Monitor points per forcing period (the minimum of the normal force is
/// refined by a parabola through each local minimum of the monitor values:
/// error O(Δτ³)).
pub const MONITOR_PER_PERIOD: f64 = 64.0;

impl Observer for ToTrace<'_> {
    fn point(&mut self, p: &Point) {
        self.out.sample(&to_sample(&self.scale, &self.eq, p));
    }
    fn monitor(&mut self, p: &Point) {
        let n = p.dynamics.normal;
        self.recent = [self.recent[1], self.recent[2], n];
        let [a, b, c] = self.recent;
        self.min_normal = self.min_normal.min(n);
        if b < a && b <= c {
            // Vertex of the parabola through three equally spaced values.
            let curv = a - 2.0 * b + c;
            if curv > 0.0 {
                self.min_normal = self.min_normal.min(b - (c - a) * (c - a) / (8.0 * curv));
            }
        }
    }
    fn mark(&mut self, p: &Point) {
        self.x80 = Some(self.scale.length_m(p.y[stick_slip::X]));
    }
    fn switch(&mut self, s: &Switch) {
        let t_s = self.scale.t_s(s.tau);
        self.out.switch(&ModeSwitch { t_s, from: s.from, to: s.to });
    }
    fn stop(&self) -> bool {
        self.out.stop()
    }
}

/// x (m) at `tau` of a run of `model` (for the velocity window of a run that
/// ended early).
fn x_at(model: &Model, tau: f64) -> Result<f64, SimError> {
    let none = OutputGrid { start: f64::INFINITY, step: f64::INFINITY, include_final: false };
    let mut ignore = |_: &Point| {};
    let info = stick_slip::simulate(model, tau, none, &mut ignore)?;
    Ok(model.scale().length_m(info.last.y[stick_slip::X]))
}

/// Run sampled every `step_tau`, streaming samples and switches to `out`.
/// The summary's exact figures (x at 0.8 T, the minimum normal force) come
/// from the solution, not from the samples.
pub fn run_streaming(
    model: &Model,
    step_tau: f64,
    out: &mut dyn TraceObserver,
) -> Result<RunMeta, SimError> {
    let (scale, eq) = (*model.scale(), model.equations());
    let grid = OutputGrid { start: 0.0, step: step_tau, include_final: true };
    let tau80 = 0.8 * model.duration_tau();
    let inf = f64::INFINITY;
    let mut obs = ToTrace { scale, eq, out, x80: None, recent: [inf, inf, inf], min_normal: inf };
    let period = model.period_tau().unwrap_or_else(|| scale.tau(1.0));
    let monitor = Monitor { step: period / MONITOR_PER_PERIOD };
    let end =
        stick_slip::drive(model, model.duration_tau(), grid, &[tau80], Some(monitor), &mut obs)?;
    let (status, liftoff, x80) = match end.outcome {
        Outcome::Completed => (Status::Ok, None, obs.x80),
        Outcome::Liftoff { tau } => {
            (Status::Liftoff, Some(scale.t_s(tau)), Some(x_at(model, 0.8 * tau)?))
        }
    };
    Ok(RunMeta {
        engine: "ode".into(),
        status,
        liftoff_t_s: liftoff,
        initial_mode: end.initial_mode,
        engine_stats: serde_json::json!({
            "normal_force": model.normal_force(),
            "rtol": model.ode().rtol,
            "atol": model.ode().atol,
            "rhs_evals": end.stats.rhs_evals,
            "steps_accepted": end.stats.accepted,
            "steps_rejected": end.stats.rejected,
            "mode_switches": end.n_switches,
        }),
        exact: ExactFigures {
            x_at_80_m: x80,
            min_normal_force_n: Some(
                scale.force_n(obs.min_normal.min(end.min_normal).min(end.last.dynamics.normal)),
            ),
        },
    })
}
