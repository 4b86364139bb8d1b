//! Motion generation and tracking (paper Secs. 4–5).

mod common;

use capsim::analysis::tracking::{check_constraints, cycle_metrics};
use common::model;

#[test]
fn the_ode_engine_tracks_the_profile() {
    for scene in ["table1-tracking", "pdc-tracking"] {
        let m = model(scene, &[]);
        let t = capsim::ode::run(&m).unwrap();
        let cm = cycle_metrics(&m, &t);
        assert_eq!(cm.len(), 6, "whole run + 5 cycles");
        // Computed torque with the exact model: only integration error remains.
        assert!(
            cm[0].rms_tracking_error_rad < 1e-8,
            "{scene}: RMS error {:.3e}",
            cm[0].rms_tracking_error_rad
        );
    }
}

#[test]
fn rapier_travels_within_5_percent_of_the_ode_on_both_tracking_scenes() {
    for scene in ["table1-tracking", "pdc-tracking"] {
        let m = model(scene, &[]);
        let a = capsim::ode::run(&m).unwrap();
        let b = capsim::rigid::run(&m).unwrap();
        let (xa, xb) = (a.last().unwrap().x_m, b.last().unwrap().x_m);
        assert!(xa.abs() > 0.01, "{scene}: the robot must travel");
        assert!((xa - xb).abs() <= 0.05 * xa.abs(), "{scene}: ODE {xa} vs rapier {xb}");
    }
}

#[test]
fn the_energy_bookkeeping_of_a_tracked_run_closes() {
    let m = model("table1-tracking", &[]);
    let s = capsim::trace::Summary::of(&capsim::ode::run(&m).unwrap());
    assert!(s.energy_residual_rel < 1e-8, "residual {:.3e}", s.energy_residual_rel);
    let r = capsim::trace::Summary::of(&capsim::rigid::run(&m).unwrap());
    assert!(r.energy_residual_rel < 5e-3, "rapier residual {:.3e}", r.energy_residual_rel);
}

#[test]
fn the_constraint_check_flags_a_violating_profile_and_passes_a_feasible_one() {
    // Table 1's timings on mu = 0.01: phase IV decelerates too hard to stay stuck.
    let bad = check_constraints(&model("table1-tracking", &[]), 2000).unwrap();
    assert!(!bad.ok && !bad.cone_violations.is_empty());
    let (t0, t1) = bad.cone_violations[0];
    assert!(
        t0 >= 0.275 - 1e-3 && t1 <= 0.9 + 1e-3,
        "violation {t0}..{t1} s should lie in phase IV"
    );
    // A rougher floor holds the restoring stage.
    let good = check_constraints(&model("table1-tracking", &["params.mu=0.2"]), 2000).unwrap();
    assert!(good.ok, "{good:?}");
    assert!(good.min_normal_n > 0.0);
}

#[test]
fn a_tracking_scene_rejects_harmonic_keys_and_bad_timings() {
    let e = capsim::scene::load("table1-tracking", &["params.h=1".into()]).unwrap_err().to_string();
    assert!(e.contains("--set params.h=1: ") && e.contains("tracking controller"), "{e}");
    let e = capsim::scene::load("table1-tracking", &["control.t_s=[0.1, 0.2]".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set control.t_s=[0.1, 0.2]: ") && e.contains("7 phase end times"), "{e}");
}

#[test]
fn the_optimiser_finds_a_feasible_profile_that_travels_further_at_bounded_energy() {
    use capsim::analysis::optimize::{Goal, optimize};
    let base = model("table1-tracking", &[]);
    let r = optimize(&base, 0.5037, Goal::Travel, 0.1105, 150).unwrap();
    assert!(r.best.feasible, "{:?}", r.best.constraints);
    assert!(r.best.cycle.abs_energy_j <= 0.1105 * 1.01);
    assert!(r.best.cycle.max_abs_torque_nm <= 0.5037 * 1.01);
    assert!(
        r.best.cycle.displacement_m > 0.01,
        "travel {:.4} m per cycle",
        r.best.cycle.displacement_m
    );
    assert!(r.evaluations > 100);
}

/// The names `capsim track` checks before its study are the files the
/// study's report writes (both normal forces, one scene).
#[test]
fn the_tracking_files_checked_before_the_work_are_those_written() {
    let models: Vec<_> = ["rigid", "paper"]
        .iter()
        .map(|nf| model("table1-tracking", &[&format!("model.normal_force={nf}")]))
        .collect();
    let study = capsim::study::tracking::tracking(&models).unwrap();
    let written: Vec<String> =
        capsim::report::tracking::files(&study).unwrap().names().map(String::from).collect();
    let cases: Vec<_> = models.iter().map(|m| (m.name(), m.normal_force())).collect();
    let mut checked = capsim::report::tracking::file_names(&cases);
    let mut written_sorted = written.clone();
    checked.sort();
    written_sorted.sort();
    assert_eq!(checked, written_sorted);
}

/// A stiff gain (kp = 1e10 s⁻²) makes the ODE's steps ~1e-5 in τ around
/// τ ≈ 103 (t = 18.03 s), where a stick phase's guard minimum was searched
/// to 1e-15 in τ, finer than the doubles there: the run never ended. It ends.
#[test]
fn a_stiff_tracking_gain_runs_to_its_end() {
    let (t, s) = common::ode(
        "table1-tracking",
        &["control.kp_per_s2=1e10", "run.duration_s=18.1", "run.output_interval_s=0.1"],
    );
    assert_eq!(s.status, capsim::trace::Status::Ok);
    assert!((t.samples.last().unwrap().t_s - 18.1).abs() < 1e-9);
}
