//! Writing what a subcommand rendered: a report to a file or standard
//! output, a set of CSV files into a directory, a result directory as one
//! unit.

use std::path::Path;

use super::CliError;
use super::interrupt::{self, Cleanup};
use capsim::error::OutputError;
use capsim::trace::csv::write_atomic;
use capsim::trace::run_dir::{
    DirLock, LOCK_NAME, MadeDirs, Part, RunDir, check_replaceable, not_a_directory,
};

/// Take `out` for a result written as one unit, before any work: checked
/// (a directory or nothing yet, and each of the `parts` the commit will
/// replace absent or an earlier output of its kind), locked against a
/// second writer, a private directory made inside it and registered for
/// removal if a signal comes. Write into [`RunDir::tmp_path`], then
/// [`commit`] (which checks the parts again, under the lock).
pub fn begin(out: &Path, parts: &[(&str, Part)]) -> Result<RunDir, CliError> {
    for &(name, part) in parts {
        check_replaceable(out, name, part)?;
    }
    interrupt::install();
    // A signal that comes while the private directory is being made waits
    // until it is registered for removal.
    let mut held = interrupt::hold();
    let unit = RunDir::begin(out)?;
    // Under the lock: another command's set cannot arrive between this check
    // and the commit. Refused, `unit` goes with its lock and what it made.
    check_no_other_set(out, parts)?;
    held.push(Cleanup::Tree(unit.tmp_path().to_path_buf()));
    held.push(Cleanup::File(out.join(LOCK_NAME)));
    // Deepest first: each goes only if empty, as `remove_made` does.
    held.extend(unit.made().iter().cloned().map(Cleanup::EmptyDir));
    Ok(unit)
}

/// The commands whose results are a directory of plain files, each set
/// told by its markers (files no other command writes) and listed by the
/// files of it another command could replace: a directory holding a
/// marker is that command's results.
const SETS: [(&str, &[&str], &[&str]); 4] = [
    ("capsim continue", &["branch.csv", "events.csv"], &capsim::report::continuation::FILES),
    ("capsim basins", &["basins.csv", "attractors.csv"], &capsim::report::basins::FILES),
    // Its plots and page are named as a continuation's are.
    ("capsim sweep", &["manifest.json", "sweep.csv"], &["index.html", "bifurcation.svg"]),
    ("capsim validate", &["index.md"], &["index.html", "index.md"]),
];

/// Refuse to replace a file of another command's results in `out` (its
/// `index.html`, its `bifurcation.svg`) while the rest of them stays there:
/// `basins` after `continue` into one `--out` left branch.csv beside an
/// index.html about basins; `continue` into a sweep's directory replaced
/// its page and plot, and the sweep could not be resumed.
fn check_no_other_set(out: &Path, parts: &[(&str, Part)]) -> Result<(), CliError> {
    let ours: Vec<&str> = parts.iter().map(|p| p.0).collect();
    for (command, markers, files) in SETS {
        let Some(shared) = files.iter().copied().find(|n| ours.contains(n)) else { continue };
        let theirs: Vec<&str> = markers
            .iter()
            .copied()
            .filter(|n| !ours.contains(n) && out.join(n).is_file())
            .collect();
        if !theirs.is_empty() {
            return Err(OutputError::NotOurs {
                path: out.join(shared),
                found: format!(
                    "it belongs to the results of {command} there ({}), which would be left \
                     beside this command's",
                    theirs.join(", ")
                ),
            }
            .into());
        }
    }
    Ok(())
}

/// A run's results in an engine's directory, told by the files only a run
/// writes there.
const RUN_MARKERS: [&str; 2] = ["trace.csv", "summary.json"];

/// For a command that adds files into `out` without a run directory
/// (`validate`), under its lock and before the work: refuse where its
/// `places` (a name ending in `/` is a directory) would replace another
/// command's files (a sweep's `index.html`) or mix with a run's directory
/// (a case named `ode` in a run's directory, after which every run there
/// was refused).
pub fn check_no_other_results(out: &Path, places: &[&str]) -> Result<(), CliError> {
    let files: Vec<&str> = places.iter().copied().filter(|p| !p.ends_with('/')).collect();
    check_no_other_set(out, &file_parts(&files))?;
    for d in places.iter().filter_map(|p| p.strip_suffix('/')) {
        if let Some(m) = RUN_MARKERS.iter().find(|m| out.join(d).join(m).is_file()) {
            return Err(OutputError::NotOurs {
                path: out.join(d),
                found: format!(
                    "it belongs to the results of capsim run there ({d}/{m}), which would be \
                     mixed with this command's"
                ),
            }
            .into());
        }
    }
    Ok(())
}

/// Refuse, before the work, a `--report` file that is `out` itself or one
/// of the `places` the command writes into `out` (a name ending in `/` is a
/// directory: anything inside it): found after the work, it failed then, or
/// silently replaced the suite's index.md. Call with `out` made.
pub fn check_report_outside(report: &Path, out: &Path, places: &[&str]) -> Result<(), CliError> {
    let Ok(o) = out.canonicalize() else { return Ok(()) };
    let refuse = |what: String| {
        Err(CliError::usage(format!(
            "--report {}: {what}; give --report a path outside them",
            report.display()
        )))
    };
    if report.canonicalize().is_ok_and(|r| r == o) {
        return refuse("is the --out directory, where this command writes its files".to_string());
    }
    let dir = report.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let (Ok(d), Some(name)) = (dir.canonicalize(), report.file_name()) else { return Ok(()) };
    let full = d.join(name);
    let Ok(rel) = full.strip_prefix(&o) else { return Ok(()) };
    for p in places {
        let place = Path::new(p.trim_end_matches('/'));
        if rel == place || (p.ends_with('/') && rel.starts_with(place)) {
            return refuse(format!(
                "is {} in --out {}, one of the places this command writes",
                rel.display(),
                out.display()
            ));
        }
    }
    Ok(())
}

/// Hold `out`'s lock (`out` made already, by [`check_dir`]) for a command
/// that adds files there without a run directory (`plot`, `track`,
/// `validate`): a run's commit cannot move a directory it writes into, nor
/// a second such command mix its files in, meanwhile (either is refused as
/// busy). The lock file goes when the guard is dropped or a signal comes.
pub fn lock(out: &Path) -> Result<DirLock, CliError> {
    interrupt::install();
    let mut held = interrupt::hold();
    let lock = DirLock::take(out)?;
    held.push(Cleanup::File(lock.path().to_path_buf()));
    Ok(lock)
}

/// The output directory of a command that adds files to it (plot, track,
/// validate), checked and locked before the work; made here if missing, and
/// then removed again if the command ends with nothing written in it (bad
/// input found later, a failed computation).
pub struct Output {
    /// Dropped first (fields drop in order): the lock file goes, then the
    /// directories, only if empty.
    _lock: DirLock,
    /// The directories `prepare` made.
    _made: Made,
}

/// The directories a command made for an output ([`MadeDirs`]: dropped,
/// each goes again if it is empty), registered with the signal handler too.
pub struct Made {
    _dirs: MadeDirs,
}

impl Made {
    /// What making `dir` will make, noted before it is made.
    fn before_making(dir: &Path) -> Made {
        let made = MadeDirs::before_making(dir);
        interrupt::hold().extend(made.paths().iter().cloned().map(Cleanup::EmptyDir));
        Made { _dirs: made }
    }
}

impl Drop for Made {
    /// Unregistered first: once `MadeDirs` has removed them (or they are
    /// kept), a signal must not remove what another made there since.
    fn drop(&mut self) {
        let mine = self._dirs.paths();
        interrupt::forget(|c| matches!(c, Cleanup::EmptyDir(p) if mine.contains(p)));
    }
}

impl Drop for Output {
    /// The lock file unregistered before the lock removes it (fields drop
    /// after this): a later signal must not remove another's lock file.
    fn drop(&mut self) {
        let lock = self._lock.path().to_path_buf();
        interrupt::forget(|c| matches!(c, Cleanup::File(p) if *p == lock));
    }
}

/// [`check_dir`] then [`lock`]: `out` (the value of `flag`) ready to take
/// files, held until the [`Output`] is dropped.
pub fn prepare(flag: &str, out: &Path) -> Result<Output, CliError> {
    let made = Made::before_making(out);
    check_dir(flag, out)?;
    Ok(Output { _lock: lock(out)?, _made: made })
}

/// Move the files `names` of `unit` into place together (each replaces the
/// one of the same name; other files in the directory stay).
pub fn commit(unit: RunDir, parts: &[(&str, Part)]) -> Result<(), CliError> {
    let mut held = interrupt::hold();
    unit.commit(parts)?;
    held.clear();
    Ok(())
}

/// The error for `flag PATH` that cannot be written: bad input when the
/// path is at fault, else an I/O failure.
fn refused(flag: &str, path: &Path, e: std::io::Error) -> CliError {
    // A file on the way: the system says "File exists" (making ff/x with a
    // file ff) or "Not a directory".
    if let Some(file) = capsim::trace::run_dir::file_on_the_way(path) {
        return CliError::usage(format!(
            "{flag} {}: {} is a file, not a directory; give {flag} a path through directories",
            path.display(),
            file.display()
        ));
    }
    if capsim::error::path_at_fault(e.kind()) {
        CliError::usage(format!(
            "{flag} {}: cannot write there ({e}); give {flag} a path you can write to",
            path.display()
        ))
    } else {
        OutputError::Io { path: path.to_path_buf(), source: e }.into()
    }
}

/// Make `dir` if missing and a file in it, removed again: the errors name
/// `shown`, the value of `flag`.
fn probe(flag: &str, shown: &Path, dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| refused(flag, shown, e))?;
    capsim::trace::csv::probe_writable(dir).map_err(|e| refused(flag, shown, e))
}

/// Make `dir` (the value of `flag`) if missing and check that a file can be
/// made in it, before any work: a bad output path costs nothing.
pub fn check_dir(flag: &str, dir: &Path) -> Result<(), CliError> {
    if not_a_directory(dir) {
        return Err(CliError::usage(format!(
            "{flag} {}: exists and is not a directory; give {flag} a directory (or a new path)",
            dir.display()
        )));
    }
    probe(flag, dir, dir)
}

/// Check, before any work, that the file `path` (the value of `flag`) can
/// be written: not a directory, its directory made and writable.
/// The directories it made for the file go again, if still empty, when the
/// guard returned is dropped: keep it for the command's length.
#[must_use = "dropped, it removes the directories made for the file"]
pub fn check_file(flag: &str, path: &Path) -> Result<Made, CliError> {
    if path.is_dir() {
        return Err(CliError::usage(format!(
            "{flag} {}: is a directory; give {flag} a file path",
            path.display()
        )));
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let made = Made::before_making(parent);
    probe(flag, path, parent)?;
    // The name itself, made and removed again if it is not there yet (a
    // name too long for the file system failed after the work).
    match std::fs::OpenOptions::new().write(true).create_new(true).open(path) {
        Ok(_) => std::fs::remove_file(path).map_err(|e| refused(flag, path, e))?,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(e) => return Err(refused(flag, path, e)),
    }
    Ok(made)
}

/// Write the rendered `files` into `dir`, a signal waiting until they are
/// (each file is written whole; a command without a run directory).
pub fn write_files(dir: &Path, files: &capsim::report::files::Files) -> Result<(), CliError> {
    let _held = interrupt::hold();
    capsim::trace::csv::write_files(dir, files)?;
    Ok(())
}

/// The parts of a directory of plain files `names` (a study's outputs), for
/// [`begin`].
pub fn file_parts<'a>(names: &[&'a str]) -> Vec<(&'a str, Part<'a>)> {
    names.iter().map(|&n| (n, Part::File)).collect()
}

/// Write the rendered `files` into `unit`'s private directory and move them
/// into place together.
pub fn write_and_commit(
    unit: RunDir,
    files: &capsim::report::files::Files,
) -> Result<(), CliError> {
    capsim::trace::csv::write_files(unit.tmp_path(), files)?;
    // What moves into place is each top-level entry (`sub/x` moves `sub`,
    // which may then hold only what the files put in it).
    let mut tops: Vec<(&str, Vec<&str>)> = vec![];
    for name in files.names() {
        let (top, below) = name.split_once('/').map_or((name, None), |(t, b)| (t, Some(b)));
        let below = below.map(|b| b.split('/').next().unwrap_or(b));
        match tops.iter_mut().find(|(t, _)| *t == top) {
            Some((_, inside)) => inside.extend(below),
            None => tops.push((top, below.into_iter().collect())),
        }
    }
    let parts: Vec<(&str, Part)> = tops
        .iter()
        .map(|(top, inside)| (*top, if inside.is_empty() { Part::File } else { Part::Dir(inside) }))
        .collect();
    commit(unit, &parts)
}

/// Write `text` to `path` (atomically) and say so, or print it.
pub fn print_or_write(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        Some(p) => {
            write_atomic(p, text.as_bytes())?;
            outln!("wrote {}", super::console::path(p));
        }
        None => super::console::out_bytes(text.as_bytes()),
    }
    Ok(())
}
