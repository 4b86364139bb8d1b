//! `continue`, `sweep` maps and `basins` on hostile input: numbers checked
//! before work (exit 2), lift-off exits 3, results written as one unit, and
//! nothing of the user's lost or left behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn capsim(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().expect("capsim runs");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-study-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `capsim continue SCENE --param KEY --from A --to B --sweep-steps 0 --out OUT`.
fn cont(scene: &str, key: &str, from: &str, to: &str, out: &Path) -> (Option<i32>, String) {
    let args = ["continue", scene, "--param", key, "--from", from, "--to", to];
    capsim(&[&args[..], &["--sweep-steps", "0", "--out", s(out)]].concat())
}

const MAP: [&str; 12] = [
    "sweep",
    "paper-fig3",
    "--param",
    "params.rho",
    "--range",
    "0.5:1",
    "--steps",
    "2",
    "--transient",
    "10",
    "--record",
    "5",
];

#[test]
fn values_too_large_for_a_range_are_refused_before_any_work() {
    let d = tmp("huge");
    let out = d.join("o");
    let mut map: Vec<&str> = MAP.to_vec();
    map.extend(["--param2", "params.v", "--range2", "0.5:1e308", "--steps2", "2"]);
    map.extend(["--out", s(&out)]);
    let basins = [
        "basins",
        "paper-fig3",
        "--grid",
        "theta_rad=-1e308:1e308:2",
        "--grid",
        "theta_dot_rad_s=-1:1:2",
        "--out",
        s(&out),
    ];
    let runs =
        [capsim(&map), capsim(&basins), cont("paper-fig3", "params.rho", "1e308", "1", &out)];
    for (args, (code, err)) in ["map", "basins", "continue"].iter().zip(runs) {
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains("within ±1e12"), "{err}");
        assert!(!err.contains("00000000000000000000"), "digits spelled out: {err}");
    }
    assert!(!out.exists());
}

#[test]
fn a_continuation_that_lifts_off_exits_3() {
    let d = tmp("liftoff");
    let out = d.join("o");
    let (code, err) = cont("liftoff-demo", "params.rho", "5", "5.1", &out);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("lift-off") && err.contains("no contact orbit"), "{err}");
    // Nothing committed into the directory the run would have made.
    assert!(!out.exists());
}

#[test]
fn continue_checks_its_output_and_key_before_the_work() {
    let d = tmp("cont-args");
    let file = d.join("afile");
    std::fs::write(&file, "mine").unwrap();
    let (code, err) = cont("paper-fig3", "params.rho", "0.9", "0.95", &file);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("not a directory"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    let out = d.join("o");
    let (code, err) = cont("paper-fig3", "run.duration_periods", "10", "20", &out);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("a key under [params]"), "{err}");
    // A negative start is a number, not a flag (and rho < 0 is no scene).
    let (code, err) = cont("paper-fig3", "params.rho", "-1", "0.1", &out);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("must be >= 0") && !err.contains("-- -1"), "{err}");
}

/// rho = 0 is a valid start: the parameter difference is one-sided there
/// (it failed with the internal rho - h before).
#[test]
fn continuation_starts_at_the_edge_of_a_keys_values() {
    let d = tmp("edge");
    let out = d.join("o");
    let (code, err) = cont("paper-fig3", "params.rho", "0", "0.05", &out);
    assert_eq!(code, Some(0), "{err}");
    let branch = std::fs::read_to_string(out.join("branch.csv")).unwrap();
    assert!(branch.lines().nth(1).unwrap().starts_with("0,"), "{branch}");
    for f in ["branch.csv", "events.csv", "bifurcation.svg", "index.html"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // Only the results: no private directory or lock file left.
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert_eq!(names.len(), 4, "{names:?}");
}

#[test]
fn a_sweep_does_not_replace_a_directory_holding_other_files() {
    let d = tmp("foreign");
    let out = d.join("o");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let mut a = MAP.to_vec();
    a.extend(["--out", s(&out)]);
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("notes.txt") && err.contains("a sweep does not write"), "{err}");
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    // Into a fresh directory it runs, and leaves no lock file beside it.
    let fresh = d.join("fresh");
    let mut a = MAP.to_vec();
    a.extend(["--out", s(&fresh)]);
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(0), "{err}");
    let beside: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(beside.iter().all(|n| !n.ends_with(".lock")), "{beside:?}");
    // Run again into its own output: allowed (it holds only a sweep's files).
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn a_map_needs_two_keys_and_a_period() {
    let d = tmp("map-args");
    let out = d.join("o");
    let mut a = MAP.to_vec();
    a.extend(["--param2", "params.rho", "--range2", "0.5:1", "--steps2", "2", "--out", s(&out)]);
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("the same key as --param"), "{err}");
    let mut a = MAP.to_vec();
    a.extend(["--set", "params.omega=0", "--set", "run.duration_s=10", "--out", s(&out)]);
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no period") && err.contains("params.omega=VALUE > 0"), "{err}");
    // A second key no point can take (SI beside dimensionless): every point
    // would fail, so the map is refused before any work.
    let mut a = MAP.to_vec();
    a.extend(["--param2", "params.M_kg", "--range2", "1:2", "--steps2", "2", "--out", s(&out)]);
    let (code, err) = capsim(&a);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("mixes SI keys (M_kg)"), "{err}");
    assert!(!out.exists());
}

#[test]
fn bench_refuses_overrides_it_would_ignore() {
    for what in ["map", "run", "sweep"] {
        let (code, err) = capsim(&["bench", what, "--set", "params.rho=nan"]);
        assert_eq!(code, Some(2), "bench {what}: {err}");
        assert!(err.contains("only bench ode and bench rapier"), "{err}");
    }
}

/// An `--out` that cannot be a directory (under a file, on a pseudo file
/// system) is the user's choice at fault: exit 2 before any work, a message
/// naming `--out` as given and none of capsim's own lock or staging paths.
#[cfg(target_os = "linux")]
#[test]
fn an_out_that_cannot_be_a_directory_is_bad_input_everywhere() {
    for out in ["/dev/null/x", "/proc/capsim-x"] {
        let commands: [Vec<&str>; 4] = [
            vec!["run", "paper-fig6-rho0.9", "-q"],
            MAP.to_vec(),
            vec![
                "continue",
                "paper-fig6-rho0.9",
                "--param",
                "params.rho",
                "--from",
                "0.9",
                "--to",
                "0.91",
                "--sweep-steps",
                "0",
            ],
            vec![
                "basins",
                "paper-fig6-rho0.9",
                "--grid",
                "theta_rad=0:1:2",
                "--grid",
                "theta_dot_rad_s=0:1:2",
            ],
        ];
        for c in commands {
            let (code, err) = capsim(&[&c[..], &["--out", out]].concat());
            assert_eq!(code, Some(2), "{c:?} --out {out}: {err}");
            assert!(err.contains(&format!("--out {out}:")), "{c:?}: {err}");
            assert!(!err.contains(".lock") && !err.contains(".tmp"), "{c:?}: {err}");
            assert_eq!(err.lines().count(), 1, "{c:?}: {err}");
        }
    }
}

/// A bad output path of the commands without a run directory is refused
/// before the work (claims takes seconds otherwise), with exit 2 and one
/// line naming the flag.
#[cfg(target_os = "linux")]
#[test]
fn outputs_of_every_command_are_checked_before_the_work() {
    let commands: [&[&str]; 7] = [
        &["plot", "paper-fig6-rho0.9", "--out", "/dev/null/x"],
        &["track", "table1-tracking", "--out", "/dev/null/x"],
        &["validate", "paper-fig6-rho0.9", "--out", "/dev/null/x"],
        &["validate", "paper-fig6-rho0.9", "--out", "/tmp", "--report", "/dev/null/r.md"],
        &["claims", "--out", "/dev/null/claims.md"],
        &["claims", "--out", "/tmp"],
        &["man", "--out", "/proc/capsim-man"],
    ];
    for c in commands {
        let (code, err) = capsim(c);
        assert_eq!(code, Some(2), "{c:?}: {err}");
        let flag = if c.contains(&"--report") { "--report" } else { "--out" };
        assert!(err.starts_with(&format!("error: {flag} ")), "{c:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{c:?}: {err}");
    }
}

/// What clap refuses is one line too (the valid values kept), and text the
/// user typed with a newline in it is shown escaped, not as a second line.
#[test]
fn every_error_is_one_line() {
    let cases: [(&[&str], &str); 4] = [
        (&["run", "paper-fig6-rho0.9", "--engine", "bogus"], "possible values: ode, rapier, both"),
        (&["run"], "<SCENE>"),
        (&["bogus-command"], "bogus-command"),
        (&["run", "no-such\nscene"], "no-such\\nscene"),
    ];
    for (args, needle) in cases {
        let (code, err) = capsim(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{args:?}: {err}");
    }
}

/// A sweep's or a branch's own value that the scene refuses is named as
/// that value, not as a `--set` the user never gave.
#[test]
fn a_refused_value_of_the_study_is_named_as_such() {
    let out = tmp("own-value");
    let sweep = ["sweep", "paper-fig3", "--param", "params.rho", "--range=-1:-0.5", "--steps", "3"];
    let (code, err) = capsim(&[&sweep[..], &["--out", s(&out)]].concat());
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("params.rho = -1 (a point of the sweep)") && !err.contains("--set"),
        "{err}"
    );
    let (code, err) = cont("paper-fig6-rho0.9", "params.rho", "-1", "0.9", &out);
    assert_eq!(code, Some(2), "{err}");
    let said = "--param params.rho with --from -1: -1 must be >= 0";
    assert!(err.contains(said) && !err.contains("--set"), "{err}");
}

/// A directory (holding the user's file) where a study's output file goes
/// is refused before the work, naming it, and left as it was: `continue`
/// on a scene that lifts off would exit 3 once it worked, so exit 2 shows
/// the refusal came first; a `basins` grid of hours is refused at once.
#[test]
fn a_studys_output_name_the_user_holds_is_refused_before_the_work() {
    let d = tmp("not-ours");
    for (name, study) in [("branch.csv", "continue"), ("basins.svg", "basins")] {
        let out = d.join(study);
        let held = out.join(name);
        std::fs::create_dir_all(&held).unwrap();
        std::fs::write(held.join("mine.txt"), "mine").unwrap();
        let (code, err) = if study == "continue" {
            cont("liftoff-demo", "params.rho", "5", "5.1", &out)
        } else {
            let grid = ["--grid", "theta_rad=-1:1:300", "--grid", "theta_dot_rad_s=-1:1:300"];
            let mut child = Command::new(env!("CARGO_BIN_EXE_capsim"))
                .args(["basins", "paper-fig3", "--transient", "2000", "--record", "100"])
                .args(grid)
                .args(["--out", s(&out)])
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap();
            // 90,000 cells of 2,100 periods: hours of work, refused in
            // milliseconds. A watchdog, not a speed check.
            let start = std::time::Instant::now();
            while child.try_wait().unwrap().is_none() {
                if start.elapsed() > std::time::Duration::from_secs(120) {
                    let _ = child.kill();
                    panic!("basins worked before it checked {}", held.display());
                }
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            let o = child.wait_with_output().unwrap();
            (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
        };
        assert_eq!(code, Some(2), "{study}: {err}");
        assert!(err.contains(s(&held)) && err.contains("not a file"), "{study}: {err}");
        assert_eq!(std::fs::read_to_string(held.join("mine.txt")).unwrap(), "mine");
        let left: Vec<_> =
            std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, [std::ffi::OsString::from(name)], "{study}: nothing else written");
    }
}

/// What `files` writes is what the commands check before their work.
#[test]
fn the_studies_write_the_files_they_check() {
    let d = tmp("names");
    let out = d.join("c");
    let (code, err) = cont("paper-fig3", "params.rho", "0.9", "0.92", &out);
    assert_eq!(code, Some(0), "{err}");
    let out_b = d.join("b");
    let grid = ["--grid", "theta_rad=-0.5:0.5:2", "--grid", "theta_dot_rad_s=-1:1:2"];
    let args = ["basins", "paper-fig3", "--transient", "10", "--record", "4"];
    let (code, err) = capsim(&[&args[..], &grid, &["--out", s(&out_b)]].concat());
    assert_eq!(code, Some(0), "{err}");
    for (dir, want) in
        [(&out, capsim::report::continuation::FILES), (&out_b, capsim::report::basins::FILES)]
    {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let mut want: Vec<String> = want.iter().map(|w| w.to_string()).collect();
        want.sort();
        assert_eq!(names, want, "{}", dir.display());
    }
}

/// Flags that were accepted and then ignored, or numbers let through that
/// every other flag refuses, are refused before any work (exit 2), nothing
/// made.
#[test]
fn flags_that_would_be_ignored_or_tiny_limits_are_refused() {
    let d = tmp("ignored-flags");
    let out = d.join("v");
    let o = s(&out);
    let cases: [(&[&str], &str); 7] = [
        (&["optimize", "--torque-limit-nm=1e-320"], "from 1e-300 to 1e12"),
        (&["optimize", "--energy-limit-j=1e-320", "--goal", "travel"], "from 1e-300 to 1e12"),
        (
            &["validate", "paper-fig6-rho0.9", "--convergence-duration-s", "nan", "--out", o],
            "--convergence",
        ),
        (&["validate", "paper-fig6-rho0.9", "--ci", "--out", o], "--all"),
        (&["validate", "--update-golden", "--all"], "cannot be used with"),
        (
            &[
                "validate",
                "paper-fig6-rho0.9",
                "--max",
                "final_x_rel=1",
                "--max",
                "final_x_rel=2",
                "--out",
                o,
            ],
            "has a limit already",
        ),
        (&["track", "table1-tracking", "table1-tracking", "--out", o], "is given twice"),
    ];
    for (args, needle) in cases {
        let (code, err) = capsim(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
        assert!(!out.exists(), "{args:?} made {o}");
    }
    // Run from anywhere but the repository's top, it made validation/golden/ there.
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["validate", "--update-golden"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!d.join("validation").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// A basins map in which no cell reached an attractor says so (exit 0: the
/// cells are data); `continue --param` with a key the scene lacks names it
/// once.
#[test]
fn a_basins_map_with_no_attractor_warns_and_an_unknown_key_is_named_once() {
    let d = tmp("basins-none");
    let out = d.join("b");
    let grid = ["--grid", "theta_rad=-1:1:2", "--grid", "theta_dot_rad_s=-1:1:2"];
    let mut args = vec!["basins", "liftoff-demo", "--transient", "1", "--record", "2"];
    args.extend(grid);
    args.extend(["--out", s(&out)]);
    let (code, err) = capsim(&args);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("warning: no cell reached an attractor"), "{err}");
    let (code, err) = cont("paper-fig3", "params.nosuch", "0.5", "0.6", &d.join("c"));
    assert_eq!(code, Some(2), "{err}");
    let head = "error: --param params.nosuch with --from 0.5: unknown key `params.nosuch`";
    assert!(err.starts_with(head), "{err}");
    assert_eq!(err.matches("nosuch").count(), 2, "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
