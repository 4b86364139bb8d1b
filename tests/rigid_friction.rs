//! Static friction in the rapier engine: the capsule is held exactly as long
//! as the friction that holding requires is inside the static cone (issue 12).

mod common;

use capsim::model::Mode;
use capsim::trace::Trace;
use common::model;

/// Issue 12's example: λ = 3.6, ρ = 1.2, v = 0.5, h = 1, ω = 1.9, rigid
/// normal force, θ0 = π/3 at rest; holding needs 0.0748 N per newton of
/// normal force at t = 0.
fn issue12(mu_static: f64) -> Vec<String> {
    [
        "params.rho=1.2",
        "params.v=0.5",
        "params.omega=1.9",
        "params.mu_kinetic=0.02",
        "run.duration_s=0.5",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("params.mu_static={mu_static}")])
    .collect()
}

fn both(sets: &[String]) -> (Trace, Trace) {
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let m = model("sticking-mu0.1", &refs);
    (capsim::ode::run(&m).unwrap(), capsim::rigid::run(&m).unwrap())
}

#[test]
fn a_start_inside_the_static_cone_sticks_as_long_as_the_ode_says() {
    // 0.0748 < 0.08: both engines hold from t = 0 and break away together
    // (the ODE at 0.209 s); one step of rapier is 1e-4 s, so 5 steps is
    // the event's resolution with margin. Before the holding rule rapier
    // broke away at t = 0 and slid for 0.13 s.
    let (ode, rapier) = both(&issue12(0.08));
    assert_eq!(ode.initial_mode, Mode::Stick);
    assert_eq!(rapier.initial_mode, Mode::Stick);
    let (a, b) = (ode.switches[0], rapier.switches[0]);
    assert_eq!((a.from, b.from), (Mode::Stick, Mode::Stick));
    assert_eq!(a.to, b.to);
    assert!((a.t_s - b.t_s).abs() < 5e-4, "break-away at {:.5} s (ODE {:.5} s)", b.t_s, a.t_s);
}

#[test]
fn a_start_just_outside_the_static_cone_breaks_away_at_once() {
    // 0.0748 > 0.074: no stick at t = 0 on either engine.
    let (ode, rapier) = both(&issue12(0.074));
    assert_ne!(ode.initial_mode, Mode::Stick);
    assert_eq!(rapier.initial_mode, ode.initial_mode);
}
