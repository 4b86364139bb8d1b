//! One exit-code policy for every subcommand: the same bad inputs give the
//! same code (2) and a message that names what was wrong, before any work.

use std::process::Command;

fn capsim(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().expect("capsim runs");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
}

/// (subcommand and its fixed arguments, where the scene goes).
fn commands(scene: &str) -> Vec<Vec<String>> {
    let s = scene.to_string();
    // One directory per call: the tests run at once, and a command that got
    // as far as the output would find another's lock there.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = format!("capsim-exit-{}-{call}", std::process::id());
    let out = std::env::temp_dir().join(name);
    let out = out.to_string_lossy().to_string();
    vec![
        vec!["run".into(), s.clone(), "--out".into(), out.clone()],
        vec!["plot".into(), s.clone(), "--out".into(), out.clone()],
        vec!["validate".into(), s.clone(), "--out".into(), out.clone()],
        vec![
            "sweep".into(),
            s.clone(),
            "--param".into(),
            "params.rho".into(),
            "--range=0.5:1".into(),
            "--steps".into(),
            "2".into(),
            "--out".into(),
            out.clone(),
        ],
        vec!["track".into(), s.clone(), "--out".into(), out.clone()],
        vec!["optimize".into(), s.clone(), "--iters".into(), "1".into()],
    ]
}

fn check_all(scene: &str, extra: &[&str], needle: &str) {
    for mut cmd in commands(scene) {
        cmd.extend(extra.iter().map(|s| s.to_string()));
        let args: Vec<&str> = cmd.iter().map(String::as_str).collect();
        let (code, err) = capsim(&args);
        assert_eq!(code, Some(2), "`capsim {}` exited {code:?}: {err}", args.join(" "));
        assert!(err.contains(needle), "`capsim {}`: {err}", args.join(" "));
        assert_eq!(err.matches(needle).count(), 1, "named once: {err}");
        if let Some(i) = cmd.iter().position(|a| a == "--out") {
            let out = std::path::Path::new(&cmd[i + 1]);
            assert!(
                !out.exists(),
                "`capsim {}` made {} for bad input",
                args.join(" "),
                out.display()
            );
        }
    }
}

#[test]
fn an_unknown_scene_is_bad_input_everywhere() {
    check_all("no-such-scene", &[], "unknown scene `no-such-scene`");
}

#[test]
fn a_bad_override_value_is_bad_input_everywhere() {
    check_all("paper-fig6-rho0.9", &["--set", "params.mu=-1"], "params.mu=-1: -1 must be >= 0");
    check_all("table1-tracking", &["--set", "params.mu=-1"], "params.mu=-1: -1 must be >= 0");
    // The key is named once, in the --set that gave it.
    check_all("paper-fig6-rho0.9", &["--set", "params.mu=-1"], "params.mu");
}

#[test]
fn a_malformed_override_is_bad_input_everywhere() {
    check_all("paper-fig6-rho0.9", &["--set", "params.rho"], "--set params.rho: expected");
}

#[test]
fn a_missing_scene_file_is_bad_input_everywhere() {
    check_all("/nonexistent/scene.toml", &[], "/nonexistent/scene.toml: no such file");
}

#[test]
fn tracking_commands_refuse_a_scene_without_a_profile() {
    for cmd in
        [vec!["track", "paper-fig6-rho0.9"], vec!["optimize", "paper-fig6-rho0.9", "--iters", "1"]]
    {
        let (code, err) = capsim(&cmd);
        assert_eq!(code, Some(2), "{cmd:?}: {err}");
        assert!(err.contains("not a tracking scene"), "{err}");
    }
    // It runs both normal-force variants: an override of it was lost.
    let (code, err) = capsim(&["track", "--set", "model.normal_force=paper"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--set model.normal_force=paper: track runs each scene with"), "{err}");
    // optimize checks its runs before the work as track does (it ran for
    // hours at ode.max_step = 1e-9, and wrote NaN at engine.dt_s = 1).
    for (set, words) in [
        ("ode.max_step=1e-9", "the limit is 2e9"),
        ("engine.dt_s=1", "does not resolve the forcing"),
    ] {
        let (code, err) = capsim(&["optimize", "table1-tracking", "--iters", "1", "--set", set]);
        assert_eq!(code, Some(2), "{set}: {err}");
        assert!(err.contains(words), "{set}: {err}");
    }
}

#[test]
fn bad_flag_values_are_bad_input() {
    let cont_out = std::env::temp_dir().join(format!("capsim-exit-cont-{}", std::process::id()));
    let cont_out = cont_out.to_string_lossy().to_string();
    // `plot` makes its --out (to check it can write there) before the study.
    let plot_out = std::env::temp_dir().join(format!("capsim-exit-plot-{}", std::process::id()));
    let plot_out = plot_out.to_string_lossy().to_string();
    for (cmd, needle) in [
        (vec!["optimize", "--torque-limit-nm", "-1"], "--torque-limit-nm -1"),
        (vec!["optimize", "--energy-limit-j", "nan"], "--energy-limit-j NaN"),
        (vec!["optimize", "--iters", "0"], "--iters 0"),
        // A flag that would be ignored is refused.
        (vec!["optimize", "--energy-limit-j", "5"], "--goal travel only"),
        (vec!["bench", "ode", "--size", "5"], "`bench map` only"),
        (vec!["bench", "run", "--record", "5"], "`bench map` only"),
        (vec!["optimize", "--torque-limit-nm", "1e308"], "--torque-limit-nm 1e308: must be"),
        (vec!["basins", "paper-fig6-rho0.9", "--transient", "abc"], "must be a whole number"),
        // Digits beyond the type's range are said to be too large.
        (
            vec!["optimize", "--iters", "18446744073709551616"],
            "is far too large: give a whole number from 1 to 100000",
        ),
        (vec!["optimize", "--energy-limit-j", "abc"], "must be a number"),
        // A whole-number flag says what it takes; a negative value reaches
        // the flag (clap took `-1` for a flag and advised `-- -1`).
        (vec!["continue", "paper-fig3", "--period", "-1"], "(digits only) from 1 to 16"),
        (vec!["bench", "ode", "--repeats", "-1"], "--repeats -1"),
        (vec!["bench", "map", "--size", "-2"], "--size -2"),
        (
            vec![
                "validate",
                "--convergence",
                "paper-fig6-rho0.9",
                "--convergence-duration-s",
                "-1",
            ],
            "--convergence-duration-s -1: must be",
        ),
        (
            vec![
                "validate",
                "--convergence",
                "paper-fig6-rho0.9",
                "--convergence-duration-s",
                "nan",
            ],
            "--convergence-duration-s NaN: must be",
        ),
        // A study of a million hours, or shorter than its longest step, is
        // refused before it starts (both ran: the first until killed).
        (
            vec![
                "validate",
                "--convergence",
                "paper-fig6-rho0.9",
                "--convergence-duration-s",
                "1e7",
            ],
            "the limit is 2e9: give at most 568.569 s",
        ),
        (
            vec![
                "validate",
                "--convergence",
                "paper-fig6-rho0.9",
                "--convergence-duration-s",
                "1e-3",
            ],
            "give at least 0.1 s, so that every step size takes 10 steps or more",
        ),
        (
            vec!["validate", "paper-fig6-rho0.9", "--max", "final_x_rel=abc"],
            "--max final_x_rel=abc",
        ),
        // A limit beyond the bounds on every number a user gives.
        (
            vec!["validate", "paper-fig6-rho0.9", "--max", "final_x_rel=1e-301"],
            "--max final_x_rel=1e-301: the limit must be a finite number within ±1e12",
        ),
        (
            vec!["validate", "paper-fig6-rho0.9", "--at-least", "mode_agreement=1e13"],
            "--at-least mode_agreement=1e13: the limit must be",
        ),
        (
            vec!["validate", "paper-fig6-rho0.9", "--max", "final_x_rell=1"],
            "did you mean `final_x_rel`?",
        ),
        // Limits no run meets were found only after the run.
        (
            vec!["validate", "paper-fig6-rho0.9", "--max", "final_x_rel=-1"],
            "`final_x_rel` is never negative, so no run meets it",
        ),
        (
            vec!["validate", "paper-fig6-rho0.9", "--at-least", "mode_agreement=2"],
            "`mode_agreement` is a fraction, at most 1",
        ),
        (
            vec!["run", "paper-fig6-rho0.9", "--set", "engine.dt_s=100", "--engine", "rapier"],
            "engine.dt_s = 100 s",
        ),
        (
            vec!["run", "paper-fig6-rho0.9", "--set", "run.output_interval_s=1e-12"],
            "rows of trace.csv",
        ),
        (vec!["run", "paper-fig6-rho0.9", "--set", "name=../../x"], "--set name=../../x: "),
        // Runs that would not end in a bounded time, refused before work.
        (
            vec![
                "run",
                "paper-fig3",
                "--set",
                "params.omega=1e-9",
                "--set",
                "run.output_interval_s=1e9",
            ],
            "τ (ω_n t) of integration",
        ),
        (vec!["run", "paper-fig3", "--set", "ode.max_step=1e-12"], "ode.max_step = 1e-12"),
        (
            vec![
                "run",
                "paper-fig6-rho0.9",
                "--engine",
                "rapier",
                "--set",
                "engine.substeps=1000",
                "--set",
                "engine.solver_iterations=1000",
            ],
            "engine.substeps = 1000 × (engine.solver_iterations = 1000 + engine.stabilization_iterations = 0)",
        ),
        // Stabilization iterations are passes too (1000 of them ran for
        // hours with no estimate or limit).
        (
            vec![
                "run",
                "paper-fig3",
                "--engine",
                "rapier",
                "--set",
                "run.duration_periods=1000",
                "--set",
                "engine.stabilization_iterations=1000",
            ],
            "engine.stabilization_iterations = 1000) over",
        ),
        (
            vec!["validate", "paper-fig6-rho0.9", "--set", "run.duration_periods=1e7"],
            "kept in memory",
        ),
        (
            vec![
                "continue",
                "paper-fig3",
                "--param",
                "params.omega",
                "--from",
                "1e-9",
                "--to",
                "1e-8",
                "--out",
                &cont_out,
            ],
            "τ (ω_n t) of integration",
        ),
        (vec!["run", "paper-fig3", "--set", "params.rho=1\nparams.v=2"], "must be one line"),
        (
            vec![
                "sweep",
                "paper-fig3",
                "--param",
                "params.rho",
                "--range",
                "1:2",
                "--steps",
                "2",
                "--set",
                "params.omega=1e-8",
                "--out",
                &cont_out,
            ],
            "params.rho = 1 (a point of the sweep): ",
        ),
        (
            vec!["plot", "paper-fig6-rho0.9", "--transient", "1000000", "--out", &plot_out],
            "--transient 1000000: the run has 100 whole forcing periods; give 0 to 99",
        ),
        (
            vec![
                "plot",
                "paper-fig6-rho0.9",
                "--set",
                "run.duration_periods=1e7",
                "--out",
                &plot_out,
            ],
            "kept in memory",
        ),
        (vec!["sweep", "paper-fig3", "--range", "a:b", "--steps", "2"], "--range a:b"),
        (vec!["sweep", "paper-fig3", "--shard", "3/2", "--steps", "2"], "--shard 3/2"),
        (vec!["nosuchcommand"], "nosuchcommand"),
    ] {
        let (code, err) = capsim(&cmd);
        assert_eq!(code, Some(2), "{cmd:?}: {err}");
        assert!(err.contains(needle), "{cmd:?}: {err}");
    }
    // Refused before the output directory was made.
    assert!(!std::path::Path::new(&cont_out).exists());
    let _ = std::fs::remove_dir_all(&plot_out);
}

#[test]
fn a_solver_failure_is_exit_1_and_liftoff_is_exit_3() {
    let out = std::env::temp_dir().join(format!("capsim-exit-sim-{}", std::process::id()));
    let out = out.to_string_lossy().to_string();
    // lambda = 0.01 with mu = 2: Painlevé's paradox stops the ODE with an error.
    let (code, err) = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--out",
        &out,
        "--set",
        "params.lambda=0.01",
        "--set",
        "params.mu=2",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("Painlevé"), "{err}");
    for cmd in ["run", "plot"] {
        let (code, err) = capsim(&[cmd, "liftoff-demo", "--out", &out]);
        assert_eq!(code, Some(3), "{cmd}: {err}");
    }
    // plot said "avg velocity 0 after 5 periods" of a run that stopped
    // before them.
    let said = std::process::Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["plot", "liftoff-demo", "--out", &out])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&said.stdout);
    assert!(
        said.contains("no section points after 5 periods (the run lifted off at t = 0.3158"),
        "{said}"
    );
    assert!(!said.contains("avg velocity"), "{said}");
    // track too (it exited 0 with an empty table): its files written, the
    // runs that lifted off named.
    let track_out = format!("{out}-track");
    let report = format!("{out}-track.md");
    let (code, err) = capsim(&[
        "track",
        "table1-tracking",
        "--set",
        "control.theta0_rad=3",
        "--out",
        &track_out,
        "--report",
        &report,
    ]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("lift-off: `table1-tracking` (rigid, ode engine): the normal force reached zero at t = 0.11"), "{err}");
    assert_eq!(err.matches("lift-off:").count(), 4, "{err}");
    let md = std::fs::read_to_string(&report).unwrap();
    assert!(md.contains("**Lift-off**"), "{md}");
    let json = std::fs::read_to_string(format!("{track_out}/track.json")).unwrap();
    assert!(json.contains("\"liftoff_t_s\": 0.11"), "{json}");
    let _ = std::fs::remove_dir_all(&track_out);
    let _ = std::fs::remove_file(&report);
    let _ = std::fs::remove_dir_all(&out);
}

/// Output read by a reader that is gone (`capsim list | head -1`): the
/// process ends by SIGPIPE, as Unix tools do, not with a panic (exit 101).
#[cfg(unix)]
#[test]
fn a_closed_output_pipe_ends_the_process_without_a_panic() {
    use std::os::unix::process::ExitStatusExt;
    for args in [&["list"][..], &["man"][..]] {
        // The reading end closed before the process starts, so that its first
        // write finds no reader whatever the machine's load.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_capsim"))
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{args:?}: {:?} {err}", out.status);
    }
}

/// A negative count is a value, refused by the flag's own check (not taken
/// for an unknown flag).
#[test]
fn negative_counts_are_refused_as_values() {
    for (args, needle) in [
        (
            &[
                "continue",
                "paper-fig3",
                "--param",
                "params.rho",
                "--from",
                "0.5",
                "--to",
                "0.6",
                "--period",
                "-1",
                "--out",
                "x",
            ][..],
            "invalid value '-1' for '--period",
        ),
        (
            &[
                "basins",
                "paper-fig3",
                "--grid",
                "theta_rad=0:1:2",
                "--grid",
                "theta_dot_rad_s=0:1:2",
                "--transient",
                "-1",
                "--out",
                "x",
            ],
            "invalid value '-1' for '--transient",
        ),
        (&["sweep", "paper-fig3", "--shard", "-1/2", "--out", "x"], "--shard -1/2: I must be"),
    ] {
        let (code, err) = capsim(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// A run or a plot that fails (exit 1) into `--out a/b/c` removes the
/// directories it made, `a` and `b` too, not only `c`; a directory that
/// existed before stays.
#[test]
fn a_failed_command_removes_every_directory_it_made() {
    let base = std::env::temp_dir().join(format!("capsim-exit-nested-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    for cmd in ["run", "plot"] {
        let out = base.join(cmd).join("b").join("c");
        let out = out.to_string_lossy().to_string();
        let painleve = ["--set", "params.lambda=0.01", "--set", "params.mu=2"];
        let mut args = vec![cmd, "paper-fig6-rho0.9", "--out", &out];
        args.extend(painleve);
        let (code, err) = capsim(&args);
        assert_eq!(code, Some(1), "{cmd}: {err}");
        assert!(!base.join(cmd).exists(), "{cmd} left {}", base.join(cmd).display());
    }
    // Made part of the way (the last name too long) or before a later
    // refusal: what was made goes again, for every output flag.
    let long = "L".repeat(300);
    let under = |top: &str, rest: &str| base.join(top).join("b").join(rest).display().to_string();
    let sweep = ["sweep", "paper-fig3", "--range", "0.5:1", "--steps", "2", "--out"];
    let cases: Vec<Vec<String>> = vec![
        vec!["run".into(), "paper-fig6-rho0.9".into(), "--out".into(), under("r", &long)],
        vec!["plot".into(), "paper-fig6-rho0.9".into(), "--out".into(), under("p", &long)],
        vec!["claims".into(), "--out".into(), under("c", &format!("{long}/c.md"))],
        vec!["optimize".into(), "nosuch".into(), "--report".into(), under("o", "r.md")],
        sweep.iter().map(|a| a.to_string()).chain([under("s", &long)]).collect(),
    ];
    for args in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, err) = capsim(&args);
        assert_eq!(code, Some(2), "{}: {err}", args[0]);
        let left: Vec<_> = std::fs::read_dir(&base).unwrap().map(|e| e.unwrap().path()).collect();
        assert!(left.is_empty(), "{} left {left:?}", args[0]);
    }
    let missing = base.join("none").join("tmp");
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["bench", "run", "--repeats", "5"])
        .env("TMPDIR", &missing)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("(TMPDIR)") && !base.join("none").exists(), "{err}");
    assert!(base.is_dir());
    std::fs::remove_dir_all(&base).unwrap();
}

/// Standard output on a full disk (Linux's /dev/full): the command does
/// its work, then exits 1 saying what was lost (it panicked, exit 101); a
/// full standard error does not change the exit code of bad input (2).
#[cfg(target_os = "linux")]
#[test]
fn a_standard_output_that_cannot_be_written_is_exit_1_not_a_panic() {
    let full = || std::fs::File::options().write(true).open("/dev/full").unwrap();
    let out = std::env::temp_dir().join(format!("capsim-exit-full-{}", std::process::id()));
    let out = out.to_string_lossy().to_string();
    let bin = env!("CARGO_BIN_EXE_capsim");
    let run = ["run", "paper-fig6-rho0.9", "--set", "run.duration_periods=2", "--out", &out];
    for args in [&["list"][..], &["--help"], &["completions", "bash"], &run] {
        let o = Command::new(bin).args(args).stdout(full()).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("standard output cannot be written") && !err.contains("panicked"));
    }
    assert!(std::path::Path::new(&out).join("ode/summary.json").is_file(), "the run's results");
    let o = Command::new(bin).args(["run", "nosuch"]).stderr(full()).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&out).unwrap();
}

/// A named pipe that no process reads is bad input (exit 2) at once, not a
/// wait for ever, and stays a pipe.
#[cfg(unix)]
#[test]
fn a_named_pipe_nobody_reads_is_bad_input() {
    use std::os::unix::fs::FileTypeExt;
    let dir = std::env::temp_dir().join(format!("capsim-exit-fifo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("capsim.1");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let (code, err) = capsim(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("capsim.1: a named pipe that no process reads from"), "{err}");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `man --out a/b/NAME` with a name too long for the file system: refused,
/// and the `a/b/` it made on the way goes again.
#[test]
fn a_man_out_that_cannot_be_made_leaves_no_directories() {
    let base = std::env::temp_dir().join(format!("capsim-exit-manlong-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let out = base.join("b").join("x".repeat(300));
    let (code, err) = capsim(&["man", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("File name too long"), "{err}");
    assert!(!base.exists(), "left {}", base.display());
}

/// An entry of another kind where an output goes (a file where `plot` puts
/// a directory of figures, a directory where a figure or a man page goes) is
/// bad input, named once, found before the work and left as it was: with
/// λ = 0.01 and μ = 2 the run stops on Painlevé's paradox (exit 1), so a
/// check after it would not be reached.
#[test]
fn an_entry_in_the_way_of_an_output_is_bad_input_found_before_the_work() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-way-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (file_at_dir, dir_at_file, man) = (dir.join("a"), dir.join("b"), dir.join("c"));
    std::fs::create_dir_all(&file_at_dir).unwrap();
    std::fs::write(file_at_dir.join("ode"), "mine").unwrap();
    std::fs::create_dir_all(dir_at_file.join("ode/time_history.svg")).unwrap();
    std::fs::create_dir_all(man.join("capsim-run.1")).unwrap();
    // (track's study cannot be made to fail this way: its names are
    // checked against what it writes in tests/tracking.rs.)
    let validate = dir.join("e");
    std::fs::create_dir_all(&validate).unwrap();
    std::fs::write(validate.join("paper-fig6-rho0.9"), "mine").unwrap();
    let plot = ["plot", "paper-fig6-rho0.9", "--set", "params.lambda=0.01", "--set", "params.mu=2"];
    let cases = [
        (
            &plot[..],
            &file_at_dir,
            "a/ode: this command writes a directory of files there, but it is not a directory",
        ),
        (
            &plot[..],
            &dir_at_file,
            "b/ode/time_history.svg: this command writes a file there, but it is a directory",
        ),
        (
            &["man"][..],
            &man,
            "c/capsim-run.1: this command writes a file there, but it is a directory",
        ),
        (
            &[
                "validate",
                "paper-fig6-rho0.9",
                "--set",
                "params.lambda=0.01",
                "--set",
                "params.mu=2",
            ][..],
            &validate,
            "e/paper-fig6-rho0.9: this command writes a directory of files there",
        ),
    ];
    for (args, out, needle) in cases {
        let out_s = out.to_string_lossy().to_string();
        let mut args = args.to_vec();
        args.extend(["--out", &out_s]);
        let (code, err) = capsim(&args);
        assert_eq!(code, Some(2), "`capsim {}`: {err}", args.join(" "));
        assert_eq!(err.matches(needle).count(), 1, "`capsim {}`: {err}", args.join(" "));
    }
    assert_eq!(std::fs::read_to_string(file_at_dir.join("ode")).unwrap(), "mine");
    assert!(dir_at_file.join("ode/time_history.svg").is_dir());
    assert_eq!(std::fs::read_dir(&man).unwrap().count(), 1, "no page written");
    assert_eq!(std::fs::read_to_string(validate.join("paper-fig6-rho0.9")).unwrap(), "mine");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scene argument that is not UTF-8 is refused by every command that
/// takes one, naming the argument (clap's own message named none).
#[test]
fn a_scene_path_that_is_not_utf8_is_bad_input_naming_the_argument() {
    use std::os::unix::ffi::OsStrExt;
    let bad = std::ffi::OsStr::from_bytes(b"n\xffx.toml");
    for cmd in ["run", "plot", "continue", "basins", "sweep", "validate", "track", "optimize"] {
        let o = Command::new(env!("CARGO_BIN_EXE_capsim")).arg(cmd).arg(bad).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "capsim {cmd}: {err}");
        assert!(err.contains("SCENE") && err.contains("not UTF-8 text"), "capsim {cmd}: {err}");
    }
}

/// A key without a default, missing from a scene file or from the table a
/// `--set` makes, is named with where the keys are listed.
#[test]
fn a_missing_key_without_a_default_is_named() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let empty = dir.join("empty.toml");
    std::fs::write(&empty, "").unwrap();
    // (An --out under a file: nothing is made whatever happens.)
    let out = empty.join("x");
    let (code, err) = capsim(&["run", empty.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("empty.toml:1:1: missing key `name`, which has no default (README"),
        "{err}"
    );
    let (code, err) = capsim(&["run", "paper-fig3", "--set", "control.theta0_rad=1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--set control.theta0_rad=1: missing key `t_s`, which has no default"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A stiff scene (a large damping v) runs at its stable step, or, when
/// that would take hours, is refused before the work, naming the likely
/// key (it overflowed at τ = 0 and named none).
#[test]
fn a_stiff_run_steps_through_or_is_refused_before_the_work() {
    let out = std::env::temp_dir().join(format!("capsim-exit-stiff-{}", std::process::id()));
    let o = out.to_str().unwrap();
    // Its first trial steps overflowed, which ended the run at τ = 0: now
    // they are rejected as any failed step, and it runs at its stable step.
    let args = ["run", "paper-fig3", "-q", "--set", "run.duration_periods=1", "--out", o];
    let (code, err) = capsim(&[&args[..], &["--set", "params.v=4e5"]].concat());
    assert_eq!(code, Some(0), "{err}");
    // 2e3 times stiffer: ~20 h of 6e-9 τ steps, refused before the work and
    // the likely cause named.
    let (code, err) = capsim(&["run", "paper-fig3", "--set", "params.v=1e9", "--out", o]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("the dynamics' fastest rate at the start is 1.059e9 per τ"), "{err}");
    assert!(err.contains("v = 1000000000, from params.v"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// A forcing too fast for the run's length is refused before the work: the
/// integrator takes at least 7 steps a period (half a second at ω = 1e12 ran
/// until stopped: its 3 τ were within every limit).
#[test]
fn a_run_of_too_many_forcing_periods_is_refused() {
    let args = ["run", "paper-fig6-rho0.9", "--set", "params.omega=1e12"];
    let (code, err) = capsim(&[&args[..], &["--set", "run.duration_s=0.5"]].concat());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("holds 4.551e11 forcing periods, each at least 7 steps"), "{err}");
    assert!(err.contains("lower params.omega"), "{err}");
}

/// `validate` of a name that is no scene says so, with no note first (it
/// noted "with these overrides has no tolerances", then "unknown scene").
#[test]
fn validate_of_an_unknown_name_says_only_that() {
    let (code, err) = capsim(&["validate", "nosuch"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.starts_with("error: unknown scene `nosuch`"), "{err}");
    // A suite case whose name is no scene, with an override: its own scene
    // is loaded (the check loaded the case's name and refused it).
    let out = std::env::temp_dir().join(format!("capsim-exit-case-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let (code, err) = capsim(&["validate", "no-motion", "--set", "params.mu=40", "--out", o]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("note: `no-motion` with these overrides has no tolerances"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// A report path is checked before the work as --out is: a name too long
/// for the file system (found after claims' 15 s of work, exit 1), and, for
/// track, one of --out's own files (its report overwrote track.json).
#[test]
fn a_report_path_is_checked_before_the_work() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let long = dir.join(format!("{}.md", "b".repeat(300)));
    let long = long.to_str().unwrap();
    for args in [
        vec!["claims", "--out", long],
        vec!["optimize", "--iters", "1", "--report", long],
        vec!["track", "--report", long],
    ] {
        let (code, err) = capsim(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains("cannot write there (File name too long"), "{args:?}: {err}");
    }
    let out = dir.join("t");
    let o = out.to_str().unwrap();
    let json = out.join("track.json");
    std::fs::create_dir_all(&out).unwrap();
    let (code, err) = capsim(&["track", "--out", o, "--report", json.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("is track.json in --out"), "{err}");
    assert!(err.contains("one of the places this command writes"), "{err}");
    // --out itself as the report (made by the command): refused before the
    // study (it failed after).
    let fresh = dir.join("t2");
    let o = fresh.to_str().unwrap();
    let (code, err) = capsim(&["track", "--out", o, "--report", o]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("is the --out directory"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A path with an escape sequence in it is shown escaped in the lines that
/// name it on success too (errors already were): printed raw, it drove the
/// terminal.
#[test]
fn a_control_character_in_a_path_is_shown_escaped_on_success() {
    let out =
        std::env::temp_dir().join(format!("capsim-exit-esc-{}-\u{1b}[31mred", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig6-rho0.9", "--set", "run.duration_periods=1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{said}");
    assert!(!said.contains('\u{1b}'), "{said:?}");
    assert!(said.contains("-\\u{1b}[31mred/ode"), "{said}");
    std::fs::remove_dir_all(&out).unwrap();
    // A newline in a path stays in its line (it started a line of its own,
    // which a script reading "wrote PATH" took for another).
    let out = std::env::temp_dir().join(format!("capsim-exit-nl-{}\nwrote x", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["run", "paper-fig6-rho0.9", "--set", "run.duration_periods=1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{said}");
    assert!(!said.lines().any(|l| l.starts_with("wrote x")), "{said:?}");
    assert!(said.contains("\\nwrote x/ode"), "{said}");
    std::fs::remove_dir_all(&out).unwrap();
}

/// validate's flag checks that came after the work, or not at all: a scene
/// with --all (the scene was ignored and the whole suite ran), limits no
/// value meets (a FAIL, exit 1, after the run); and a file in the current
/// directory named like a suite case does not pass under the case's
/// tolerances (the file ran, and passed).
#[test]
fn validate_checks_its_request_and_runs_a_suite_case_on_its_own_scene() {
    let (code, err) = capsim(&["validate", "--all", "zzz-not-a-scene"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--all runs every case of validation/cases.toml: give it or a scene (zzz-not-a-scene), not both"), "{err}");
    let (code, err) = capsim(&[
        "validate",
        "paper-fig6-rho0.9",
        "--max",
        "final_x_rel=1",
        "--at-least",
        "final_x_rel=2",
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--max final_x_rel=1 and --at-least final_x_rel=2: no value is"), "{err}");
    let dir = std::env::temp_dir().join(format!("capsim-exit-shadow-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = "name = \"shadow\"\n[params]\nrho = 5.0\n";
    std::fs::write(dir.join("paper-fig6-rho0.9"), scene).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .current_dir(&dir)
        .args(["validate", "paper-fig6-rho0.9", "--out", "o"])
        .output()
        .unwrap();
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{out}{err}");
    assert!(
        err.contains("note: `paper-fig6-rho0.9` is a suite case: its built-in scene runs"),
        "{err}"
    );
    let metrics = std::fs::read_to_string(dir.join("o/paper-fig6-rho0.9/metrics.json")).unwrap();
    let metrics: serde_json::Value = serde_json::from_str(&metrics).unwrap();
    let x = metrics["vs_rigid"]["final_x_ref_m"].as_f64().unwrap();
    assert!((x - 0.4998).abs() < 1e-3, "the built-in scene's final x, not the file's: {x}");
    // What a case writes is what validate checks a --report against.
    let mut wrote: Vec<String> = std::fs::read_dir(dir.join("o/paper-fig6-rho0.9"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    wrote.sort();
    let mut listed = capsim::report::validation::CASE_FILES.map(String::from).to_vec();
    listed.sort();
    assert_eq!(wrote, listed);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A continuation into forcing far faster than the dynamics stops where
/// the map becomes the identity (it wrote 129 branch points and 15 folds
/// at one value, multipliers exactly 1, and "within inf of zero").
#[test]
fn a_continuation_stops_where_its_map_is_the_identity() {
    let out = std::env::temp_dir().join(format!("capsim-exit-inert-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["continue", "paper-fig3", "--param", "params.omega", "--from", "1e6"])
        .args(["--to", "1e12", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(
            "continuation stopped early: the stroboscopic map is the identity to within 1e-9"
        ),
        "{err}"
    );
    assert!(!err.contains("inf"), "{err}");
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert_eq!(events.lines().count(), 1, "{events}");
    std::fs::remove_dir_all(&out).unwrap();
}

/// `validate --update-golden` compares with the file it replaces, not the
/// binary's copy (over a file of garbage it said "nothing moved"), and a
/// directory where the file goes is refused before the grid's work.
#[test]
fn update_golden_compares_with_the_file_it_replaces() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-golden-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let golden = dir.join("validation/golden/friction_grid.csv");
    std::fs::create_dir_all(&golden).unwrap();
    let update = || {
        Command::new(env!("CARGO_BIN_EXE_capsim"))
            .current_dir(&dir)
            .args(["validate", "--update-golden"])
            .output()
            .unwrap()
    };
    let o = update();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("friction_grid.csv is a directory; move it away"), "{err}");
    std::fs::remove_dir(&golden).unwrap();
    std::fs::write(&golden, b"\x00\x01 not a grid").unwrap();
    let o = update();
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{err}");
    assert!(err.contains("note: the file replaced is not a golden grid"), "{err}");
    assert!(!out.contains("nothing moved"), "{out}");
    let written = std::fs::read_to_string(&golden).unwrap();
    assert!(written.starts_with("scene,h,mu,engine,"), "{written}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An output path through a file names the file (it said "File exists
/// (os error 17)"), and a continued key is one name under [params] (a
/// dotted one was blamed on a --set the user never gave).
#[test]
fn a_path_through_a_file_and_a_dotted_key_are_named() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-through-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("ff");
    std::fs::write(&file, "x").unwrap();
    let through = file.join("x");
    let (code, err) = capsim(&["claims", "--out", through.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains(&format!("{} is a file, not a directory", file.display())), "{err}");
    let cx = dir.join("cx");
    let (code, err) = capsim(&[
        "continue",
        "paper-fig3",
        "--param",
        "params.rho.x",
        "--from",
        "0.5",
        "--to",
        "0.6",
        "--out",
        cx.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--param params.rho.x: a key is params.NAME"), "{err}");
    assert!(!err.contains("--set"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A continuation from omega = 0 says there is no periodic orbit (it
/// advised run.duration_s, a run's length that a continuation does not take).
#[test]
fn a_continuation_from_no_forcing_says_there_is_no_orbit() {
    let out = std::env::temp_dir().join(format!("capsim-exit-omega0-{}", std::process::id()));
    let (code, err) = capsim(&[
        "continue",
        "paper-fig3",
        "--param",
        "params.omega",
        "--from",
        "0",
        "--to",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("the input has no period (omega = 0): there is no periodic orbit"),
        "{err}"
    );
    assert!(!err.contains("run.duration_s"), "{err}");
    assert!(!out.exists());
    // The scene without forcing, another key continued: the scene is named,
    // not the end (`--from 0.5: the input has no period` blamed it).
    let o = out.to_str().unwrap();
    let (code, err) = capsim(&[
        "continue",
        "paper-fig3",
        "--param",
        "params.rho",
        "--from",
        "0.5",
        "--to",
        "0.6",
        "--set",
        "params.omega=0",
        "--set",
        "run.duration_s=1",
        "--out",
        o,
    ]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("paper-fig3: the input has no period (params.omega = 0)"), "{err}");
    assert!(err.contains("set params.omega to a value > 0") && !err.contains("--from"), "{err}");
    assert!(!out.exists());
}

/// `validate` adds files into `--out`: refused before the work where they
/// would replace a sweep's page or mix with a run's engine directory (it
/// replaced the sweep's index.html, which then could not be resumed), and
/// a `--report` that is `--out` or one of its files is refused up front too
/// (it failed after the cases ran, or silently replaced index.md).
#[test]
fn validate_leaves_other_commands_results_and_its_own_files_alone() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-validate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let at = |n: &str| dir.join(n).to_str().unwrap().to_string();
    let short = ["--set", "run.duration_periods=2"];
    let sweep = at("s");
    let (code, err) = tiny_sweep(&sweep);
    assert_eq!(code, Some(0), "{err}");
    let page = std::fs::read(dir.join("s/index.html")).unwrap();
    let (code, err) =
        capsim(&[&["validate", "paper-fig6-rho0.9", "--out", &sweep], &short[..]].concat());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("belongs to the results of capsim sweep there"), "{err}");
    assert_eq!(std::fs::read(dir.join("s/index.html")).unwrap(), page);
    assert!(!dir.join("s/index.md").exists());

    let run = at("r");
    let (code, err) =
        capsim(&["run", "paper-fig6-rho0.9", "--set", "run.duration_periods=1", "--out", &run]);
    assert_eq!(code, Some(0), "{err}");
    let scene = std::fs::read_to_string("scenes/paper-fig6-rho0.9.toml").unwrap();
    let named_ode = scene.replacen("name = \"paper-fig6-rho0.9\"", "name = \"ode\"", 1);
    assert_ne!(named_ode, scene);
    std::fs::write(dir.join("ode.toml"), named_ode).unwrap();
    let (code, err) = capsim(&[&["validate", &at("ode.toml"), "--out", &run], &short[..]].concat());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("belongs to the results of capsim run there (ode/trace.csv)"), "{err}");
    assert!(!dir.join("r/ode/metrics.json").exists());

    let v = at("v");
    for (report, says) in [
        (v.clone(), "is the --out directory".to_string()),
        (format!("{v}/index.md"), "is index.md in --out".into()),
        (
            format!("{v}/paper-fig6-rho0.9/report.md"),
            "is paper-fig6-rho0.9/report.md in --out".into(),
        ),
    ] {
        let args =
            [&["validate", "paper-fig6-rho0.9", "--out", &v, "--report", &report], &short[..]];
        let (code, err) = capsim(&args.concat());
        assert_eq!(code, Some(2), "{report}: {err}");
        assert_eq!(err.matches(&format!("--report {report}:")).count(), 1, "{err}");
        assert!(err.contains(&says), "{report}: {err}");
        assert!(!dir.join("v").join("paper-fig6-rho0.9").exists(), "{report}: the case ran");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep's `--out` whose name leaves no room for the names a sweep makes
/// beside it, or with a file on the way, is refused naming --out and what
/// would do (an internal `.partial` path and "File exists" were named).
#[test]
fn a_sweep_out_path_is_checked_for_the_names_beside_it() {
    let dir = std::env::temp_dir().join(format!("capsim-exit-sweep-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = |out: &std::path::Path| tiny_sweep(out.to_str().unwrap());
    for n in [230, 249] {
        let (code, err) = sweep(&dir.join("e".repeat(n)));
        assert_eq!(code, Some(2), "{n}: {err}");
        assert!(err.contains(&format!("its name is {n} bytes")), "{err}");
        assert!(err.contains("give --out a name of at most 229 bytes"), "{err}");
        assert!(!err.contains(".partial/"), "{err}");
    }
    let (code, err) = sweep(&dir.join("e".repeat(229)));
    assert_eq!(code, Some(0), "{err}");
    std::fs::write(dir.join("afile"), "").unwrap();
    let (code, err) = sweep(&dir.join("afile").join("sub"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("afile is a file, not a directory"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A two-point sweep of paper-fig3 (a few ms) into `out`.
fn tiny_sweep(out: &str) -> (Option<i32>, String) {
    capsim(&[
        "sweep",
        "paper-fig3",
        "--param",
        "params.rho",
        "--range",
        "0.5:1",
        "--steps",
        "2",
        "--transient",
        "1",
        "--record",
        "1",
        "--out",
        out,
    ])
}
