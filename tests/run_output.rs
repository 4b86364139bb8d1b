//! A run's outputs are one unit: a failed, interrupted or concurrent run
//! leaves the previous complete output byte-identical and no temporary
//! files; summary.json records what produced it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn capsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().expect("capsim runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-unit-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every file below `dir` with its bytes, sorted.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// The same files with the same bytes (names first, for a readable failure).
fn assert_unchanged(now: &[(PathBuf, Vec<u8>)], before: &[(PathBuf, Vec<u8>)], what: &str) {
    let names = |v: &[(PathBuf, Vec<u8>)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(now), names(before), "{what}: files differ");
    assert!(now == before, "{what}: a file's bytes changed");
}

/// Wait (at most 20 s) until `ready`, then 50 ms more for the run to get going.
fn wait_until(what: &str, ready: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !ready() {
        assert!(t0.elapsed() < Duration::from_secs(20), "never saw {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(50));
}

fn first_run(out: &Path) {
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--engine",
        "both",
        "-q",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "run.duration_periods=2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn summary_json_records_what_produced_it() {
    let out = tmp("prov");
    first_run(&out);
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("ode/summary.json")).unwrap()).unwrap();
    let p = &s["provenance"];
    assert_eq!(p["capsim_version"], env!("CARGO_PKG_VERSION"));
    assert!(p["command_line"].as_array().unwrap().iter().any(|a| a == "run.duration_periods=2"));
    let r = &p["resolved"];
    assert_eq!(r["scene"], "paper-fig6-rho0.9");
    assert_eq!(r["params_dimensionless"]["rho"], 0.9);
    assert!(r["params_si"]["k_nm_per_rad"].as_f64().unwrap() > 0.0);
    assert_eq!(r["friction"]["kinetic_fwd"], 0.01);
    assert!(r["engine"]["dt_s"].is_number() && r["ode"]["rtol"].is_number());
}

/// A directory the user made inside `--out` under an engine's name (or a
/// file where report.html goes) is not an earlier output: the run refuses
/// before any work and removes nothing; a capsim output there is replaced.
#[test]
fn what_the_user_keeps_under_an_outputs_name_is_refused_not_replaced() {
    let out = tmp("theirs");
    std::fs::create_dir_all(out.join("ode")).unwrap();
    std::fs::write(out.join("ode/thesis.tex"), "mine").unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "paper-fig6-rho0.9", "-q", "--out", out.to_str().unwrap()];
        args.extend_from_slice(&["--set", "run.duration_periods=1"]);
        args.extend_from_slice(extra);
        capsim(&args)
    };
    let o = run(&[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("ode") && err.contains("thesis.tex") && err.contains("--out"), "{err}");
    assert_eq!(std::fs::read_to_string(out.join("ode/thesis.tex")).unwrap(), "mine");
    assert!(!out.join("ode/trace.csv").exists(), "no work was done");
    // A file where the directory goes, and a directory where report.html goes.
    std::fs::remove_dir_all(out.join("ode")).unwrap();
    std::fs::write(out.join("ode"), "mine").unwrap();
    assert_eq!(run(&[]).status.code(), Some(2));
    std::fs::remove_file(out.join("ode")).unwrap();
    std::fs::create_dir_all(out.join("report.html")).unwrap();
    assert_eq!(run(&["--html"]).status.code(), Some(2));
    std::fs::remove_dir(out.join("report.html")).unwrap();
    // capsim's own output of before is replaced, as always: a run's, the
    // figures `capsim plot` put beside it, what a killed write left.
    for _ in 0..2 {
        let o = run(&["--html"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(out.join("ode/trace.csv").exists() && out.join("report.html").is_file());
    let o = capsim(&["plot", "paper-fig6-rho0.9", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // What plot wrote there is what the run's check takes for capsim's.
    let mut names: Vec<String> = std::fs::read_dir(out.join("ode"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut ours = vec!["summary.json", "trace.csv"];
    ours.extend(capsim::report::figures::SCENE_FIGURES);
    ours.sort();
    assert_eq!(names, ours);
    std::fs::write(out.join("ode/.poincare.svg.99.0.partial"), "half").unwrap();
    let o = run(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("ode/poincare.svg").exists(), "replaced with the run's directory");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_failed_run_leaves_the_previous_output_byte_identical() {
    let out = tmp("failed");
    first_run(&out);
    let before = snapshot(&out);
    // Painlevé's paradox stops the ODE with an error after the run started.
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--engine",
        "both",
        "-q",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "params.lambda=0.01",
        "--set",
        "params.mu=2",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    assert_unchanged(&snapshot(&out), &before, "failed run");
}

#[test]
fn an_interrupted_run_leaves_the_previous_output_and_no_temporary_files() {
    let out = tmp("signal");
    first_run(&out);
    let before = snapshot(&out);
    for (signal, code) in [("TERM", 143), ("INT", 130), ("HUP", 129)] {
        let child = Command::new(env!("CARGO_BIN_EXE_capsim"))
            .args([
                "run",
                "paper-fig6-rho0.9",
                "--engine",
                "both",
                "-q",
                "--out",
                out.to_str().unwrap(),
                "--set",
                "run.duration_periods=400",
            ])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the run's private directory exists, then signal.
        wait_until("the run's private directory", || {
            std::fs::read_dir(&out)
                .unwrap()
                .any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp"))
        });
        let kill =
            Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status();
        assert!(kill.unwrap().success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{}", String::from_utf8_lossy(&o.stderr));
        assert_unchanged(&snapshot(&out), &before, &format!("SIG{signal}"));
    }
}

#[test]
fn a_second_run_into_a_busy_directory_is_refused() {
    let out = tmp("busy");
    first_run(&out);
    let mut long = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args([
            "run",
            "paper-fig6-rho0.9",
            "--engine",
            "rapier",
            "-q",
            "--out",
            out.to_str().unwrap(),
            "--set",
            "run.duration_periods=200",
        ])
        .spawn()
        .unwrap();
    wait_until("the lock", || out.join(".capsim.lock").exists());
    let o = capsim(&["run", "paper-fig6-rho0.9", "-q", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("another capsim run is writing here"), "{err}");
    assert!(long.wait().unwrap().success());
    // The long run committed both parts it had: rapier replaced, ode kept.
    assert!(out.join("rapier/trace.csv").is_file() && out.join("ode/trace.csv").is_file());
    assert!(!out.join(".capsim.lock").exists());
}

#[test]
fn messages_name_what_the_user_typed() {
    let dir = tmp("msgs");
    std::fs::create_dir_all(&dir).unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["run".into(), "paper-fig6-rho0.8".into()], "did you mean `paper-fig6-rho0.9`"),
        (vec!["run".into(), dir.to_string_lossy().to_string()], "is a directory"),
        (
            vec!["run".into(), "table1-si".into(), "--set".into(), "params.m_kg=1e-13".into()],
            "--set params.m_kg=1e-13: gives lambda",
        ),
        (
            vec![
                "run".into(),
                "table1-tracking".into(),
                "--set".into(),
                "control.t_s=[1,2,3,4,5,6,0.5]".into(),
            ],
            "s: the phase end times",
        ),
    ];
    for (args, needle) in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = capsim(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let dup = dir.join("dup.toml");
    std::fs::write(&dup, "name = \"a\"\nname = \"b\"\n").unwrap();
    let o = capsim(&["run", dup.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("duplicate key `name`"));
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, b"name = \"a\xff\"\n").unwrap();
    let o = capsim(&["run", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:1:") && err.contains("not UTF-8"), "{err}");
}

/// A run killed earlier under the process id this one gets (ids repeat in
/// containers and batch jobs) left its private directory behind: the next
/// run with that id removes it under the lock and goes on.
#[cfg(unix)]
#[test]
fn a_private_directory_left_under_the_same_process_id_does_not_block_a_run() {
    let out = tmp("stale-pid");
    std::fs::create_dir_all(&out).unwrap();
    // `exec` keeps the shell's process id, so the names are the run's own.
    let script = format!(
        "for n in 0 1 2 3; do mkdir -p '{0}/.run.'$$.$n.tmp/ode; done; exec '{1}' run \
         paper-fig6-rho0.9 -q --out '{0}' --set run.duration_periods=2",
        out.display(),
        env!("CARGO_BIN_EXE_capsim")
    );
    let o = Command::new("sh").args(["-c", &script]).output().expect("sh runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("ode/trace.csv").is_file());
    let _ = std::fs::remove_dir_all(&out);
}

/// Runs killed under other process ids (SIGKILL leaves no chance to clean)
/// left their private directories: the next run, holding the lock, removes
/// them all and leaves a file of the user's alone.
#[test]
fn private_directories_of_killed_runs_are_removed_by_the_next_run() {
    let out = tmp("stale-other-pids");
    for pid in [1, 99999, 4242] {
        std::fs::create_dir_all(out.join(format!(".run.{pid}.0.tmp/ode"))).unwrap();
    }
    std::fs::write(out.join(".run.notes.txt"), "mine").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig6-rho0.9", "-q", "--set", "run.duration_periods=2", "--out"])
        .arg(&out)
        .output()
        .expect("capsim runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, [".run.notes.txt", "ode"]);
    let _ = std::fs::remove_dir_all(&out);
}

/// `plot` has no run directory: an interrupt during its solve exits 130 or
/// 143 with a message, and the plots of an earlier call stay as they were.
#[cfg(unix)]
#[test]
fn an_interrupted_plot_exits_with_the_signals_code_and_keeps_earlier_plots() {
    let out = tmp("plot-signal");
    let plot = |periods: &str| {
        let args = ["plot", "paper-fig6-rho0.9", "--out", out.to_str().unwrap(), "--set"];
        let mut c = Command::new(env!("CARGO_BIN_EXE_capsim"));
        c.args(args).arg(format!("run.duration_periods={periods}"));
        c.args(["--set", "run.output_interval_s=1"]);
        c.stdout(Stdio::null()).stderr(Stdio::piped());
        c
    };
    let first = plot("2").output().unwrap();
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let before = snapshot(&out);
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let child = plot("100000").spawn().unwrap();
        // Long enough to be past the start and into the solve.
        std::thread::sleep(Duration::from_millis(300));
        let kill =
            Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status();
        assert!(kill.unwrap().success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert!(err.starts_with("interrupted"), "{err}");
        assert_unchanged(&snapshot(&out), &before, &format!("SIG{signal}"));
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `plot`, `track` and `validate` add files to a directory without a run
/// directory of their own: while a run holds the directory's lock (its
/// commit would move `ode/` away under their writes) they are refused as
/// busy and write nothing; once it is free they take the lock themselves
/// and leave no lock file.
#[test]
fn commands_that_add_files_are_refused_while_a_run_writes_and_leave_no_lock() {
    let out = tmp("plot-lock");
    first_run(&out);
    let before = snapshot(&out);
    let o = out.to_str().unwrap();
    let lock = std::fs::File::create(out.join(".capsim.lock")).unwrap();
    lock.try_lock().unwrap();
    let plot = ["plot", "paper-fig6-rho0.9", "--out", o, "--set", "run.duration_periods=2"];
    let track = ["track", "table1-tracking", "--out", o];
    let validate = ["validate", "paper-fig6-rho0.9", "--out", o];
    for args in [&plot[..], &track, &validate] {
        let r = capsim(args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("another capsim run is writing here"), "{args:?}: {err}");
        assert!(err.contains(o), "{args:?}: {err}");
        // A bad number is the user's to fix first: it is checked before the lock.
        let bad: Vec<&str> = args.iter().copied().chain(["--set", "params.mu=-1"]).collect();
        let r = capsim(&bad);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{bad:?}: {err}");
        assert!(err.contains("params.mu=-1: -1 must be >= 0"), "{bad:?}: {err}");
        assert!(!err.contains("another capsim run"), "{bad:?}: {err}");
    }
    drop(lock);
    std::fs::remove_file(out.join(".capsim.lock")).unwrap();
    assert_unchanged(&snapshot(&out), &before, "refused while locked");
    let r = capsim(&plot);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.join("ode/trace.csv").is_file() && out.join("ode/phase_pendulum.svg").is_file());
    assert!(!out.join(".capsim.lock").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A path that is not UTF-8 is a valid --out on Unix: the run writes there
/// (summary.json records it as near as a string can) instead of panicking.
#[cfg(unix)]
#[test]
fn an_output_path_that_is_not_utf8_is_written_to() {
    use std::os::unix::ffi::OsStrExt;
    let base = tmp("not-utf8");
    std::fs::create_dir_all(&base).unwrap();
    let out = base.join(std::ffi::OsStr::from_bytes(b"q\xfe"));
    let r = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig6-rho0.9", "-q", "--set", "run.duration_periods=2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(0), "{err}");
    assert!(out.join("ode/trace.csv").is_file() && out.join("ode/summary.json").is_file());
    let names: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["ode"], "nothing but the results");
    let _ = std::fs::remove_dir_all(&base);
}

/// plot, track and validate make their --out only to write into it: bad
/// input found by the study, or a failed computation, leaves no empty
/// directory behind (an existing one stays).
#[test]
fn a_refused_or_failed_plot_leaves_no_directory_it_made() {
    let base = tmp("plot-made");
    std::fs::create_dir_all(&base).unwrap();
    let out = base.join("new");
    let o = out.to_str().unwrap();
    let short = ["--set", "run.duration_periods=2"];
    for (extra, code) in [(&["--transient", "5"][..], 2), (&["--set", "ode.atol=1e-300"][..], 1)] {
        let args: Vec<&str> = ["plot", "paper-fig3", "--out", o]
            .into_iter()
            .chain(short)
            .chain(extra.iter().copied())
            .collect();
        let r = capsim(&args);
        assert_eq!(r.status.code(), Some(code), "{args:?}: {}", String::from_utf8_lossy(&r.stderr));
        assert!(!out.exists(), "{args:?} left {o}");
    }
    std::fs::create_dir_all(&out).unwrap();
    let r = capsim(&["plot", "paper-fig3", "--out", o, "--set", "ode.atol=1e-300"]);
    assert_eq!(r.status.code(), Some(1));
    assert!(out.is_dir(), "the user's directory was removed");
    let _ = std::fs::remove_dir_all(&base);
}

/// An interrupted run removes the directories it made for `--out` only if
/// they are empty, whatever their names: ones called `*.tmp` (like a run's
/// private directory) that another job wrote into meanwhile keep that
/// job's files (they were removed whole).
#[test]
fn an_interrupted_run_keeps_what_others_put_in_the_directories_it_made() {
    let base = tmp("signal-made");
    let made = base.join("jobs.tmp");
    let out = made.join("scratch.tmp");
    let child = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig6-rho0.9", "--engine", "both", "-q", "--out"])
        .arg(&out)
        .args(["--set", "run.duration_periods=400"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_until("the run's private directory", || {
        std::fs::read_dir(&out).is_ok_and(|mut d| {
            d.any(|e| e.unwrap().file_name().to_string_lossy().starts_with(".run."))
        })
    });
    for dir in [&made, &out] {
        std::fs::write(dir.join("other-job.csv"), "value\n").unwrap();
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    assert!(kill.unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", String::from_utf8_lossy(&o.stderr));
    for dir in [&made, &out] {
        let kept = std::fs::read_to_string(dir.join("other-job.csv"));
        assert_eq!(kept.ok().as_deref(), Some("value\n"), "{}", dir.display());
    }
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, ["other-job.csv"], "the run's own files are removed");
    std::fs::remove_dir_all(&base).unwrap();
}

/// An interrupted `validate --all` leaves the earlier results as they were:
/// it computes every case before it writes any (each case's files were
/// written as it finished, and an interrupt left new cases beside an old
/// index.md while saying "nothing written").
#[cfg(unix)]
#[test]
fn an_interrupted_validate_all_leaves_the_earlier_results_unchanged() {
    let out = tmp("validate-signal");
    let validate = |periods: &str| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_capsim"));
        c.args(["validate", "--all", "--ci", "--out", out.to_str().unwrap(), "--set"]);
        c.arg(format!("run.duration_periods={periods}"));
        c.stdout(Stdio::null()).stderr(Stdio::piped());
        c
    };
    let first = validate("2").output().unwrap();
    assert!(
        first.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let before = snapshot(&out);
    // The results (not the lock file, not a file being written), read
    // while they may change.
    let results = || {
        let mut all = vec![];
        let mut stack = vec![out.clone()];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
                let p = e.path();
                if e.file_name().to_string_lossy().starts_with('.') {
                    continue;
                }
                if p.is_dir() {
                    stack.push(p);
                } else if let Ok(bytes) = std::fs::read(&p) {
                    all.push((p, bytes));
                }
            }
        }
        all.sort();
        all
    };
    assert!(results() == before, "the first run left only its results");
    // ~80 s here: signalled once a result changes (what the old code did as
    // each case finished) or after 2 s, long before it could end.
    let child = validate("400").spawn().unwrap();
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(2) && results() == before {
        std::thread::sleep(Duration::from_millis(20));
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    assert!(kill.unwrap().success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "ended before the signal? {err}");
    assert!(err.contains("nothing written; earlier results are unchanged"), "{err}");
    assert_unchanged(&snapshot(&out), &before, "SIGINT");
    let _ = std::fs::remove_dir_all(&out);
}

/// One of a run's own names as a directory (`ode/trace.csv/`) is named as
/// a directory in the refusal, which said it "holds trace.csv, which
/// capsim does not write (only trace.csv, …)".
#[test]
fn a_directory_under_one_of_the_runs_names_is_named_as_a_directory() {
    let out = tmp("name-as-dir");
    std::fs::create_dir_all(out.join("ode/trace.csv")).unwrap();
    let o = capsim(&["run", "paper-fig6-rho0.9", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("it holds trace.csv/ (a directory), which capsim does not write"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// An --out that is a symbolic link to nothing is refused as not a
/// directory (making it failed with "File exists").
#[cfg(unix)]
#[test]
fn a_dangling_link_as_out_is_not_a_directory() {
    let d = tmp("dangling-out");
    std::fs::create_dir_all(&d).unwrap();
    let link = d.join("out");
    std::os::unix::fs::symlink(d.join("missing"), &link).unwrap();
    for cmd in ["run", "plot"] {
        let o = capsim(&[cmd, "paper-fig6-rho0.9", "--out", link.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("exists and is not a directory"), "{cmd}: {err}");
    }
    assert!(!d.join("missing").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// `--report /dev/stdout` with standard output appended to a file (`>>`)
/// writes into that stream: the file keeps what it held and stays the same
/// file (it was resolved through /proc/self/fd and renamed over). An
/// interrupted `validate` into a new `--out a/b` removes both directories
/// (they were left: the lock file was still in `b` when it was tried).
#[cfg(target_os = "linux")]
#[test]
fn a_report_to_dev_stdout_appends_and_an_interrupt_removes_made_directories() {
    use std::os::unix::fs::MetadataExt;
    let d = tmp("stdout-report");
    std::fs::create_dir_all(&d).unwrap();
    let log = d.join("log.txt");
    std::fs::write(&log, "earlier\n").unwrap();
    let inode = std::fs::metadata(&log).unwrap().ino();
    let appended = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["validate", "paper-fig6-rho0.9", "--report", "/dev/stdout", "--out"])
        .arg(d.join("v"))
        .args(["--set", "run.duration_periods=2"])
        .stdout(appended)
        .output()
        .unwrap();
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.starts_with("earlier\n") && text.contains("# capsim validation report"), "{text}");
    assert_eq!(std::fs::metadata(&log).unwrap().ino(), inode, "the same file");

    // A report device that refuses the bytes fails the computation (1),
    // names --report once and says the cases' results were kept.
    if Path::new("/dev/full").exists() {
        let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
            .args(["validate", "paper-fig6-rho0.9", "--report", "/dev/full", "--out"])
            .arg(d.join("full"))
            .args(["--set", "run.duration_periods=2"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.matches("--report /dev/full").count(), 1, "{err}");
        assert!(err.contains("written to") && d.join("full").join("index.md").exists(), "{err}");
    }

    let nest = d.join("nest");
    let child = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["validate", "paper-fig6-rho0.9", "--set", "run.duration_periods=400", "--out"])
        .arg(nest.join("b"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_until("the lock file", || nest.join("b").join(".capsim.lock").exists());
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    assert!(kill.unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!nest.exists(), "left {}", nest.display());
    let _ = std::fs::remove_dir_all(&d);
}

/// A directory named like a built-in scene (a run's `--out paper-fig3`)
/// does not hide that scene: it is never a scene file (it was refused as
/// "is a directory").
#[test]
fn a_directory_named_like_a_built_in_scene_does_not_hide_it() {
    let dir = tmp("shadow");
    std::fs::create_dir_all(dir.join("paper-fig3")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig3", "-q", "--set", "run.duration_periods=2", "--out", "o"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("o/ode/trace.csv").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `bench run` interrupted removes its scratch runs (100–200 MB stayed in
/// TMPDIR, and no later run removed them), and a later one removes those
/// of a bench that was killed outright (its process is gone).
#[test]
fn an_interrupted_bench_run_leaves_nothing_in_tmpdir() {
    let d = tmp("bench-scratch");
    std::fs::create_dir_all(&d).unwrap();
    // A killed bench's scratch: a PID above Linux's pid_max is no process.
    let stale = d.join(".bench.99999999.0.run");
    std::fs::create_dir_all(stale.join("fresh-0")).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["bench", "run", "--repeats", "1000"])
        .env("TMPDIR", &d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mine = format!(".bench.{}.", child.id());
    let scratch = || {
        std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with(&mine))
    };
    wait_until("the bench's scratch directory", scratch);
    assert!(!stale.exists(), "the killed bench's scratch stayed");
    let kill = Command::new("kill").args(["-TERM", &child.id().to_string()]).status();
    assert!(kill.unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(143), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("interrupted"));
    // (A run it had started may still end, and its empty directories go.)
    wait_until("the scratch directory removed", || !scratch());
    let _ = std::fs::remove_dir_all(&d);
}
