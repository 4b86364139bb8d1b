//! The profile-optimisation report (`capsim optimize`, validation/OPTIMIZE.md).

use std::fmt::Write as _;

use crate::analysis::optimize::{Candidate, Goal, optimize, with_profile};

pub type ReportError = Box<dyn std::error::Error + Send + Sync>;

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

/// Travel of cycle 2 on the rapier engine, cm.
fn rapier_cycle_cm(base: &crate::model::Model, c: &Candidate) -> Result<f64, ReportError> {
    let m = with_profile(base, c.theta0_rad, c.p2_over_p1, c.t_s)
        .ok_or("the profile does not build")?;
    let t = crate::rigid::run(&m)?;
    let cm = crate::analysis::tracking::cycle_metrics(&m, &t);
    Ok(cm.get(2).map_or(f64::NAN, |c| c.displacement_m * 100.0))
}

/// Optimise each scene's profile and report it against the scene's own.
pub fn optimize_report(
    scenes: &[String],
    sets: &[String],
    torque_limit_nm: f64,
    goal: Goal,
    energy_limit_j: f64,
    iters: u64,
) -> Result<String, ReportError> {
    let goal_text = match goal {
        crate::analysis::optimize::Goal::TravelPerEnergy => {
            ("travel-per-energy", "travel per cycle per unit ∫abs(Tθ̇) dt".to_string())
        }
        crate::analysis::optimize::Goal::Travel => (
            "travel",
            format!("travel per cycle with ∫abs(Tθ̇) dt ≤ {:.4} J per cycle", energy_limit_j),
        ),
    };
    let mut s = String::new();
    let _ = writeln!(s, "# Optimising the motion profile\n");
    let _ = writeln!(
        s,
        "Regenerate with `cargo run --release -- optimize {} --goal {} --report FILE`. Objective: {} (cycle 2 of a two-cycle ODE run), with penalties for the normal force (eq. 9) and the friction cone in the restoring stage (eq. 11) along the profile, and |T| ≤ {} N m. argmin Nelder–Mead over (θ0, P2/P1, ln of the seven phase durations), starting from each scene's own profile (Table 1's timings). Each system gets the profile best suited to it.\n",
        scenes.join(" "),
        goal_text.0,
        goal_text.1,
        torque_limit_nm
    );
    let _ = writeln!(
        s,
        "| scene | profile | θ0 [rad] | P2/P1 | t1 … t7 [s] | travel/cycle ODE [cm] | rapier [cm] | energy/cycle [J] | travel/energy [m/J] | max abs T [N m] | min N [N] | min cone margin [N] | feasible |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    let mut best = vec![];
    for scene in scenes {
        let base = crate::scene::load(scene, sets)?;
        let r = optimize(&base, torque_limit_nm, goal, energy_limit_j, iters)
            .map_err(|e| format!("{scene}: {e}"))?;
        row(
            &mut s,
            &format!("{scene} | Table 1 timings"),
            &r.start,
            rapier_cycle_cm(&base, &r.start)?,
        );
        row(
            &mut s,
            &format!("{scene} | optimum ({} evaluations)", r.evaluations),
            &r.best,
            rapier_cycle_cm(&base, &r.best)?,
        );
        best.push((scene.clone(), r));
    }
    for (scene, r) in &best {
        let _ = writeln!(
            s,
            "\n`{scene}`: against Table 1's timings the optimum {} travel per unit energy by a factor {:.2}{}.",
            if r.best.travel_per_energy_m_j >= r.start.travel_per_energy_m_j {
                "raises"
            } else {
                "lowers"
            },
            r.best.travel_per_energy_m_j / r.start.travel_per_energy_m_j,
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
    Ok(s)
}
