//! Every number given to `capsim sweep` / `capsim bench` is checked before
//! any work: exit 2, the flag and what was typed named, what is valid said;
//! never a panic, an abort or a hang.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_capsim");

/// (extra flags, words the message must contain).
const BAD: &[(&[&str], &[&str])] = &[
    // Equal ends computed one point eight times.
    (&["--range", "1:1"], &["--range 1:1 with --steps 8: the ends are equal", "--steps 1"]),
    // One point of two different ends computed the first alone.
    (
        &["--range", "0.5:0.6", "--steps", "1"],
        &["--range 0.5:0.6 with --steps 1: one point is the first end alone", "--steps 2 or more"],
    ),
    // Ends a few doubles apart: 8 points held 2 values, each computed 4 times.
    (
        &["--range", "1:1.0000000000000002"],
        &["--range 1:1.0000000000000002 with --steps 8: only 2 different numbers", "--steps 2"],
    ),
    // A sweep sets each point's run: run.* and [sweep] keys changed nothing.
    (&["--param", "run.duration_periods"], &["--param run.duration_periods:", "[run] keys"]),
    (
        &["--param2", "sweep.steps", "--range2", "1:2", "--steps2", "2"],
        &["--param2 sweep.steps:", "[sweep] keys change nothing"],
    ),
    // A shard's --locate missed a change between shards.
    (&["--locate", "period-change", "--shard", "0/2"], &["--locate needs the whole sweep"]),
    (&["--threads", "5000"], &["--threads 5000", "1024"]),
    (&["--threads", "100000"], &["--threads 100000", "1024"]),
    (&["--threads", "-1"], &["--threads -1", "0 (all cores) to 1024"]),
    (&["--record", "-3"], &["--record -3"]),
    (&["--steps", "18446744073709551615"], &["--steps 18446744073709551615", "1000000"]),
    (&["--steps", "1e10"], &["--steps 1e10", "10000000000 is too large", "1000000"]),
    (&["--steps", "0"], &["--steps 0", "from 1 to 1000000"]),
    (&["--steps", "2.5"], &["--steps 2.5", "whole number"]),
    (&["--period-tol", "-1"], &["--period-tol -1", "from 1e-300 to 1"]),
    (&["--period-tol", "1e-320"], &["--period-tol 1e-320", "from 1e-300 to 1"]),
    (&["--param", ""], &["--param \"\"", "SECTION.KEY"]),
    (&["--param", "params."], &["--param \"params.\"", "SECTION.KEY"]),
    (&["--param", "a.b.c"], &["--param \"a.b.c\"", "SECTION.KEY"]),
    (&["--set", "params.rho=5"], &["--set params.rho=5", "[sweep] param params.rho sets it"]),
    (&["--param", "params.v", "--set", "params.v=1"], &["--set params.v=1", "--param params.v"]),
    // Matched as --set reads the key (its parts trimmed).
    (&["--set", "params . rho=5"], &["--set params . rho=5", "sets it at every point"]),
    (&["--period-tol", "nan"], &["--period-tol nan"]),
    (&["--period-tol", "0"], &["--period-tol 0"]),
    (&["--record", "0"], &["--record 0", "from 1 to 100000"]),
    (&["--record", "1e9"], &["--record 1e9", "too large"]),
    (&["--transient", "-5"], &["--transient -5", "auto"]),
    (&["--transient", "often"], &["--transient often", "auto:CAP"]),
    (&["--transient", "auto:0"], &["--transient auto:CAP 0"]),
    (&["--transient", "auto", "--engine", "rapier"], &["--transient auto", "--engine ode"]),
    (&["--range", "1:inf"], &["--range 1:inf", "finite"]),
    (&["--range", "a:2"], &["--range a:2", "`a` is not a number"]),
    (&["--range", "-1"], &["--range -1", "--range=-1:TO"]),
    (&["--shard", "2/2"], &["--shard 2/2", "I must be"]),
    (&["--shard", "0/0"], &["--shard 0/0", "N must be"]),
    (&["--shard", "0/99"], &["--shard 0/99", "the points"]),
    (&["--shard", "x"], &["--shard x", "I/N"]),
    (&["--param2", "params.v", "--range2", "0:1", "--steps2", "0"], &["--steps2 0"]),
    (&["--param2", "params.v", "--range2", "0:nan", "--steps2", "3"], &["--range2 0:nan"]),
    (&["--param2", "params.v", "--steps2", "3"], &["--range2"]),
    (
        &["--steps", "100000", "--param2", "params.v", "--range2", "0:1", "--steps2", "1000"],
        &["100000000 points", "10000000"],
    ),
];

#[test]
fn bad_numbers_are_refused_with_exit_2_before_any_work() {
    let base = std::env::temp_dir().join(format!("capsim-checks-{}", std::process::id()));
    for (i, (flags, words)) in BAD.iter().enumerate() {
        let out = base.join(i.to_string());
        let mut args = vec!["sweep", "paper-fig3", "--range", "0.5:1.0", "--steps", "8"];
        // A flag given twice is a clap error: drop the defaults the case sets.
        for f in ["--range", "--steps"] {
            if flags.contains(&f) {
                let at = args.iter().position(|a| *a == f).unwrap();
                args.drain(at..at + 2);
            }
        }
        args.extend_from_slice(flags);
        let o = Command::new(BIN).args(&args).arg("--out").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {err}");
        for w in *words {
            assert!(err.contains(w), "{flags:?}: `{w}` not in {err}");
        }
        assert!(!err.contains("panicked"), "{flags:?}: {err}");
        assert!(!out.exists(), "{flags:?}: wrote {}", out.display());
    }
}

/// `--range -1:1` is a value, not a flag: it is accepted (and so is
/// `--range=-1:1`).
#[test]
fn a_negative_range_start_is_a_value() {
    let base = std::env::temp_dir().join(format!("capsim-negrange-{}", std::process::id()));
    for (i, r) in [["--range", "-1:1"], ["--range=-1:1", "--steps=3"]].iter().enumerate() {
        let out = base.join(i.to_string());
        let mut args =
            vec!["sweep", "paper-fig3", "--param", "params.h", "--transient", "2", "--record", "2"];
        args.extend_from_slice(r);
        if i == 0 {
            args.extend(["--steps", "3"]);
        }
        let o = Command::new(BIN).args(&args).arg("--out").arg(&out).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
        assert!(text.contains("params.h,-1,"), "{text}");
    }
}

#[test]
fn bench_counts_are_checked() {
    for (args, word) in [
        (&["bench", "sweep", "--repeats", "0"][..], "--repeats 0"),
        (&["bench", "map", "--repeats", "100000"][..], "--repeats 100000"),
        (&["bench", "ode", "--set", "params.rho=-1"][..], "rho"),
        // A named bench's own range: refused, not clamped to it.
        (&["bench", "rapier", "--repeats", "50"][..], "bench rapier takes 1 to 5"),
        (&["bench", "run", "--repeats", "3"][..], "bench run takes 5 to 1000"),
        // A run that would not end, refused as `run` refuses it.
        (&["bench", "ode", "--set", "run.duration_periods=1e12"][..], "the limit is 1e9"),
        (&["bench", "rapier", "--set", "engine.dt_s=1e-300"][..], "the limit is 2e9 steps"),
    ] {
        let o = Command::new(BIN).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(word), "{args:?}: `{word}` not in {err}");
    }
}

/// A small sweep into `out` (2 points unless `extra` gives `--steps`), its
/// output.
fn tiny(out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["sweep", "paper-fig3", "--param", "params.rho", "--range", "0.5:1.5"];
    args.extend(["--transient", "5", "--record", "3", "--threads", "1"]);
    if !extra.contains(&"--steps") {
        args.extend(["--steps", "2"]);
    }
    args.extend(extra);
    Command::new(BIN).args(&args).arg("--out").arg(out).output().unwrap()
}

/// `--out` a symbolic link to a directory: the sweep replaces the directory
/// it points to and the link stays (as `run` writes through one); a link to
/// a file or to nothing is refused (exit 2, naming it). Before, the link
/// itself was replaced by a directory, and the lock missed a second sweep
/// into the same place through the link.
#[test]
fn an_out_that_is_a_link_is_followed_to_its_directory() {
    let dir = std::env::temp_dir().join(format!("capsim-sweep-link-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (target, link) = (dir.join("target"), dir.join("link"));
    assert!(tiny(&target, &[]).status.success());
    std::os::unix::fs::symlink("target", &link).unwrap();
    let o = tiny(&link, &["--steps", "3"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    let rows = std::fs::read_to_string(target.join("sweep.csv")).unwrap().lines().count();
    assert_eq!(rows, 4, "the header and the second sweep's 3 points");
    // `link/` is the same place (its staging and lock were once made inside
    // the target, and the results set aside there after the whole sweep).
    let o = tiny(&dir.join("link/"), &["--steps", "5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    let rows = std::fs::read_to_string(target.join("sweep.csv")).unwrap().lines().count();
    assert_eq!(rows, 6, "the header and the third sweep's 5 points");
    let names: Vec<_> =
        std::fs::read_dir(&target).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(names.iter().all(|n| !n.to_string_lossy().starts_with('.')), "{names:?}");
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    for (bad, needle) in [("to-file", "which is not a directory"), ("to-nothing", "leads nowhere")]
    {
        let l = dir.join(bad);
        std::os::unix::fs::symlink(if bad == "to-file" { "file" } else { "nothing" }, &l).unwrap();
        let o = tiny(&l, &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("--out {}: a symbolic link", l.display())), "{err}");
        assert!(err.contains(needle), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A shard whose manifest was edited to a shard number no sweep writes
/// (5 of 2), or to a range of points that ends before it starts, is named
/// by `sweep merge` (not reported as other shards missing, nor as
/// 18446744073709551613 points).
#[test]
fn merge_names_a_shard_whose_number_cannot_be() {
    let dir = std::env::temp_dir().join(format!("capsim-sweep-shardno-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (a, b) = (dir.join("a"), dir.join("b"));
    assert!(tiny(&a, &["--shard", "0/2"]).status.success());
    assert!(tiny(&b, &["--shard", "1/2"]).status.success());
    let path = b.join("manifest.json");
    let original = std::fs::read(&path).unwrap();
    for (key, says) in [("shard", "says shard 5/2"), ("points", "says points 5..2")] {
        let mut m: serde_json::Value = serde_json::from_slice(&original).unwrap();
        m[key] = serde_json::json!([5, 2]);
        m["complete"] = serde_json::json!(false);
        std::fs::write(&path, serde_json::to_vec_pretty(&m).unwrap()).unwrap();
        let o = Command::new(BIN)
            .args(["sweep", "merge"])
            .args([&a, &b])
            .arg("--out")
            .arg(dir.join("m"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("{}: its manifest.json {says}", b.display())), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lock file in `--out` that is not a regular file (a directory, a link
/// to a file elsewhere) is named as what a sweep does not write, and
/// nothing is opened through it.
#[test]
fn a_lock_file_that_is_not_a_file_is_refused_without_following_it() {
    let dir = std::env::temp_dir().join(format!("capsim-sweep-lockkind-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (a, b) = (dir.join("a"), dir.join("b"));
    assert!(tiny(&a, &[]).status.success());
    assert!(tiny(&b, &[]).status.success());
    let lock = capsim::trace::run_dir::LOCK_NAME;
    std::fs::create_dir(a.join(lock)).unwrap();
    let victim = dir.join("victim");
    std::os::unix::fs::symlink(&victim, b.join(lock)).unwrap();
    for (out, kind) in [(&a, "(a directory)"), (&b, "(not a regular file)")] {
        let o = tiny(out, &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("holds {lock}")) && err.contains(kind), "{err}");
    }
    assert!(!victim.exists(), "nothing made through the link");
    assert!(std::fs::symlink_metadata(b.join(lock)).unwrap().file_type().is_symlink());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The probe a sweep makes in an existing `--out` (to know it can write
/// there before the work), if a killed sweep left it, is not taken for a
/// user's file: the next sweep replaces the directory with it.
#[test]
fn a_probe_left_by_a_killed_sweep_does_not_block_the_next() {
    let dir = std::env::temp_dir().join(format!("capsim-sweep-probe-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    assert!(tiny(&out, &[]).status.success());
    std::fs::write(out.join(".probe.99.0.probe"), "").unwrap();
    let o = tiny(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join(".probe.99.0.probe").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
