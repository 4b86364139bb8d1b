//! The per-run numbers of `summary.json`, accumulated while an engine runs
//! ([`SummaryBuilder`]) so that a streamed run needs no trace in memory, and
//! computed from the solution itself (exact switches, the exact state at
//! 0.8 T, the engine's own minimum of the normal force), not from the printed
//! samples: they do not depend on `run.output_interval_s`.

use serde::Serialize;

use super::{ModeSwitch, Sample, Status, Trace};
use crate::model::Mode;

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
#[allow(non_snake_case)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// `ode` or `rapier`.
    pub engine: String,
    /// `ok` or `liftoff`.
    pub status: Status,
    /// Simulated time, s.
    pub duration_s: f64,
    /// x at the end, m.
    pub final_x_m: f64,
    /// X = x/l at the end.
    pub final_X: f64,
    /// θ at the end, rad.
    pub final_theta_rad: f64,
    /// (x(T) − x(0.8 T)) / (0.2 T), with x(0.8 T) from the solution at that
    /// instant.
    pub avg_velocity_m_s: f64,
    /// Total time in stick, s.
    pub stick_time_s: f64,
    /// Number of stick phases.
    pub n_stick_phases: usize,
    /// Changes of sliding direction between successive slip phases.
    pub n_reversals: usize,
    /// Mode switches.
    pub n_switches: usize,
    /// Smallest normal force the engine saw (ODE: at every step end and
    /// event; rapier: at every step), N.
    pub min_normal_force_n: f64,
    /// Lift-off time, s.
    pub liftoff_t_s: Option<f64>,
    /// ∫ T θ̇ dt.
    pub energy_input_j: f64,
    /// ∫ |T θ̇| dt.
    pub abs_energy_input_j: f64,
    /// ∫ c θ̇² dt.
    pub damper_loss_j: f64,
    /// ∫ −F ẋ dt.
    pub friction_loss_j: f64,
    /// |W − ΔE − D − F| / max(∫|Tθ̇|, D + F, |ΔE|, the rounding of the
    /// stored energies: 8ε·(|K| + |V| + |S|)).
    pub energy_residual_rel: f64,
    /// Engine-specific counters.
    pub engine_stats: serde_json::Value,
    /// What produced this run (scene, resolved parameters, settings, version,
    /// command line), when the run was made by the CLI or a script.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

/// What `summary.json` records about how a run was made: the capsim
/// version, the command line (or the calling script's arguments) and the
/// resolved model (parameters in SI and dimensionless form, friction law,
/// initial state, run length, both engines' settings).
pub fn provenance(model: &crate::model::Model, command_line: &[String]) -> serde_json::Value {
    serde_json::json!({
        "capsim_version": env!("CARGO_PKG_VERSION"),
        "command_line": command_line,
        "resolved": model.resolved(),
    })
}

/// Running accumulators of a [`Summary`].
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    first: Option<Sample>,
    last: Option<Sample>,
    /// The instant 0.8 T (s) where the velocity window starts, when known in
    /// advance; x there, once seen.
    t80: f64,
    x80: Option<f64>,
    /// x80 is the engine's own value at 0.8 of the run's actual length.
    exact_x80: bool,
    /// The previous observation (t, x) for interpolating across 0.8 T.
    prev: Option<(f64, f64)>,
    min_normal: f64,
    mode: Mode,
    phase_start: f64,
    stick_time: f64,
    n_stick: usize,
    last_slip: Option<f64>,
    n_reversals: usize,
    n_switches: usize,
}

impl SummaryBuilder {
    /// Accumulators for a run that starts in `initial_mode` at `t0_s` and is
    /// planned to end at `t_end_s`.
    pub fn new(initial_mode: Mode, t0_s: f64, t_end_s: f64) -> SummaryBuilder {
        SummaryBuilder {
            first: None,
            last: None,
            t80: t0_s + 0.8 * (t_end_s - t0_s),
            x80: None,
            exact_x80: false,
            prev: None,
            min_normal: f64::INFINITY,
            mode: initial_mode,
            phase_start: t0_s,
            stick_time: 0.0,
            n_stick: 0,
            last_slip: None,
            n_reversals: 0,
            n_switches: 0,
        }
    }

    /// The instant where the average-velocity window starts, s.
    pub fn t80(&self) -> f64 {
        self.t80
    }

    /// The exact x at [`SummaryBuilder::t80`] (from the engine's solution).
    pub fn mark_t80(&mut self, x_m: f64) {
        self.x80 = Some(x_m);
    }

    /// Re-plan the window for a run that ended early at `t_end_s` (lift-off);
    /// the caller then gives x at the new 0.8 T with [`Self::mark_t80`].
    pub fn replan_end(&mut self, t_end_s: f64) {
        let t0 = self.first.map_or(0.0, |s| s.t_s);
        self.t80 = t0 + 0.8 * (t_end_s - t0);
        self.x80 = None;
    }

    /// An observation of the solution between samples (every step of the
    /// engine): the normal force and, if no exact x(0.8 T) was given, x
    /// interpolated across 0.8 T.
    pub fn observe(&mut self, t_s: f64, x_m: f64, normal_n: f64) {
        self.min_normal = self.min_normal.min(normal_n);
        if let Some((t0, x0)) = self.prev
            && self.x80.is_none()
            && t0 < self.t80
            && t_s >= self.t80
        {
            let w = if t_s > t0 { (self.t80 - t0) / (t_s - t0) } else { 1.0 };
            self.x80 = Some(x0 + w * (x_m - x0));
        }
        self.prev = Some((t_s, x_m));
    }

    /// A written sample.
    pub fn sample(&mut self, s: &Sample) {
        if self.first.is_none() {
            self.first = Some(*s);
            self.phase_start = s.t_s;
        }
        self.last = Some(*s);
    }

    /// A mode switch.
    pub fn switch(&mut self, sw: &ModeSwitch) {
        if self.n_switches == 0 {
            // The first switch says what the initial mode was.
            self.mode = sw.from;
        }
        self.close_phase(sw.t_s);
        self.mode = sw.to;
        self.phase_start = sw.t_s;
        self.n_switches += 1;
    }

    fn close_phase(&mut self, end: f64) {
        match self.mode {
            Mode::Stick => {
                if end >= self.phase_start {
                    self.stick_time += end - self.phase_start;
                    self.n_stick += 1;
                }
            }
            m => {
                let s = m.sign();
                if self.last_slip.is_some_and(|p| p != s) {
                    self.n_reversals += 1;
                }
                self.last_slip = Some(s);
            }
        }
    }

    /// Take the engine's account of the run: the initial mode (if no switch
    /// told it), the end of a run that lifted off, x at 0.8 T and the minimum
    /// normal force from the solution.
    pub fn settle(&mut self, meta: &super::RunMeta) {
        if self.n_switches == 0 {
            self.mode = meta.initial_mode;
        }
        if let Some(t) = meta.liftoff_t_s {
            self.replan_end(t);
        }
        if let Some(x) = meta.exact.x_at_80_m {
            self.mark_t80(x);
            self.exact_x80 = true;
        }
        if let Some(n) = meta.exact.min_normal_force_n {
            self.min_normal = n;
        }
    }

    /// The summary.
    pub fn finish(
        mut self,
        scene: &str,
        engine: &str,
        status: Status,
        liftoff_t_s: Option<f64>,
        engine_stats: serde_json::Value,
    ) -> Summary {
        let first = self.first.unwrap_or_else(Sample::zero);
        let last = self.last.unwrap_or(first);
        self.close_phase(last.t_s);
        let duration = last.t_s - first.t_s;
        let x80 = self.x80.unwrap_or(last.x_m);
        // The engine's x(0.8 T) is at 0.8 of the run as it ended (a rigid
        // run ends on a whole step, a lift-off early).
        let t80 = if self.exact_x80 { first.t_s + 0.8 * duration } else { self.t80 };
        let window = last.t_s - t80;
        let avg_velocity = if window > 0.0 { (last.x_m - x80) / window } else { 0.0 };
        let d_energy = last.mechanical_energy_j() - first.mechanical_energy_j();
        let losses = last.damper_loss_j + last.friction_loss_j;
        let imbalance = last.motor_work_j - d_energy - losses;
        // ΔE is a difference of stored energies: it cannot be resolved below
        // their rounding, which floors the scale (a run of 1e-20 s does not
        // report a residual of 1).
        let stored = |s: &Sample| {
            s.kinetic_energy_j.abs() + s.potential_energy_j.abs() + s.spring_energy_j.abs()
        };
        let rounding = 8.0 * f64::EPSILON * stored(&first).max(stored(&last));
        let denom = last
            .abs_motor_work_j
            .max(losses)
            .max(d_energy.abs())
            .max(rounding)
            .max(f64::MIN_POSITIVE);
        Summary {
            scene: scene.to_string(),
            engine: engine.to_string(),
            status,
            duration_s: duration,
            final_x_m: last.x_m,
            final_X: last.x_dimless,
            final_theta_rad: last.theta_rad,
            avg_velocity_m_s: avg_velocity,
            stick_time_s: self.stick_time,
            n_stick_phases: self.n_stick,
            n_reversals: self.n_reversals,
            n_switches: self.n_switches,
            min_normal_force_n: self.min_normal,
            liftoff_t_s,
            energy_input_j: last.motor_work_j,
            abs_energy_input_j: last.abs_motor_work_j,
            damper_loss_j: last.damper_loss_j,
            friction_loss_j: last.friction_loss_j,
            energy_residual_rel: imbalance.abs() / denom,
            engine_stats,
            provenance: None,
        }
    }
}

impl Summary {
    /// The summary of an in-memory trace. Traces carry the engine's own
    /// minimum normal force and x at 0.8 T when the engine recorded them
    /// (`Trace::exact`); otherwise the samples stand in.
    pub fn of(trace: &Trace) -> Summary {
        let t0 = trace.samples.first().map_or(0.0, |s| s.t_s);
        let t1 = trace.last().map_or(t0, |s| s.t_s);
        let mut b = SummaryBuilder::new(trace.initial_mode, t0, t1);
        for s in &trace.samples {
            b.observe(s.t_s, s.x_m, s.normal_force_n);
            b.sample(s);
        }
        for sw in &trace.switches {
            b.switch(sw);
        }
        b.settle(&trace.meta());
        b.finish(
            &trace.scene,
            &trace.engine,
            trace.status,
            trace.liftoff_t_s,
            trace.engine_stats.clone(),
        )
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
