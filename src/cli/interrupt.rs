//! SIGINT, SIGTERM and SIGHUP during a run: the run's private temporary
//! files are removed and the process exits 130 (SIGINT), 143 (SIGTERM) or
//! 129 (SIGHUP: the terminal closed), so an
//! interrupted run leaves the previous complete output as it was. While
//! results are being moved into place the handler waits for the move to end.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, Once};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// A path to remove on a signal, by what it is: told, not guessed from its
/// name (a parent directory the run made, `scratch.tmp`, is not a private
/// tree to remove whole).
pub enum Cleanup {
    /// A run's private directory, removed with its contents.
    Tree(PathBuf),
    /// A lock file.
    File(PathBuf),
    /// A directory the command made, removed only if it is empty.
    EmptyDir(PathBuf),
}

/// The child process running now (`bench run`'s timed runs), 0 when none:
/// stopped and reaped by the handler before it removes anything (its
/// `capsim run` made its `--out` again inside the scratch tree just removed).
static CHILD: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

/// Note the child process now running (`Some(pid)`), or that none is.
pub fn child(pid: Option<u32>) {
    CHILD.store(pid.unwrap_or(0), Ordering::SeqCst);
}

/// Stop the child process noted by [`child`], if any, and wait (at most a
/// second) until it has ended: its own handler removes what it made.
fn stop_child() {
    let pid = CHILD.load(Ordering::SeqCst);
    #[cfg(unix)]
    if let Ok(pid) = i32::try_from(pid)
        && pid > 0
    {
        // SAFETY: plain system calls on a child of this process; waitpid
        // with WNOHANG does not block, and a child the main thread reaped
        // first gives -1 (ECHILD), which ends the wait.
        unsafe { libc::kill(pid, libc::SIGTERM) };
        for _ in 0..1000 {
            if unsafe { libc::waitpid(pid, std::ptr::null_mut(), libc::WNOHANG) } != 0 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }
    #[cfg(not(unix))]
    let _ = pid;
}

/// Temporary paths to remove on a signal, in order.
static CLEANUP: Mutex<Vec<Cleanup>> = Mutex::new(Vec::new());
static INSTALL: Once = Once::new();
/// Set when a signal arrived: the handler thread owns the process's exit.
static SIGNALLED: AtomicBool = AtomicBool::new(false);
/// Set once a command without a run directory has written its results
/// (under [`hold`]): a signal after that says they are complete.
static WRITTEN: AtomicBool = AtomicBool::new(false);

/// Set by a command without a run directory that writes all its files in
/// one phase at the end (`validate`): until then an interrupt has written
/// nothing.
static AT_ONCE: AtomicBool = AtomicBool::new(false);

/// The results are written: a signal from now on does not say "nothing
/// written".
pub fn mark_written() {
    WRITTEN.store(true, Ordering::SeqCst);
}

/// This command writes its files in one phase at the end (see [`AT_ONCE`]).
pub fn writes_at_once() {
    AT_ONCE.store(true, Ordering::SeqCst);
}

/// Forget registered paths (their owner removed them, or they are kept):
/// a later signal must not remove what is by then another's (a lock file
/// another process holds).
pub fn forget(done: impl Fn(&Cleanup) -> bool) {
    hold().retain(|c| !done(c));
}

/// If a signal arrived, wait for the handler to end the process (so that its
/// exit code, 130 or 143, is the one the process returns, not the error a
/// half-removed run directory makes on the main thread).
pub fn defer_to_handler() {
    if SIGNALLED.load(Ordering::SeqCst) {
        loop {
            std::thread::park();
        }
    }
}

/// SIGINT, SIGTERM and SIGHUP, but those this process was started with
/// ignored: `nohup` ignores SIGHUP so that a run outlives its terminal, and
/// a shell starts a background job (`cmd &` in a script) with SIGINT
/// ignored. Caught, they would stop what the user asked to survive them.
pub fn caught() -> Vec<i32> {
    [SIGINT, SIGTERM, SIGHUP].into_iter().filter(|&s| !ignored(s)).collect()
}

/// Whether `sig`'s disposition is to be ignored.
#[cfg(unix)]
fn ignored(sig: i32) -> bool {
    // SAFETY: a query (no new action); `old` is written by the call.
    let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
    let queried = unsafe { libc::sigaction(sig, std::ptr::null(), &mut old) } == 0;
    queried && old.sa_sigaction == libc::SIG_IGN
}

#[cfg(not(unix))]
fn ignored(_: i32) -> bool {
    false
}

/// Start the handler thread (once per process).
pub fn install() {
    INSTALL.call_once(|| {
        let Ok(mut signals) = signal_hook::iterator::Signals::new(caught()) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                SIGNALLED.store(true, Ordering::SeqCst);
                stop_child();
                let paths = CLEANUP.lock().unwrap_or_else(|e| e.into_inner());
                // Trees and files first, then the directories, deepest first
                // as registered: a directory still holding the lock file
                // (registered after it) was not removed.
                let mut order: Vec<&Cleanup> = paths.iter().collect();
                order.sort_by_key(|c| matches!(c, Cleanup::EmptyDir(_)));
                for c in order {
                    match c {
                        // The main thread may still add a file while the
                        // tree is removed (it cannot make the directory
                        // again once it is gone): retry until it is.
                        Cleanup::Tree(p) => {
                            for _ in 0..1000 {
                                if std::fs::remove_dir_all(p).is_ok() || !p.exists() {
                                    break;
                                }
                                std::thread::sleep(std::time::Duration::from_millis(1));
                            }
                        }
                        Cleanup::File(p) => {
                            let _ = std::fs::remove_file(p);
                        }
                        Cleanup::EmptyDir(p) => {
                            let _ = std::fs::remove_dir(p);
                        }
                    }
                }
                // A run directory (a private tree) or a command that writes
                // all its files at once (`validate`) has written nothing yet;
                // the others (plot, track, …) write each file whole as they
                // go.
                let unit = AT_ONCE.load(Ordering::SeqCst)
                    || paths.iter().any(|c| matches!(c, Cleanup::Tree(_)));
                if WRITTEN.load(Ordering::SeqCst) {
                    errln!("interrupted after the results were written: they are complete");
                } else if unit {
                    errln!("interrupted: nothing written; earlier results are unchanged");
                } else {
                    errln!(
                        "interrupted: stopped before the end; any file it had written is complete"
                    );
                }
                std::process::exit(super::error::exit_interrupted(sig).into());
            }
        });
    });
}

/// Hold off signals (while a run's private files are made and registered,
/// and while results are moved into place); the guard is the list of paths a
/// signal removes.
pub fn hold() -> MutexGuard<'static, Vec<Cleanup>> {
    CLEANUP.lock().unwrap_or_else(|e| e.into_inner())
}
