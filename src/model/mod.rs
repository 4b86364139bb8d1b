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
