//! The robot: parameters, equations of motion, contact modes, and the compiled
//! simulation description.

pub mod card;
pub mod compiled;
pub mod equations;
pub mod friction;
pub mod mode;
pub mod params;

pub use card::ModelCard;
pub use compiled::{Initial, Model, ModelParts, OdeSettings, SweepDefaults};
pub use equations::{Dynamics, Equations, NormalForce};
pub use friction::Friction;
pub use mode::{Guard, Mode};
pub use params::{Dimensionless, Physical, Scale};

/// The largest size of any number a scene gives: beyond it products of
/// parameters overflow or lose all precision (and no robot needs it).
pub const MAX_MAGNITUDE: f64 = 1e12;
/// The smallest size of a nonzero number a scene gives (subnormal numbers
/// below it carry a few bits and make quotients infinite).
pub const MIN_MAGNITUDE: f64 = 1e-300;
