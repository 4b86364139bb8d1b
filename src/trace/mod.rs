//! The trajectory schema every engine writes: SI samples at the output
//! interval, the located mode switches, and how the run ended. Reports, plots
//! and tests read only this.

pub mod apart;
pub mod csv;
pub mod recorder;
pub mod run_dir;
pub mod stream;
pub mod summary;
pub mod sync;

use serde::Serialize;

use crate::model::Mode;

pub use summary::{Summary, SummaryBuilder};

/// One sampled instant, SI units (energies in J, relative to θ = 0, x = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time since the start, s.
    pub t_s: f64,
    /// Dimensionless time τ = ω_n t.
    pub tau: f64,
    /// Pendulum angle from the upright, rad.
    pub theta_rad: f64,
    /// Pendulum angular rate, rad/s.
    pub theta_dot_rad_s: f64,
    /// Cart position, m.
    pub x_m: f64,
    /// Cart velocity, m/s.
    pub x_dot_m_s: f64,
    /// Dimensionless displacement X = x / l.
    pub x_dimless: f64,
    /// Contact mode at this instant.
    pub mode: Mode,
    /// Normal force of the floor on the capsule, N.
    pub normal_force_n: f64,
    /// Friction on the capsule along +x.
    pub friction_force_n: f64,
    /// Motor torque on the pendulum, N m.
    pub torque_nm: f64,
    /// Motor power T θ̇.
    pub power_w: f64,
    /// Kinetic energy of cart and ball, J.
    pub kinetic_energy_j: f64,
    /// m g l cos θ.
    pub potential_energy_j: f64,
    /// Spring energy ½ k θ², J.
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
    /// All zeros, in stick (a placeholder for an empty run).
    pub fn zero() -> Sample {
        Sample {
            t_s: 0.0,
            tau: 0.0,
            theta_rad: 0.0,
            theta_dot_rad_s: 0.0,
            x_m: 0.0,
            x_dot_m_s: 0.0,
            x_dimless: 0.0,
            mode: Mode::Stick,
            normal_force_n: 0.0,
            friction_force_n: 0.0,
            torque_nm: 0.0,
            power_w: 0.0,
            kinetic_energy_j: 0.0,
            potential_energy_j: 0.0,
            spring_energy_j: 0.0,
            motor_work_j: 0.0,
            damper_loss_j: 0.0,
            friction_loss_j: 0.0,
            abs_motor_work_j: 0.0,
        }
    }

    /// Kinetic + gravitational + spring energy, J.
    pub fn mechanical_energy_j(&self) -> f64 {
        self.kinetic_energy_j + self.potential_energy_j + self.spring_energy_j
    }
}

/// A change of contact mode at `t_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeSwitch {
    /// Time of the switch, s.
    pub t_s: f64,
    /// Mode before the switch.
    pub from: Mode,
    /// Mode after the switch.
    pub to: Mode,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
/// How a run ended.
pub enum Status {
    /// The run reached its end time.
    Ok,
    /// The normal force reached zero; the run stopped there.
    Liftoff,
}

/// A whole run of one engine.
#[derive(Debug, Clone, Serialize)]
pub struct Trace {
    /// Name of the engine that produced the run (e.g. `ode`, `rapier`).
    pub engine: String,
    /// Name of the scene that was run.
    pub scene: String,
    /// How the run ended.
    pub status: Status,
    /// Time of lift-off, s, if the run stopped there.
    pub liftoff_t_s: Option<f64>,
    /// Contact mode at t = 0.
    pub initial_mode: Mode,
    /// Samples at the output interval, in time order.
    pub samples: Vec<Sample>,
    /// Located mode switches, in time order.
    pub switches: Vec<ModeSwitch>,
    /// Engine-specific counters (RHS evaluations, steps, ...).
    pub engine_stats: serde_json::Value,
    /// What the engine knows exactly beyond the samples (for the summary).
    pub exact: ExactFigures,
}

/// Summary inputs an engine takes from its solution rather than from the
/// printed samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ExactFigures {
    /// x at 0.8 of the run, m (the start of the average-velocity window).
    pub x_at_80_m: Option<f64>,
    /// The smallest normal force over the run, N.
    pub min_normal_force_n: Option<f64>,
}

/// A capacity for `rows` samples (e.g. [`crate::plan::trace_rows`]): the
/// count, capped at 2^20 (past that the buffer grows as it goes), 0 if it is
/// not a finite count.
pub fn room(rows: f64) -> usize {
    if rows.is_finite() && rows >= 0.0 { (rows as usize).min(1 << 20) } else { 0 }
}

impl Trace {
    /// The last sample, if any.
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

/// Where an engine sends its trace as it runs: every sample of the output
/// grid and every mode switch (streamed to disk, or collected in memory).
pub trait TraceObserver {
    /// A sample of the output grid.
    fn sample(&mut self, s: &Sample);
    /// A mode switch.
    fn switch(&mut self, s: &ModeSwitch);
    /// Whether the engine should stop now (Python's Ctrl-C); engines ask
    /// once a step and end with [`crate::error::SimError::Interrupted`].
    fn stop(&self) -> bool {
        false
    }
}

/// What an engine says about a run besides its samples and switches.
#[derive(Debug, Clone)]
pub struct RunMeta {
    /// `ode` or `rapier`.
    pub engine: String,
    /// How the run ended.
    pub status: Status,
    /// Lift-off time, s.
    pub liftoff_t_s: Option<f64>,
    /// The contact mode at t = 0.
    pub initial_mode: Mode,
    /// Engine-specific counters.
    pub engine_stats: serde_json::Value,
    /// Summary inputs from the solution itself.
    pub exact: ExactFigures,
}

impl Trace {
    /// An empty trace to collect a run of `scene` on `engine` into.
    pub fn collect(scene: &str, engine: &str) -> Trace {
        Trace {
            engine: engine.to_string(),
            scene: scene.to_string(),
            status: Status::Ok,
            liftoff_t_s: None,
            initial_mode: Mode::Stick,
            samples: vec![],
            switches: vec![],
            engine_stats: serde_json::Value::Null,
            exact: ExactFigures::default(),
        }
    }

    /// An empty trace with room for `rows` samples ([`room`]; growing a
    /// megabyte-sized buffer by doubling copies it, 5 % of a 100-period ODE
    /// run).
    pub fn collect_with_room(scene: &str, engine: &str, rows: f64) -> Trace {
        let mut t = Trace::collect(scene, engine);
        t.samples.reserve_exact(room(rows));
        t
    }

    /// The engine's account of the run (what [`Trace::finish`] took).
    pub fn meta(&self) -> RunMeta {
        RunMeta {
            engine: self.engine.clone(),
            status: self.status,
            liftoff_t_s: self.liftoff_t_s,
            initial_mode: self.initial_mode,
            engine_stats: self.engine_stats.clone(),
            exact: self.exact,
        }
    }

    /// The collected trace with the engine's account of the run.
    pub fn finish(mut self, meta: RunMeta) -> Trace {
        self.engine = meta.engine;
        self.status = meta.status;
        self.liftoff_t_s = meta.liftoff_t_s;
        self.initial_mode = meta.initial_mode;
        self.engine_stats = meta.engine_stats;
        self.exact = meta.exact;
        self
    }
}

impl TraceObserver for Trace {
    fn sample(&mut self, s: &Sample) {
        self.samples.push(*s);
    }
    fn switch(&mut self, s: &ModeSwitch) {
        self.switches.push(*s);
    }
}

/// An observer whose engine stops (with
/// [`crate::error::SimError::Interrupted`]) once `cancel` is set: a caller's
/// Ctrl-C, from another thread.
pub struct Until<'a, O> {
    /// Where the samples go.
    pub inner: O,
    /// Set to stop the run.
    pub cancel: &'a std::sync::atomic::AtomicBool,
}

impl<O: TraceObserver> TraceObserver for Until<'_, O> {
    fn sample(&mut self, s: &Sample) {
        self.inner.sample(s);
    }
    fn switch(&mut self, s: &ModeSwitch) {
        self.inner.switch(s);
    }
    fn stop(&self) -> bool {
        self.cancel.load(std::sync::atomic::Ordering::Relaxed) || self.inner.stop()
    }
}

#[cfg(test)]
mod room_tests {
    #[test]
    fn room_is_the_count_capped_and_never_from_a_non_number() {
        assert_eq!(super::room(6465.0), 6465);
        assert_eq!(super::room(1e12), 1 << 20);
        assert_eq!(super::room(f64::NAN), 0);
        assert_eq!(super::room(-3.0), 0);
        assert_eq!(super::room(f64::INFINITY), 0);
    }
}
