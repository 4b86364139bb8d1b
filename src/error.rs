//! Typed errors of the library. The CLI adds context and picks exit codes.

use std::path::{Path, PathBuf};

/// A parameter outside its physical range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` = {} {rule}", num(*value))]
pub struct ParamError {
    /// Scene key of the parameter, e.g. `mu`.
    pub key: &'static str,
    /// The rejected value, in the key's units.
    pub value: f64,
    /// The rule it breaks, as a phrase (e.g. `must be positive`).
    pub rule: &'static str,
}

/// Problems with a scene: reading, parsing, overriding, validating.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(
        "unknown scene `{}` (not a file, not a built-in scene){}; `capsim list` shows the built-in scenes",
        echo(name),
        if nearest.is_empty() { String::new() } else { format!("; did you mean {}?", nearest.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" or ")) }
    )]
    /// No file and no built-in scene has this name.
    Unknown {
        /// What the user typed.
        name: String,
        /// The closest built-in names.
        nearest: Vec<String>,
    },
    /// The scene file could not be read.
    #[error("{}: {source}", echo(&path.display().to_string()))]
    Io {
        /// The file that failed.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type, located in the file.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        /// File name or other origin of the text.
        origin: String,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A value that parses but is not allowed; `at` is `file:line:column` or
    /// `--set key=value`.
    #[error("{}", invalid_text(at, key, message))]
    Invalid {
        /// Where the value came from.
        at: String,
        /// The offending key.
        key: String,
        /// Why the value is not allowed.
        message: String,
    },
    /// A `--set` argument that cannot be applied.
    #[error("--set {}: {message}", echo(arg))]
    Override {
        /// The `--set` argument as given.
        arg: String,
        /// Why it cannot be applied.
        message: String,
    },
}

/// A user's argument as a message quotes it: control characters escaped
/// (`\u{1b}`: a name holding ESC sent terminal codes to whoever printed the
/// message), in full up to 100 characters, else its first 56, its last 24
/// (a path's file name) and its length (a 60 000-entry array given to
/// `--set` is not printed back whole).
pub fn echo(arg: &str) -> std::borrow::Cow<'_, str> {
    const FULL: usize = 100;
    const HEAD: usize = 56;
    const TAIL: usize = 24;
    if arg.chars().any(char::is_control) {
        let escaped: String = arg
            .chars()
            .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
            .collect();
        return echo(&escaped).into_owned().into();
    }
    let n = arg.chars().count();
    if n <= FULL {
        return arg.into();
    }
    let at = |k: usize| arg.char_indices().nth(k).map_or(arg.len(), |(i, _)| i);
    format!("{}…{} ({n} characters)", &arg[..at(HEAD)], &arg[at(n - TAIL)..]).into()
}

/// `at: `key`: message`, without the key when `at` is the `--set` of that
/// very key: the message names it once.
fn invalid_text(at: &str, key: &str, message: &str) -> String {
    let own_set = at
        .strip_prefix("--set ")
        .and_then(|a| a.split_once('='))
        .is_some_and(|(k, _)| k.trim() == key);
    if own_set { format!("{at}: {message}") } else { format!("{at}: `{key}`: {message}") }
}

/// Failures of a simulation run (lift-off is an outcome, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The adaptive step shrank below its floor.
    #[error("step size underflow at tau = {tau}: the tolerances cannot be met")]
    StepTooSmall {
        /// Dimensionless time of the failure.
        tau: f64,
    },
    /// The state became NaN or infinite.
    #[error("the state became NaN or infinite at tau = {tau}{cause}")]
    NonFinite {
        /// Dimensionless time of the failure.
        tau: f64,
        /// The likely cause, from the model (`Model::overflow_cause`), or
        /// empty: said after the time.
        cause: String,
    },
    #[error("contact mode chatters at tau = {tau} (more than 50 zero-length modes in a row)")]
    /// The contact mode switched too often without advancing in time.
    Chattering {
        /// Dimensionless time of the failure.
        tau: f64,
    },
    /// The slip determinant Δ is not positive: no unique sliding solution.
    #[error(
        "Painlevé's paradox at tau = {tau}: the slip equations' determinant is {det} (no unique sliding solution; lambda is too small for this mu)"
    )]
    Painleve {
        /// Dimensionless time of the failure.
        tau: f64,
        /// The slip determinant Δ there (dimensionless).
        det: f64,
    },
    /// A failure reported by the rigid-body (Rapier) engine.
    #[error("rigid-body engine: {0}")]
    Rigid(String),
    /// The observer asked the engine to stop (Python's Ctrl-C).
    #[error("interrupted at tau = {tau}")]
    Interrupted {
        /// Dimensionless time where the engine stopped.
        tau: f64,
    },
}

/// Errors writing results.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file that failed.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Writing a CSV file failed.
    #[error("{path}: {source}")]
    Csv {
        /// The file that failed.
        path: PathBuf,
        /// The CSV error.
        source: csv::Error,
    },
    /// Writing a JSON file failed.
    #[error("{path}: {source}")]
    Json {
        /// The file that failed.
        path: PathBuf,
        /// The JSON error.
        source: serde_json::Error,
    },
    /// The output path exists and is not a directory.
    #[error("--out {path}: exists and is not a directory; give --out a directory (or a new path)")]
    NotADirectory {
        /// The output path.
        path: PathBuf,
    },
    /// `--out` cannot be made or written where it is: a parent that is a
    /// file, a read-only or pseudo file system, no permission.
    #[error(
        "--out {path}: cannot make or write the output directory there ({source}); give --out a directory you can write to"
    )]
    OutDir {
        /// The output directory as given.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Another capsim run is writing into this directory.
    #[error(
        "--out {path}: another capsim run is writing here (its lock is held); wait for it or give another --out"
    )]
    Busy {
        /// The locked output directory.
        path: PathBuf,
    },
    /// Something in the output directory that a commit would replace is
    /// not an earlier output of capsim's (a user's own `ode/`, say): it is
    /// refused before any work, so nothing of the user's is removed.
    #[error(
        "{path}: would be replaced by this command's output, but {found}; move it away or give another --out"
    )]
    NotOurs {
        /// The entry that would be replaced.
        path: PathBuf,
        /// What is there that capsim does not write.
        found: String,
    },
    /// Something of another kind where a command puts a file or a
    /// directory of files (checked before the work, and again as it writes).
    #[error(
        "{path}: this command writes {wanted} there, but {found}; move it away or give another --out"
    )]
    InTheWay {
        /// The entry in the way.
        path: PathBuf,
        /// What goes there ("a file", "a directory of files").
        wanted: &'static str,
        /// What is there.
        found: &'static str,
    },
    /// An output larger than allowed (checked before any work).
    #[error("{0}")]
    TooLarge(String),
    /// The output path is a named pipe that no process reads from: writing
    /// would wait for ever.
    #[error(
        "{path}: a named pipe that no process reads from; start its reader first, or give a file"
    )]
    NoReader {
        /// The pipe.
        path: PathBuf,
    },
    /// Encoding a table or document in memory failed (named by what it is).
    #[error("{what}: {message}")]
    Encode {
        /// What was being encoded, e.g. `sweep.csv`.
        what: String,
        /// The encoder's message.
        message: String,
    },
}

/// `v` as a message shows it: plain in the usual range, with an exponent
/// beyond it (not 1e300's 301 digits).
pub fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) { v.to_string() } else { format!("{v:e}") }
}

/// Whether an I/O error of `kind` on a path the user gave says the path
/// cannot be written there (a parent that is a file, a read-only or pseudo
/// file system, no permission), rather than that the system failed.
pub fn path_at_fault(kind: std::io::ErrorKind) -> bool {
    use std::io::ErrorKind as K;
    matches!(
        kind,
        K::PermissionDenied
            | K::NotADirectory
            | K::IsADirectory
            | K::ReadOnlyFilesystem
            | K::NotFound
            | K::AlreadyExists
            | K::InvalidInput
            | K::InvalidFilename
            | K::Unsupported
            | K::CrossesDevices
    ) || format!("{kind:?}") == "FilesystemLoop" // a symlink loop (its name is not stable yet)
}

impl OutputError {
    /// True when the user's choice of output is at fault (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            OutputError::NotADirectory { .. }
                | OutputError::OutDir { .. }
                | OutputError::Busy { .. }
                | OutputError::NotOurs { .. }
                | OutputError::InTheWay { .. }
                | OutputError::TooLarge(_)
                | OutputError::NoReader { .. }
        )
    }

    /// An error making or locking the output directory `out` (or its
    /// staging beside it): the user's choice of `out` when the system says
    /// the path cannot hold it, else a plain I/O failure (exit code 1).
    pub fn out_dir(out: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
        move |source| {
            if path_at_fault(source.kind()) {
                OutputError::OutDir { path: out.to_path_buf(), source }
            } else {
                OutputError::Io { path: out.to_path_buf(), source }
            }
        }
    }

    /// An encoding error of `what` (e.g. `sweep.csv`), for `map_err`.
    pub fn encode<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> OutputError + '_ {
        move |e| OutputError::Encode { what: what.to_string(), message: e.to_string() }
    }
}
