//! The command line as users call it: exit codes, messages, files written.

use std::path::Path;
use std::process::Command;

fn capsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().expect("capsim runs")
}

/// `capsim run paper-fig6-rho0.9 --out OUT EXTRA...`.
fn run_paper(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "paper-fig6-rho0.9", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    capsim(&args)
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_writes_trace_and_summary_with_the_contract_columns() {
    let out = tmp("run");
    let o = run_paper(&out, &["--set", "run.duration_periods=2", "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("ode/trace.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with(
        "t_s,tau,theta_rad,theta_dot_rad_s,x_m,x_dot_m_s,X,mode,normal_force_n,friction_force_n,torque_nm,power_w"
    ));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ode/summary.json")).unwrap())
            .unwrap();
    for k in [
        "status",
        "final_x_m",
        "final_X",
        "final_theta_rad",
        "avg_velocity_m_s",
        "stick_time_s",
        "n_stick_phases",
        "n_reversals",
        "min_normal_force_n",
        "liftoff_t_s",
        "energy_input_j",
        "energy_residual_rel",
    ] {
        assert!(json.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(json["status"], "ok");
    assert!(json["liftoff_t_s"].is_null());
}

#[test]
fn liftoff_exits_with_status_3_and_keeps_the_trace() {
    let out = tmp("liftoff");
    let o = capsim(&["run", "liftoff-demo", "--out", out.to_str().unwrap(), "-q"]);
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("lift-off: the normal force reached zero at t ="), "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ode/summary.json")).unwrap())
            .unwrap();
    assert_eq!(json["status"], "liftoff");
    assert!(json["liftoff_t_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_input_exits_2_names_the_key_and_writes_nothing() {
    let out = tmp("bad");
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "params.mu=-1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--set params.mu=-1: -1 must be >= 0"), "{err}");
    assert!(!Path::new(&out).exists(), "nothing is written for bad input");
}

#[test]
fn list_shows_the_paper_scenes() {
    let o = capsim(&["list"]);
    let s = String::from_utf8_lossy(&o.stdout);
    for n in ["paper-fig6-rho0.9", "paper-fig7-rho0.5", "paper-fig11-v5.0", "table1-si"] {
        assert!(s.contains(n), "{s}");
    }
}

#[test]
fn both_engines_write_the_same_schema_and_plot_writes_its_figures() {
    let out = tmp("both");
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--engine",
        "both",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "run.duration_periods=2",
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let h = |e: &str| {
        std::fs::read_to_string(out.join(e).join("trace.csv"))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    assert_eq!(h("ode"), h("rapier"));
    let o = capsim(&[
        "plot",
        "paper-fig6-rho0.9",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "run.duration_periods=4",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["time_history.svg", "phase_pendulum.svg", "poincare.svg", "phase_capsule.svg"] {
        assert!(out.join("ode").join(f).is_file(), "{f}");
    }
}

#[test]
fn run_timings_name_every_stage_and_add_up() {
    let out = tmp("timings");
    let o = run_paper(&out, &["-q", "--timings", "--set", "run.duration_s=0.5"]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let ms: Vec<(f64, &str)> = err
        .lines()
        .filter_map(|l| {
            let (v, what) = l.trim().split_once(" ms  ")?;
            Some((v.parse().ok()?, what))
        })
        .collect();
    for stage in ["scene loaded", "ode: solved", "trace.csv's last rows", "results committed"] {
        assert!(ms.iter().any(|(_, w)| w.contains(stage)), "no `{stage}` in:\n{err}");
    }
    let at = ms.iter().position(|(_, w)| w.starts_with("total")).expect("a total line");
    let (stages, total, cpu) = (&ms[..at], ms[at], &ms[at + 1..]);
    assert!(stages.iter().all(|(v, _)| *v >= 0.0));
    let sum: f64 = stages.iter().map(|(v, _)| v).sum();
    assert!((sum - total.0).abs() < 0.01, "{err}");
    // Then the CPU time of each thread (not part of the wall total).
    if cfg!(target_os = "linux") {
        for thread in ["trace.csv's writer thread", "the main thread"] {
            let c = cpu.iter().find(|(_, w)| w.contains(thread));
            assert!(c.is_some_and(|(v, _)| *v > 0.0), "no CPU time of {thread} in:\n{err}");
        }
    }
    assert!(cpu.iter().all(|(_, w)| w.starts_with("CPU time of")), "{err}");
    // Last, how trace.csv's batches of 64 rows were shared: all of them
    // counted, the engine's share among them.
    let split = err.lines().find_map(|l| {
        let w: Vec<&str> = l.strip_prefix("ode: ")?.split_whitespace().collect();
        (w.get(1..3)? == ["of", "trace.csv's"])
            .then(|| (w[0].parse::<usize>(), w[3].parse::<usize>()))
    });
    let Some((Ok(by_engine), Ok(batches))) = split else { panic!("no batch line in:\n{err}") };
    let rows = std::fs::read_to_string(out.join("ode/trace.csv")).unwrap().lines().count() - 1;
    assert_eq!(batches, rows.div_ceil(64), "{err}");
    assert!((usize::from(!rows.is_multiple_of(64))..=batches).contains(&by_engine), "{err}");
    // Without the flag, nothing on stderr.
    let quiet = run_paper(&out, &["-q", "--set", "run.duration_s=0.5"]);
    assert!(quiet.status.success() && quiet.stderr.is_empty());
    let _ = std::fs::remove_dir_all(&out);
}

/// `--no-fsync` (before or after the subcommand) syncs no file and writes
/// the same bytes; without it, trace.csv and summary.json are synced.
#[test]
fn no_fsync_skips_the_syncs_and_writes_the_same_files() {
    let synced = |o: &std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        let line = err.lines().find(|l| l.contains("files synced before the commit"));
        let n = line.and_then(|l| l.split_whitespace().next()?.parse::<u64>().ok());
        n.unwrap_or_else(|| panic!("no sync count in:\n{err}"))
    };
    let (a, b, c) = (tmp("fsync"), tmp("no-fsync-after"), tmp("no-fsync-before"));
    let sets = ["-q", "--timings", "--set", "run.duration_s=0.5"];
    assert_eq!(synced(&run_paper(&a, &sets)), 2);
    let mut after = sets.to_vec();
    after.push("--no-fsync");
    assert_eq!(synced(&run_paper(&b, &after)), 0);
    let mut before = vec!["--no-fsync", "run", "paper-fig6-rho0.9", "--out", c.to_str().unwrap()];
    before.extend_from_slice(&sets);
    assert_eq!(synced(&capsim(&before)), 0);
    let read = |d: &Path, f: &str| std::fs::read(d.join("ode").join(f)).unwrap();
    assert!(read(&a, "trace.csv") == read(&b, "trace.csv"), "trace.csv differs");
    assert!(read(&a, "trace.csv") == read(&c, "trace.csv"), "trace.csv differs");
    // summary.json records its command line; the rest is the same.
    let summary = |d: &Path| {
        let mut v: serde_json::Value = serde_json::from_slice(&read(d, "summary.json")).unwrap();
        v["provenance"]["command_line"] = serde_json::Value::Null;
        v
    };
    assert_eq!(summary(&a), summary(&b));
    assert_eq!(summary(&a), summary(&c));
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `validate --all --set`: the overrides reach every case. An `[engine]`
/// override keeps each case's tolerances (a far too coarse step fails them
/// all); any other makes every case unchecked unless limits are given.
#[test]
fn validate_all_applies_the_overrides_to_every_case() {
    let out = tmp("validate-all");
    let run = |sets: &[&str]| {
        let mut args = vec!["validate", "--all", "--out", out.to_str().unwrap()];
        args.extend_from_slice(sets);
        let o = capsim(&args);
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        let statuses: Vec<String> = text
            .lines()
            .filter_map(|l| l.split_whitespace().nth(1).map(str::to_string))
            .filter(|s| ["pass", "FAIL", "unchecked"].contains(&s.as_str()))
            .collect();
        (o.status.code(), statuses)
    };
    let (code, st) = run(&["--set", "engine.dt_s=0.02"]);
    assert_eq!(code, Some(1));
    assert!(st.len() >= 20 && st.iter().all(|s| s == "FAIL"), "{st:?}");
    let (code, st) = run(&["--set", "run.duration_s=0.5"]);
    assert_eq!(code, Some(0));
    assert!(st.len() >= 20 && st.iter().all(|s| s == "unchecked"), "{st:?}");
    let (code, st) = run(&["--set", "run.duration_s=0.5", "--max", "final_x_abs_m=0"]);
    assert_eq!(code, Some(1), "limits given: checked");
    assert!(st.iter().any(|s| s == "FAIL"), "{st:?}");
    let _ = std::fs::remove_dir_all(&out);
}
