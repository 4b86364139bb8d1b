//! The rigid-body engine's run loop: step a [`RigidState`], sample it, stop
//! at the end or at lift-off.

use super::state::RigidState;
use super::world::Variant;
use crate::error::SimError;
use crate::model::Model;
use crate::trace::{Status, Trace};

/// The instants the rapier engine samples: every `k` steps over `n` steps.
pub fn sampling(model: &Model) -> (f64, u64, u64) {
    let dt = model.engine().dt_s;
    let n_steps = (model.scale().t_s(model.duration_tau()) / dt).round().max(1.0) as u64;
    let every = (model.scale().t_s(model.output_interval_tau()) / dt).round().max(1.0) as u64;
    (dt, every, n_steps)
}

/// Run `model` on the rigid-body engine.
pub fn run(model: &Model) -> Result<Trace, SimError> {
    run_variant(model, Variant::default(), 0.0)
}

/// Run a variation of the robot (see [`Variant`]) with a constant horizontal
/// force `push_n` on the shell; used by the engine's tests.
pub fn run_variant(model: &Model, variant: Variant, push_n: f64) -> Result<Trace, SimError> {
    let (dt, every, n_steps) = sampling(model);
    let mut state = RigidState::new(model, variant, push_n);
    let mut samples = Vec::with_capacity((n_steps / every) as usize + 2);
    let mut switches = Vec::new();
    let (mut status, mut liftoff) = (Status::Ok, None);
    for n in 1..=n_steps {
        if let Some(sw) = state.step(model)? {
            switches.push(sw);
        }
        if n == 1 {
            samples.push(state.initial_sample(model));
        }
        if state.lifted_off() {
            status = Status::Liftoff;
            liftoff = Some(state.t_s());
            samples.push(state.sample(model));
            break;
        }
        if n % every == 0 || n == n_steps {
            samples.push(state.sample(model));
        }
    }
    let s = model.engine();
    Ok(Trace {
        engine: "rapier".into(),
        scene: model.name().to_string(),
        status,
        liftoff_t_s: liftoff,
        initial_mode: state.initial_mode(),
        samples,
        switches,
        engine_stats: serde_json::json!({
            "dt_s": dt,
            "steps": n_steps,
            "substeps": s.substeps,
            "joint": s.joint,
            "torque": s.torque,
            "contact_hz": s.contact_hz,
        }),
    })
}
