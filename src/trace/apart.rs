//! Keeps trace.csv's writer thread off the processor the engine runs on.
//!
//! The kernel places a new thread, and may later move either thread, by
//! recent load rather than by what runs now: in about a quarter of
//! `capsim run`s on this 2-core machine the writer thread shared the
//! engine's processor for the whole run while the other one idled, and the
//! run took twice as long (the engine formatted ~70 of 102 batches itself).
//! So the writer thread checks, each batch, whether it is on the engine's
//! processor and if so steps off it: its affinity set once without that
//! processor (the kernel moves it at once), then given back whole, so
//! nothing stays pinned and the scheduler is free again. Linux only; a
//! no-op elsewhere or when the process may use one processor.

use std::sync::Arc;
use std::sync::atomic::{AtomicI32, Ordering};

/// Batches after a step-off before the next check: on a machine whose
/// processors are all busy the two threads may have to share one, and
/// stepping off at every batch would only add system calls.
const SETTLE: u32 = 8;

/// The processor the engine's thread last ran on, which it publishes for
/// the writer thread (−1: not known).
#[derive(Clone)]
pub struct EngineCpu(Arc<AtomicI32>);

impl Default for EngineCpu {
    /// Not known until [`EngineCpu::publish`].
    fn default() -> Self {
        EngineCpu(Arc::new(AtomicI32::new(-1)))
    }
}

impl EngineCpu {
    /// Note the processor the calling (engine's) thread runs on now.
    pub fn publish(&self) {
        self.0.store(current_cpu().unwrap_or(-1), Ordering::Relaxed);
    }

    fn get(&self) -> Option<i32> {
        Some(self.0.load(Ordering::Relaxed)).filter(|&c| c >= 0)
    }
}

/// The writer thread's side: when it may check again, and whether it may
/// step at all.
pub struct Apart {
    engine: EngineCpu,
    /// False once giving the affinity back failed: never step again.
    may_step: bool,
    wait: u32,
    /// How many times it stepped off (for `capsim run --timings`).
    pub moves: u32,
}

impl Apart {
    /// On the writer thread.
    pub fn new(engine: EngineCpu) -> Apart {
        Apart { engine, may_step: true, wait: 0, moves: 0 }
    }

    /// Called once a batch: step off the engine's processor if on it.
    pub fn check(&mut self) {
        if self.wait > 0 {
            self.wait -= 1;
            return;
        }
        let (Some(engine), Some(mine)) = (self.engine.get(), current_cpu()) else {
            return;
        };
        if self.may_step && engine == mine && self.step_off(mine).is_some() {
            self.moves += 1;
            self.wait = SETTLE;
        }
    }

    /// Off processor `cpu`: the one this thread ran on right after, or
    /// `None` if it could not move. The affinity is read just before, so
    /// that what it gives back is what the thread had (a `taskset` or a
    /// cpuset changed during the run included).
    #[cfg(target_os = "linux")]
    fn step_off(&mut self, cpu: i32) -> Option<i32> {
        let allowed = allowed_cpus().filter(|set| count(set) >= 2)?;
        let cpu = usize::try_from(cpu).ok().filter(|&c| c < libc::CPU_SETSIZE as usize)?;
        let mut without = allowed;
        // SAFETY: `cpu` is within the set's size (checked above), cleared
        // in a set this function owns.
        unsafe { libc::CPU_CLR(cpu, &mut without) };
        let size = std::mem::size_of::<libc::cpu_set_t>();
        // SAFETY: the calling thread's affinity (pid 0) set from sets that
        // live across the calls; the kernel only reads them.
        let moved = unsafe { libc::sched_setaffinity(0, size, &without) } == 0;
        // Read before the set is given back: the kernel cannot run this
        // thread on `cpu` until then.
        let now = current_cpu();
        // SAFETY: as above.
        let back = || unsafe { libc::sched_setaffinity(0, size, &allowed) } == 0;
        if !back() && !back() {
            // Left without a processor it had: never step again (the
            // kernel keeps what it could set; nothing else to do).
            self.may_step = false;
        }
        now.filter(|_| moved)
    }

    #[cfg(not(target_os = "linux"))]
    fn step_off(&mut self, _: i32) -> Option<i32> {
        None
    }
}

/// The processor the calling thread runs on.
#[cfg(target_os = "linux")]
fn current_cpu() -> Option<i32> {
    // SAFETY: no arguments; returns the processor number or −1.
    Some(unsafe { libc::sched_getcpu() }).filter(|&c| c >= 0)
}

#[cfg(not(target_os = "linux"))]
fn current_cpu() -> Option<i32> {
    None
}

/// The processors the calling thread may run on.
#[cfg(target_os = "linux")]
fn allowed_cpus() -> Option<libc::cpu_set_t> {
    // SAFETY: an all-zero cpu_set_t is the empty set; the kernel writes at
    // most `size` bytes into it.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        let ok = libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) == 0;
        ok.then_some(set)
    }
}

#[cfg(target_os = "linux")]
fn count(set: &libc::cpu_set_t) -> i32 {
    // SAFETY: reads the set it is given.
    unsafe { libc::CPU_COUNT(set) }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// On the engine's processor, the writer steps off it and its affinity
    /// is whole again after (nothing left pinned).
    #[test]
    fn a_thread_on_the_engines_processor_steps_off_and_is_not_left_pinned() {
        let Some(all) = allowed_cpus().filter(|s| count(s) >= 2) else {
            return; // one processor: nothing to step off to
        };
        let engine = EngineCpu::default();
        let e = engine.clone();
        std::thread::spawn(move || {
            let mut apart = Apart::new(e.clone());
            let here = current_cpu().unwrap();
            let there = apart.step_off(here).expect("moved");
            assert_ne!(there, here, "still on the processor it stepped off");
            let now = allowed_cpus().unwrap();
            // SAFETY: comparing two plain sets.
            assert!(unsafe { libc::CPU_EQUAL(&now, &all) }, "affinity not given back whole");
            // Through `check`, with the engine wherever this thread is now:
            // one move, then the checks wait for the thread to settle.
            // (Again if the thread moved between the two reads of its processor.)
            for _ in 0..100 {
                e.0.store(current_cpu().unwrap(), Ordering::Relaxed);
                apart.check();
                if apart.moves == 1 {
                    break;
                }
            }
            assert_eq!(apart.moves, 1);
            let now = allowed_cpus().unwrap();
            // SAFETY: comparing two plain sets.
            assert!(unsafe { libc::CPU_EQUAL(&now, &all) }, "affinity not given back whole");
            e.0.store(current_cpu().unwrap(), Ordering::Relaxed);
            apart.check();
            assert_eq!(apart.moves, 1);
        })
        .join()
        .unwrap();
    }

    /// Not on the engine's processor, or the engine's not known: no move.
    #[test]
    fn elsewhere_or_unknown_is_left_alone() {
        let engine = EngineCpu::default();
        let mut apart = Apart::new(engine.clone());
        apart.check();
        assert_eq!(apart.moves, 0);
        // A processor that is never this thread's (beyond any set).
        engine.0.store(libc::CPU_SETSIZE + 7, Ordering::Relaxed);
        apart.check();
        assert_eq!(apart.moves, 0);
    }
}
