//! An output directory written as one unit: every engine's files go into a
//! private temporary directory beside the final ones and are moved into
//! place together at the end. A failed or interrupted run leaves the previous
//! complete output as it was and no temporary files; a second run into the
//! same directory while one is writing is refused (an advisory lock).

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::OutputError;

/// The lock file inside the output directory while a run writes to it.
pub const LOCK_NAME: &str = ".capsim.lock";

/// A run's output directory while the run is in progress.
#[derive(Debug)]
pub struct RunDir {
    dir: PathBuf,
    tmp: PathBuf,
    lock: Option<DirLock>,
    /// The directories `begin` made: dropped after the lock (fields drop
    /// after `Drop::drop`), each goes if nothing was committed into it.
    made: MadeDirs,
}

/// The advisory lock of an output directory (its [`LOCK_NAME`] file),
/// held while a command writes there: by a [`RunDir`] for its whole run,
/// and by the commands that add files without one (`capsim plot` beside a
/// run's trace), so that no commit moves a directory while another command
/// writes into it. Dropped, it removes its file and unlocks.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
    file: fs::File,
    /// Whether dropping it removes its file (not once the file has moved
    /// with its directory, see [`DirLock::moved`]).
    remove: bool,
}

impl DirLock {
    /// Lock `dir` (which must exist): [`OutputError::Busy`] if another
    /// process holds it.
    pub fn take(dir: &Path) -> Result<DirLock, OutputError> {
        let path = dir.join(LOCK_NAME);
        let file = fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(OutputError::out_dir(dir))?;
        if file.try_lock().is_err() {
            return Err(OutputError::Busy { path: dir.to_path_buf() });
        }
        Ok(DirLock { path, file, remove: true })
    }

    /// The locked directory was renamed (its lock file with it): dropped,
    /// the lock only unlocks, so that it does not remove the lock file of
    /// whatever is at the old path now.
    pub fn moved(mut self) {
        self.remove = false;
    }

    /// The lock file (for a signal handler to remove).
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        if self.remove {
            let _ = fs::remove_file(&self.path);
        }
        let _ = self.file.unlock();
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

impl RunDir {
    /// Check `dir` (a directory or nothing yet), take its lock and make the
    /// private temporary directory inside it.
    pub fn begin(dir: &Path) -> Result<RunDir, OutputError> {
        if not_a_directory(dir) {
            return Err(OutputError::NotADirectory { path: dir.to_path_buf() });
        }
        // Dropped on any early return (made part of the way, the lock not
        // had), the directories this call made go again.
        let made = MadeDirs::before_making(dir);
        let refused = OutputError::out_dir;
        fs::create_dir_all(dir).map_err(refused(dir))?;
        let lock = DirLock::take(dir)?;
        let tmp = crate::trace::csv::private_sibling(&dir.join("run"), "tmp");
        // From here on `Drop` removes the lock file and what this run made.
        let unit = RunDir { dir: dir.to_path_buf(), tmp, lock: Some(lock), made };
        // Runs killed earlier (SIGKILL, a node that went down) left their
        // private directories behind, perhaps under this very name (process
        // ids repeat in containers and batch jobs): every run takes the lock
        // before it makes one, so with the lock held none is a live run's.
        for stale in stale_private_dirs(dir) {
            fs::remove_dir_all(&stale).map_err(io(&stale))?;
        }
        fs::create_dir(&unit.tmp).map_err(refused(dir))?;
        Ok(unit)
    }

    /// The private temporary directory (for a signal handler to remove).
    pub fn tmp_path(&self) -> &Path {
        &self.tmp
    }

    /// The directories `begin` made, deepest first (for a signal handler
    /// to remove if they are empty).
    pub fn made(&self) -> &[PathBuf] {
        self.made.paths()
    }

    /// Where one part (e.g. `ode`) is written until the commit.
    pub fn part(&self, name: &str) -> Result<PathBuf, OutputError> {
        // `create_dir`, not `create_dir_all`: a private directory removed by
        // an interrupt is not made again.
        let p = self.tmp.join(name);
        fs::create_dir(&p).map_err(io(&p))?;
        Ok(p)
    }

    /// Move the parts into place: each replaces the previous one of the same
    /// name. If a move fails, the parts already moved are put back. Nothing
    /// moves if one would replace what is not an earlier output of its
    /// kind ([`check_replaceable`], again under the lock: the user may have
    /// put a file there during the run).
    pub fn commit(mut self, parts: &[(&str, Part)]) -> Result<(), OutputError> {
        for &(p, part) in parts {
            check_replaceable(&self.dir, p, part)?;
        }
        let parts: Vec<&str> = parts.iter().map(|&(p, _)| p).collect();
        // Made only when there is something to replace: on a disk mounted
        // with `discard` (this machine's) removing a directory costs ~60 µs.
        let old = self.tmp.join(".old");
        let mut old_made = false;
        let mut moved: Vec<&str> = vec![];
        let mut result = Ok(());
        for &p in &parts {
            let (new, dst, keep) = (self.tmp.join(p), self.dir.join(p), old.join(p));
            let step = (|| {
                if dst.exists() {
                    if !old_made {
                        fs::create_dir(&old)?;
                        old_made = true;
                    }
                    fs::rename(&dst, &keep)?;
                }
                fs::rename(&new, &dst).inspect_err(|_| {
                    // The earlier part back at once: left in `.old`, it would
                    // go with the private directory.
                    if keep.exists() {
                        let _ = fs::rename(&keep, &dst);
                    }
                })
            })();
            if let Err(e) = step {
                result = Err(OutputError::Io { path: dst, source: e });
                break;
            }
            moved.push(p);
        }
        if result.is_err() {
            for p in moved {
                let (dst, keep) = (self.dir.join(p), old.join(p));
                let _ = fs::rename(&dst, self.tmp.join(p));
                if keep.exists() {
                    let _ = fs::rename(&keep, &dst);
                }
            }
        } else if !parts.is_empty() {
            // They hold the committed parts now: no `rmdir` to find them
            // not empty.
            self.made.0.clear();
        }
        result
    }
}

/// `path` is there (a symbolic link to nothing included: making it fails
/// with "File exists") and is not a directory: refused as an output
/// directory.
pub fn not_a_directory(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok() && !path.is_dir()
}

/// The first parent of `path` that is a file, where making `path` fails
/// with "File exists" or "Not a directory": the message names it instead.
pub fn file_on_the_way(path: &Path) -> Option<&Path> {
    path.ancestors().skip(1).find(|a| a.is_file())
}

/// The directories that making `dir` with `create_dir_all` would make,
/// `dir` first, then each missing parent: what a command that fails
/// before it writes anything removes again, so that `--out a/b/c` leaves no
/// empty `a/b` behind either.
pub fn missing_dirs(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && fs::symlink_metadata(d).is_err())
        // `a/..` names no directory of its own (`a/../b` makes `a` and `b`).
        .filter(|d| d.file_name().is_some())
        .map(Path::to_path_buf)
        .collect()
}

/// The directories making `dir` is about to make ([`missing_dirs`]), noted
/// before: dropped, each goes again if it is empty (nothing was written
/// into it: the command failed before).
#[derive(Debug)]
pub struct MadeDirs(Vec<PathBuf>);

impl MadeDirs {
    /// Note what making `dir` will make.
    pub fn before_making(dir: &Path) -> MadeDirs {
        MadeDirs(missing_dirs(dir))
    }

    /// The directories, deepest first.
    pub fn paths(&self) -> &[PathBuf] {
        &self.0
    }
}

impl Drop for MadeDirs {
    fn drop(&mut self) {
        remove_made(&self.0);
    }
}

/// Remove `made` ([`missing_dirs`]'s list, deepest first), each only if it
/// is empty (`remove_dir`): one that holds anything now (another command's
/// files) stays, and so do its parents, which hold it. One never made (the
/// making failed part of the way, a name too long) is passed over.
pub fn remove_made(made: &[PathBuf]) {
    for d in made {
        let _ = fs::remove_dir(d);
    }
}

/// What one part of a run's output is: a directory holding only files of
/// these names (an engine's `trace.csv`, `summary.json` and the figures
/// `capsim plot` puts beside them), or one file.
#[derive(Debug, Clone, Copy)]
pub enum Part<'a> {
    /// A directory of the files capsim writes in it.
    Dir(&'a [&'a str]),
    /// One file (`report.html`).
    File,
}

/// Check, before any work, that `dir/name`, which the commit replaces, is
/// absent or an earlier output of this kind. Anything else there (a
/// directory holding a file capsim does not write, a file where a
/// directory goes, a symbolic link) is the user's, and is refused rather
/// than removed with the part it would be taken for.
pub fn check_replaceable(dir: &Path, name: &str, part: Part) -> Result<(), OutputError> {
    check_kind(dir, name, part)?;
    let path = dir.join(name);
    let refuse = |found: String| Err(OutputError::NotOurs { path: path.clone(), found });
    match part {
        Part::Dir(ours) if path.is_dir() => {
            // (Unreadable: the user's choice of --out, as `out_dir` says.)
            let foreign = foreign_entries(&path, |n| is_ours(n, ours))
                .map_err(OutputError::out_dir(&path))?;
            if foreign.is_empty() {
                return Ok(());
            }
            refuse(format!(
                "it holds {}, which capsim does not write (only {})",
                foreign.join(", "),
                ours.join(", ")
            ))
        }
        _ => Ok(()),
    }
}

/// The entries of `dir` that are not a regular file of a name `ours` takes
/// (sorted; five named at most, then how many more), for a message that
/// refuses to replace `dir` whole (a run's part, a sweep's directory).
pub fn foreign_entries(dir: &Path, ours: impl Fn(&str) -> bool) -> std::io::Result<Vec<String>> {
    let mut names = vec![];
    for e in fs::read_dir(dir)? {
        let e = e?;
        let name = e.file_name().to_string_lossy().into_owned();
        let kind = e.file_type().ok();
        if kind.is_some_and(|t| t.is_file()) {
            if !ours(&name) {
                names.push(name);
            }
        } else if kind.is_some_and(|t| t.is_dir()) {
            // One of our names as a directory is not ours either: said so.
            names.push(format!("{name}/ (a directory)"));
        } else {
            names.push(format!("{name} (not a regular file)"));
        }
    }
    names.sort();
    if names.len() > 5 {
        let more = names.len() - 5;
        names.truncate(5);
        names.push(format!("and {more} more"));
    }
    Ok(names)
}

/// `name` is one of `ours`, or what a killed write of one left
/// (`.NAME.PID.N.partial`, as `private_sibling` names it).
fn is_ours(name: &str, ours: &[&str]) -> bool {
    let leftover =
        name.strip_prefix('.').and_then(|n| n.strip_suffix(".partial")).is_some_and(|n| {
            ours.iter().any(|o| n.strip_prefix(o).is_some_and(|r| r.starts_with('.')))
        });
    leftover || ours.contains(&name)
}

/// `dir/name` absent, or of `part`'s kind and not a symbolic link.
fn check_kind(dir: &Path, name: &str, part: Part) -> Result<(), OutputError> {
    let path = dir.join(name);
    let Ok(meta) = fs::symlink_metadata(&path) else { return Ok(()) };
    let kind = meta.file_type();
    let found = if kind.is_symlink() {
        "it is a symbolic link"
    } else {
        match part {
            Part::File if !kind.is_file() => "it is not a file",
            Part::Dir(_) if !kind.is_dir() => "it is not a directory",
            _ => return Ok(()),
        }
    };
    Err(OutputError::NotOurs { path, found: found.into() })
}

/// The private directories of earlier runs in `dir` (`.run.PID.N.tmp`, as
/// `private_sibling` names them).
fn stale_private_dirs(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = fs::read_dir(dir) else { return vec![] };
    entries
        .filter_map(Result::ok)
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with(".run.")
                && name.ends_with(".tmp")
                && e.file_type().is_ok_and(|t| t.is_dir())
        })
        .map(|e| e.path())
        .collect()
}

impl Drop for RunDir {
    fn drop(&mut self) {
        // Empty after a commit: removed without reading it first.
        if fs::remove_dir(&self.tmp).is_err() {
            let _ = fs::remove_dir_all(&self.tmp);
        }
        drop(self.lock.take());
        // Then `made` (emptied by a successful commit, whose parts its
        // directories hold): after a failure each goes if it is empty.
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A part that cannot be moved into place (here it is missing from the
    /// private directory) after the earlier one was moved aside: the earlier
    /// one is put back, not removed with the private directory, and the
    /// part moved before it is undone too.
    #[test]
    fn a_failed_move_puts_the_earlier_part_back() {
        let dir = std::env::temp_dir().join(format!("capsim-putback-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        for p in ["ode", "rapier"] {
            fs::create_dir_all(dir.join(p)).unwrap();
            fs::write(dir.join(p).join("trace.csv"), format!("earlier {p}")).unwrap();
        }
        let unit = RunDir::begin(&dir).unwrap();
        let ode = unit.part("ode").unwrap();
        fs::write(ode.join("trace.csv"), "new ode").unwrap();
        // No `rapier` part was written: its move fails.
        let files = ["trace.csv"];
        let parts = [("ode", Part::Dir(&files)), ("rapier", Part::Dir(&files))];
        assert!(unit.commit(&parts).is_err());
        for p in ["ode", "rapier"] {
            let t = fs::read_to_string(dir.join(p).join("trace.csv")).unwrap();
            assert_eq!(t, format!("earlier {p}"));
        }
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A commit that would replace a directory with a file (a user's
    /// `branch.csv/`, say) moves nothing and removes nothing.
    #[test]
    fn a_commit_does_not_replace_what_is_not_of_its_kind() {
        let dir = std::env::temp_dir().join(format!("capsim-kind-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(dir.join("branch.csv")).unwrap();
        fs::write(dir.join("branch.csv/mine.txt"), "mine").unwrap();
        let unit = RunDir::begin(&dir).unwrap();
        fs::write(unit.tmp_path().join("branch.csv"), "value\n").unwrap();
        fs::write(unit.tmp_path().join("events.csv"), "value\n").unwrap();
        match unit.commit(&[("events.csv", Part::File), ("branch.csv", Part::File)]) {
            Err(OutputError::NotOurs { path, found }) => {
                assert_eq!(path, dir.join("branch.csv"));
                assert!(found.contains("not a file"), "{found}");
            }
            other => panic!("expected NotOurs, got {other:?}"),
        }
        assert_eq!(fs::read_to_string(dir.join("branch.csv/mine.txt")).unwrap(), "mine");
        assert!(!dir.join("events.csv").exists(), "nothing moved");
        fs::remove_dir_all(&dir).unwrap();
    }
}
