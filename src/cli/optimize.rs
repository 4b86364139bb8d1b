use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use capsim::analysis::optimize::{Candidate, optimize, with_profile};
use capsim::trace::csv::write_atomic;

#[derive(Args)]
pub struct OptimizeArgs {
    /// Tracking scenes (default: table1-tracking pdc-tracking, each given the
    /// profile best suited to it).
    pub scenes: Vec<String>,
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Bound on |T|, N m (default: the paper's PDC maximum, 0.5037).
    #[arg(long, default_value_t = 0.5037)]
    pub torque_limit_nm: f64,
    #[arg(long, value_enum, default_value = "travel-per-energy")]
    pub goal: capsim::analysis::optimize::Goal,
    /// With --goal travel: the bound on ∫|Tθ̇| dt per cycle, J (default: the
    /// paper's 0.5525 J over five cycles).
    #[arg(long, default_value_t = 0.5525 / 5.0)]
    pub energy_limit_j: f64,
    /// Nelder–Mead iterations.
    #[arg(long, default_value_t = 300)]
    pub iters: u64,
    /// Write the Markdown report here (e.g. validation/OPTIMIZE.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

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
fn rapier_cycle_cm(base: &capsim::model::Model, c: &Candidate) -> anyhow::Result<f64> {
    let m = with_profile(base, c.theta0_rad, c.p2_over_p1, c.t_s)
        .ok_or_else(|| anyhow::anyhow!("profile"))?;
    let t = capsim::rigid::run(&m)?;
    let cm = capsim::analysis::tracking::cycle_metrics(&m, &t);
    Ok(cm.get(2).map_or(f64::NAN, |c| c.displacement_m * 100.0))
}

pub fn optimize_cmd(a: OptimizeArgs) -> anyhow::Result<ExitCode> {
    let scenes = if a.scenes.is_empty() {
        vec!["table1-tracking".to_string(), "pdc-tracking".to_string()]
    } else {
        a.scenes.clone()
    };
    let goal = match a.goal {
        capsim::analysis::optimize::Goal::TravelPerEnergy => {
            ("travel-per-energy", "travel per cycle per unit ∫abs(Tθ̇) dt".to_string())
        }
        capsim::analysis::optimize::Goal::Travel => (
            "travel",
            format!("travel per cycle with ∫abs(Tθ̇) dt ≤ {:.4} J per cycle", a.energy_limit_j),
        ),
    };
    let mut s = String::new();
    let _ = writeln!(s, "# Optimising the motion profile\n");
    let _ = writeln!(
        s,
        "Regenerate with `cargo run --release -- optimize {} --goal {} --report FILE`. Objective: {} (cycle 2 of a two-cycle ODE run), with penalties for the normal force (eq. 9) and the friction cone in the restoring stage (eq. 11) along the profile, and |T| ≤ {} N m. argmin Nelder–Mead over (θ0, P2/P1, ln of the seven phase durations), starting from each scene's own profile (Table 1's timings). Each system gets the profile best suited to it.\n",
        scenes.join(" "),
        goal.0,
        goal.1,
        a.torque_limit_nm
    );
    let _ = writeln!(
        s,
        "| scene | profile | θ0 [rad] | P2/P1 | t1 … t7 [s] | travel/cycle ODE [cm] | rapier [cm] | energy/cycle [J] | travel/energy [m/J] | max abs T [N m] | min N [N] | min cone margin [N] | feasible |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    let mut best = vec![];
    for scene in &scenes {
        let base = capsim::scene::load(scene, &a.set)?;
        let r = optimize(&base, a.torque_limit_nm, a.goal, a.energy_limit_j, a.iters)
            .map_err(|e| anyhow::anyhow!("{scene}: {e}"))?;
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
    match &a.report {
        Some(p) => {
            write_atomic(p, s.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{s}"),
    }
    Ok(ExitCode::SUCCESS)
}
