//! Sweeps on a cluster: SIGTERM, --resume, outputs as one unit, the lock,
//! and merges that refuse shards which do not belong together.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::sweep::{SMALL, files, ok, s};

const BIN: &str = env!("CARGO_BIN_EXE_capsim");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn capsim(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn refused(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
}

/// 160 points slow enough (800 transient periods each) to be signalled
/// part-way on one thread.
const SLOW: [&str; 10] = [
    "sweep",
    "paper-fig3",
    "--range",
    "0.3:3.0",
    "--steps",
    "160",
    "--transient",
    "800",
    "--record",
    "10",
];

fn signal(child: &mut std::process::Child, sig: &str) -> Option<i32> {
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    child.wait().unwrap().code()
}

/// SIGTERM (Slurm's time limit) into a directory that holds an earlier
/// complete result: exit 143, the earlier result untouched, the finished
/// points in `OUT.partial`; `--resume` then completes the sweep bit for bit
/// as an uninterrupted run writes it, and the partial directory goes.
#[test]
fn sigterm_keeps_the_finished_points_and_resume_completes_them_bit_for_bit() {
    let d = tmp("sigterm");
    let (reference, work) = (d.join("ref"), d.join("work"));
    ok(&capsim(&[&SLOW[..], &["--threads", "2", "--out", &s(&reference)]].concat()));
    ok(&capsim(&[&SMALL[..], &["--out", &s(&work)]].concat()));
    let before = files(&work);

    let mut child = Command::new(BIN)
        .args(SLOW)
        .args(["--threads", "1", "--out", &s(&work)])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    assert_eq!(signal(&mut child, "-TERM"), Some(143));
    assert_eq!(files(&work), before, "an interrupted run replaced a complete result");
    let partial = d.join("work.partial");
    let mut r = csv::Reader::from_path(partial.join("sweep.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>().unwrap();
    assert!(!rows.is_empty() && rows.len() < 160, "{} rows", rows.len());
    assert!(rows.iter().all(|row| row.len() == 12 && row.get(3) == Some("ok")));
    let manifest = std::fs::read_to_string(partial.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"complete\": false"), "{manifest}");
    assert!(!partial.join("bifurcation.svg").exists(), "plots of a partial result");

    ok(&capsim(&[&SLOW[..], &["--threads", "2", "--resume", "--out", &s(&work)]].concat()));
    assert_eq!(files(&work), files(&reference), "resumed sweep differs from the uninterrupted one");
    assert!(!partial.exists());
    let left: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.contains("tmp-") || n.contains("old-"))
        .collect();
    assert!(left.is_empty(), "temporary directories left: {left:?}");
}

/// Drop some rows from a complete sweep (as an interruption leaves it) and
/// resume: only the missing points are computed and the result is identical.
#[test]
fn resume_computes_the_missing_points_and_refuses_another_sweep() {
    let d = tmp("resume");
    let (full, part) = (d.join("full"), d.join("part"));
    ok(&capsim(&[&SMALL[..], &["--out", &s(&full)]].concat()));
    std::fs::create_dir_all(&part).unwrap();
    let drop = ["2", "5", "6", "11"];
    for f in ["sweep.csv", "poincare.csv"] {
        let text = std::fs::read_to_string(full.join(f)).unwrap();
        let kept: String = text
            .lines()
            .filter(|l| !drop.contains(&l.split(',').next().unwrap()))
            .map(|l| format!("{l}\n"))
            .collect();
        std::fs::write(part.join(f), kept).unwrap();
    }
    let m = std::fs::read_to_string(full.join("manifest.json")).unwrap();
    let m = m
        .replace("\"done\": 12", "\"done\": 8")
        .replace("\"complete\": true", "\"complete\": false");
    std::fs::write(part.join("manifest.json"), m).unwrap();

    // Without --resume the unfinished points are not thrown away.
    let unfinished = files(&part);
    let again = capsim(&[&SMALL[..], &["--out", &s(&part)]].concat());
    refused(&again, "holds 8 of 12 points of an unfinished run of this sweep");
    assert_eq!(files(&part), unfinished, "a refused run changed the unfinished points");
    // What a killed run (SIGKILL: no clean-up) left beside --out goes.
    let stale = d.join(".part.tmp-99999");
    std::fs::create_dir_all(stale.join("x")).unwrap();
    let other =
        capsim(&[&SMALL[..], &["--period-tol", "1e-5", "--resume", "--out", &s(&part)]].concat());
    refused(&other, "holds a different sweep (period_tol");
    let o = capsim(&[&SMALL[..], &["--resume", "--out", &s(&part)]].concat());
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("12 points"));
    assert_eq!(files(&part), files(&full));
    assert!(!stale.exists(), "a killed run's staging directory was left");
}

#[test]
fn an_out_that_is_a_file_is_refused_before_any_work() {
    let d = tmp("outfile");
    let f = d.join("results");
    std::fs::write(&f, "keep me").unwrap();
    refused(&capsim(&[&SMALL[..], &["--out", &s(&f)]].concat()), "is a file");
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "keep me");
    let merge = capsim(&["sweep", "merge", &s(&d), "--out", &s(&f)]);
    refused(&merge, "is a file");
}

/// Two sweeps into one --out: the second is refused while the first runs.
#[test]
fn a_second_sweep_into_the_same_out_is_refused() {
    let d = tmp("lock");
    let out = d.join("out");
    let mut first = Command::new(BIN)
        .args(["sweep", "paper-fig3", "--steps", "100", "--transient", "5000", "--threads", "1"])
        .args(["--out", &s(&out)])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    let second = capsim(&[&SMALL[..], &["--out", &s(&out)]].concat());
    refused(&second, "another capsim process is writing it");
    assert_eq!(signal(&mut first, "-INT"), Some(130));
}

fn shard(d: &Path, scene: &str, name: &str, i: &str, extra: &[&str]) -> PathBuf {
    let out = d.join(name);
    let base = [
        "sweep",
        scene,
        "--range",
        "0.5:2.0",
        "--steps",
        "6",
        "--transient",
        "10",
        "--record",
        "3",
    ];
    ok(&capsim(&[&base[..], &["--shard", i, "--out", &s(&out)], extra].concat()));
    out
}

#[test]
fn shards_of_different_sweeps_or_with_gaps_do_not_merge() {
    let d = tmp("merge");
    let f3 = shard(&d, "paper-fig3", "f3-0", "0/2", &[]);
    let f3b = shard(&d, "paper-fig3", "f3-1", "1/2", &[]);
    let f8 = shard(&d, "paper-fig8", "f8-1", "1/2", &[]);
    let h = shard(&d, "paper-fig3", "h-1", "1/2", &["--set", "params.h=1.2"]);
    let three = shard(&d, "paper-fig3", "t-1", "1/3", &[]);
    let merged = d.join("merged");
    let m = |dirs: &[&PathBuf], extra: &[&str]| {
        let mut a = vec!["sweep".to_string(), "merge".into()];
        a.extend(dirs.iter().map(|p| s(p)));
        a.extend(["--out".into(), s(&merged)]);
        a.extend(extra.iter().map(|x| x.to_string()));
        Command::new(BIN).args(&a).output().unwrap()
    };
    refused(
        &m(&[&f3, &f8], &[]),
        "are not shards of one sweep (scene: \"paper-fig3\" vs \"paper-fig8\")",
    );
    refused(&m(&[&f3, &h], &[]), "params_hash");
    refused(&m(&[&f3, &three], &[]), "shard");
    refused(&m(&[&f3, &f3], &[]), "both shard 0/2");
    refused(&m(&[&f3], &[]), "missing shard(s) 1/2");
    // --out one of the shards: refused, the shard kept.
    let before = files(&f3);
    let into_shard = ["sweep", "merge", &s(&f3), &s(&f3b), "--out", &s(&f3)];
    refused(&capsim(&into_shard), "is the shard");
    assert_eq!(files(&f3), before, "the shard was replaced");
    // A manifest that is not text is not a capsim manifest: bad input.
    let garbled = d.join("garbled-1");
    std::fs::create_dir_all(&garbled).unwrap();
    std::fs::write(garbled.join("manifest.json"), b"{\"x\": \"\xfe\"}").unwrap();
    refused(&m(&[&f3, &garbled], &[]), "not UTF-8");
    // A shard whose manifest does not match its rows (edited, cut short).
    let cut = d.join("cut-1");
    std::fs::create_dir_all(&cut).unwrap();
    for f in ["manifest.json", "sweep.csv", "poincare.csv"] {
        std::fs::copy(f3b.join(f), cut.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(cut.join("sweep.csv")).unwrap();
    let short: Vec<&str> = text.lines().collect();
    std::fs::write(cut.join("sweep.csv"), short[..short.len() - 1].join("\n") + "\n").unwrap();
    refused(&m(&[&f3, &cut], &[]), "manifest.json says 3 points are done, sweep.csv holds 2");
    let written: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .filter(|n| n.to_string_lossy().contains("merged"))
        .collect();
    assert!(written.is_empty(), "a refused merge wrote {written:?}");

    ok(&m(&[&f3], &["--allow-gaps"]));
    let rows = csv::Reader::from_path(merged.join("sweep.csv")).unwrap().records().count();
    assert_eq!(rows, 3);
    assert!(
        std::fs::read_to_string(merged.join("manifest.json"))
            .unwrap()
            .contains("\"complete\": false")
    );
    ok(&m(&[&f3b, &f3], &[]));
    let full = shard(&d, "paper-fig3", "full", "0/1", &[]);
    assert_eq!(files(&merged), files(&full), "merged shards differ from the unsharded sweep");
}

/// A shard edited by hand (a value moved off the grid, a NaN on an `ok`
/// row) or holding a FIFO or a device where its files go is refused, and
/// quickly: a FIFO blocked the read forever, `/dev/zero` filled memory.
#[cfg(unix)]
#[test]
fn a_tampered_shard_or_one_whose_files_are_not_files_does_not_merge() {
    let d = tmp("merge-tampered");
    let a = shard(&d, "paper-fig3", "a", "0/2", &[]);
    let b = shard(&d, "paper-fig3", "b", "1/2", &[]);
    let merged = s(&d.join("merged"));
    let merge = || capsim(&["sweep", "merge", &s(&a), &s(&b), "--out", &merged]);
    ok(&merge());
    let csv = std::fs::read_to_string(b.join("sweep.csv")).unwrap();
    let edit = |from: usize, to: &str| {
        // Field `from` of the first data row replaced by `to`.
        let mut lines: Vec<String> = csv.lines().map(String::from).collect();
        let mut f: Vec<String> = lines[1].split(',').map(String::from).collect();
        f[from] = to.into();
        lines[1] = f.join(",");
        std::fs::write(b.join("sweep.csv"), lines.join("\n") + "\n").unwrap();
    };
    edit(2, "0.1");
    refused(&merge(), "its value is not the manifest's grid value");
    edit(5, "NaN");
    refused(&merge(), "an `ok` row with a number that is not finite");
    std::fs::remove_file(b.join("sweep.csv")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", b.join("sweep.csv")).unwrap();
    refused(&merge(), "not a regular file");
    std::fs::remove_file(b.join("sweep.csv")).unwrap();
    let fifo = Command::new("mkfifo").arg(b.join("sweep.csv")).status().unwrap();
    assert!(fifo.success());
    refused(&merge(), "not a regular file");
    // A manifest's count no sweep has: refused before its grid is made (it
    // panicked, or aborted allocating 80 GB).
    let manifest = std::fs::read_to_string(a.join("manifest.json")).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    for steps in [u64::MAX, 10_000_000_000] {
        m["steps"] = steps.into();
        std::fs::write(a.join("manifest.json"), m.to_string()).unwrap();
        let merge = capsim(&["sweep", "merge", &s(&a), "--out", &merged, "--allow-gaps"]);
        refused(&merge, "which no sweep has (1 to 1000000)");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Fields edited by hand that no sweep writes were merged into a result
/// that says complete (`complete: true` with points missing, `record: 0`,
/// `engine: "warp"`, `param2` equal to `param`, a shard's points moved, a
/// stick fraction of 2): each is refused, naming the field.
#[test]
fn a_manifest_or_row_no_sweep_writes_does_not_merge() {
    let d = tmp("merge-edited");
    let a = shard(&d, "paper-fig3", "a", "0/2", &[]);
    let b = shard(&d, "paper-fig3", "b", "1/2", &[]);
    let merged = s(&d.join("merged"));
    let merge = || capsim(&["sweep", "merge", &s(&a), &s(&b), "--out", &merged]);
    ok(&merge());
    let text = std::fs::read_to_string(a.join("manifest.json")).unwrap();
    let original: serde_json::Value = serde_json::from_str(&text).unwrap();
    let edits: [(&str, serde_json::Value, &str); 8] = [
        ("record", 0.into(), "`record` = 0, which no sweep writes (1 to 100000)"),
        ("engine", "warp".into(), "`engine` = \"warp\", which no sweep writes (ode or rapier)"),
        ("transient", "auto:0".into(), "`transient` = \"auto:0\""),
        ("param2", "params.rho".into(), "`param2`, `range2` and `steps2` are not all given"),
        ("param", "run.duration_s".into(), "`param` = \"run.duration_s\""),
        ("period_tol", 0.0.into(), "`period_tol` = 0"),
        ("done", 1.into(), "`done` = 1 and `complete` = true of a shard of 3 points"),
        (
            "points",
            serde_json::json!([0, 2]),
            "holds points 0..2, but that shard holds points 0..3",
        ),
    ];
    for (key, value, words) in edits {
        let mut m = original.clone();
        m[key] = value;
        if key == "points" {
            // Consistent with itself: only its place is wrong.
            m["done"] = 2.into();
        }
        std::fs::write(a.join("manifest.json"), m.to_string()).unwrap();
        refused(&merge(), words);
    }
    std::fs::write(a.join("manifest.json"), &text).unwrap();
    ok(&merge());
    // A row no run gives.
    let csv = std::fs::read_to_string(b.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "stick_fraction").unwrap();
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let mut f: Vec<String> = lines[1].split(',').map(String::from).collect();
    assert_eq!(f[3], "ok", "{}", lines[1]);
    f[col] = "2".into();
    lines[1] = f.join(",");
    std::fs::write(b.join("sweep.csv"), lines.join("\n") + "\n").unwrap();
    refused(&merge(), "stick_fraction 2, outside 0..1");
    let _ = std::fs::remove_dir_all(&d);
}

/// A long sweep says how long before it starts (stopped at once here).
#[cfg(unix)]
#[test]
fn a_long_sweep_prints_its_estimate_first() {
    use std::io::{BufRead, BufReader};
    let d = tmp("estimate");
    let out = s(&d.join("out"));
    let mut child = Command::new(BIN)
        .args(["sweep", "paper-fig3", "--range", "0.1:5", "--steps", "1000000", "--out", &out])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap()).read_line(&mut line).unwrap();
    let _ = signal(&mut child, "-TERM");
    assert!(line.starts_with("note: about ") && line.contains("1000000 points"), "{line}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A file of the user's in `OUT.partial` is not removed with it: refused.
#[test]
fn a_foreign_file_in_the_partial_directory_is_refused_not_removed() {
    let d = tmp("partial-foreign");
    let out = d.join("out");
    let partial = d.join("out.partial");
    std::fs::create_dir_all(&partial).unwrap();
    std::fs::write(partial.join("notes.txt"), "mine").unwrap();
    let args = ["sweep", "paper-fig3", "--range", "0.5:1", "--steps", "2", "--transient", "2"];
    let o = capsim(&[&args[..], &["--record", "2", "--resume", "--out", &s(&out)]].concat());
    refused(&o, "holds notes.txt, which a sweep does not write");
    assert_eq!(std::fs::read_to_string(partial.join("notes.txt")).unwrap(), "mine");
    let _ = std::fs::remove_dir_all(&d);
}

/// A signal during a long point ends the sweep at once, the point left out
/// for `--resume` (not computed to its end, nor written as an error row).
#[test]
fn a_signal_stops_the_point_in_progress() {
    let d = tmp("sigpoint");
    let out = d.join("out");
    // One point of a million transient periods: tens of seconds of solving.
    let args = ["--range", "0.9:0.9", "--steps", "1", "--transient", "1000000", "--record", "10"];
    let start = std::time::Instant::now();
    let mut child = Command::new(BIN)
        .args(["sweep", "paper-fig3"])
        .args(args)
        .args(["--out", &s(&out)])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    assert_eq!(signal(&mut child, "-TERM"), Some(143));
    let took = start.elapsed();
    assert!(took < std::time::Duration::from_secs(10), "ended {took:?} after its start");
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"complete\": false"), "{manifest}");
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    assert_eq!(r.records().count(), 0, "the cut-short point was written");
    let _ = std::fs::remove_dir_all(&d);
}

/// A `capsim run` into a sweep's --out while the sweep runs: the sweep's
/// commit finds the run's results there and replaces nothing; its own
/// results are set aside beside --out, complete, and it says where.
#[test]
fn a_sweep_does_not_replace_what_a_run_wrote_into_its_out_meanwhile() {
    let d = tmp("sweep-vs-run");
    let out = d.join("out");
    let sweep = Command::new(BIN)
        .args(SLOW)
        .args(["--threads", "1", "--out", &s(&out)])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Once the sweep has staged (its lock taken, its checks of --out done).
    let staged = || {
        std::fs::read_dir(&d)
            .unwrap()
            .any(|e| e.unwrap().file_name().to_string_lossy().starts_with(".out.tmp-"))
    };
    let start = std::time::Instant::now();
    while !staged() {
        assert!(start.elapsed().as_secs() < 60, "the sweep did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let run = ["run", "paper-fig6-rho0.9", "-q", "--set", "run.duration_periods=2", "--out"];
    ok(&capsim(&[&run[..], &[&s(&out)]].concat()));
    let trace = std::fs::read(out.join("ode/trace.csv")).unwrap();
    let o = sweep.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("nothing there was replaced"), "{err}");
    assert_eq!(std::fs::read(out.join("ode/trace.csv")).unwrap(), trace, "the run's results");
    assert!(!out.join("manifest.json").exists());
    let aside = d.join(format!("out.sweep-{}", sweep_pid(&err)));
    assert!(err.contains(&s(&aside)), "{err}");
    let manifest = std::fs::read_to_string(aside.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"complete\": true"), "{manifest}");
    let _ = std::fs::remove_dir_all(&d);
}

/// The process id in the `.sweep-PID` name the message gives.
fn sweep_pid(err: &str) -> String {
    let at = err.find(".sweep-").expect("the set-aside directory is named") + ".sweep-".len();
    err[at..].chars().take_while(char::is_ascii_digit).collect()
}

/// A sweep into a directory whose lock another command holds is refused as
/// busy (not "holds .capsim.lock"); a lock file a killed command left is
/// taken over, and the sweep replaces the directory.
#[test]
fn a_sweep_respects_a_live_directory_lock_and_takes_over_a_dead_one() {
    let d = tmp("sweep-lock");
    let out = d.join("out");
    ok(&capsim(&[&SMALL[..], &["--out", &s(&out)]].concat()));
    let lock = std::fs::File::create(out.join(".capsim.lock")).unwrap();
    lock.try_lock().unwrap();
    let o = capsim(&[&SMALL[..], &["--out", &s(&out)]].concat());
    refused(&o, "another capsim run is writing here");
    drop(lock);
    ok(&capsim(&[&SMALL[..], &["--out", &s(&out)]].concat()));
    assert!(!out.join(".capsim.lock").exists(), "the dead lock file stayed");
    let _ = std::fs::remove_dir_all(&d);
}

/// A sweep in which no point ran to its end (all lift off) says so, and so
/// does the merge of its shards (it said nothing); both still exit 0: the
/// rows are data.
#[test]
fn a_sweep_and_a_merge_with_no_point_run_to_its_end_warn() {
    let d = tmp("none-ran");
    let warned = |o: &Output| {
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{err}");
        assert!(err.contains("warning: no point ran to its end"), "{err}");
    };
    let mut shards = vec![];
    for k in ["0/2", "1/2"] {
        let out = s(&d.join(k.replace('/', "-")));
        let range = ["--param", "params.h", "--range", "4:5", "--steps", "2"];
        let lengths = ["--transient", "2", "--record", "2"];
        let mut a = vec!["sweep", "liftoff-demo", "--shard", k, "--out", &out];
        a.extend(range.iter().chain(&lengths));
        warned(&capsim(&a));
        shards.push(out);
    }
    let merged = s(&d.join("merged"));
    warned(&capsim(&["sweep", "merge", &shards[0], &shards[1], "--out", &merged]));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A merge stopped by a signal (it died by it, leaving its lock and its
/// staging directory beside --out): exit 130, a message, --out as it was
/// and nothing beside it. The signal comes part-way, sooner each try until
/// one lands before the merge's end.
#[test]
fn a_signal_stops_a_merge_and_leaves_nothing_beside_its_out() {
    let d = tmp("merge-signal");
    let map = |i: &str, name: &str| {
        let out = d.join(name);
        let args = [
            "sweep",
            "paper-fig3",
            "--param",
            "params.rho",
            "--range",
            "0.5:2",
            "--steps",
            "150",
            "--param2",
            "params.v",
            "--range2",
            "0.5:2",
            "--steps2",
            "120",
            "--transient",
            "1",
            "--record",
            "1",
            "--shard",
            i,
            "--out",
            &s(&out),
        ];
        ok(&capsim(&args));
        out
    };
    let (a, b) = (map("0/2", "a"), map("1/2", "b"));
    let merged = d.join("merged");
    let mut stopped = false;
    for delay_ms in [150, 80, 40, 20, 10, 5] {
        let child = Command::new(BIN)
            .args(["sweep", "merge", &s(&a), &s(&b), "--out", &s(&merged)])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
        assert!(killed.unwrap().success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let beside: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(".merged"))
            .collect();
        assert!(beside.is_empty(), "left beside --out: {beside:?} ({err})");
        match o.status.code() {
            Some(0) => {
                // Done before the signal: try again, sooner.
                std::fs::remove_dir_all(&merged).unwrap();
                continue;
            }
            Some(130) if err.contains("interrupted after the merge: ") => {
                assert!(err.contains("holds all 18000 points it merged"), "{err}");
                std::fs::remove_dir_all(&merged).unwrap();
                continue;
            }
            Some(130) => {
                assert!(err.contains("nothing merged; ") && err.contains("is unchanged"), "{err}");
                assert!(!merged.exists(), "{err}");
                stopped = true;
                break;
            }
            // Before its handlers were installed: dead, nothing made yet.
            None => assert!(!merged.exists()),
            other => panic!("exit {other:?}: {err}"),
        }
    }
    assert!(stopped, "no signal came before the merge's end");
    let _ = std::fs::remove_dir_all(&d);
}

/// Started with SIGHUP ignored (`nohup`, so that a sweep outlives its
/// terminal), a sweep leaves it ignored (it caught it and stopped, exit
/// 129); SIGTERM still stops it.
#[cfg(unix)]
#[test]
fn a_sweep_started_under_nohup_outlives_its_terminal() {
    let d = tmp("nohup");
    let out = d.join("out");
    let mut child = Command::new("nohup")
        .arg(BIN)
        .args(SLOW)
        .args(["--threads", "1", "--out", &s(&out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let hup = Command::new("kill").args(["-HUP", &child.id().to_string()]).status().unwrap();
    assert!(hup.success());
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "SIGHUP stopped a sweep started under nohup");
    assert_eq!(signal(&mut child, "-TERM"), Some(143));
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert!(err.contains("interrupted: "), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
