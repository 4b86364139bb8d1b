//! Reports: SVG plots and Markdown tables.

pub mod markdown;
pub mod plot;
pub mod validation;
