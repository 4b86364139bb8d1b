//! A sweep's directory on disk: staging it as one unit (a private temporary
//! directory beside `--out` under an advisory lock), its manifest, and
//! checking and joining shards for `sweep merge`. Its points are read back
//! by `sweep_read`; the files themselves are rendered by `report::sweep`
//! and written by `sweep_stream`.

use std::fs;
use std::path::{Path, PathBuf};

use crate::analysis::sweep::Manifest;
use crate::analysis::sweep_read::{CheckedPoints, open_regular, scan};
pub use crate::analysis::sweep_read::{
    check_earlier, check_points, manifest_grid, read_points, read_points_any_order,
};
use crate::error::OutputError;
use crate::study::StudyError;

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Output(OutputError::Io { path: path.to_path_buf(), source })
}

/// `dir` (`--out`, or its `.partial`: `shown` is `--out`) as a sweep may
/// replace it, checked before the work: writable and readable (the commit
/// locks and reads it; refused then, the results were set aside), not held
/// by another command (its lock), and holding only what a sweep writes.
fn check_replaceable_dir(shown: &Path, dir: &Path) -> Result<(), StudyError> {
    use crate::trace::run_dir::{DirLock, LOCK_NAME};
    let of = if dir == shown { String::new() } else { format!("{} ", dir.display()) };
    let refused = |e: std::io::Error| {
        if crate::error::path_at_fault(e.kind()) {
            StudyError::Input(format!(
                "--out {}: {of}cannot be written or read ({e}), and a sweep replaces it whole \
                 once it has looked inside; give --out a directory you can read and write",
                shown.display()
            ))
        } else {
            io(dir)(e)
        }
    };
    crate::trace::csv::probe_writable(dir).map_err(refused)?;
    let foreign = foreign_to_a_sweep(dir).map_err(refused)?;
    if !foreign.is_empty() {
        return Err(StudyError::Input(format!(
            "--out {}: {of}holds {}, which a sweep does not write, and a sweep replaces the whole \
             directory: move {}, or give another --out",
            shown.display(),
            foreign.join(", "),
            if foreign.len() == 1 { "it" } else { "them" }
        )));
    }
    // A lock file (a regular one: anything else was named just above) is
    // no one's data, but a live one means another command writes there now.
    if fs::symlink_metadata(dir.join(LOCK_NAME)).is_ok_and(|m| m.is_file()) {
        drop(DirLock::take(dir).map_err(StudyError::Output)?);
    }
    Ok(())
}

/// `--out` as a sweep writes it: a symbolic link to a directory is followed
/// (the sweep replaces the directory it points to, and locks that, as `run`
/// writes through it), one to nothing or to a file is refused.
pub fn follow_out_link(out: &Path) -> Result<PathBuf, StudyError> {
    // `link/` and `dir/.` name what `link` and `dir` do; the staging and the
    // lock go beside the last component, so it must be the directory's own.
    let out: PathBuf = out.components().collect();
    let is_link = fs::symlink_metadata(&out).is_ok_and(|m| m.file_type().is_symlink());
    if !is_link {
        return Ok(out);
    }
    match fs::canonicalize(&out) {
        Ok(target) if target.is_dir() => Ok(target),
        Ok(target) => Err(StudyError::Input(format!(
            "--out {}: a symbolic link to {}, which is not a directory; give --out a directory \
             (or a link to one)",
            out.display(),
            target.display()
        ))),
        Err(e) => Err(StudyError::Input(format!(
            "--out {}: a symbolic link that leads nowhere ({e}); give --out a directory (or a \
             link to one)",
            out.display()
        ))),
    }
}

/// A private temporary directory beside `--out`, holding an advisory lock on
/// `--out` (released by the kernel however the process ends), that becomes
/// `--out` (or `--out.partial`) as a whole by [`Staging::commit`].
pub struct Staging {
    tmp: PathBuf,
    lock_path: PathBuf,
    _lock: fs::File,
    /// The directories made for `--out`'s parent, removed last if empty.
    _made: crate::trace::run_dir::MadeDirs,
}

/// `--out` with `.partial` appended: where an interrupted run's points go
/// when `--out` already holds a complete result.
pub fn partial_path(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// `--out` as a path a sweep can use, before anything reads or writes
/// there: no file on the way, and a name short enough for the names a sweep
/// makes beside it.
pub fn check_out_path(out: &Path) -> Result<(), StudyError> {
    // A file on the way (the system said "File exists").
    if let Some(file) = crate::trace::run_dir::file_on_the_way(out) {
        return Err(StudyError::Input(format!(
            "--out {}: {} is a file, not a directory; give --out a path through directories",
            out.display(),
            file.display()
        )));
    }
    // Beside `--out` go names longer than its own (`NAME.partial`):
    // one the file system takes may leave no room for them (the message
    // named an internal path, File name too long).
    let len = out.file_name().map_or(0, |n| n.len());
    if len > NAME_MAX - BESIDE_EXTRA {
        return Err(StudyError::Input(format!(
            "--out {}: its name is {len} bytes, and a sweep keeps its lock and stages its \
             results beside it under names up to {BESIDE_EXTRA} bytes longer \
             (NAME.partial, NAME.partial.sweep-PID.N); give --out a name of at most {} bytes",
            out.display(),
            NAME_MAX - BESIDE_EXTRA
        )));
    }
    Ok(())
}

/// The longest file name most file systems take (Linux's NAME_MAX).
const NAME_MAX: usize = 255;
/// How much longer than `--out`'s the longest name beside it is: results
/// set aside from `NAME.partial` go to `NAME.partial.sweep-PID.N` (N < 1000,
/// a PID of up to 7 digits: Linux's pid_max 4194304), longer than
/// `.NAME.partial.old-PID` and `.NAME.tmp-PID`.
const BESIDE_EXTRA: usize = ".partial".len() + ".sweep-".len() + 7 + ".999".len();

fn sibling(out: &Path, tag: &str) -> Result<PathBuf, StudyError> {
    let name = out.file_name().ok_or_else(|| {
        StudyError::Input(format!("--out {}: give a directory name", out.display()))
    })?;
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    Ok(parent.join(format!(".{}.{tag}", name.to_string_lossy())))
}

/// Remove `.NAME.tmp-PID` and `.NAME.old-PID` beside `out` (call under the
/// lock).
fn remove_stale(out: &Path) -> Result<(), StudyError> {
    let Some(name) = out.file_name().map(|n| n.to_string_lossy().to_string()) else {
        return Ok(());
    };
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let Ok(entries) = fs::read_dir(parent) else { return Ok(()) };
    let stale = |e: &str| {
        ["tmp-", "old-"].iter().any(|tag| {
            e.strip_prefix(&format!(".{name}.{tag}"))
                .is_some_and(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
        })
    };
    for e in entries.flatten() {
        if stale(&e.file_name().to_string_lossy()) && e.path().is_dir() {
            fs::remove_dir_all(e.path()).map_err(io(&e.path()))?;
        }
    }
    Ok(())
}

impl Staging {
    /// Check `--out`, take its lock and make the staging directory; nothing
    /// is computed before this succeeds.
    pub fn begin(out: &Path) -> Result<Staging, StudyError> {
        if crate::trace::run_dir::not_a_directory(out) {
            return Err(StudyError::Input(format!(
                "--out {}: is a file; give a directory (it is created if missing)",
                out.display()
            )));
        }
        check_out_path(out)?;
        // The lock and the staging directory go beside `--out`: its parent
        // must take them.
        let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let refused = |e: std::io::Error| {
            if crate::error::path_at_fault(e.kind()) {
                StudyError::Input(format!(
                    "--out {}: cannot write beside it in {} ({e}), where a sweep keeps its lock and stages its results; give --out a path whose directory you can write to",
                    out.display(),
                    parent.display()
                ))
            } else {
                StudyError::Output(OutputError::Io { path: out.to_path_buf(), source: e })
            }
        };
        let lock_path = sibling(out, "lock")?;
        // Dropped on the way out of a failure here, it removes them again.
        let made = crate::trace::run_dir::MadeDirs::before_making(parent);
        fs::create_dir_all(parent).map_err(refused)?;
        let lock = fs::File::create(&lock_path).map_err(refused)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                return Err(StudyError::Input(format!(
                    "--out {}: another capsim process is writing it (lock {}); wait for it or use another --out",
                    out.display(),
                    lock_path.display()
                )));
            }
            Err(fs::TryLockError::Error(e)) => return Err(refused(e)),
        }
        // From here a failure removes the lock file again (`Drop`).
        let mut staging = Staging { tmp: PathBuf::new(), lock_path, _lock: lock, _made: made };
        // `--out` and its `.partial` beside it are each replaced whole: under
        // the sweep's own lock (a second sweep starting cannot then disturb
        // the first one's commit), each is looked at now.
        for dir in [out.to_path_buf(), partial_path(out)] {
            if dir.is_dir() {
                check_replaceable_dir(out, &dir)?;
            }
        }
        // Staging and old directories of runs that were killed (SIGKILL,
        // a node lost): the lock says none of them is live.
        remove_stale(out)?;
        let tmp = sibling(out, &format!("tmp-{}", std::process::id()))?;
        if tmp.exists() {
            fs::remove_dir_all(&tmp).map_err(io(&tmp))?;
        }
        fs::create_dir(&tmp).map_err(refused)?;
        staging.tmp = tmp;
        Ok(staging)
    }

    /// The staging directory to write into.
    pub fn dir(&self) -> &Path {
        &self.tmp
    }

    /// Move the staging directory to `to`, replacing what was there: only
    /// an earlier sweep's files. Another capsim command (`run`, `plot`) may
    /// have written into `to` while the sweep ran: under that directory's
    /// own lock, as those commands take it, `to` is looked at again. If it
    /// is busy or holds what a sweep does not write, or the move fails,
    /// nothing there is replaced and the results are set aside beside it
    /// (the error says where): a commit never loses the computed points.
    pub fn commit(self, to: &Path) -> Result<(), StudyError> {
        match self.replace(to) {
            Ok(()) => Ok(()),
            Err(why) => self.set_aside(to, why),
        }
    }

    /// The staged directory moved to `to`, or why it cannot be (what was at
    /// `to` is then there still).
    fn replace(&self, to: &Path) -> Result<(), String> {
        use crate::trace::run_dir::DirLock;
        let cannot_move = |e| format!("the results cannot be moved there ({e})");
        if !to.exists() {
            return fs::rename(&self.tmp, to).map_err(cannot_move);
        }
        let held = match DirLock::take(to) {
            Ok(lock) => lock,
            Err(OutputError::Busy { .. }) => {
                return Err("another capsim command is writing in it".into());
            }
            Err(e) => return Err(format!("its lock cannot be taken ({e})")),
        };
        let foreign = foreign_to_a_sweep(to).map_err(|e| format!("it cannot be read ({e})"))?;
        if !foreign.is_empty() {
            return Err(format!(
                "it now holds {}, which a sweep does not write",
                foreign.join(", ")
            ));
        }
        let old = sibling(to, &format!("old-{}", std::process::id())).map_err(|e| e.to_string())?;
        if old.exists() {
            fs::remove_dir_all(&old)
                .map_err(|e| format!("{} cannot be removed ({e})", old.display()))?;
        }
        fs::rename(to, &old).map_err(|e| format!("it cannot be moved aside ({e})"))?;
        if let Err(e) = fs::rename(&self.tmp, to) {
            // The earlier results go back where they were (their lock file
            // with them, which the lock then removes).
            return Err(match fs::rename(&old, to) {
                Ok(()) => cannot_move(e),
                Err(b) => {
                    held.moved();
                    format!(
                        "{}, and the earlier ones are in {} ({b})",
                        cannot_move(e),
                        old.display()
                    )
                }
            });
        }
        // The lock file went with the earlier directory, which goes now (if
        // that fails, the next sweep into `to` removes it: `remove_stale`).
        held.moved();
        let _ = fs::remove_dir_all(&old);
        Ok(())
    }

    /// The results moved to `TO.sweep-PID` (or `TO.sweep-PID.N`, the first
    /// that is free) instead of `to` (`why` says what was found there), as
    /// an error; if even that fails, they stay where they were staged.
    fn set_aside(mut self, to: &Path, why: String) -> Result<(), StudyError> {
        let named = |n: usize| {
            let mut aside = to.as_os_str().to_owned();
            aside.push(format!(".sweep-{}", std::process::id()));
            if n > 0 {
                aside.push(format!(".{n}"));
            }
            PathBuf::from(aside)
        };
        let aside = (0..1000).map(named).find(|p| !p.exists()).unwrap_or_else(|| named(0));
        let kept = match fs::rename(&self.tmp, &aside) {
            Ok(()) => aside,
            Err(_) => {
                // Not removed on drop: the points are worth more than the mess.
                std::mem::take(&mut self.tmp)
            }
        };
        Err(StudyError::Input(format!(
            "--out {}: {why}; nothing there was replaced, and the sweep's results are in {}: move them where you want them",
            to.display(),
            kept.display()
        )))
    }
}

/// What `dir` holds that a sweep does not write (a lock file aside): the
/// names, as `foreign_entries` gives them.
pub fn foreign_to_a_sweep(dir: &Path) -> std::io::Result<Vec<String>> {
    let lock = crate::trace::run_dir::LOCK_NAME;
    // (A probe left by a killed process goes with the directory.)
    let probe = crate::trace::csv::is_probe;
    crate::trace::run_dir::foreign_entries(dir, |n| {
        SWEEP_FILES.contains(&n) || n == lock || probe(n)
    })
}

/// Every file a sweep's directory can hold (`report::sweep`, `located.csv`).
const SWEEP_FILES: [&str; 11] = [
    "manifest.json",
    "sweep.csv",
    "poincare.csv",
    "map.csv",
    "located.csv",
    "bifurcation.svg",
    "avg_velocity.svg",
    "map_avg_velocity.svg",
    "map_stick_fraction.svg",
    "map_period.svg",
    "index.html",
];

impl Drop for Staging {
    fn drop(&mut self) {
        // After a commit the directory is gone; on an error path it is
        // removed (none yet if `begin` failed).
        if !self.tmp.as_os_str().is_empty() {
            let _ = fs::remove_dir_all(&self.tmp);
        }
        // The lock file goes too (the lock itself ends when the file closes,
        // right after): nothing is left beside --out.
        let _ = fs::remove_file(&self.lock_path);
    }
}

/// Largest manifest.json read (it holds the scene's text, at most 1 MiB).
const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// The manifest in `dir`, or None when there is none.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, StudyError> {
    use std::io::{ErrorKind, Read};
    let path = dir.join("manifest.json");
    match fs::symlink_metadata(&path) {
        Ok(_) => {}
        // None there, or a path through a file: no manifest (the caller
        // says what is wrong with the path).
        Err(e) if matches!(e.kind(), ErrorKind::NotFound | ErrorKind::NotADirectory) => {
            return Ok(None);
        }
        // A directory that cannot be looked into is not one without a
        // manifest.
        Err(e) if crate::error::path_at_fault(e.kind()) => {
            return Err(StudyError::Input(format!(
                "{}: cannot be read ({e}); give a directory you can read",
                path.display()
            )));
        }
        Err(e) => return Err(io(&path)(e)),
    }
    let mut text = String::new();
    let read = open_regular(&path)?.take(MAX_MANIFEST_BYTES + 1).read_to_string(&mut text);
    match read {
        // Bytes that are not text: not a manifest capsim wrote.
        Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
            return Err(StudyError::Input(format!(
                "{}: not a capsim manifest (not UTF-8 text); remove it, or give the directory a sweep wrote",
                path.display()
            )));
        }
        r => r.map_err(io(&path))?,
    };
    if text.len() as u64 > MAX_MANIFEST_BYTES {
        return Err(StudyError::Input(format!(
            "{}: larger than {} MiB, not a capsim manifest",
            path.display(),
            MAX_MANIFEST_BYTES >> 20
        )));
    }
    let m: Manifest = serde_json::from_str(&text).map_err(|e| {
        StudyError::Input(format!("{}: not a capsim manifest: {e}", path.display()))
    })?;
    // Its grid is made from these before any point is read: a count no sweep
    // can have (edited by hand) panicked or aborted allocating it.
    use crate::analysis::sweep::{MAX_MAP_POINTS, MAX_STEPS};
    let counts = [("steps", Some(m.steps)), ("steps2", m.steps2)];
    for (key, n) in counts.iter().filter_map(|(k, n)| n.map(|n| (k, n))) {
        if !(1..=MAX_STEPS).contains(&n) {
            return Err(StudyError::Input(format!(
                "{}: `{key}` = {n}, which no sweep has (1 to {MAX_STEPS}): the file was changed by hand; remove {} and run the sweep again",
                path.display(),
                dir.display()
            )));
        }
    }
    let points = m.steps.saturating_mul(m.steps2.unwrap_or(1));
    if points > MAX_MAP_POINTS {
        return Err(StudyError::Input(format!(
            "{}: {points} points, more than a map has ({MAX_MAP_POINTS}): the file was changed by hand; remove {} and run the sweep again",
            path.display(),
            dir.display()
        )));
    }
    if let Some(why) = m.invalid() {
        return Err(StudyError::Input(format!(
            "{}: {why}: the file was changed by hand; remove {} and run the sweep again",
            path.display(),
            dir.display()
        )));
    }
    Ok(Some(m))
}

/// What `merge_shards` joined.
#[derive(Debug, Clone)]
pub struct Merged {
    /// Shards joined.
    pub shards: usize,
    /// Points in the result.
    pub points: usize,
    /// Points of the full sweep missing from the result (`--allow-gaps`).
    pub missing: usize,
}

/// The manifests of `dirs`, checked to be distinct shards of one sweep.
fn shard_manifests(dirs: &[PathBuf]) -> Result<Vec<(PathBuf, Manifest)>, StudyError> {
    let input = |m: String| StudyError::Input(format!("sweep merge: {m}"));
    let mut manifests: Vec<(PathBuf, Manifest)> = vec![];
    for d in dirs {
        let m = read_manifest(d)?.ok_or_else(|| {
            input(format!("{}: no manifest.json (not a shard written by this capsim)", d.display()))
        })?;
        let ([i, n], [from, to]) = (m.shard, m.points);
        if from > to {
            return Err(input(format!(
                "{}: its manifest.json says points {from}..{to}, which no sweep writes (the first \
                 at most the last); the manifest was changed: run that shard again",
                d.display()
            )));
        }
        if i >= n {
            return Err(input(format!(
                "{}: its manifest.json says shard {i}/{n}, which no sweep writes (shard i/N has \
                 0 <= i < N); the manifest was changed: run that shard again",
                d.display()
            )));
        }
        // The shard's points are the ones `--shard i/N` gives.
        let total = m.steps * m.steps2.unwrap_or(1);
        let holds = match crate::analysis::sweep::shard_range(i, n, total) {
            Some(r) if (r.start, r.end) == (from, to) => None,
            Some(r) => Some(format!("that shard holds points {}..{}", r.start, r.end)),
            None => Some(format!("a sweep of {total} points has no {n} shards")),
        };
        if let Some(holds) = holds {
            return Err(input(format!(
                "{}: its manifest.json says shard {i}/{n} of {total} points holds points \
                 {from}..{to}, but {holds}; the manifest was changed: run that shard again",
                d.display()
            )));
        }
        if let Some((d0, m0)) = manifests.first()
            && let Some(why) = m0.mismatch(&m, false)
        {
            return Err(input(format!(
                "{} and {} are not shards of one sweep ({why})",
                d0.display(),
                d.display()
            )));
        }
        if let Some((dj, _)) = manifests.iter().find(|(_, mj)| mj.shard == m.shard) {
            return Err(input(format!(
                "{} and {} are both shard {}/{}",
                dj.display(),
                d.display(),
                m.shard[0],
                m.shard[1]
            )));
        }
        manifests.push((d.clone(), m));
    }
    Ok(manifests)
}

/// Join shard directories of one sweep: every shard must carry a manifest of
/// the same sweep, each shard 0..N exactly once and complete, unless
/// `allow_gaps`. Returns the merged manifest and its points, checked in a
/// first pass that keeps only their indices, to be read again in index
/// order with [`CheckedPoints::stream`] (the caller renders them into
/// `out`; nothing is written here). `None` when `cancel` is set before the
/// next shard is read (a signal: reading thousands of shards takes a while).
pub fn merge_shards(
    dirs: &[PathBuf],
    out: &Path,
    allow_gaps: bool,
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Option<(Manifest, CheckedPoints, Merged)>, StudyError> {
    let input = |m: String| StudyError::Input(format!("sweep merge: {m}"));
    if dirs.is_empty() {
        return Err(input("give the shard directories".into()));
    }
    if out.exists() && !out.is_dir() {
        return Err(input(format!("--out {}: is a file; give a directory", out.display())));
    }
    // The merge replaces --out whole: not one of the shards it reads.
    if let Ok(o) = fs::canonicalize(out)
        && let Some(d) = dirs.iter().find(|d| fs::canonicalize(d).is_ok_and(|d| d == o))
    {
        return Err(input(format!(
            "--out {}: is the shard {} it reads, which the merge would replace; give another --out",
            out.display(),
            d.display()
        )));
    }
    let manifests = shard_manifests(dirs)?;
    let m0 = manifests[0].1.clone();
    let n = m0.shard[1];
    let missing: Vec<String> = (0..n)
        .filter(|i| !manifests.iter().any(|(_, m)| m.shard[0] == *i))
        .map(|i| format!("{i}/{n}"))
        .collect();
    let incomplete: Vec<String> = manifests
        .iter()
        .filter(|(_, m)| !m.complete)
        .map(|(d, m)| {
            format!("{} ({} of {} points)", d.display(), m.done, m.points[1] - m.points[0])
        })
        .collect();
    if !allow_gaps && !missing.is_empty() {
        return Err(input(format!(
            "missing shard(s) {} (or pass --allow-gaps)",
            missing.join(", ")
        )));
    }
    if !allow_gaps && !incomplete.is_empty() {
        return Err(input(format!(
            "incomplete shard(s): {} (finish them with --resume, or pass --allow-gaps)",
            incomplete.join(", ")
        )));
    }
    let mut shards: Vec<CheckedPoints> = vec![];
    for (d, m) in &manifests {
        if cancel.load(std::sync::atomic::Ordering::Relaxed) {
            return Ok(None);
        }
        let mut s = scan(d, m)?;
        if s.indices.len() != m.done {
            return Err(input(format!(
                "{}: manifest.json says {} points are done, sweep.csv holds {}: the shard was changed or cut short; run it again with --resume",
                d.display(),
                m.done,
                s.indices.len()
            )));
        }
        if let Some(e) = s.wrong.take() {
            return Err(e);
        }
        if let Some(i) = s.indices.iter().find(|&&i| i < m.points[0] || i >= m.points[1]) {
            return Err(input(format!(
                "{}: point {i} is outside its shard's {}..{}",
                d.display(),
                m.points[0],
                m.points[1]
            )));
        }
        shards.push(CheckedPoints::of_scan(d, m, s));
    }
    let mut all: Vec<usize> = shards.iter().flat_map(|s| s.indices().iter().copied()).collect();
    all.sort_unstable();
    if let Some(w) = all.windows(2).find(|w| w[0] == w[1]) {
        return Err(input(format!("index {} appears twice", w[0])));
    }
    drop(all);
    // Shard after shard by their first index: in index order, as the shards
    // cover disjoint ranges. Manifests edited so that their points
    // interleave are joined in memory, as before streaming.
    shards.sort_by_key(|s| s.indices().first().copied());
    let mut points = shards.into_iter().fold(CheckedPoints::default(), CheckedPoints::then);
    if !points.strictly_ascending() {
        points = points.into_memory()?;
    }
    let total = m0.steps * m0.steps2.unwrap_or(1);
    let merged = Manifest {
        shard: [0, 1],
        points: [0, total],
        done: points.len(),
        complete: points.len() == total,
        ..m0.clone()
    };
    let summary =
        Merged { shards: manifests.len(), points: points.len(), missing: total - points.len() };
    Ok(Some((merged, points, summary)))
}
