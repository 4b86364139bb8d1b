//! Writing what a subcommand rendered: a report to a file or standard
//! output, a set of CSV files into a directory, a result directory as one
//! unit.

use std::path::Path;

use super::{CliError, interrupt};
use capsim::trace::csv::write_atomic;
use capsim::trace::run_dir::{LOCK_NAME, RunDir};

/// Take `out` for a result written as one unit, before any work: checked
/// (a directory or nothing yet), locked against a second writer, a private
/// directory made inside it and registered for removal if a signal comes.
/// Write into [`RunDir::tmp_path`], then [`commit`].
pub fn begin(out: &Path) -> Result<RunDir, CliError> {
    interrupt::install();
    let existed = out.is_dir();
    // A signal that comes while the private directory is being made waits
    // until it is registered for removal.
    let mut held = interrupt::hold();
    let unit = RunDir::begin(out)?;
    held.push(unit.tmp_path().to_path_buf());
    held.push(out.join(LOCK_NAME));
    if !existed {
        held.push(out.to_path_buf());
    }
    Ok(unit)
}

/// Move the files `names` of `unit` into place together (each replaces the
/// one of the same name; other files in the directory stay).
pub fn commit(unit: RunDir, names: &[&str]) -> Result<(), CliError> {
    let mut held = interrupt::hold();
    unit.commit(names)?;
    held.clear();
    Ok(())
}

/// Write the rendered `files` into `unit`'s private directory and move them
/// into place together.
pub fn write_and_commit(
    unit: RunDir,
    files: &capsim::report::files::Files,
) -> Result<(), CliError> {
    capsim::trace::csv::write_files(unit.tmp_path(), files)?;
    let names: Vec<&str> = files.names().collect();
    commit(unit, &names)
}

/// Write `text` to `path` (atomically) and say so, or print it.
pub fn print_or_write(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        Some(p) => {
            write_atomic(p, text.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}
