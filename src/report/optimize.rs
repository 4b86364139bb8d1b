//! The profile-optimisation report (`capsim optimize`, validation/OPTIMIZE.md).

use std::fmt::Write as _;

use crate::analysis::optimize::Candidate;
use crate::study::optimize::OptimizeStudy;

fn row(s: &mut String, name: &str, c: &Candidate, rapier_cm: f64) {
    let _ = writeln!(
        s,
        "| {name} | {:.4} | {:.3} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {} |",
        c.theta0_rad,
        c.p2_over_p1,
        c.t_s.iter().map(|t| format!("{t:.3}")).collect::<Vec<_>>().join(", "),
        c.cycle.displacement_m * 100.0,
        rapier_cm,
        c.cycle.abs_energy_j,
        c.travel_per_energy_m_j,
        c.cycle.max_abs_torque_nm,
        c.constraints.min_normal_n,
        c.constraints.min_cone_margin_n,
        if c.feasible { "yes" } else { "no" }
    );
}

/// The report of an optimisation study (validation/OPTIMIZE.md).
pub fn markdown(st: &OptimizeStudy) -> String {
    let (goal, energy_limit_j) = (st.settings.goal, st.settings.energy_limit_j);
    let goal_text = match goal {
        crate::analysis::optimize::Goal::TravelPerEnergy => {
            ("travel-per-energy", "travel per cycle per unit ∫abs(Tθ̇) dt".to_string())
        }
        crate::analysis::optimize::Goal::Travel => (
            "travel",
            format!("travel per cycle with ∫abs(Tθ̇) dt ≤ {} J per cycle", fixed4(energy_limit_j)),
        ),
    };
    let mut s = String::new();
    let _ = writeln!(s, "# Optimising the motion profile\n");
    let _ = writeln!(
        s,
        "Regenerate with `cargo run --release -- optimize {} --goal {} --report FILE`. Objective: {} (cycle 2 of a two-cycle ODE run), with penalties for the normal force (eq. 9) and the friction cone in the restoring stage (eq. 11) along the profile, and |T| ≤ {} N m. argmin Nelder–Mead over (θ0, P2/P1, ln of the seven phase durations), starting from each scene's own profile (Table 1's timings). Each system gets the profile best suited to it.\n",
        st.scenes.join(" "),
        goal_text.0,
        goal_text.1,
        crate::error::num(st.settings.torque_limit_nm)
    );
    let _ = writeln!(
        s,
        "| scene | profile | θ0 [rad] | P2/P1 | t1 … t7 [s] | travel/cycle ODE [cm] | rapier [cm] | energy/cycle [J] | travel/energy [m/J] | max abs T [N m] | min N [N] | min cone margin [N] | feasible |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for o in &st.results {
        let r = &o.result;
        row(&mut s, &format!("{} | Table 1 timings", o.scene), &r.start, o.rapier_start_cm);
        row(
            &mut s,
            &format!("{} | optimum ({} evaluations)", o.scene, r.evaluations),
            &r.best,
            o.rapier_best_cm,
        );
    }
    let best: Vec<(&String, &crate::analysis::optimize::OptimizeResult)> =
        st.results.iter().map(|o| (&o.scene, &o.result)).collect();
    for o in &st.results {
        let (scene, r) = (&o.scene, &o.result);
        let (a, b) = (r.start.travel_per_energy_m_j, r.best.travel_per_energy_m_j);
        let moves = |c: &crate::analysis::tracking::CycleMetrics| {
            c.displacement_m.abs() >= o.no_travel_m && c.displacement_m.is_finite()
        };
        // A factor between travels of one direction only: with one of them
        // nil (no friction: μ = 0 gives rounding noise) or of the other
        // sign, it is meaningless (0/0 printed "a factor -89.84").
        let change = if moves(&r.start.cycle) && moves(&r.best.cycle) && (a > 0.0) == (b > 0.0) {
            format!(
                "{} travel per unit energy by a factor {:.2}",
                if b.abs() >= a.abs() { "raises" } else { "lowers" },
                b / a
            )
        } else {
            let under = format!(" (no travel: under {} a cycle)", micrometres(o.no_travel_m));
            let nil = |c| if moves(c) { String::new() } else { under.clone() };
            format!(
                "takes travel per unit energy from {} m/J{} to {} m/J{}",
                crate::report::markdown::e(a),
                nil(&r.start.cycle),
                crate::report::markdown::e(b),
                nil(&r.best.cycle)
            )
        };
        let _ = writeln!(
            s,
            "\n`{scene}`: against Table 1's timings the optimum {change}{}.",
            if r.best.feasible {
                ""
            } else {
                "; **the optimum is not feasible** (the penalty did not remove every violation)"
            }
        );
    }
    if best.len() == 2 {
        let (a0, b0) = (&best[0].1.best, &best[1].1.best);
        let _ = writeln!(
            s,
            "\nEach with its own best profile, five cycles: `{}` travels {:.4} cm for {:.4} J, `{}` {:.4} cm for {:.4} J (the paper: 20.7588 cm for 0.5525 J against 17.4865 cm for 0.6435 J).",
            best[0].0,
            5.0 * a0.cycle.displacement_m * 100.0,
            5.0 * a0.cycle.abs_energy_j,
            best[1].0,
            5.0 * b0.cycle.displacement_m * 100.0,
            5.0 * b0.cycle.abs_energy_j
        );
    }
    s
}

/// A small length as the report says it: `3 µm`, `0.3 µm`.
fn micrometres(m: f64) -> String {
    format!("{} µm", crate::error::num(m * 1e6))
}

/// A limit to four decimals where that shows it (`0.1200`), else in
/// exponent form (1e-300 printed `0.0000`).
fn fixed4(v: f64) -> String {
    if (1e-3..1e6).contains(&v.abs()) { format!("{v:.4}") } else { crate::error::num(v) }
}
