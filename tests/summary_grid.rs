//! Every summary figure comes from the solution itself, not from the printed
//! samples: the same run at output intervals from 1 ms to 10 s has the same
//! summary (exact 0.8 T, switches, monitored normal force, last instant).

use capsim::engine::Engine;
use capsim::trace::{Summary, recorder::Recorder};

fn summary(engine: Engine, interval: &str, extra: &[&str]) -> Summary {
    let mut sets =
        vec![format!("run.output_interval_s={interval}"), "run.duration_periods=20".into()];
    sets.extend(extra.iter().map(|s| s.to_string()));
    let m = capsim::scene::load("paper-fig6-rho0.9", &sets).unwrap();
    let dir = std::env::temp_dir().join(format!(
        "capsim-grid-{}-{interval}-{}",
        std::process::id(),
        engine.name()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let none = |_: f64| {};
    let mut rec = Recorder::create(&m, &dir, &none).unwrap();
    let meta = engine.run_streaming(&m, &mut rec).unwrap();
    let (s, closing) = rec.finish(m.name(), &meta);
    closing.wait().unwrap();
    // The in-memory path gives the same summary.
    let t = engine.run(&m).unwrap();
    let again = Summary::of(&t);
    assert_eq!(again.avg_velocity_m_s, s.avg_velocity_m_s);
    assert_eq!(again.min_normal_force_n, s.min_normal_force_n);
    let _ = std::fs::remove_dir_all(&dir);
    s
}

fn same(a: &Summary, b: &Summary, what: &str) {
    assert_eq!(a.final_x_m, b.final_x_m, "{what}: final x");
    assert_eq!(a.n_stick_phases, b.n_stick_phases, "{what}");
    assert_eq!(a.n_reversals, b.n_reversals, "{what}");
    assert_eq!(a.stick_time_s, b.stick_time_s, "{what}");
    assert_eq!(a.energy_residual_rel, b.energy_residual_rel, "{what}");
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
    assert!(
        rel(a.avg_velocity_m_s, b.avg_velocity_m_s) < 1e-12,
        "{what}: avg velocity {} vs {}",
        a.avg_velocity_m_s,
        b.avg_velocity_m_s
    );
    assert!(
        rel(a.min_normal_force_n, b.min_normal_force_n) < 1e-12,
        "{what}: min N {} vs {}",
        a.min_normal_force_n,
        b.min_normal_force_n
    );
}

#[test]
fn the_ode_summary_does_not_depend_on_the_output_interval() {
    let base = summary(Engine::Ode, "0.01", &[]);
    // 1e12 s, the largest interval a scene takes: the ends only.
    for dt in ["0.001", "0.5", "10", "1e12"] {
        same(&base, &summary(Engine::Ode, dt, &[]), dt);
    }
    // With a stick phase per period as well.
    let base = summary(Engine::Ode, "0.01", &["params.mu=0.1"]);
    assert!(base.n_stick_phases > 10);
    same(&base, &summary(Engine::Ode, "10", &["params.mu=0.1"]), "mu=0.1");
}

#[test]
fn the_rigid_body_summary_does_not_depend_on_the_output_interval() {
    let base = summary(Engine::Rapier, "0.01", &["run.duration_periods=5"]);
    for dt in ["0.5", "10"] {
        same(&base, &summary(Engine::Rapier, dt, &["run.duration_periods=5"]), dt);
    }
}

#[test]
fn a_run_shorter_than_the_snap_still_samples_its_start_and_balances() {
    // 1e-20 s: τ_end ~6e-20, once within the old absolute snap (1e-9) of
    // the start, which then went unsampled: one row, and a residual of 1.
    let m = capsim::scene::load("paper-fig3", &["run.duration_s=1e-20".into()]).unwrap();
    let t = Engine::Ode.run(&m).unwrap();
    assert_eq!(t.samples.len(), 2, "the start and the end");
    assert_eq!(t.samples[0].t_s, 0.0);
    assert!(t.samples[1].t_s > 0.0);
    let s = Summary::of(&t);
    // The balance cannot be resolved below the stored energies' rounding
    // (~1e-16 J); the run's work is 1e-39 J.
    assert!(s.energy_residual_rel < 1e-6, "{}", s.energy_residual_rel);
}
