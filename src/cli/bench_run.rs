//! `capsim bench run`: the whole `capsim run` process (start, scene, solve,
//! trace.csv and summary.json written and synced, commit) against the solve
//! inside it, measured in alternation so both see the same machine load.

use std::fmt::Write;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use super::CliError;
use capsim::error::OutputError;

const SCENE: &str = "paper-fig6-rho0.9";
/// The same problem as `capsim bench ode`.
const SETS: [&str; 2] = ["ode.rtol=1e-10", "run.duration_periods=100"];

/// Median of `v` (seconds), sorted in place.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `cmd` (of the binary `exe`, doing `what`) run to its end, timed (s).
fn timed(exe: &Path, mut cmd: Command, what: &str) -> Result<f64, CliError> {
    let io = |source| OutputError::Io { path: exe.into(), source };
    let t = Instant::now();
    // (`status()` is this spawn and wait; the child is noted for a signal.)
    let mut child = cmd.spawn().map_err(io)?;
    super::interrupt::child(Some(child.id()));
    let status = child.wait();
    let dt = t.elapsed().as_secs_f64();
    super::interrupt::child(None);
    let status = status.map_err(io)?;
    if !status.success() {
        return Err(CliError::Failed(format!("`{} {what}` failed: {status}", exe.display())));
    }
    Ok(dt)
}

/// One `capsim run` of the benchmark problem into `out`, timed (s); with
/// `fsync` false, `--no-fsync`.
fn one_process(exe: &Path, out: &Path, fsync: bool) -> Result<f64, CliError> {
    let mut cmd = Command::new(exe);
    if !fsync {
        cmd.arg("--no-fsync");
    }
    cmd.args(["run", SCENE, "-q", "--out"]).arg(out);
    for s in SETS {
        cmd.args(["--set", s]);
    }
    timed(exe, cmd, &format!("run {SCENE}"))
}

/// One `capsim --version` process, timed (s): what starting and ending this
/// binary costs before any work.
fn start_only(exe: &Path) -> Result<f64, CliError> {
    let mut cmd = Command::new(exe);
    cmd.arg("--version").stdout(std::process::Stdio::null());
    timed(exe, cmd, "--version")
}

/// The scratch directories (`.bench.PID.N.run`) of `bench run`s that were
/// killed (SIGKILL: no handler ran), removed: their process is gone.
fn remove_stale_scratch(tmp: &Path) {
    let Ok(entries) = std::fs::read_dir(tmp) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = name.strip_prefix(".bench.").and_then(|r| r.strip_suffix(".run"));
        let Some(pid) = pid.and_then(|r| r.split('.').next()) else { continue };
        let gone = pid.bytes().all(|b| b.is_ascii_digit())
            && Path::new("/proc/self").exists()
            && !Path::new("/proc").join(pid).exists();
        if gone && e.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// `repeats` rounds, each a whole process into a new directory, one
/// replacing the previous results, one into a new directory with
/// `--no-fsync`, the binary's start alone, then the solve with the trace
/// sampled, then the solve alone; medians and their ratios.
pub fn process_vs_solve(repeats: usize) -> Result<String, CliError> {
    let exe = std::env::current_exe()
        .map_err(|source| OutputError::Io { path: "capsim".into(), source })?;
    let sets: Vec<String> = SETS.iter().map(|s| s.to_string()).collect();
    let model = capsim::scene::load(SCENE, &sets)?;
    let tmp = std::env::temp_dir();
    remove_stale_scratch(&tmp);
    let scratch = capsim::trace::csv::private_sibling(&tmp.join("bench"), "run");
    // `create_dir`, not `_all`: a TMPDIR that is missing is refused, not made.
    std::fs::create_dir(&scratch).map_err(|e| {
        CliError::usage(format!(
            "bench run writes its runs under the temporary directory {} (TMPDIR), and cannot write there ({e}); set TMPDIR to a directory you can write to",
            tmp.display()
        ))
    })?;
    // Its 100–200 MB of runs go with a signal too (they stayed in TMPDIR).
    super::interrupt::install();
    super::interrupt::hold().push(super::interrupt::Cleanup::Tree(scratch.clone()));
    let out = scratch.join("out");
    let none = capsim::ode::OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
    let solve = || capsim::ode::simulate(&model, model.duration_tau(), none, &mut |_| {});
    let sampled = || capsim::ode::run(&model);
    let sim = |e| CliError::Sim { context: format!("ode engine on scene `{SCENE}`"), source: e };
    // Warm-up: the binary in the page cache, the output directory made.
    // (An error here too goes past the scratch directory's removal below.)
    let warm = one_process(&exe, &out, true);
    let (mut p, mut r, mut s, mut a, mut v) = (vec![], vec![], vec![], vec![], vec![]);
    let mut n = vec![];
    let cpu0 = capsim::cpu_time::children_cpu_seconds();
    let mut start_cpu = 0.0;
    let result = warm.and_then(|_| {
        (0..repeats.max(1)).try_for_each(|i| {
            p.push(one_process(&exe, &scratch.join(format!("fresh-{i}")), true)?);
            r.push(one_process(&exe, &out, true)?);
            n.push(one_process(&exe, &scratch.join(format!("lazy-{i}")), false)?);
            // Its CPU time is kept out of the per-process mean below.
            let c0 = capsim::cpu_time::children_cpu_seconds();
            v.push(start_only(&exe)?);
            if let (Some(c0), Some(c1)) = (c0, capsim::cpu_time::children_cpu_seconds()) {
                start_cpu += c1 - c0;
            }
            let t = Instant::now();
            sampled().map_err(sim)?;
            s.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            solve().map_err(sim)?;
            a.push(t.elapsed().as_secs_f64());
            Ok::<(), CliError>(())
        })
    });
    let runs = (p.len() + r.len() + n.len()).max(1) as f64;
    let cpu = capsim::cpu_time::children_cpu_seconds()
        .zip(cpu0)
        .map(|(b, a0)| (b - a0 - start_cpu) / runs);
    let fs_kind = file_system(&scratch);
    {
        let mut held = super::interrupt::hold();
        let _ = std::fs::remove_dir_all(&scratch);
        held.retain(|c| !matches!(c, super::interrupt::Cleanup::Tree(p) if *p == scratch));
    }
    result?;
    let (p, r, s, a) = (median(&mut p), median(&mut r), median(&mut s), median(&mut a));
    let (v, n) = (median(&mut v), median(&mut n));
    let mut text = format!(
        "capsim run {SCENE} (100 periods, rtol 1e-10; trace.csv written and synced), medians of {} alternating rounds,\n  into {} ({}; TMPDIR chooses another place):\n",
        repeats.max(1),
        // An empty TMPDIR is the current directory.
        if tmp.as_os_str().is_empty() { ".".into() } else { tmp.display().to_string() },
        fs_kind
    );
    let _ = writeln!(text, "  whole process, into a new directory: {:.3} ms", p * 1e3);
    let _ = writeln!(
        text,
        "  whole process, replacing the previous results: {:.3} ms (+ removing the old 2.2 MB trace: the file system's cost)",
        r * 1e3
    );
    let _ = writeln!(
        text,
        "  whole process, into a new directory, `--no-fsync` (nothing forced to disk): {:.3} ms",
        n * 1e3
    );
    if let Some(cpu) = cpu {
        // However well the threads overlap, the processors bound the wall.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let _ = writeln!(
            text,
            "    (CPU per process, mean: {:.1} ms; on {cores} processor{}, no less than {:.2} ms of wall time, {:.2}× the sampled solve below)",
            cpu * 1e3,
            if cores == 1 { "" } else { "s" },
            cpu / cores as f64 * 1e3,
            cpu / cores as f64 / s
        );
    }
    let _ = writeln!(
        text,
        "  the solve with the trace sampled (no I/O): {:.3} ms; process / solve = {:.2} ({:.2} with `--no-fsync`)",
        s * 1e3,
        p / s,
        n / s
    );
    let _ = writeln!(
        text,
        "  the solve alone (final state only): {:.3} ms; process / solve = {:.2}",
        a * 1e3,
        p / a
    );
    let _ = writeln!(
        text,
        "  starting and ending the binary alone (`capsim --version`): {:.3} ms; the rest of the process / the sampled solve = {:.2}",
        v * 1e3,
        (p - v) / s
    );
    // What no faster code inside the process can go below: the binary's
    // start, the solve itself and the wait for the disk (the `--no-fsync`
    // difference) follow one another.
    let least = v + s + (p - n).max(0.0);
    let _ = writeln!(
        text,
        "  start + sampled solve + the syncs' wait (whole - `--no-fsync`): {:.3} ms, {:.2}× the sampled solve: {}",
        least * 1e3,
        least / s,
        if least <= p {
            "the least a synced run takes here"
        } else {
            "more than the whole process measured, so no bound from this run (the machine's load moved between the measures)"
        }
    );
    Ok(text)
}

/// What kind of file system `dir` is on, for the reader of the figures: on
/// a disk (ext4, xfs) the syncs that make a commit durable wait for the
/// device, ~0.7 ms here, that a memory file system (tmpfs) does not have.
#[cfg(target_os = "linux")]
fn file_system(dir: &Path) -> String {
    use std::os::unix::ffi::OsStrExt;
    let Ok(path) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else {
        return "file system unknown".into();
    };
    // SAFETY: `statfs` writes only into the zeroed struct it is given and
    // reads the NUL-terminated path, both alive for the call.
    let mut st: libc::statfs = unsafe { std::mem::zeroed() };
    if unsafe { libc::statfs(path.as_ptr(), &mut st) } != 0 {
        return "file system unknown".into();
    }
    let known = [
        (libc::TMPFS_MAGIC, "tmpfs, in memory"),
        (libc::EXT4_SUPER_MAGIC, "ext4, on disk"),
        (libc::XFS_SUPER_MAGIC, "xfs, on disk"),
        (libc::BTRFS_SUPER_MAGIC, "btrfs, on disk"),
        (libc::NFS_SUPER_MAGIC, "nfs, over the network"),
        (libc::OVERLAYFS_SUPER_MAGIC, "overlayfs"),
    ];
    match known.iter().find(|(magic, _)| *magic == st.f_type) {
        Some((_, name)) => (*name).into(),
        None => format!("file system type {:#x}", st.f_type),
    }
}

#[cfg(not(target_os = "linux"))]
fn file_system(_: &Path) -> String {
    "file system unknown".into()
}
