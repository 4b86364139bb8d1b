//! Typed errors of the library. The CLI adds context and picks exit codes.

use std::path::PathBuf;

/// A parameter outside its physical range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` = {value} {rule}")]
pub struct ParamError {
    pub key: &'static str,
    pub value: f64,
    pub rule: &'static str,
}

/// Problems with a scene: reading, parsing, overriding, validating.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(
        "unknown scene `{name}` (not a file, not a built-in scene){}; `capsim list` shows the built-in scenes",
        if nearest.is_empty() { String::new() } else { format!("; did you mean {}?", nearest.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" or ")) }
    )]
    Unknown {
        /// What the user typed.
        name: String,
        /// The closest built-in names.
        nearest: Vec<String>,
    },
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// TOML syntax, an unknown key or a wrong type, located in the file.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax { origin: String, line: usize, column: usize, message: String },
    /// A value that parses but is not allowed; `at` is `file:line:column` or
    /// `--set key=value`.
    #[error("{at}: `{key}`: {message}")]
    Invalid { at: String, key: String, message: String },
    #[error("--set {arg}: {message}")]
    Override { arg: String, message: String },
}

/// Failures of a simulation run (lift-off is an outcome, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("step size underflow at tau = {tau}: the tolerances cannot be met")]
    StepTooSmall { tau: f64 },
    #[error("the state became NaN or infinite at tau = {tau}")]
    NonFinite { tau: f64 },
    #[error("contact mode chatters at tau = {tau} (more than 50 zero-length modes in a row)")]
    Chattering { tau: f64 },
    #[error(
        "Painlevé's paradox at tau = {tau}: the slip equations' determinant is {det} (no unique sliding solution; lambda is too small for this mu)"
    )]
    Painleve { tau: f64, det: f64 },
    #[error("rigid-body engine: {0}")]
    Rigid(String),
}

/// Errors writing results.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {source}")]
    Csv { path: PathBuf, source: csv::Error },
    #[error("{path}: {source}")]
    Json { path: PathBuf, source: serde_json::Error },
    /// The output path exists and is not a directory.
    #[error("{path}: exists and is not a directory; give --out a directory (or a new path)")]
    NotADirectory { path: PathBuf },
    /// Another capsim run is writing into this directory.
    #[error(
        "{path}: another capsim run is writing here (its lock is held); wait for it or give another --out"
    )]
    Busy { path: PathBuf },
    /// An output larger than allowed (checked before any work).
    #[error("{0}")]
    TooLarge(String),
    /// Encoding a table or document in memory failed (named by what it is).
    #[error("{what}: {message}")]
    Encode { what: String, message: String },
}

impl OutputError {
    /// True when the user's choice of output is at fault (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            OutputError::NotADirectory { .. } | OutputError::Busy { .. } | OutputError::TooLarge(_)
        )
    }

    /// An encoding error of `what` (e.g. `sweep.csv`), for `map_err`.
    pub fn encode<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> OutputError + '_ {
        move |e| OutputError::Encode { what: what.to_string(), message: e.to_string() }
    }
}
