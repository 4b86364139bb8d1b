//! The rigid-body model in rapier (`rapier2d-f64`, renamed `rapier2d`).

pub mod engine;
pub mod settings;
pub mod world;

pub use engine::{run, run_variant, sampling};
pub use settings::{EngineSettings, EngineTable, JointKind, TorqueEval};
pub use world::Variant;
