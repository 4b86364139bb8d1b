//! The rigid-body engine's run loop: step a [`RigidState`], sample it, stop
//! at the end or at lift-off.

use super::state::RigidState;
use super::world::Variant;
use crate::error::SimError;
use crate::model::Model;
use std::sync::atomic::AtomicBool;

use crate::trace::{ExactFigures, RunMeta, Status, Trace, TraceObserver, Until};

/// The instants the rapier engine samples: every `k` steps over `n` steps.
pub fn sampling(model: &Model) -> (f64, u64, u64) {
    let dt = model.engine().dt_s;
    let n_steps = (model.scale().t_s(model.duration_tau()) / dt).round().max(1.0) as u64;
    let every = (model.scale().t_s(model.output_interval_tau()) / dt).round().max(1.0) as u64;
    (dt, every, n_steps)
}

/// Run `model` on the rigid-body engine.
pub fn run(model: &Model) -> Result<Trace, SimError> {
    run_until(model, &AtomicBool::new(false))
}

/// [`run`], stopped with [`SimError::Interrupted`] once `cancel` is set
/// (from another thread).
pub fn run_until(model: &Model, cancel: &AtomicBool) -> Result<Trace, SimError> {
    collect(model, Variant::default(), 0.0, cancel)
}

/// Run a variation of the robot (see [`Variant`]) with a constant horizontal
/// force `push_n` on the shell; used by the engine's tests.
pub fn run_variant(model: &Model, variant: Variant, push_n: f64) -> Result<Trace, SimError> {
    collect(model, variant, push_n, &AtomicBool::new(false))
}

/// The run's trace collected in memory (room made for its rows at once).
fn collect(
    model: &Model,
    variant: Variant,
    push_n: f64,
    cancel: &AtomicBool,
) -> Result<Trace, SimError> {
    let (_, every, n_steps) = sampling(model);
    let rows = (n_steps / every) as f64 + 2.0;
    let mut t = Until { inner: Trace::collect_with_room(model.name(), "rapier", rows), cancel };
    let meta = stream_variant(model, variant, push_n, &mut t)?;
    Ok(t.inner.finish(meta))
}

/// Run `model`, streaming samples and switches to `out` (memory flat in the
/// run's length). The summary's exact figures come from every step: x at
/// 0.8 T interpolated between the steps around it, the normal force's
/// minimum over all steps.
pub fn run_streaming(model: &Model, out: &mut dyn TraceObserver) -> Result<RunMeta, SimError> {
    stream_variant(model, Variant::default(), 0.0, out)
}

/// Tracks x(0.8 T) and the minimum normal force over every step.
struct Exact {
    t80: f64,
    prev: (f64, f64),
    x80: Option<f64>,
    min_normal: f64,
}

impl Exact {
    fn observe(&mut self, t: f64, x: f64, normal: f64) {
        self.min_normal = self.min_normal.min(normal);
        let (t0, x0) = self.prev;
        if self.x80.is_none() && t0 < self.t80 && t >= self.t80 {
            self.x80 = Some(x0 + (self.t80 - t0) / (t - t0) * (x - x0));
        }
        self.prev = (t, x);
    }
}

fn stream_variant(
    model: &Model,
    variant: Variant,
    push_n: f64,
    out: &mut dyn TraceObserver,
) -> Result<RunMeta, SimError> {
    let (dt, every, n_steps) = sampling(model);
    let mut state = RigidState::new(model, variant, push_n);
    let x0 = state.kinematics().x_m;
    let t80 = 0.8 * n_steps as f64 * dt;
    let mut exact = Exact { t80, prev: (0.0, x0), x80: None, min_normal: f64::INFINITY };
    let (mut status, mut liftoff) = (Status::Ok, None);
    for n in 1..=n_steps {
        if out.stop() {
            let tau = model.scale().tau(state.t_s());
            return Err(SimError::Interrupted { tau });
        }
        if let Some(sw) = state.step(model)? {
            out.switch(&sw);
        }
        if n == 1 {
            let s0 = state.initial_sample(model);
            exact.observe(0.0, s0.x_m, s0.normal_force_n);
            out.sample(&s0);
        }
        let (k, c) = (state.kinematics(), state.contact());
        exact.observe(state.t_s(), k.x_m, c.normal_n);
        if state.lifted_off() {
            status = Status::Liftoff;
            liftoff = Some(state.t_s());
            out.sample(&state.sample(model));
            break;
        }
        if n % every == 0 || n == n_steps {
            out.sample(&state.sample(model));
        }
    }
    let x80 = match liftoff {
        // x at 0.8 of the shortened run: the same run again up to there.
        Some(t) => Some(x_at(model, variant, push_n, 0.8 * t)?),
        None => exact.x80,
    };
    let s = model.engine();
    Ok(RunMeta {
        engine: "rapier".into(),
        status,
        liftoff_t_s: liftoff,
        initial_mode: state.initial_mode(),
        engine_stats: serde_json::json!({
            "dt_s": dt,
            "steps": n_steps,
            "substeps": s.substeps,
            "joint": s.joint,
            "torque": s.torque,
            "contact_hz": s.contact_hz,
        }),
        exact: ExactFigures { x_at_80_m: x80, min_normal_force_n: Some(exact.min_normal) },
    })
}

/// x at `t_s` of the same run (interpolated between the steps around it).
fn x_at(model: &Model, variant: Variant, push_n: f64, t_s: f64) -> Result<f64, SimError> {
    let mut state = RigidState::new(model, variant, push_n);
    let mut prev = (0.0, state.kinematics().x_m);
    loop {
        state.step(model)?;
        let (t, x) = (state.t_s(), state.kinematics().x_m);
        if t >= t_s || state.lifted_off() {
            let w = if t > prev.0 { ((t_s - prev.0) / (t - prev.0)).clamp(0.0, 1.0) } else { 1.0 };
            return Ok(prev.1 + w * (x - prev.1));
        }
        prev = (t, x);
    }
}
