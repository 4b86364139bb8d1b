//! Regime maps (`--param2`) and `--transient auto`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;

use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{MAP_COLUMNS, SweepSpec, linspace, run_indices};
use capsim::engine::Engine;

const BIN: &str = env!("CARGO_BIN_EXE_capsim");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn go(args: &[&str], out: &Path) {
    let o = Command::new(BIN).args(args).arg("--out").arg(out).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

const MAP: [&str; 16] = [
    "sweep",
    "paper-fig3",
    "--range",
    "0.5:2.0",
    "--steps",
    "3",
    "--param2",
    "params.v",
    "--range2",
    "0.6:1.2",
    "--steps2",
    "4",
    "--transient",
    "auto",
    "--record",
    "6",
];

/// map.csv has the documented columns, one row per grid point with the
/// second parameter varying fastest; three shards merge into the unsharded
/// map bit for bit (map.csv, sweep.csv, poincare.csv, manifest, heat maps).
#[test]
fn a_map_is_a_grid_and_its_shards_merge_bit_for_bit() {
    let d = tmp("map");
    let full = d.join("full");
    go(&MAP, &full);
    let mut r = csv::Reader::from_path(full.join("map.csv")).unwrap();
    assert_eq!(r.headers().unwrap().iter().collect::<Vec<_>>(), MAP_COLUMNS);
    let rows: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>().unwrap();
    assert_eq!(rows.len(), 12);
    let v = |i: usize, c: usize| rows[i][c].parse::<f64>().unwrap();
    let (v1, v2) = (linspace(0.5, 2.0, 3), linspace(0.6, 1.2, 4));
    assert_eq!((v(0, 0), v(0, 1)), (v1[0], v2[0]));
    assert_eq!((v(1, 0), v(1, 1)), (v1[0], v2[1]));
    assert_eq!((v(4, 0), v(4, 1)), (v1[1], v2[0]));
    assert_eq!((v(11, 0), v(11, 1)), (v1[2], v2[3]));
    for f in ["map_avg_velocity.svg", "map_stick_fraction.svg", "map_period.svg"] {
        let svg = std::fs::read_to_string(full.join(f)).unwrap();
        assert!(svg.matches("<rect").count() >= 12, "{f}: fewer cells than points");
    }
    let shards: Vec<PathBuf> = (0..3).map(|i| d.join(format!("s{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        go(&[&MAP[..], &["--shard", &format!("{i}/3")]].concat(), s);
    }
    let merged = d.join("merged");
    let mut args = vec!["sweep".to_string(), "merge".into()];
    args.extend(shards.iter().rev().map(|p| p.to_str().unwrap().to_string()));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    go(&a, &merged);
    for f in ["map.csv", "sweep.csv", "poincare.csv", "manifest.json", "map_period.svg"] {
        assert_eq!(
            std::fs::read(full.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f} differs after merge"
        );
    }
}

/// On period-1 points of paper-fig3 `--transient auto` stops long before a
/// 600-period transient and reaches the same steady state: section points
/// within 10 × the period tolerance (dimensionless θ, θ', X'; the stop rule
/// bounds the distance still to go by one tolerance, the factor covers the
/// estimate of the contraction rate) and the average velocity within the
/// same distance in X' (l ω_n × 10 tol), period and stick phases equal.
#[test]
fn auto_transient_reaches_the_long_transient_steady_state() {
    let tol = 1e-6;
    let values = linspace(0.3, 3.0, 6);
    let spec = |auto: bool, transient: usize| {
        let s = SectionSettings {
            transient_periods: transient,
            record_periods: 8,
            period_tol: tol,
            auto_transient: auto,
            ..Default::default()
        };
        SweepSpec::new("paper-fig3", &[], "params.rho", values.clone(), Engine::Ode, s).unwrap()
    };
    let never = AtomicBool::new(false);
    let idx: Vec<usize> = (0..values.len()).collect();
    let auto = run_indices(&spec(true, 1000), &idx, 2, &never, &|| {}).unwrap();
    let long = run_indices(&spec(false, 600), &idx, 2, &never, &|| {}).unwrap();
    let m = spec(false, 1).model_at(1.0).unwrap();
    let (l, wn) = (m.scale().l_m, m.scale().omega_n());
    let mut checked = 0;
    for (a, b) in auto.iter().zip(&long) {
        let (sa, sb) = (&a.section, &b.section);
        if sb.period != Some(1) {
            continue;
        }
        checked += 1;
        assert_eq!(sa.period, Some(1), "rho = {}", a.value);
        assert!(sa.transient_periods < 200, "rho = {}: {}", a.value, sa.transient_periods);
        let (pa, pb) = (sa.points.last().unwrap(), sb.points.last().unwrap());
        let d = [
            (pa.theta_rad - pb.theta_rad).abs(),
            (pa.theta_dot_rad_s - pb.theta_dot_rad_s).abs() / wn,
            (pa.x_dot_m_s - pb.x_dot_m_s).abs() / (l * wn),
        ];
        assert!(d.iter().all(|&x| x < 10.0 * tol), "rho = {}: {d:?}", a.value);
        let dv = (sa.avg_velocity_m_s - sb.avg_velocity_m_s).abs();
        assert!(dv < 10.0 * tol * l * wn, "rho = {}: velocity off by {dv}", a.value);
        assert_eq!(sa.stick_phases_per_period, sb.stick_phases_per_period);
        // Switching instants move by about the state error over the slip
        // velocity's O(1) slope: ~1e-5 of a period; 1e-4 leaves margin.
        assert!((sa.stick_fraction - sb.stick_fraction).abs() < 1e-4);
    }
    assert!(checked >= 4, "only {checked} period-1 points");
    // The section's period index continues after the transient it took.
    assert!(auto.iter().all(|p| p.section.points[0].k == p.section.transient_periods));
}
