//! Sweeps stream their rows: each point's rows reach the staging directory
//! as it finishes (in index order), byte for byte the files an in-memory
//! render of all points writes.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use capsim::analysis::sweep::{SweepPoint, SweepSpec, linspace, run, run_ordered};
use capsim::analysis::sweep_stream::{SectionDots, SweepWriter};
use capsim::report::sweep::{MapCells, SweepOutput, bifurcation_stride};

mod common;
use common::sweep::{fig3_rho, manifest};

const BIN: &str = env!("CARGO_BIN_EXE_capsim");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-stream-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The files of `points` streamed through a `SweepWriter` into `dir`, and
/// closed as `capsim sweep` closes them, against `SweepOutput::files`.
fn assert_streamed_as_rendered(dir: &Path, spec: &SweepSpec, points: &[SweepPoint]) {
    std::fs::create_dir_all(dir).unwrap();
    let m = manifest(spec, points.len());
    let grid = spec.second.as_ref().map(|a| (spec.values.as_slice(), a.values.as_slice()));
    let want = SweepOutput { manifest: &m, points, grid }.files().unwrap();

    let mut w = SweepWriter::create(dir, &m, grid.is_some()).unwrap();
    // What `capsim sweep` keeps: every point of a sweep, a map's drawn cells.
    let mut kept = vec![];
    let mut cells = grid.map(|(v1, v2)| MapCells::new((v1.len(), v2.len())));
    for p in points {
        let back = w.push(p.clone()).unwrap();
        assert!(back.section.points.is_empty(), "section points kept");
        match &mut cells {
            Some(c) => c.add(back),
            None => kept.push(back),
        }
    }
    let written = w.finish().unwrap();
    assert_eq!(written.points, points.len());
    let ok = points.iter().filter(|p| p.section.outcome.label() == "ok").count();
    assert_eq!(written.ok, ok);
    let out = SweepOutput { manifest: &m, points: &kept, grid };
    let dots = match out.draws_bifurcation() {
        true => SectionDots::read(dir, bifurcation_stride(written.section_rows)).unwrap(),
        false => SectionDots::default(),
    };
    capsim::trace::csv::write_files(dir, &out.closing(&dots, cells.as_ref()).unwrap()).unwrap();

    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    let mut want_names: Vec<String> = want.names().map(String::from).collect();
    want_names.sort();
    assert_eq!(names, want_names);
    for (name, bytes) in want.iter() {
        let got = std::fs::read(dir.join(name)).unwrap();
        assert!(got == bytes, "{name} differs from the in-memory render");
    }
}

/// A sweep with error rows (rho < 0) and more section points than the
/// bifurcation diagram draws (so it thins them), a regime map, and an
/// unfinished sweep: each streamed file is the rendered one, byte for byte.
#[test]
fn streamed_files_are_the_in_memory_files_byte_for_byte() {
    let never = AtomicBool::new(false);
    let d = tmp("bytes");
    let spec = fig3_rho(-0.5, 3.0, 40, 20, 60);
    let points = run(&spec, 0..40, 2, &never, &|| {});
    let rows: usize = points.iter().map(|p| p.section.points.len()).sum();
    assert!(bifurcation_stride(rows) > 1, "{rows} section points are all drawn");
    assert!(points.iter().any(|p| p.section.outcome.label() == "error"));
    assert_streamed_as_rendered(&d.join("sweep"), &spec, &points);
    let mut some = points.clone();
    some.retain(|p| p.index % 3 != 1);
    assert_streamed_as_rendered(&d.join("partial"), &spec, &some);
    assert_streamed_as_rendered(&d.join("none"), &spec, &[]);

    let map = fig3_rho(0.5, 1.5, 4, 20, 5).with_second("params.v", linspace(0.2, 2.0, 3)).unwrap();
    let points = run(&map, 0..12, 2, &never, &|| {});
    assert_streamed_as_rendered(&d.join("map"), &map, &points);
    let _ = std::fs::remove_dir_all(&d);
}

/// The sink gets each point in index order while later ones are still to
/// run: a cancel at the first point leaves most of a 200-point sweep
/// unstarted, and every point computed was handed over.
#[test]
fn points_reach_the_sink_in_index_order_before_the_sweep_ends() {
    let spec = fig3_rho(0.5, 2.0, 200, 2, 2);
    let cancel = AtomicBool::new(false);
    let computed = AtomicUsize::new(0);
    let idx: Vec<usize> = (0..200).collect();
    let mut got = vec![];
    run_ordered(
        &spec,
        &idx,
        1,
        &cancel,
        &|| {
            computed.fetch_add(1, Ordering::Relaxed);
        },
        &mut |p| {
            got.push(p.index);
            cancel.store(true, Ordering::Relaxed);
            Ok(())
        },
    )
    .unwrap();
    assert!(!got.is_empty() && got.len() < 200, "{} of 200 points handed over", got.len());
    assert_eq!(got, (0..got.len()).collect::<Vec<_>>(), "not in index order");
    assert_eq!(computed.load(Ordering::Relaxed), got.len(), "a computed point was dropped");
}

/// A sink that panics (a bug, not an error) ends the sweep with its panic
/// instead of leaving the workers waiting for their turn: the run returns
/// within the watchdog's minute (it hung before).
#[test]
fn a_sink_that_panics_does_not_leave_the_workers_waiting() {
    let (done, finished) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let spec = fig3_rho(0.5, 2.0, 400, 2, 2);
        let idx: Vec<usize> = (0..400).collect();
        let never = AtomicBool::new(false);
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_ordered(&spec, &idx, 2, &never, &|| {}, &mut |_| panic!("the sink's own bug"))
        }));
        let _ = done.send(outcome.is_err());
    });
    let panicked = finished.recv_timeout(std::time::Duration::from_secs(60));
    assert_eq!(panicked, Ok(true), "run_ordered did not end with the sink's panic");
}

/// `capsim sweep`: section rows are on disk in the staging directory while
/// the sweep runs (they were rendered in memory at the end before); a
/// SIGINT then commits the finished points, an unfinished sweep.
#[test]
fn rows_are_on_disk_in_the_staging_directory_while_the_sweep_runs() {
    let d = tmp("cli");
    let out = d.join("work");
    let mut child = Command::new(BIN)
        .args(["sweep", "paper-fig3", "--range", "0.3:3.0", "--steps", "160"])
        .args(["--transient", "800", "--record", "10", "--threads", "1"])
        .arg("--out")
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let staged = d.join(format!(".work.tmp-{}", child.id())).join("poincare.csv");
    let seen = loop {
        if child.try_wait().unwrap().is_some() {
            break false;
        }
        if std::fs::metadata(&staged).is_ok_and(|m| m.len() > 0) {
            break true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let code = child.wait().unwrap().code();
    assert!(seen, "the sweep ended before any of its rows was on disk");
    assert!(killed.success());
    assert_eq!(code, Some(130));
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"complete\": false"), "{manifest}");
    let _ = std::fs::remove_dir_all(&d);
}
