//! The analytic model's engine: an adaptive Runge–Kutta integrator and the
//! exact stick-slip driver on top of it.

pub mod dop853;
pub mod events;
pub mod run;
pub mod stick_slip;

pub use run::{run, run_on_grid};
pub use stick_slip::{
    MIN_STEPS_PER_PERIOD, Outcome, OutputGrid, Point, RunInfo, STABLE_STEP_RATE, Switch,
    TRACKED_STEPS_PER_RATE, fastest_rate, simulate, simulate_unscreened, simulate_until,
};
