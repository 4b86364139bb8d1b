//! The CLI's one error type and the one place where errors become exit
//! codes: 0 ok, 1 the computation failed, 2 bad input or usage, 3 lift-off,
//! 130 / 143 interrupted (SIGINT / SIGTERM; 129 for SIGHUP).

use std::process::ExitCode;

use capsim::error::{OutputError, SceneError, SimError};
use capsim::study::StudyError;

/// Exit status when the model stopped at lift-off (N ≤ 0).
pub const EXIT_LIFTOFF: u8 = 3;
/// Exit status for bad input (scene file, --set, a flag's value).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status when the computation failed.
pub const EXIT_FAILED: u8 = 1;

/// Exit status of a command ended by signal `sig`: the shell's 128 + n
/// (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
pub fn exit_interrupted(sig: i32) -> u8 {
    u8::try_from(128 + sig).unwrap_or(EXIT_FAILED)
}

/// Everything a subcommand can fail with.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A scene, `--set` or case file that does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A flag's value or a combination of flags that cannot be used.
    #[error("{0}")]
    Usage(String),
    /// An engine failed (solver, non-finite state, Painlevé).
    #[error("{context}: {source}")]
    Sim {
        /// Which run failed.
        context: String,
        /// Why.
        source: SimError,
    },
    /// A study failed (its own error says whether the input was bad).
    #[error(transparent)]
    Study(#[from] StudyError),
    /// Results could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The computation failed for a reason told as text: validation
    /// tolerances exceeded (already reported line by line), a thread pool
    /// that cannot start, a benchmarked child process that failed.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    /// A bad flag value or usage.
    pub fn usage(msg: impl Into<String>) -> CliError {
        CliError::Usage(msg.into())
    }

    /// The exit code of this error: the project's one policy.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Scene(_) | CliError::Usage(_) => EXIT_BAD_INPUT,
            CliError::Study(StudyError::Liftoff(_)) => EXIT_LIFTOFF,
            CliError::Study(e) if e.is_bad_input() => EXIT_BAD_INPUT,
            CliError::Output(e) if e.is_bad_input() => EXIT_BAD_INPUT,
            CliError::Sim { .. } | CliError::Study(_) | CliError::Output(_) => EXIT_FAILED,
            CliError::Failed(_) => EXIT_FAILED,
        }
    }
}

/// `Ok` when `ok`, else the usage error `FLAG VALUE: must be MUST`.
/// The usage error for a scene whose input has no period, which `needs`
/// (e.g. "a periodic orbit") requires; `alt` adds a second way out.
pub fn no_period(scene: &str, needs: &str, alt: &str) -> CliError {
    CliError::usage(format!(
        "{scene}: the input has no period (params.omega = 0), and {needs} needs one: give --set \
         params.omega=VALUE > 0{alt}"
    ))
}

/// A scene argument (a built-in name or a scene file's path) as text: scenes
/// are named by it in every output, so a path that is not UTF-8 is refused
/// here, naming the argument (clap's own refusal names none).
pub fn scene_text() -> impl clap::builder::TypedValueParser<Value = String> {
    use clap::builder::TypedValueParser;
    clap::builder::OsStringValueParser::new().try_map(|s| {
        s.into_string().map_err(
            |_| "not UTF-8 text; give the scene file a UTF-8 name (or link to it under one)",
        )
    })
}

/// A whole-number flag's parser, with a message that says so and what the
/// flag takes, `valid` (e.g. "from 1 to 16"; "abc" is not "an invalid
/// digit"); each command checks the range again, with the value.
pub fn whole<T: std::str::FromStr>(
    valid: &'static str,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        let t = s.trim();
        t.parse::<T>().map_err(|_| {
            let digits = t.strip_prefix('+').unwrap_or(t);
            let what = if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
                // Digits that overflow the type: "digits only" would be no help.
                "is far too large: give a whole number"
            } else {
                "must be a whole number (digits only)"
            };
            format!("{what} {valid}")
        })
    }
}

/// A number flag's value (`nan` and `inf` pass here; each command says what
/// range it takes): "abc" is "not a number", not "an invalid float literal".
pub fn number(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| "must be a number, e.g. 0.5 or 1e-3".to_string())
}

pub use capsim::error::num;

pub fn require(
    ok: bool,
    flag: &str,
    value: impl std::fmt::Display,
    must: &str,
) -> Result<(), CliError> {
    if ok { Ok(()) } else { Err(CliError::usage(format!("{flag} {value}: must be {must}"))) }
}

/// Print the error once and turn it into the process's exit code.
pub fn report(result: Result<ExitCode, CliError>) -> ExitCode {
    super::interrupt::defer_to_handler();
    match result {
        Ok(code) => code,
        Err(e) => {
            errln!("error: {}", one_line(&e.to_string()));
            ExitCode::from(e.exit_code())
        }
    }
}

/// `text` on one line: a newline or other control character that came in
/// with the user's text (a path, an override) is shown escaped.
pub fn one_line(text: &str) -> String {
    text.chars()
        .flat_map(|c| if c.is_control() { c.escape_default().collect() } else { vec![c] })
        .collect()
}

/// Whether clap stopped to show help (or the version) rather than on an error.
pub fn is_help(e: &clap::Error) -> bool {
    use clap::error::ErrorKind as K;
    matches!(
        e.kind(),
        K::DisplayHelp | K::DisplayVersion | K::DisplayHelpOnMissingArgumentOrSubcommand
    )
}

/// A command line clap refused: help and version as clap prints them; any
/// other error on one line (without the usage block), exit code 2.
pub fn usage_error(e: clap::Error) -> ExitCode {
    if is_help(&e) {
        // Help and the version on standard output (clap's `exit` drops a
        // failed write), the usage with exit 2 when no subcommand was given.
        // (The usage without a subcommand goes to standard error, whose
        // failure is not standard output's.)
        if let Err(err) = e.print()
            && !e.use_stderr()
        {
            super::console::failed(err);
        }
        return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(EXIT_BAD_INPUT));
    }
    let text = e.render().to_string();
    let mut parts = vec![];
    let mut in_usage = false;
    for line in text.lines().map(str::trim) {
        if line.starts_with("Usage:") {
            in_usage = true;
            continue;
        }
        if line.is_empty() {
            in_usage = false;
            continue;
        }
        if in_usage || line.starts_with("For more information") {
            continue;
        }
        parts.push(line.strip_prefix("error: ").unwrap_or(line));
    }
    errln!("error: {}; see --help", one_line(&parts.join(" ")));
    ExitCode::from(EXIT_BAD_INPUT)
}
