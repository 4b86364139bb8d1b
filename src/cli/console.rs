//! Standard output and standard error written without a panic. `println!`
//! panics when the write fails (output redirected to a full disk, `capsim
//! list > /dev/full`: exit 101); [`outln!`] keeps the first failure for the
//! end of the command, which then exits 1 saying so, after its results
//! are written. A reader that is gone (`| head -1`) ends the process by
//! SIGPIPE before any of this (`main`). A failed write to standard error is
//! dropped: there is nowhere left to say it.

use std::io::Write;
use std::sync::OnceLock;

/// The first failed write to standard output.
static STDOUT_FAILED: OnceLock<std::io::Error> = OnceLock::new();

/// One line on standard output; a failure is kept for [`stdout_failure`].
pub fn out(args: std::fmt::Arguments) {
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(shown(args).as_bytes()).and_then(|()| o.write_all(b"\n")) {
        failed(e);
    }
}

/// A path as a line of standard output shows it: every control character
/// escaped, a newline too (one in a path started a new line, which a script
/// reading "wrote PATH" lines would take for another).
pub fn path(p: &std::path::Path) -> String {
    super::error::one_line(&p.display().to_string())
}

/// `args` as text, a control character in it (one that came with a path or
/// a scene name: an escape sequence would drive the terminal) shown escaped
/// as an error's are ([`super::error::one_line`]), line by line.
fn shown(args: std::fmt::Arguments) -> String {
    let text = args.to_string();
    if !text.chars().any(|c| c.is_control() && c != '\n') {
        return text;
    }
    text.split('\n').map(super::error::one_line).collect::<Vec<_>>().join("\n")
}

/// Bytes on standard output as they are (a report, a script).
pub fn out_bytes(bytes: &[u8]) {
    if let Err(e) = std::io::stdout().lock().write_all(bytes) {
        failed(e);
    }
}

/// A write to standard output that failed elsewhere (clap's help).
pub fn failed(e: std::io::Error) {
    let _ = STDOUT_FAILED.set(e);
}

/// One line on standard error, if it can be written.
pub fn err(args: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr().lock(), "{}", shown(args));
}

/// Standard output flushed; the first write to it that failed, if any.
pub fn stdout_failure() -> Option<&'static std::io::Error> {
    if let Err(e) = std::io::stdout().lock().flush() {
        failed(e);
    }
    STDOUT_FAILED.get()
}
