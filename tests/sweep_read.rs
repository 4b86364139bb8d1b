//! A sweep directory's points read back one at a time (`--resume`, `sweep
//! merge`): exactly the points, and the errors, of a whole read; rows out
//! of index order (edited by hand) read as a whole; files changed after
//! the first pass refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::AtomicBool;

use capsim::analysis::sweep::{Manifest, SweepPoint, SweepSpec, linspace, run};
use capsim::analysis::sweep_read::{
    PointReader, ReadError, check_earlier, read_points, read_points_any_order,
};
use capsim::analysis::sweep_stream::SweepWriter;

mod common;
use common::sweep::{SMALL, fig3_rho, files, manifest, ok, s};

const BIN: &str = env!("CARGO_BIN_EXE_capsim");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-read-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `points` written into `dir` as `capsim sweep` writes them, with a
/// manifest.
fn write_dir(dir: &Path, spec: &SweepSpec, points: &[SweepPoint]) -> Manifest {
    std::fs::create_dir_all(dir).unwrap();
    let m = manifest(spec, points.len());
    let mut w = SweepWriter::create(dir, &m, spec.second.is_some()).unwrap();
    for p in points {
        w.push(p.clone()).unwrap();
    }
    w.finish().unwrap();
    std::fs::write(dir.join("manifest.json"), serde_json::to_string_pretty(&m).unwrap()).unwrap();
    m
}

fn show(points: &[SweepPoint]) -> Vec<String> {
    points.iter().map(|p| format!("{p:?}")).collect()
}

fn streamed(dir: &Path) -> Result<Vec<SweepPoint>, String> {
    let r = PointReader::open(dir).map_err(|e| format!("{e:?}"))?;
    r.collect::<Result<Vec<_>, _>>().map_err(|e| format!("{e:?}"))
}

fn sweep_spec(record: usize) -> SweepSpec {
    fig3_rho(-0.5, 3.0, 24, 20, record)
}

/// A sweep with error rows (rho < 0) and `ok` rows of many section
/// points, an unfinished one (rows missing) and a regime map: the reader
/// yields the points that were written, in index order, bit for bit what
/// a whole read returns.
#[test]
fn the_streaming_reader_yields_the_whole_reads_points_in_order() {
    let never = AtomicBool::new(false);
    let d = tmp("same");
    let spec = sweep_spec(12);
    let points = run(&spec, 0..24, 2, &never, &|| {});
    assert!(points.iter().any(|p| p.section.outcome.label() == "error"));
    assert!(points.iter().any(|p| p.section.points.len() > 1));
    let mut some = points.clone();
    some.retain(|p| p.index % 3 != 1);

    let map = fig3_rho(0.5, 1.5, 3, 20, 4).with_second("params.v", linspace(0.2, 2.0, 3)).unwrap();
    let map_points = run(&map, 0..9, 2, &never, &|| {});

    for (name, spec, pts) in
        [("all", &spec, &points), ("some", &spec, &some), ("map", &map, &map_points)]
    {
        let dir = d.join(name);
        let m = write_dir(&dir, spec, pts);
        let got = streamed(&dir).unwrap();
        assert_eq!(show(&got), show(pts), "{name}: streamed points differ from those written");
        assert_eq!(show(&read_points(&dir).unwrap()), show(pts), "{name}");
        assert_eq!(show(&read_points_any_order(&dir).unwrap()), show(pts), "{name}");
        // The first pass keeps the indices; the second yields the points.
        let checked = check_earlier(&dir, &m).unwrap();
        let want: Vec<usize> = pts.iter().map(|p| p.index).collect();
        assert_eq!(checked.indices(), want.as_slice(), "{name}");
        let mut stream = checked.stream();
        let mut again = vec![];
        while let Some(p) = stream.next_before(None).unwrap() {
            again.push(p);
        }
        assert_eq!(show(&again), show(pts), "{name}: second pass");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Lines of `dir/file`, edited by `f`, written back.
fn edit(dir: &Path, file: &str, f: impl FnOnce(&mut Vec<String>)) {
    let path = dir.join(file);
    let mut lines: Vec<String> =
        std::fs::read_to_string(&path).unwrap().lines().map(String::from).collect();
    f(&mut lines);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
}

/// The rows after the header in reverse index order, each index's rows
/// kept in their order (as a hand edit that moves whole points).
fn reverse_points(l: &mut Vec<String>) {
    let mut groups: Vec<Vec<String>> = vec![];
    for row in l.drain(1..) {
        let index = row.split(',').next().unwrap().to_string();
        match groups.last_mut() {
            Some(g) if g[0].split(',').next() == Some(index.as_str()) => g.push(row),
            _ => groups.push(vec![row]),
        }
    }
    l.extend(groups.into_iter().rev().flatten());
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// Rows out of index order stop the reader ([`ReadError::Unsorted`]);
/// `read_points` and the first pass then read the directory as a whole,
/// as before, with the same points; broken files fail with the error a
/// whole read gives (poincare.csv's before sweep.csv's, file and line
/// named).
#[test]
fn rows_out_of_order_are_read_whole_and_errors_are_the_whole_reads() {
    let never = AtomicBool::new(false);
    let d = tmp("order");
    let spec = sweep_spec(6);
    let points = run(&spec, 0..24, 2, &never, &|| {});
    let good = d.join("good");
    let m = write_dir(&good, &spec, &points);

    // sweep.csv's last two rows swapped; poincare.csv's rows reversed.
    let unsorted = d.join("unsorted");
    copy_dir(&good, &unsorted);
    edit(&unsorted, "sweep.csv", |l| {
        let n = l.len();
        l.swap(n - 1, n - 2);
    });
    let sections = d.join("sections");
    copy_dir(&good, &sections);
    edit(&sections, "poincare.csv", reverse_points);
    for dir in [&unsorted, &sections] {
        let r = PointReader::open(dir).unwrap().collect::<Result<Vec<_>, _>>();
        assert!(matches!(r, Err(ReadError::Unsorted(_))), "{}: {r:?}", dir.display());
        let whole = read_points_any_order(dir).unwrap();
        assert_eq!(show(&read_points(dir).unwrap()), show(&whole));
        let mut sorted = whole.clone();
        sorted.sort_by_key(|p| p.index);
        assert_eq!(show(&sorted), show(&points), "{}", dir.display());
        let mut stream = check_earlier(dir, &m).unwrap().stream();
        let mut again = vec![];
        while let Some(p) = stream.next_before(None).unwrap() {
            again.push(p);
        }
        assert_eq!(show(&again), show(&points), "{}: second pass", dir.display());
    }

    // Broken files: the streaming reader fails as the whole read does.
    let last_ok_poincare = {
        let text = std::fs::read_to_string(good.join("poincare.csv")).unwrap();
        text.lines().count()
    };
    type Edit = Box<dyn Fn(&Path)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "a bad sweep row early and a bad poincare row late",
            Box::new(move |dir| {
                edit(dir, "sweep.csv", |l| l[11] = l[11].replace(",ok,", ",maybe,"));
                edit(dir, "poincare.csv", |l| {
                    let n = l.len();
                    l[n - 1] = l[n - 1].replacen(',', ",x", 2);
                });
            }),
        ),
        (
            "a bad sweep row",
            Box::new(|dir| edit(dir, "sweep.csv", |l| l[12] = l[12].replace(",ok,", ",maybe,"))),
        ),
        (
            "n_points off",
            Box::new(|dir| {
                edit(dir, "sweep.csv", |l| {
                    let mut f: Vec<String> = l[20].split(',').map(String::from).collect();
                    f[9] = "99".into();
                    l[20] = f.join(",");
                })
            }),
        ),
        ("a short row", Box::new(|dir| edit(dir, "poincare.csv", |l| l[5] = "1,2".into()))),
        ("no sweep.csv", Box::new(|dir| std::fs::remove_file(dir.join("sweep.csv")).unwrap())),
        (
            "no sweep.csv and a bad poincare row",
            Box::new(move |dir| {
                std::fs::remove_file(dir.join("sweep.csv")).unwrap();
                edit(dir, "poincare.csv", |l| l[last_ok_poincare - 1] = "a,b,c,d,e,f,g,h".into());
            }),
        ),
    ];
    for (i, (what, f)) in cases.iter().enumerate() {
        let dir = d.join(format!("broken-{i}"));
        copy_dir(&good, &dir);
        f(&dir);
        let whole = read_points_any_order(&dir).map(|_| ()).unwrap_err().to_string();
        let stream = match streamed(&dir) {
            Ok(_) => panic!("{what}: read"),
            Err(e) => e,
        };
        assert!(stream.starts_with("Bad("), "{what}: {stream}");
        let got = read_points(&dir).map(|_| ()).unwrap_err().to_string();
        assert_eq!(got, whole, "{what}");
        let first_pass = check_earlier(&dir, &m).map(|_| ()).unwrap_err().to_string();
        assert_eq!(first_pass, whole, "{what}");
        assert!(whole.contains(&dir.display().to_string()), "{what}: {whole}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A directory changed between the first pass and the second (the sweep
/// running in between) is an error naming it, not a silently different
/// result.
#[test]
fn files_changed_after_the_first_pass_are_refused() {
    let never = AtomicBool::new(false);
    let d = tmp("changed");
    let spec = sweep_spec(4);
    let points = run(&spec, 0..24, 2, &never, &|| {});
    let dir = d.join("dir");
    let m = write_dir(&dir, &spec, &points);
    let checked = check_earlier(&dir, &m).unwrap();
    edit(&dir, "sweep.csv", |l| {
        l.remove(4);
    });
    let mut stream = checked.stream();
    let err = loop {
        match stream.next_before(None) {
            Ok(Some(_)) => {}
            Ok(None) => panic!("a changed file read back without an error"),
            Err(e) => break e.to_string(),
        }
    };
    assert!(err.contains("changed after it was checked"), "{err}");
    assert!(err.contains(&dir.display().to_string()), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

fn capsim(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// `capsim sweep --resume` over an unfinished run whose rows were put out
/// of index order by hand, and `sweep merge` of such a shard: the same
/// files as the run in order (read whole); a broken earlier file is
/// refused before any work, naming it.
#[test]
fn resume_and_merge_of_rows_out_of_order_or_broken() {
    let d = tmp("cli");
    let full = d.join("full");
    ok(&capsim(&[&SMALL[..], &["--out", &s(&full)]].concat()));
    // An unfinished run: points 3 and 7 missing, the rest out of order.
    let part = d.join("part");
    copy_dir(&full, &part);
    for f in ["bifurcation.svg", "avg_velocity.svg", "index.html"] {
        let _ = std::fs::remove_file(part.join(f));
    }
    for f in ["sweep.csv", "poincare.csv"] {
        edit(&part, f, |l| {
            l.retain(|r| !["3", "7"].contains(&r.split(',').next().unwrap()));
            reverse_points(l);
        });
    }
    let m = std::fs::read_to_string(full.join("manifest.json")).unwrap();
    let m = m
        .replace("\"done\": 12", "\"done\": 10")
        .replace("\"complete\": true", "\"complete\": false");
    std::fs::write(part.join("manifest.json"), m).unwrap();

    let broken = d.join("broken");
    copy_dir(&part, &broken);
    edit(&broken, "poincare.csv", |l| l[1] = l[1].replacen(',', ",zz", 3));
    let before = files(&broken);
    let o = capsim(&[&SMALL[..], &["--resume", "--out", &s(&broken)]].concat());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("{}:2:", broken.join("poincare.csv").display())), "{err}");
    assert!(files(&broken) == before, "a refused resume changed the earlier points");

    let o = capsim(&[&SMALL[..], &["--resume", "--out", &s(&part)]].concat());
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("12 points"));
    assert!(files(&part) == files(&full), "resumed over rows out of order");

    // Shards, one of them with its rows out of order.
    let shard = |i: &str, name: &str| {
        let out = d.join(name);
        ok(&capsim(&[&SMALL[..], &["--shard", i, "--out", &s(&out)]].concat()));
        out
    };
    let (a, b, c) = (shard("0/3", "a"), shard("1/3", "b"), shard("2/3", "c"));
    let merged = d.join("merged");
    ok(&capsim(&["sweep", "merge", &s(&c), &s(&a), &s(&b), "--out", &s(&merged)]));
    assert!(files(&merged) == files(&full), "merged shards differ from the unsharded sweep");
    for f in ["sweep.csv", "poincare.csv"] {
        edit(&b, f, reverse_points);
    }
    let merged2 = d.join("merged2");
    ok(&capsim(&["sweep", "merge", &s(&b), &s(&c), &s(&a), "--out", &s(&merged2)]));
    assert!(files(&merged2) == files(&full), "a shard out of order merged differently");
    let _ = std::fs::remove_dir_all(&d);
}

/// A hand-edited sweep.csv is refused saying what is wrong: a value that
/// is not a number says so, a renamed column is the header's line (it was
/// blamed on line 2 as an empty value), an unknown outcome lists the
/// valid ones.
#[test]
fn a_hand_edited_sweep_csv_says_what_is_wrong_and_where() {
    let spec = fig3_rho(0.5, 1.0, 2, 2, 2);
    let never = AtomicBool::new(false);
    let points = run(&spec, 0..2, 1, &never, &|| {});
    let base = tmp("edited");
    let err = |edit_rows: &dyn Fn(&mut Vec<String>)| {
        let d = base.join(format!("d{}", std::time::UNIX_EPOCH.elapsed().unwrap().as_nanos()));
        write_dir(&d, &spec, &points);
        edit(&d, "sweep.csv", |l| edit_rows(l));
        read_points(&d).unwrap_err().to_string()
    };
    // The first row's cell of column `name` set to `to`.
    let set = |name: &'static str, to: &'static str| {
        move |l: &mut Vec<String>| {
            let i = l[0].split(',').position(|c| c == name).unwrap();
            let mut cells: Vec<String> = l[1].split(',').map(String::from).collect();
            cells[i] = to.into();
            l[1] = cells.join(",");
        }
    };
    let e = err(&set("avg_velocity_m_s", "abc"));
    assert!(e.contains("sweep.csv:2: column avg_velocity_m_s: `abc` is not a number"), "{e}");
    let e = err(&|l| l[0] = l[0].replacen("index", "idx", 1));
    assert!(e.contains("sweep.csv:1: the header has no column `index`"), "{e}");
    let e = err(&set("outcome", "weird"));
    assert!(e.contains("outcome `weird`: must be ok, liftoff"), "{e}");
    let _ = std::fs::remove_dir_all(&base);
}
