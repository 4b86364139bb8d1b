//! Scenes: the TOML files in `scenes/`, `--set` overrides, and their
//! compilation into a validated [`crate::model::Model`].

pub mod catalog;
pub mod load;
pub mod overrides;
pub mod schema;
mod wrong_type;

pub use load::{Source, check_swept_key, compile_source, load, resolve, resolve_with};
pub use overrides::Override;
