//! The cross-check cases of `validation/cases.toml`: a scene, overrides,
//! tolerances per metric and the reason for each tolerance.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::error::SceneError;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub name: String,
    pub scene: String,
    #[serde(default)]
    pub set: Vec<String>,
    /// Why the tolerances are what they are.
    pub why: String,
    /// Upper limits on metrics (`metric = limit`).
    #[serde(default)]
    pub max: BTreeMap<String, f64>,
    /// Lower limits on metrics.
    #[serde(default)]
    pub at_least: BTreeMap<String, f64>,
    /// Run in CI (`capsim validate --ci`); the report says which are not.
    #[serde(default = "yes")]
    pub ci: bool,
    /// Whether the limits apply: false for an ad-hoc run or a case whose
    /// physics was overridden, unless the user gave limits (status
    /// `unchecked`, never `pass`).
    #[serde(skip, default = "yes")]
    pub checked: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    case: Vec<Case>,
}

/// The suite, compiled into the binary from `validation/cases.toml`.
pub const SUITE_TOML: &str = include_str!("../../validation/cases.toml");
pub const SUITE_PATH: &str = "validation/cases.toml";

pub fn suite() -> Result<Vec<Case>, SceneError> {
    parse(SUITE_PATH, SUITE_TOML)
}

pub fn parse(origin: &str, text: &str) -> Result<Vec<Case>, SceneError> {
    let f: CaseFile = toml::from_str(text).map_err(|e| {
        let (line, column) =
            e.span().map_or((1, 1), |s| crate::scene::load::line_col(text, s.start));
        SceneError::Syntax { origin: origin.into(), line, column, message: e.message().to_string() }
    })?;
    Ok(f.case)
}
