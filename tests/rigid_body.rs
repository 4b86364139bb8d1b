//! The rapier model on problems with known answers, and against the ODE.

mod common;

use capsim::model::Mode;
use capsim::reference::centre_of_mass;
use capsim::rigid::{Variant, run_variant};
use common::model;

fn block() -> Variant {
    Variant { weld_pendulum: true, ..Variant::default() }
}

#[test]
fn sub_threshold_push_does_not_creep() {
    let m = model(
        "paper-fig6-rho0.9",
        &["params.h=0", "initial.theta_rad=0", "run.duration_s=100", "run.output_interval_s=1"],
    );
    let (p, mu) = (m.physical(), m.friction().static_fwd);
    let push = 0.5 * mu * (p.big_m_kg + p.m_kg) * p.g_m_s2;
    let t = run_variant(&m, block(), push).unwrap();
    let worst = t.samples.iter().map(|s| s.x_m.abs()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "the block crept {worst:.3e} m under half the breakaway force");
    assert!(t.samples.iter().skip(1).all(|s| s.mode == Mode::Stick));
}

#[test]
fn super_threshold_push_slides_with_the_coulomb_acceleration() {
    let m = model(
        "paper-fig6-rho0.9",
        &["params.h=0", "initial.theta_rad=0", "run.duration_s=10", "run.output_interval_s=0.5"],
    );
    let (p, mu) = (m.physical(), m.friction().kinetic_fwd);
    let total = p.big_m_kg + p.m_kg;
    let push = 1.1 * mu * total * p.g_m_s2;
    let a = (push - mu * total * p.g_m_s2) / total;
    let t = run_variant(&m, block(), push).unwrap();
    let last = t.last().unwrap();
    let expected = 0.5 * a * last.t_s * last.t_s;
    let rel = (last.x_m - expected).abs() / expected;
    assert!(rel < 0.01, "x(10 s) = {:.6e} m, analytic {expected:.6e} m ({rel:.2e})", last.x_m);
}

#[test]
fn frictionless_floor_keeps_the_centre_of_mass() {
    let m = model("paper-fig6-rho0.9", &["params.mu=0", "run.duration_s=10"]);
    let t = capsim::rigid::run(&m).unwrap();
    let lam = m.params().lambda;
    let l = m.scale().l_m;
    let c0 = centre_of_mass(lam, t.samples[0].theta_rad, t.samples[0].x_dimless);
    let worst = t
        .samples
        .iter()
        .map(|s| (centre_of_mass(lam, s.theta_rad, s.x_dimless) - c0).abs() * l)
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "centre of mass drifted {worst:.3e} m");
}

/// No gravity, cart held, no motor: θ̈ = −(kθ + cθ̇)/(m l² + I).
#[test]
fn spring_damper_free_decay_matches_the_damped_oscillator() {
    let m = model("table1-si", &["params.A_nm=0", "initial.theta_rad=0.3", "run.duration_s=5"]);
    let p = m.physical();
    let variant = Variant { gravity: false, fixed_shell: true, weld_pendulum: false };
    let t = run_variant(&m, variant, 0.0).unwrap();
    let inertia = p.m_kg * p.l_m * p.l_m + m.engine().pendulum_inertia_kgm2;
    let w0 = (p.k_nm_per_rad / inertia).sqrt();
    let zeta = p.c_nms_per_rad / (2.0 * (p.k_nm_per_rad * inertia).sqrt());
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact =
        |t: f64| 0.3 * (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
    let worst = t.samples.iter().map(|s| (s.theta_rad - exact(s.t_s)).abs()).fold(0.0, f64::max);
    // First order in dt (see validation/REPORT.md): ~1e-5 rad at dt = 1e-4 s.
    assert!(worst < 5e-5, "free decay differs by {worst:.3e} rad");
}

#[test]
fn paper_scene_agrees_with_the_ode_over_10_s() {
    let m = model("paper-fig6-rho0.9", &["run.duration_s=10"]);
    let a = capsim::ode::run(&m).unwrap();
    let b = capsim::rigid::run(&m).unwrap();
    assert_eq!(a.samples.len(), b.samples.len());
    let mut worst = 0.0f64;
    for (p, q) in a.samples.iter().zip(&b.samples) {
        assert!((p.t_s - q.t_s).abs() < 1e-9);
        worst = worst.max((p.theta_rad - q.theta_rad).abs());
    }
    let dx = (a.last().unwrap().x_m - b.last().unwrap().x_m).abs();
    // Issue 12's targets at the default settings (measured: 3.1e-7 rad,
    // 4.6e-7 m).
    assert!(worst <= 5e-5, "max |dtheta| = {worst:.3e} rad");
    assert!(dx <= 2e-5, "|dx(10 s)| = {dx:.3e} m");
}

/// max |Δθ| against the ODE of the paper scene with `sets`.
fn max_dtheta(sets: &[&str]) -> f64 {
    let m = model("paper-fig6-rho0.9", sets);
    let (a, b) = (capsim::ode::run(&m).unwrap(), capsim::rigid::run(&m).unwrap());
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(p, q)| (p.theta_rad - q.theta_rad).abs())
        .fold(0.0, f64::max)
}

/// Rapier's relax pass (the unbiased solve after the positions are
/// integrated) projects the bob's velocity onto the turned rod and takes a
/// share of θ̇ ∝ (1 − cos Δθ) every step, a damping ∝ θ̇³ dt that makes θ's
/// error first order in dt. The defaults have no relax pass; with one,
/// `engine.rate_compensation = "auto"` gives the rate back with the bob's
/// share m_c / (m + m_c) of the hinge's correction, on both robots, held and
/// sliding (docs/rigid.md). A conservative pendulum (no motor, no damper)
/// with the stiff default hinge, so that the projection is the only error
/// left.
#[test]
fn the_relax_pass_damping_is_absent_by_default_and_compensated_with_it() {
    let relax = ["engine.stabilization_iterations=1"];
    let off = ["engine.stabilization_iterations=1", "engine.rate_compensation=0"];
    for (robot, floor) in [
        ("engine.one_body=true", "params.mu=50"),
        ("engine.one_body=true", "params.mu=0"),
        ("engine.one_body=false", "params.mu=50"),
        ("engine.one_body=false", "params.mu=0"),
    ] {
        let base = [robot, floor, "params.h=0", "params.v=0", "run.duration_s=10"];
        let with = |extra: &[&str]| max_dtheta(&[&base[..], extra].concat());
        let (default, damped, compensated) = (with(&[]), with(&off), with(&relax));
        // Measured: 1.0e-6 to 4.0e-6 rad at the defaults and compensated,
        // 8.9e-5 to 1.8e-4 rad with the relax pass uncompensated.
        assert!(damped > 5e-5, "{robot} {floor}: relax pass, no compensation: {damped:.3e} rad");
        assert!(default < 0.1 * damped, "{robot} {floor}: defaults {default:.3e} rad");
        assert!(compensated < 0.1 * damped, "{robot} {floor}: compensated {compensated:.3e} rad");
    }
}

#[test]
fn rapier_trace_is_bit_identical_between_runs() {
    let m = model("sticking-mu0.1", &["run.duration_s=1"]);
    let a = capsim::trace::csv::trace_csv(&capsim::rigid::run(&m).unwrap()).unwrap();
    let b = capsim::trace::csv::trace_csv(&capsim::rigid::run(&m).unwrap()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_copied_state_steps_on_exactly_like_the_original() {
    // The engine state is data: a clone taken mid-run and stepped on gives
    // the same θ, x and contact force to the last bit as the original.
    let m = model("sticking-mu0.1", &["run.duration_s=1"]);
    let mut a = capsim::rigid::RigidState::new(&m, Variant::default(), 0.0);
    for _ in 0..500 {
        a.step(&m).unwrap();
    }
    let mut b = a.clone();
    for _ in 0..2000 {
        a.step(&m).unwrap();
        b.step(&m).unwrap();
    }
    assert_eq!(a.kinematics(), b.kinematics());
    assert_eq!(a.contact(), b.contact());
    assert_eq!(a.energies(), b.energies());
    assert_eq!(a.current_mode(), b.current_mode());
}

/// |Δx| against the ODE at the end of `scene` with `sets`.
fn final_dx(scene: &str, sets: &[&str]) -> f64 {
    let m = model(scene, sets);
    let (a, b) = (capsim::ode::run(&m).unwrap(), capsim::rigid::run(&m).unwrap());
    (a.last().unwrap().x_m - b.last().unwrap().x_m).abs()
}

/// Stepped with the old direction's kinetic coefficient, a shell that stops
/// and turns within one step is held at ẋ = 0 for the rest of it: an O(dt)
/// velocity lost per reversal, a steady drift of x on a case that reverses
/// every half period. `engine.reversal_friction` gives the step the exact
/// friction impulse (docs/rigid.md, "The reversal step").
#[test]
fn the_reversal_friction_removes_the_reversal_drift() {
    let off =
        final_dx("paper-fig7-rho0.7", &["run.duration_s=10", "engine.reversal_friction=false"]);
    let on = final_dx("paper-fig7-rho0.7", &["run.duration_s=10"]);
    // Measured at the defaults (on): 1.5e-7 m; off: 6.1e-6 m.
    assert!(off > 3e-6, "without the reversal friction |dx(10 s)| = {off:.3e} m");
    assert!(on < 0.1 * off, "|dx(10 s)| {on:.3e} m with, {off:.3e} m without");
}
