//! Reports: pure functions of results to SVG plots, Markdown, HTML and CSV,
//! as [`files::Files`] in memory (written by the caller).

pub mod basins;
pub mod claims;
pub mod continuation;
pub mod figures;
pub mod files;
pub mod html;
pub mod markdown;
pub mod optimize;
pub mod plot;
pub mod suite;
pub mod sweep;
pub mod tracking;
pub mod validation;
