//! The tracking report (`capsim track`, validation/TRACKING.md): both systems,
//! both normal-force variants, both engines; per-cycle metrics, constraint
//! margins, Fig. 14 plots, the paper's claims.

use std::fmt::Write as _;
use std::path::Path;

use crate::analysis::tracking::{CycleMetrics, check_constraints, cycle_metrics, profile_of};
use crate::engine::Engine;
use crate::report::plot::{self, Panel, Series};
use crate::trace::csv::write_atomic;

pub type ReportError = Box<dyn std::error::Error + Send + Sync>;

/// The paper's Fig. 14 numbers over five cycles: (travel cm, max |T| N m, max θ rad, energy J).
const PAPER: [(&str, [f64; 4]); 2] =
    [("proposed", [20.7588, 0.4582, 1.2059, 0.5525]), ("PDC", [17.4865, 0.5037, 1.2775, 0.6435])];

/// Run every scene × variant × engine; write track.json, margins CSVs and
/// Fig. 14 SVGs into `out`; return the Markdown report.
pub fn tracking_report(
    scenes: &[String],
    sets: &[String],
    out: &Path,
) -> Result<String, ReportError> {
    std::fs::create_dir_all(out)?;
    let mut md = String::new();
    let _ = writeln!(md, "# Tracking the two-stage profile (paper Secs. 4–5)\n");
    let _ = writeln!(
        md,
        "Regenerate with `cargo run --release -- track --out validation/report/tracking --report validation/TRACKING.md`.\n"
    );
    let _ = writeln!(
        md,
        "Profile: capsim's seven-phase rate profile (`src/control/profile.rs`: cosine blends, θ ∈ C², the paper's boundary conditions). Controller: computed torque from the model's inverse dynamics for the current contact mode plus PD (kp, kd in the scene). Metrics over the five cycles; energy both as ∫|Tθ̇| dt and as the positive work ∫max(Tθ̇, 0) dt.\n"
    );
    let _ = writeln!(
        md,
        "| scene | normal force | engine | travel [cm] | max abs T [N m] | max abs θ [rad] | ∫abs(Tθ̇) [J] | positive work [J] | RMS tracking error [rad] | restoring-stage stick fraction | energy residual |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    let mut json = vec![];
    let mut totals: Vec<(String, String, String, CycleMetrics)> = vec![];
    let mut constraints = String::new();
    for scene in scenes {
        for nf in ["rigid", "paper"] {
            let mut sets = sets.to_vec();
            sets.push(format!("model.normal_force={nf}"));
            let model = crate::scene::load(scene, &sets)?;
            if profile_of(&model).is_none() {
                return Err(
                    format!("`{scene}` has no [control] table: not a tracking scene").into()
                );
            }
            if let Some(c) = check_constraints(&model, 4000) {
                let _ = writeln!(
                    constraints,
                    "| {scene} | {nf} | {:.4} N at t = {:.3} s | {:.4} N at t = {:.3} s | {} | {} |",
                    c.min_normal_n,
                    c.min_normal_t_s,
                    c.min_cone_margin_n,
                    c.min_cone_margin_t_s,
                    if c.ok {
                        "ok".to_string()
                    } else {
                        format!(
                            "**violated** at {:?} s",
                            c.cone_violations
                                .iter()
                                .chain(&c.normal_violations)
                                .map(|v| (round3(v.0), round3(v.1)))
                                .collect::<Vec<_>>()
                        )
                    },
                    if c.ok { "" } else { "reported, run anyway" }
                );
                let mut w = csv::Writer::from_writer(vec![]);
                w.write_record(["t_s", "normal_force_n", "cone_margin_n"])?;
                for (t, n, m) in &c.margins {
                    w.write_record([t.to_string(), n.to_string(), m.to_string()])?;
                }
                let bytes = w.into_inner().map_err(|e| e.into_error())?;
                write_atomic(&out.join(format!("{scene}-{nf}-margins.csv")), &bytes)?;
                json.push(
                    serde_json::json!({"scene": scene, "normal_force": nf, "constraints": c}),
                );
            }
            for engine in [Engine::Ode, Engine::Rapier] {
                let trace = engine.run(&model)?;
                let s = crate::trace::Summary::of(&trace);
                let cm = cycle_metrics(&model, &trace);
                let t = &cm[0];
                let _ = writeln!(
                    md,
                    "| {scene} | {nf} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.2e} | {:.3} | {:.1e} |",
                    engine.name(),
                    t.displacement_m * 100.0,
                    t.max_abs_torque_nm,
                    t.max_abs_theta_rad,
                    t.abs_energy_j,
                    t.positive_work_j,
                    t.rms_tracking_error_rad,
                    t.restoring_stick_fraction,
                    s.energy_residual_rel
                );
                if nf == "rigid" && engine == Engine::Ode {
                    figure14(out, scene, &model, &trace)?;
                }
                json.push(serde_json::json!({"scene": scene, "normal_force": nf, "engine": engine.name(), "cycles": cm, "energy_residual_rel": s.energy_residual_rel}));
                totals.push((
                    scene.clone(),
                    nf.to_string(),
                    engine.name().to_string(),
                    cm[0].clone(),
                ));
            }
        }
    }
    let _ = writeln!(md, "\n## The paper's Fig. 14 against capsim (5 cycles, ODE, `rigid`)\n");
    let _ = writeln!(
        md,
        "| system | | travel [cm] | max abs T [N m] | max abs θ [rad] | energy [J] |\n| --- | --- | --- | --- | --- | --- |"
    );
    for (i, (name, p)) in PAPER.iter().enumerate() {
        let _ = writeln!(md, "| {name} | paper | {} | {} | {} | {} |", p[0], p[1], p[2], p[3]);
        if let Some((sc, _, _, t)) = totals.iter().filter(|r| r.1 == "rigid" && r.2 == "ode").nth(i)
        {
            let _ = writeln!(
                md,
                "| {name} | capsim `{sc}` | {:.4} | {:.4} | {:.4} | {:.4} (∫abs) / {:.4} (positive) |",
                t.displacement_m * 100.0,
                t.max_abs_torque_nm,
                t.max_abs_theta_rad,
                t.abs_energy_j,
                t.positive_work_j
            );
        }
    }
    let _ = writeln!(
        md,
        "\n## Constraints along the profile (cart held; eq. 9 normal force, eq. 11 friction cone in the restoring stage)\n"
    );
    let _ = writeln!(
        md,
        "Margins over one cycle: `report/tracking/SCENE-VARIANT-margins.csv` (t_s, normal_force_n, cone_margin_n).\n"
    );
    let _ = writeln!(
        md,
        "| scene | normal force | min N | min cone margin μN − abs(F) | verdict | |\n| --- | --- | --- | --- | --- | --- |"
    );
    md.push_str(&constraints);
    let ode_rigid: Vec<_> = totals.iter().filter(|r| r.1 == "rigid" && r.2 == "ode").collect();
    if ode_rigid.len() == 2 {
        let (a0, b0) = (&ode_rigid[0].3, &ode_rigid[1].3);
        let _ = writeln!(md, "\n## Reading\n");
        let _ = writeln!(
            md,
            "- **Travel is the same for both systems** ({:.4} cm and {:.4} cm): under exact tracking the cart's motion depends only on θ(t) (eqs. 5–6 with θ prescribed), not on k or c. The paper's 20.76 against 17.49 cm can only come from *different* profiles for the two systems; its PDC profile is not given.",
            a0.displacement_m * 100.0,
            b0.displacement_m * 100.0
        );
        let save = |a: f64, b: f64| {
            if a <= b {
                format!("saves {:.1} %", 100.0 * (1.0 - a / b))
            } else {
                format!("costs {:.1} % more", 100.0 * (a / b - 1.0))
            }
        };
        let _ = writeln!(
            md,
            "- **Energy** on the same profile: the visco-elastic joint {} of ∫abs(Tθ̇) ({:.4} J against {:.4} J) and {} of positive work ({:.4} against {:.4} J) — the paper claims 16.46 %. Our absolute numbers are not the paper's: its θ0 and levels P1, P2, P3 are not given (we chose θ0 for its 1.2059 rad maximum), so ours is not its profile, and our restoring stage breaks the friction cone (below).",
            save(a0.abs_energy_j, b0.abs_energy_j),
            a0.abs_energy_j,
            b0.abs_energy_j,
            save(a0.positive_work_j, b0.positive_work_j),
            a0.positive_work_j,
            b0.positive_work_j
        );
        let _ = writeln!(
            md,
            "- **Which energy is the paper's?** Most likely the positive work: it calls 0.5525 J the energy \"necessary to perform the desired trajectory\", which is what a motor that cannot recover braking energy draws, ∫max(Tθ̇, 0) dt; ∫abs(Tθ̇) would also charge the braking phases. The numbers cannot settle it (its profile is not ours), so both are reported."
        );
        let _ = writeln!(
            md,
            "- **rapier** reproduces the ODE's travel on both scenes (table above; tests/tracking.rs holds it within 5 %)."
        );
    }
    let _ = writeln!(
        md,
        "\n![Fig. 14](report/tracking/table1-tracking-fig14.svg)\n\n![Fig. 14 PDC](report/tracking/pdc-tracking-fig14.svg)"
    );
    write_atomic(&out.join("track.json"), &serde_json::to_vec_pretty(&json)?)?;
    Ok(md)
}

fn round3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// Fig. 14 (a–d): displacement and torque over one and five cycles; θ_d against θ.
fn figure14(
    out: &std::path::Path,
    scene: &str,
    model: &crate::model::Model,
    trace: &crate::trace::Trace,
) -> Result<(), ReportError> {
    let profile = profile_of(model).expect("tracking scene");
    let period = model.scale().t_s(profile.period());
    let one: Vec<_> = trace.samples.iter().filter(|s| s.t_s <= period).collect();
    let line = |name, points, color| Series { name, points, color };
    let panels = [
        Panel {
            title: format!("{scene}: displacement, one cycle"),
            x_label: "t [s]",
            y_label: "x [cm]".into(),
            series: vec![line(
                "x",
                one.iter().map(|s| (s.t_s, s.x_m * 100.0)).collect(),
                plot::BLUE_,
            )],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{scene}: torque, one cycle"),
            x_label: "t [s]",
            y_label: "T [N m]".into(),
            series: vec![line("T", one.iter().map(|s| (s.t_s, s.torque_nm)).collect(), plot::RED_)],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{scene}: displacement, five cycles"),
            x_label: "t [s]",
            y_label: "x [cm]".into(),
            series: vec![line(
                "x",
                trace.samples.iter().map(|s| (s.t_s, s.x_m * 100.0)).collect(),
                plot::BLUE_,
            )],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{scene}: torque, five cycles"),
            x_label: "t [s]",
            y_label: "T [N m]".into(),
            series: vec![line(
                "T",
                trace.samples.iter().map(|s| (s.t_s, s.torque_nm)).collect(),
                plot::RED_,
            )],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{scene}: desired and actual angle"),
            x_label: "t [s]",
            y_label: "theta [rad]".into(),
            series: vec![
                line(
                    "theta_d",
                    one.iter().map(|s| (s.t_s, profile.eval(s.tau).0)).collect(),
                    plot::GREEN_,
                ),
                line("theta", one.iter().map(|s| (s.t_s, s.theta_rad)).collect(), plot::ORANGE_),
            ],
            log_y: false,
            dots: false,
        },
    ];
    let p = out.join(format!("{scene}-fig14.svg"));
    plot::panels(&p, &panels, 900).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(())
}
