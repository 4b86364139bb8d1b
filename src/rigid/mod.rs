//! The rigid-body model in rapier (`rapier2d-f64`, renamed `rapier2d`).

#[cfg(not(feature = "f32"))]
pub(crate) use rapier2d as rapier;
#[cfg(feature = "f32")]
pub(crate) use rapier2d_f32 as rapier;

pub mod engine;
pub mod real;
pub mod settings;
mod start;
pub mod state;
pub mod world;

pub use engine::{run, run_streaming, run_until, run_variant, sampling};
pub use settings::{EngineSettings, JointKind, SpringModel, TorqueEval};
pub use state::{ContactForce, Energies, Kinematics, RigidState};
pub use world::Variant;
