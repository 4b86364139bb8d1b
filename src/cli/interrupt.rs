//! SIGINT, SIGTERM and SIGHUP during a run: the run's private temporary
//! files are removed and the process exits 130 (SIGINT), 143 (SIGTERM) or
//! 129 (SIGHUP: the terminal closed), so an
//! interrupted run leaves the previous complete output as it was. While
//! results are being moved into place the handler waits for the move to end.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, Once};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// Temporary paths to remove on a signal.
static CLEANUP: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static INSTALL: Once = Once::new();
/// Set when a signal arrived: the handler thread owns the process's exit.
static SIGNALLED: AtomicBool = AtomicBool::new(false);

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

/// Start the handler thread (once per process).
pub fn install() {
    INSTALL.call_once(|| {
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                SIGNALLED.store(true, Ordering::SeqCst);
                let paths = CLEANUP.lock().unwrap_or_else(|e| e.into_inner());
                for p in paths.iter() {
                    // A private directory goes whole; a lock file alone; a
                    // directory the run made only if nothing else is in it.
                    if p.is_dir() && p.extension().is_some_and(|e| e == "tmp") {
                        // The main thread may still add a file while the
                        // tree is removed (it cannot make the directory
                        // again once it is gone): retry until it is.
                        for _ in 0..1000 {
                            if std::fs::remove_dir_all(p).is_ok() || !p.exists() {
                                break;
                            }
                            std::thread::sleep(std::time::Duration::from_millis(1));
                        }
                    } else if p.is_dir() {
                        let _ = std::fs::remove_dir(p);
                    } else {
                        let _ = std::fs::remove_file(p);
                    }
                }
                if paths.is_empty() {
                    // A command without a run directory (plot, validate, …):
                    // its files are written whole, each, under `hold`.
                    eprintln!(
                        "interrupted: stopped before the end; any file it had written is complete"
                    );
                } else {
                    eprintln!("interrupted: nothing written; earlier results are unchanged");
                }
                std::process::exit(128 + sig);
            }
        });
    });
}

/// Hold off signals (while a run's private files are made and registered,
/// and while results are moved into place); the guard is the list of paths a
/// signal removes: a `*.tmp` directory with its contents, a file, or an
/// empty directory.
pub fn hold() -> MutexGuard<'static, Vec<PathBuf>> {
    CLEANUP.lock().unwrap_or_else(|e| e.into_inner())
}
