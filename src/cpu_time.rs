//! CPU time of this process, its children and the calling thread: what
//! `capsim bench` and `capsim run --timings` report beside wall times (on a
//! shared machine the wall time says little).

/// CPU time (user + system) of this process so far, from /proc/self/stat
/// (Linux; USER_HZ = 100 ticks/s), or None elsewhere. On a shared machine
/// the wall time says little; CPU time / cores is what a quiet machine takes.
pub fn cpu_seconds() -> Option<f64> {
    stat_seconds(11)
}

/// CPU time (user + system) of this process's finished children so far
/// (10 ms ticks: only a sum over many runs means something), or None.
pub fn children_cpu_seconds() -> Option<f64> {
    stat_seconds(13)
}

/// CPU time of the calling thread so far (s; for `capsim run --timings`).
#[cfg(target_os = "linux")]
pub fn thread_cpu_s() -> Option<f64> {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: writes only the `timespec` it is given, which lives across the call.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0;
    ok.then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

#[cfg(not(target_os = "linux"))]
pub fn thread_cpu_s() -> Option<f64> {
    None
}

/// Two consecutive tick counts of /proc/self/stat, counted from the field
/// after the command name (11: utime, stime; 13: cutime, cstime), in s.
fn stat_seconds(first: usize) -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(first)?.parse::<f64>().ok()? + f.get(first + 1)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}
