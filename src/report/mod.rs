//! Reports: SVG plots and Markdown tables.

pub mod basins;
pub mod claims;
pub mod continuation;
pub mod figures;
pub mod html;
pub mod markdown;
pub mod optimize;
pub mod plot;
pub mod suite;
pub mod sweep;
pub mod tracking;
pub mod validation;
