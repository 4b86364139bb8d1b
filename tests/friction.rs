//! Regression tests on friction parameters, on both engines.

mod common;

use capsim::model::Mode;
use capsim::validate::friction::{self, GridRow};
use common::model;

/// Engines agree on a grid point: the suite's final-x tolerance (2–3e-4 m at
/// mu = 0.01) plus 1e-3 of the distance travelled (rapier's x error grows
/// with distance: the `anisotropic` case, ~6e-4 relative), and the stick
/// fraction within 0.01 (measured at most 0.004).
fn engines_agree(ode: &GridRow, rapier: &GridRow) -> Result<(), String> {
    let dx = (ode.net_displacement_m - rapier.net_displacement_m).abs();
    let lim = 2.5e-4 + 1e-3 * ode.net_displacement_m.abs();
    let ds = (ode.stick_fraction - rapier.stick_fraction).abs();
    if dx > lim || ds > 0.01 {
        return Err(format!(
            "| {} h={} mu={} | dx {dx:.3e} m (limit {lim:.3e}) | stick fraction {:.4} vs {:.4} |",
            ode.scene, ode.h, ode.mu, ode.stick_fraction, rapier.stick_fraction
        ));
    }
    Ok(())
}

#[test]
fn friction_grid_matches_golden_values_and_engines_agree() {
    let rows = friction::grid().unwrap();
    let golden = friction::golden().unwrap();
    let moved = friction::moved(&golden, &rows);
    assert!(
        moved.is_empty(),
        "friction grid moved against {} (regenerate with `capsim validate --update-golden` only after reading why):\n| point | metric | golden | now | change |\n| --- | --- | --- | --- | --- |\n{}",
        friction::GOLDEN_PATH,
        moved.join("\n")
    );
    let bad: Vec<String> =
        rows.chunks(2).filter_map(|p| engines_agree(&p[0], &p[1]).err()).collect();
    assert!(bad.is_empty(), "engines disagree:\n{}", bad.join("\n"));
}

#[test]
fn no_slip_threshold_agrees_with_the_static_force_balance_on_both_engines() {
    let mu_star = friction::no_slip_threshold("paper-fig6-rho0.9", &[]).unwrap();
    assert!(mu_star > 0.1 && mu_star < 0.5, "threshold {mu_star}");
    let run = |mu: f64| {
        let m =
            model("paper-fig6-rho0.9", &[&format!("params.mu={mu}"), "run.duration_periods=20"]);
        let a = capsim::ode::run(&m).unwrap();
        let b = capsim::rigid::run(&m).unwrap();
        let xa = a.samples.iter().map(|s| s.x_m.abs()).fold(0.0, f64::max);
        let xb = b.samples.iter().map(|s| s.x_m.abs()).fold(0.0, f64::max);
        (xa, xb)
    };
    let (xa, xb) = run(1.02 * mu_star);
    assert_eq!(xa, 0.0, "ODE moved above the threshold");
    assert!(xb < 1e-8, "rapier moved {xb:.3e} m above the threshold");
    let (xa, xb) = run(0.98 * mu_star);
    assert!(xa > 1e-6 && xb > 1e-6, "below the threshold both must slip: {xa:.3e} {xb:.3e}");
}

#[test]
fn friction_loss_never_decreases() {
    for scene in ["sticking-mu0.1", "paper-fig6-rho0.9"] {
        let m = model(scene, &["run.duration_periods=20"]);
        for t in [capsim::ode::run(&m).unwrap(), capsim::rigid::run(&m).unwrap()] {
            let worst = t
                .samples
                .windows(2)
                .map(|w| w[1].friction_loss_j - w[0].friction_loss_j)
                .fold(f64::INFINITY, f64::min);
            assert!(worst >= -1e-12, "{scene} {}: friction loss fell by {worst:.3e} J", t.engine);
        }
    }
}

#[test]
fn net_displacement_is_continuous_in_mu() {
    // Across the range where sticking sets in (grid points 0.05 and 0.1).
    let xs: Vec<f64> = (0..=20)
        .map(|i| {
            let mu = 0.05 + 0.0025 * i as f64;
            let m = model(
                "paper-fig6-rho0.9",
                &[&format!("params.mu={mu}"), "run.duration_periods=20"],
            );
            capsim::ode::run(&m).unwrap().last().unwrap().x_m
        })
        .collect();
    let range = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let jump = xs.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    assert!(
        jump <= 0.25 * range + 1e-6,
        "a jump of {jump:.3e} m in a range of {range:.3e} m: {xs:?}"
    );
}

#[test]
fn static_above_kinetic_holds_at_mu_s_and_slides_at_mu_k() {
    let m = model(
        "paper-fig6-rho0.9",
        &["params.mu_static=0.15", "params.mu_kinetic=0.1", "run.duration_periods=20"],
    );
    let t = capsim::ode::run(&m).unwrap();
    let mut sticks = 0;
    for s in &t.samples {
        let ratio = s.friction_force_n.abs() / s.normal_force_n;
        match s.mode {
            Mode::Stick => {
                sticks += 1;
                assert!(ratio <= 0.15 + 1e-12, "stick needs {ratio} > mu_s at {}", s.t_s);
            }
            _ => assert!((ratio - 0.1).abs() < 1e-12, "slip feels {ratio}, not mu_k, at {}", s.t_s),
        }
    }
    assert!(sticks > 0 && t.samples.iter().any(|s| s.mode == Mode::Stick && s.friction_force_n.abs() / s.normal_force_n > 0.1), "some stick must need more than mu_k");
    let r = capsim::rigid::run(&m).unwrap();
    let (xa, xb) = (t.last().unwrap().x_m, r.last().unwrap().x_m);
    assert!((xa - xb).abs() <= 2.5e-4 + 1e-3 * xa.abs(), "ODE {xa} vs rapier {xb}");
}

#[test]
fn anisotropic_friction_by_direction_on_both_engines() {
    let m = model(
        "paper-fig6-rho0.9",
        &["params.mu_forward=0.01", "params.mu_backward=0.03", "run.duration_periods=20"],
    );
    let t = capsim::ode::run(&m).unwrap();
    for s in &t.samples {
        let ratio = s.friction_force_n.abs() / s.normal_force_n;
        match s.mode {
            Mode::SlipPos => assert!((ratio - 0.01).abs() < 1e-12),
            Mode::SlipNeg => assert!((ratio - 0.03).abs() < 1e-12),
            Mode::Stick => {}
        }
    }
    let r = capsim::rigid::run(&m).unwrap();
    let (xa, xb) = (t.last().unwrap().x_m, r.last().unwrap().x_m);
    assert!((xa - xb).abs() <= 2.5e-4 + 1e-3 * xa.abs(), "ODE {xa} vs rapier {xb}");
    // Harder to slide back: the capsule goes further forward than on mu = 0.01.
    let iso = capsim::ode::run(&model("paper-fig6-rho0.9", &["run.duration_periods=20"])).unwrap();
    assert!(xa > iso.last().unwrap().x_m);
}

#[test]
fn friction_keys_are_validated() {
    let e = capsim::scene::load(
        "paper-fig6-rho0.9",
        &["params.mu_static=0.05".into(), "params.mu_kinetic=0.1".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("--set params.mu_static=0.05: ") && e.contains("below mu_kinetic"), "{e}");
    let e = capsim::scene::load("paper-fig6-rho0.9", &["params.mu_backward=-1".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set params.mu_backward=-1: ") && e.contains(">= 0"), "{e}");
}
