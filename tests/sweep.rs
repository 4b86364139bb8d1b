//! Sweeps: determinism across thread counts, shards, cancellation, locating.

use std::process::Command;
use std::sync::atomic::AtomicBool;

use capsim::analysis::locate::{Feature, locate};
use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{SweepSpec, linspace, poincare_csv, run, sweep_csv};
use capsim::engine::Engine;

fn small(param: &str, a: f64, b: f64, n: usize) -> SweepSpec {
    let s = SectionSettings { transient_periods: 30, record_periods: 10, ..Default::default() };
    SweepSpec::new("paper-fig3", &[], param, linspace(a, b, n), Engine::Ode, s).unwrap()
}

#[test]
fn results_are_bit_identical_for_any_thread_count() {
    let spec = small("params.rho", 0.5, 2.0, 8);
    let never = AtomicBool::new(false);
    let one = run(&spec, 0..8, 1, &never, &|| {});
    let two = run(&spec, 0..8, 2, &never, &|| {});
    assert_eq!(sweep_csv(&one, "params.rho").unwrap(), sweep_csv(&two, "params.rho").unwrap());
    assert_eq!(poincare_csv(&one).unwrap(), poincare_csv(&two).unwrap());
    assert!(one.iter().all(|p| p.section.points.len() == 11));
}

#[test]
fn a_cancelled_sweep_returns_what_it_finished() {
    let spec = small("params.rho", 0.5, 2.0, 4);
    let cancelled = AtomicBool::new(true);
    assert!(run(&spec, 0..4, 1, &cancelled, &|| {}).is_empty());
}

#[test]
fn invalid_values_become_error_rows_not_a_crash() {
    let spec = small("params.rho", -1.0, 1.0, 3);
    let never = AtomicBool::new(false);
    let pts = run(&spec, 0..3, 1, &never, &|| {});
    assert_eq!(pts[0].section.outcome.label(), "error");
    assert_eq!(pts[2].section.outcome.label(), "ok");
}

/// Near mu = 0.0731 (paper-fig6-rho0.9) the steady state starts to stick
/// once a period; the onset is bracketed to 1e-4.
#[test]
fn stick_onset_is_located_to_1e_4() {
    let s = SectionSettings { transient_periods: 50, record_periods: 20, ..Default::default() };
    let spec = SweepSpec::new(
        "paper-fig6-rho0.9",
        &[],
        "params.mu",
        linspace(0.070, 0.076, 3),
        Engine::Ode,
        s,
    )
    .unwrap();
    let never = AtomicBool::new(false);
    let pts = run(&spec, 0..3, 0, &never, &|| {});
    let found = locate(&spec, &pts, Feature::StickOnset, 1e-4);
    assert_eq!(found.len(), 1, "{found:?}");
    let l = &found[0];
    assert!(l.hi - l.lo <= 1e-4 && l.from == "no-stick" && l.to == "sticks");
    assert!(l.value > 0.0725 && l.value < 0.0735, "onset at {}", l.value);
}

#[test]
fn shards_merge_into_the_full_sweep() {
    let bin = env!("CARGO_BIN_EXE_capsim");
    let tmp = std::env::temp_dir().join(format!("capsim-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let base = [
        "sweep",
        "paper-fig3",
        "--range",
        "0.5:2.0",
        "--steps",
        "6",
        "--transient",
        "20",
        "--record",
        "5",
    ];
    let go = |extra: &[&str]| {
        let o = Command::new(bin).args(base).args(extra).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let d = |n: &str| tmp.join(n).to_str().unwrap().to_string();
    go(&["--out", &d("full")]);
    go(&["--out", &d("s0"), "--shard", "0/2"]);
    go(&["--out", &d("s1"), "--shard", "1/2"]);
    let o = Command::new(bin)
        .args(["sweep", "merge", &d("s1"), &d("s0"), "--out", &d("merged")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["sweep.csv", "poincare.csv"] {
        let a = std::fs::read(tmp.join("full").join(f)).unwrap();
        let b = std::fs::read(tmp.join("merged").join(f)).unwrap();
        assert_eq!(a, b, "{f} differs after merge");
    }
    assert!(
        tmp.join("full/bifurcation.svg").is_file() && tmp.join("full/avg_velocity.svg").is_file()
    );
}

/// Ctrl-C (SIGINT) stops a sweep with a valid partial sweep.csv and exit 130.
#[test]
fn an_interrupted_sweep_leaves_a_valid_partial_csv() {
    let bin = env!("CARGO_BIN_EXE_capsim");
    let dir = std::env::temp_dir().join(format!("capsim-sigint-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut child = Command::new(bin)
        .args([
            "sweep",
            "paper-fig3",
            "--steps",
            "4000",
            "--threads",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let mut r = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>().unwrap();
    assert!(!rows.is_empty() && rows.len() < 4000, "{} rows", rows.len());
    // Finished points only, each a complete row.
    assert!(rows.iter().all(|row| row.len() == 12 && row.get(3) == Some("ok")));
}

/// A sweep's estimate is the sum of its points' own costs, which grow as
/// 1/ω: a sweep of ω down to 1e-3 is not estimated at its first point's
/// cost. A point refused as too long to integrate costs nothing (it is an
/// error row at once).
#[test]
fn a_sweeps_estimate_sums_each_points_cost() {
    let spec = small("params.omega", 1.7, 1e-3, 11);
    let all: Vec<usize> = (0..11).collect();
    let whole = spec.estimate_seconds(&all, 1).unwrap();
    let each: f64 = all.iter().map(|&i| spec.estimate_seconds(&[i], 1).unwrap()).sum();
    assert!((whole - each).abs() <= 1e-9 * each, "{whole} against {each}");
    let first = spec.estimate_seconds(&[0], 1).unwrap();
    assert!(whole > 100.0 * first, "{whole} against the first point's {first}");
    assert!((spec.estimate_seconds(&all, 2).unwrap() - whole / 2.0).abs() <= 1e-9 * whole);
    let refused = small("params.omega", 1.7, 1e-9, 2);
    assert_eq!(refused.estimate_seconds(&[1], 1), Some(0.0));
}

/// A map too large to cost every point is sampled over both axes: a stride
/// through its rows saw some columns only, and a map whose second axis is
/// ω down to 1e-3 was estimated ~40 times too low.
#[test]
fn a_large_maps_estimate_samples_both_axes() {
    let exact = |m: &SweepSpec, ix: &[usize]| -> f64 {
        ix.iter().map(|&i| m.estimate_seconds(&[i], 1).unwrap()).sum()
    };
    let map = small("params.rho", 0.5, 1.5, 400)
        .with_second("params.omega", linspace(1.7, 1e-3, 10))
        .unwrap();
    let all: Vec<usize> = (0..map.len()).collect();
    assert!(all.len() > capsim::analysis::sweep::ESTIMATE_POINTS);
    let (sampled, whole) = (map.estimate_seconds(&all, 1).unwrap(), exact(&map, &all));
    assert!((0.5..2.0).contains(&(sampled / whole)), "{sampled} against {whole}");
    // A shard (a run of rows) is costed as its own rows, not as the map's.
    let map = small("params.omega", 1.7, 1e-3, 400)
        .with_second("params.rho", linspace(0.5, 1.5, 10))
        .unwrap();
    for shard in [&all[..2500], &all[2500..]] {
        let (sampled, want) = (map.estimate_seconds(shard, 1).unwrap(), exact(&map, shard));
        assert!((0.5..2.0).contains(&(sampled / want)), "{sampled} against {want}");
    }
}

/// located.csv and the lines the sweep prints name a feature as `--locate`
/// does (`stick-onset`; they wrote Rust's `StickOnset`).
#[test]
fn located_features_are_named_as_the_flag_names_them() {
    let out = std::env::temp_dir().join(format!("capsim-located-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_capsim"))
        .args(["sweep", "paper-fig3", "--range", "0.7:0.9", "--steps", "5", "--transient", "50"])
        .args(["--record", "5", "--locate", "stick-onset", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{said}");
    assert!(said.contains("stick-onset: params.rho = 0.78384 (no-stick -> sticks)"), "{said}");
    let csv = std::fs::read_to_string(out.join("located.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows.iter().all(|r| r.starts_with("stick-onset,")), "{csv}");
    std::fs::remove_dir_all(&out).unwrap();
}

/// A whole-number key can be swept (its points were refused as "not
/// floating point `1.0`"), its values set as TOML integers; a value that is
/// not whole is an error row saying so, named with the point.
#[test]
fn a_whole_number_key_is_swept_with_whole_values() {
    use capsim::analysis::poincare::SectionSettings;
    use capsim::analysis::sweep::{SweepSpec, linspace};
    let settings =
        SectionSettings { transient_periods: 1, record_periods: 1, ..SectionSettings::default() };
    let spec = |a, b, n| {
        SweepSpec::new(
            "paper-fig3",
            &["engine.dt_s=1e-3".to_string()],
            "engine.substeps",
            linspace(a, b, n),
            capsim::engine::Engine::Rapier,
            settings,
        )
    };
    let sp = spec(1.0, 3.0, 3).unwrap();
    for v in [1.0, 2.0, 3.0] {
        let m = sp.model_at(v).unwrap_or_else(|e| panic!("{v}: {e}"));
        assert_eq!(m.engine().substeps as f64, v);
    }
    let sp = spec(1.0, 2.0, 3).unwrap();
    let e = sp.model_at(1.5).unwrap_err().to_string();
    assert!(e.contains("engine.substeps = 1.5 (a point of the sweep)"), "{e}");
    assert!(e.contains("whole number"), "{e}");
}
