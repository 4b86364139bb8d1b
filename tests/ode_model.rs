//! The analytic model's physics: energy balance, momentum, sticking,
//! tolerance independence, lift-off, unit scaling.

mod common;

use capsim::model::Mode;
use capsim::reference::{centre_of_mass, forced_pendulum, horizontal_momentum};
use capsim::trace::Status;
use common::{model, ode};

#[test]
fn energy_balance_closes_at_rtol_1e10() {
    for (scene, sets) in [
        ("paper-fig6-rho0.9", vec![]),
        ("sticking-mu0.1", vec![]),
        ("paper-fig11-v5.0", vec!["model.normal_force=paper"]),
        ("paper-fig7-rho0.5", vec!["params.mu=0.3"]),
    ] {
        let (_, s) = ode(scene, &sets);
        assert!(
            s.energy_residual_rel < 1e-8,
            "{scene} {sets:?}: residual {:.3e}",
            s.energy_residual_rel
        );
        assert!(s.friction_loss_j >= 0.0 && s.damper_loss_j >= 0.0);
    }
}

#[test]
fn frictionless_floor_conserves_momentum_and_centre_of_mass() {
    let (t, s) = ode("paper-fig6-rho0.9", &["params.mu=0", "ode.rtol=1e-12", "ode.atol=1e-14"]);
    assert_eq!(s.n_stick_phases, 0, "nothing holds the cart at mu = 0");
    let m = model("paper-fig6-rho0.9", &[]);
    let (lam, sc) = (m.params().lambda, *m.scale());
    let p0 = &t.samples[0];
    let mom = |s: &capsim::trace::Sample| {
        horizontal_momentum(
            lam,
            s.theta_rad,
            s.theta_dot_rad_s / sc.omega_n(),
            s.x_dot_m_s / (sc.l_m * sc.omega_n()),
        )
    };
    let com0 = centre_of_mass(lam, p0.theta_rad, p0.x_dimless);
    let (mut worst_p, mut worst_c) = (0.0f64, 0.0f64);
    for s in &t.samples {
        worst_p = worst_p.max((mom(s) - mom(p0)).abs());
        worst_c = worst_c.max((centre_of_mass(lam, s.theta_rad, s.x_dimless) - com0).abs());
    }
    assert!(worst_p < 1e-9, "momentum drift {worst_p:.3e}");
    assert!(worst_c * sc.l_m < 1e-9, "centre of mass drift {:.3e} m", worst_c * sc.l_m);
}

#[test]
fn huge_friction_holds_the_cart_and_leaves_a_forced_pendulum() {
    let m = model("paper-fig6-rho0.9", &["params.mu=50"]);
    let t = capsim::ode::run(&m).unwrap();
    assert!(t.samples.iter().all(|s| s.x_m == 0.0 && s.x_dot_m_s == 0.0), "x must stay exactly 0");
    assert!(t.switches.is_empty() && t.initial_mode == Mode::Stick);
    let taus: Vec<f64> = t.samples.iter().map(|s| s.tau).collect();
    let theta = forced_pendulum(&m, &taus, 1e-12);
    let worst =
        t.samples.iter().zip(&theta).map(|(s, th)| (s.theta_rad - th).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-7, "theta differs from the forced pendulum by {worst:.3e}");
}

#[test]
fn sticking_run_is_tolerance_independent() {
    let (_, loose) = ode("sticking-mu0.1", &["ode.rtol=1e-9", "ode.atol=1e-11"]);
    let (_, tight) = ode("sticking-mu0.1", &["ode.rtol=1e-12", "ode.atol=1e-14"]);
    assert!(tight.n_stick_phases > 100, "expected real sticking, got {}", tight.n_stick_phases);
    assert_eq!(loose.n_stick_phases, tight.n_stick_phases);
    assert_eq!(loose.n_reversals, tight.n_reversals);
    let dx = (loose.final_X - tight.final_X).abs();
    assert!(dx < 1e-5, "final X differs by {dx:.3e}");
}

/// Near μ ≈ 0.0733 (paper-fig6-rho0.9) the steady state starts to stick once
/// a period, and the stick phases are very short (~6e-5 s, hundreds of times
/// shorter than a step at rtol 1e-6). Long steps must still find every one.
#[test]
fn short_stick_phases_are_not_missed_with_long_steps() {
    for mu in ["0.0732", "0.0733"] {
        let mu_set = format!("params.mu={mu}");
        let (t, tight) = ode("paper-fig6-rho0.9", &[&mu_set, "ode.rtol=1e-12", "ode.atol=1e-14"]);
        let shortest = t
            .phases()
            .iter()
            .filter(|p| p.2 == Mode::Stick)
            .map(|p| p.1 - p.0)
            .fold(f64::INFINITY, f64::min);
        let (_, loose) = ode(
            "paper-fig6-rho0.9",
            &[&mu_set, "ode.rtol=1e-6", "ode.atol=1e-8", "ode.max_step=1.0"],
        );
        assert!(tight.n_stick_phases > 50, "mu = {mu}: expected stick phases");
        assert!(shortest < 2e-4, "mu = {mu}: shortest stick {shortest:.3e} s is not short");
        let steps = loose.engine_stats["steps_accepted"].as_f64().unwrap();
        let mean_step_s = loose.duration_s / steps;
        assert!(shortest < mean_step_s / 50.0, "steps {mean_step_s:.3e} s are not long");
        assert_eq!(
            loose.n_stick_phases, tight.n_stick_phases,
            "mu = {mu}: shortest stick phase {shortest:.3e} s"
        );
    }
}

#[test]
fn switch_times_converge_with_tolerance() {
    let (a, _) =
        ode("sticking-mu0.1", &["ode.rtol=1e-11", "ode.atol=1e-13", "run.duration_periods=20"]);
    let (b, _) =
        ode("sticking-mu0.1", &["ode.rtol=1e-13", "ode.atol=1e-15", "run.duration_periods=20"]);
    assert_eq!(a.switches.len(), b.switches.len());
    let worst =
        a.switches.iter().zip(&b.switches).map(|(x, y)| (x.t_s - y.t_s).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "switch times move by {worst:.3e} s");
}

#[test]
fn liftoff_is_located_and_stops_the_run() {
    let (t, s) = ode("liftoff-demo", &[]);
    assert_eq!(s.status, Status::Liftoff);
    let tl = s.liftoff_t_s.expect("lift-off time");
    let last = t.last().unwrap();
    assert_eq!(last.t_s, tl, "the trace ends at the lift-off instant");
    assert!(last.normal_force_n.abs() < 1e-9, "N at lift-off = {:.3e}", last.normal_force_n);
    assert!(t.samples.iter().all(|p| p.t_s <= tl));
    let (_, s2) = ode("liftoff-demo", &["ode.rtol=1e-13", "ode.atol=1e-15"]);
    assert!((s2.liftoff_t_s.unwrap() - tl).abs() < 1e-9);
}

#[test]
fn si_and_dimensionless_scenes_give_the_same_trajectory() {
    let si = model("table1-si", &[]);
    let (d, sc) = (*si.params(), *si.scale());
    let sets = [
        format!("params.lambda={:e}", d.lambda),
        format!("params.rho={:e}", d.rho),
        format!("params.v={:e}", d.v),
        format!("params.h={:e}", d.h),
        format!("params.omega={:e}", d.omega),
        format!("params.m_kg={:e}", sc.m_kg),
        format!("params.l_m={:e}", sc.l_m),
        format!("params.g_m_s2={:e}", sc.g_m_s2),
        "params.mu=0.01".to_string(),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let a = capsim::ode::run(&si).unwrap();
    let (b, _) = ode("paper-fig11-v0.6", &sets);
    assert_eq!(a.samples.len(), b.samples.len());
    for (p, q) in a.samples.iter().zip(&b.samples) {
        assert!((p.t_s - q.t_s).abs() < 1e-12);
        assert!((p.theta_rad - q.theta_rad).abs() < 1e-9, "theta at {}", p.t_s);
        assert!((p.x_m - q.x_m).abs() < 1e-10, "x at {}", p.t_s);
        assert!((p.torque_nm - q.torque_nm).abs() < 1e-12);
    }
}

#[test]
fn trace_is_bit_identical_between_runs() {
    let (a, _) = ode("sticking-mu0.1", &["run.duration_periods=10"]);
    let (b, _) = ode("sticking-mu0.1", &["run.duration_periods=10"]);
    let ca = capsim::trace::csv::trace_csv(&a).unwrap();
    let cb = capsim::trace::csv::trace_csv(&b).unwrap();
    assert_eq!(ca, cb);
}

#[test]
fn trace_includes_the_final_instant() {
    let m = model("paper-fig6-rho0.9", &["run.duration_s=1.234", "run.output_interval_s=0.1"]);
    let t = capsim::ode::run(&m).unwrap();
    assert!((t.last().unwrap().t_s - 1.234).abs() < 1e-12);
    assert_eq!(t.samples.len(), 14); // 0, 0.1, ..., 1.2, then 1.234
}

/// Slip steps that a cheap screen shows far from every guard skip the
/// guard samples (and the 7th-order interpolant when no point is due in
/// them); that must not change a single switch, nor where a lift-off is
/// found, against every step checked in full. Sampled or not, the screened
/// run is the same.
#[test]
fn the_quiet_step_screen_changes_no_switch() {
    use capsim::ode::{OutputGrid, simulate, simulate_unscreened};
    let long_steps = ["ode.rtol=1e-6", "ode.atol=1e-8", "ode.max_step=1.0"];
    for (scene, sets) in [
        ("sticking-mu0.1", vec![]),
        ("paper-fig6-rho0.9", [&["params.mu=0.0733"][..], &long_steps].concat()),
        ("paper-fig7-rho0.5", vec![]),
        ("liftoff-demo", vec![]),
        ("liftoff-demo", long_steps.to_vec()),
    ] {
        let m = model(scene, &sets);
        let every_step = OutputGrid { start: 0.0, step: 1e-3, include_final: true };
        let none = OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
        let full = simulate_unscreened(&m, m.duration_tau(), none, &mut |_| {}).unwrap();
        for grid in [none, every_step] {
            let b = simulate(&m, m.duration_tau(), grid, &mut |_| {}).unwrap();
            assert_eq!(full.switches.len(), b.switches.len(), "{scene} {sets:?}");
            for (x, y) in full.switches.iter().zip(&b.switches) {
                assert_eq!((x.from, x.to), (y.from, y.to), "{scene}");
                assert!((x.tau - y.tau).abs() < 1e-9, "{scene}: {} vs {}", x.tau, y.tau);
            }
            assert_eq!(full.outcome, b.outcome, "{scene} {sets:?}");
            if grid.step.is_infinite() {
                assert!(
                    b.stats.rhs_evals < full.stats.rhs_evals,
                    "{scene}: the screen saved nothing"
                );
            }
        }
    }
}

/// A very light cart on a very rough floor: the slip equations lose their
/// determinant (Painlevé's paradox); the run stops with that error.
#[test]
fn painleve_is_reported_not_integrated_through() {
    let m = model("paper-fig6-rho0.9", &["params.lambda=0.01", "params.mu=2"]);
    let e = capsim::ode::run(&m).unwrap_err();
    assert!(matches!(e, capsim::error::SimError::Painleve { det, .. } if det <= 0.0), "{e}");
    // A huge mu that never lets the cart slip is fine.
    assert!(capsim::ode::run(&model("paper-fig6-rho0.9", &["params.mu=50"])).is_ok());
}

/// The output grid only reads the solution: a run sampled densely (with
/// the interpolant built on every step) takes the same steps, finds the
/// same switches and ends in the same state, to the bit, as a run with no
/// grid, also where stick phases are far shorter than a step and where the
/// capsule lifts off; so does the CLI's run with its monitor points.
#[test]
fn the_trajectory_does_not_depend_on_the_output_grid() {
    use capsim::ode::{OutputGrid, simulate};
    let cases: [(&str, &[&str]); 4] = [
        (
            "paper-fig6-rho0.9",
            &["params.mu=0.0733", "ode.rtol=1e-6", "ode.atol=1e-8", "ode.max_step=1.0"],
        ),
        ("sticking-mu0.1", &[]),
        ("liftoff-demo", &[]),
        ("table1-tracking", &["run.duration_s=2"]),
    ];
    for (scene, sets) in cases {
        let m = model(scene, sets);
        let end = m.duration_tau();
        let none = OutputGrid { start: 0.0, step: f64::INFINITY, include_final: true };
        let dense = OutputGrid { start: 0.0, step: end / 20_000.0, include_final: true };
        let mut n = 0usize;
        let a = simulate(&m, end, none, &mut |_| {}).unwrap();
        let b = simulate(&m, end, dense, &mut |_| n += 1).unwrap();
        // (liftoff-demo stops within 3 % of its duration.)
        assert!(n > 500, "{scene}: {n} grid points");
        assert_eq!(a.stats.accepted, b.stats.accepted, "{scene}: steps");
        assert_eq!(a.outcome, b.outcome, "{scene}");
        let switches = |r: &capsim::ode::RunInfo| {
            r.switches.iter().map(|s| (s.tau.to_bits(), s.from, s.to)).collect::<Vec<_>>()
        };
        assert_eq!(switches(&a), switches(&b), "{scene}: switches");
        assert!(!a.switches.is_empty(), "{scene}: no switch to compare");
        let bits = |r: &capsim::ode::RunInfo| r.last.y.map(f64::to_bits);
        assert_eq!((a.last.tau.to_bits(), bits(&a)), (b.last.tau.to_bits(), bits(&b)), "{scene}");
        // The CLI's run (its output grid, the normal-force monitor and the
        // mark at 0.8 T) ends where the plain solve does, switch for switch.
        let t = capsim::ode::run(&m).unwrap();
        let last = t.samples.last().unwrap();
        let end_state = [last.theta_rad, last.x_dimless].map(f64::to_bits);
        let y = &a.last.y;
        assert_eq!(end_state, [y[0], y[2]].map(f64::to_bits), "{scene}: the run's last sample");
        let s = m.scale();
        let times: Vec<u64> = a.switches.iter().map(|w| s.t_s(w.tau).to_bits()).collect();
        let run_times: Vec<u64> = t.switches.iter().map(|w| w.t_s.to_bits()).collect();
        assert_eq!(times, run_times, "{scene}: the run's switches");
    }
}
