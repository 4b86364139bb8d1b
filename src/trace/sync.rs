//! Whether outputs are forced to disk before they are committed.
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

use std::fs::File;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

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
