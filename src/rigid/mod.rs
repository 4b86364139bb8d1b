//! The rigid-body model in rapier.

pub mod settings;

pub use settings::{EngineSettings, EngineTable, JointKind, TorqueEval};
