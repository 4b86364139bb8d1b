//! Analyses of runs: Poincaré sections, period detection, parameter sweeps
//! and locating where the steady state changes.

pub mod basins;
pub mod continuation;
pub mod locate;
pub mod optimize;
pub mod poincare;
pub mod sweep;
pub mod sweep_read;
pub mod sweep_store;
pub mod sweep_stream;
pub mod tracking;
