#![warn(missing_docs)]
//! capsim: a simulator and validation tool for a self-propelled capsule robot
//! (an inverted pendulum on a visco-elastic joint inside a capsule that
//! stick-slips on a floor).
//!
//! Data flows one way: scene file → [`scene`] → validated [`model::Model`] →
//! engine ([`ode`] or [`rigid`]) → [`trace::Trace`] → analysis and reports.

pub mod analysis;
pub mod bench;
pub mod control;
pub mod cpu_time;
pub mod engine;
pub mod error;
pub mod export;
pub mod model;
pub mod ode;
pub mod plan;
pub mod reference;
pub mod report;
pub mod rigid;
pub mod scene;
pub mod study;
pub mod trace;
pub mod validate;
