//! Whether outputs are forced to disk before they are committed, and how.
//!
//! By default every file capsim commits is synced first (`fdatasync`), so
//! that a power loss or an operating-system crash after the commit cannot
//! leave a renamed-into-place file empty or short, nor earlier results
//! replaced by such a file. `capsim --no-fsync` turns that off for the
//! process: the commit stays atomic against a failed, killed or concurrent
//! run (a rename), and the kernel writes the files back in its own time
//! (seconds). On a disk the syncs are the largest cost of a short run:
//! `capsim bench run` measures both. One process-wide setting, like a
//! umask: it is I/O policy, not part of any result.
//!
//! A set of files committed together (`csv::write_files`: plot's figures,
//! the reports) is synced as one ([`all`]): the write-back of every file is
//! started before any is waited for, so that ext4 can commit them in one
//! journal transaction rather than one each.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::error::OutputError;

static OFF: AtomicBool = AtomicBool::new(false);
static SYNCED: AtomicU64 = AtomicU64::new(0);

/// Sync outputs before committing them (`true`, the default) or not.
pub fn set(on: bool) {
    OFF.store(!on, Ordering::Relaxed);
}

/// Whether outputs are synced.
pub fn on() -> bool {
    !OFF.load(Ordering::Relaxed)
}

/// `f`'s data to disk, unless syncs are off.
pub fn data(f: &File) -> std::io::Result<()> {
    if !on() {
        return Ok(());
    }
    f.sync_data()?;
    SYNCED.fetch_add(1, Ordering::Relaxed);
    Ok(())
}

/// Files synced by this process so far (`capsim run --timings` says it).
pub fn count() -> u64 {
    SYNCED.load(Ordering::Relaxed)
}

/// A file written in full and not yet synced: [`all`] syncs it with the
/// others of its set. Dropped unsynced, it is only closed.
#[must_use = "a written file is synced by `sync::all` before it is committed"]
#[derive(Debug)]
pub struct Unsynced {
    /// As the errors name it.
    pub path: PathBuf,
    /// Open for writing, all of it written.
    pub file: File,
}

impl Unsynced {
    /// `file`, written in full, found at `path`.
    pub fn new(path: &Path, file: File) -> Unsynced {
        Unsynced { path: path.to_path_buf(), file }
    }
}

/// Sync `files` together, unless syncs are off: the write-back of all of
/// them is started first, then each is waited for. On ext4 the first wait
/// then likely commits the journal transaction that holds every file's new
/// blocks, and the others find it committed. Measured: six new files of
/// 60 kB on this machine's ext4 disk, 1.1 ms against 1.7-1.9 ms synced one
/// by one (a throwaway C program doing both in turn); `capsim man --out
/// DIR`, 15 pages, 6.7 against 11.4 ms, per-pair 0.589 (`python3
/// scripts/compare-run.py OLD NEW --pairs 60 --command man --dir /tmp/cmp`).
/// The first error, naming its file.
pub fn all(files: &[Unsynced]) -> Result<(), OutputError> {
    if !on() {
        return Ok(());
    }
    // (One file has nothing to overlap.)
    if files.len() > 1 {
        for f in files {
            start_writeback(&f.file, 0, 0);
        }
    }
    files.iter().try_for_each(|f| {
        data(&f.file).map_err(|source| OutputError::Io { path: f.path.clone(), source })
    })
}

/// Ask the kernel to start writing bytes `from..from + len` of `f` (`len`
/// 0: to the end) to disk without waiting (Linux's `sync_file_range`).
/// Advice: an error here changes nothing, the sync that follows reports
/// what matters.
#[cfg(target_os = "linux")]
pub fn start_writeback(f: &File, from: u64, len: u64) {
    use std::os::fd::AsRawFd;
    let (Ok(from), Ok(len)) = (i64::try_from(from), i64::try_from(len)) else {
        return;
    };
    // SAFETY: a system call on a descriptor that `f` keeps open for the call;
    // it reads and writes no memory of this process.
    unsafe {
        libc::sync_file_range(f.as_raw_fd(), from, len, libc::SYNC_FILE_RANGE_WRITE);
    }
}

#[cfg(not(target_os = "linux"))]
pub fn start_writeback(_: &File, _: u64, _: u64) {}

#[cfg(test)]
mod tests {
    use super::*;

    /// A set is synced file by file after its write-back was started: two
    /// new files sync; a file that cannot be synced (Linux's /dev/null
    /// refuses `fdatasync`) fails the set with its own path.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_set_is_synced_and_its_first_failure_names_the_file() {
        use std::io::Write;
        let dir = std::env::temp_dir().join(format!("capsim-sync-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = |name: &str| {
            let path = dir.join(name);
            let mut f = File::create(&path).unwrap();
            f.write_all(b"1,2,3\n").unwrap();
            Unsynced::new(&path, f)
        };
        let before = count();
        all(&[file("a"), file("b")]).unwrap();
        let null = Path::new("/dev/null");
        let opened = std::fs::OpenOptions::new().write(true).open(null).unwrap();
        match all(&[file("c"), Unsynced::new(null, opened), file("d")]) {
            Err(OutputError::Io { path, source }) => {
                assert_eq!(path, null);
                assert_eq!(source.raw_os_error(), Some(libc::EINVAL), "{source}");
            }
            other => panic!("expected /dev/null's error, got {other:?}"),
        }
        // a and b at least (other tests sync files meanwhile).
        let synced = count() - before;
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(synced >= 2, "{synced}");
    }
}
