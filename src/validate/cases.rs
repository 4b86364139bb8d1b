//! The cross-check cases of `validation/cases.toml`: a scene, overrides,
//! tolerances per metric and the reason for each tolerance.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::error::SceneError;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
/// One cross-check case: a scene, its overrides and the tolerances on its metrics.
pub struct Case {
    /// Name of the case.
    pub name: String,
    /// Scene to run: a built-in name or a file path.
    pub scene: String,
    #[serde(default)]
    /// `--set key=value` overrides applied to the scene.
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
    /// Whether `scene` is the built-in scene of that name whatever the
    /// current directory holds: a suite case's tolerances were measured on
    /// it (a file of the name there passed under them).
    #[serde(skip)]
    pub builtin: bool,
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
/// Path of the suite file, for error messages.
pub const SUITE_PATH: &str = "validation/cases.toml";

/// The built-in suite of cases.
pub fn suite() -> Result<Vec<Case>, SceneError> {
    let mut cases = parse(SUITE_PATH, SUITE_TOML)?;
    for c in &mut cases {
        c.builtin = crate::scene::catalog::find(&c.scene).is_some();
    }
    Ok(cases)
}

/// Parse a cases file; `origin` names it in syntax errors.
pub fn parse(origin: &str, text: &str) -> Result<Vec<Case>, SceneError> {
    let f: CaseFile = toml::from_str(text).map_err(|e| {
        let (line, column) =
            e.span().map_or((1, 1), |s| crate::scene::load::line_col(text, s.start));
        SceneError::Syntax { origin: origin.into(), line, column, message: e.message().to_string() }
    })?;
    Ok(f.case)
}

/// The case for a request `validate NAME --set ... [--max ...]`: a suite case
/// keeps its limits when only `[engine]` keys are overridden (is this engine
/// configuration still valid?); other overrides, or a scene that is not a
/// case, are `unchecked` unless limits are given, which then apply alone.
pub fn select(
    name: &str,
    suite: &[Case],
    sets: &[String],
    max: BTreeMap<String, f64>,
    at_least: BTreeMap<String, f64>,
) -> Case {
    let user_limits = !(max.is_empty() && at_least.is_empty());
    let engine_only = sets.iter().all(|s| s.trim_start().starts_with("engine."));
    let mut case = match suite.iter().find(|c| c.name == name) {
        Some(c) => {
            let mut c = c.clone();
            c.set.extend(sets.iter().cloned());
            c.checked = engine_only;
            c
        }
        None => Case {
            name: name.rsplit('/').next().unwrap_or(name).trim_end_matches(".toml").to_string(),
            scene: name.to_string(),
            set: sets.to_vec(),
            why: "ad-hoc run: no tolerances of the suite".into(),
            max: Default::default(),
            at_least: Default::default(),
            ci: false,
            checked: false,
            builtin: false,
        },
    };
    if !case.checked {
        // The suite's limits were measured for the case as it is.
        case.max.clear();
        case.at_least.clear();
    }
    if user_limits {
        case.max.extend(max);
        case.at_least.extend(at_least);
        case.why = format!("{} Limits given on the command line.", case.why);
        case.checked = true;
    }
    case
}
