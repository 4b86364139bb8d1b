//! The tracking report (`capsim track`, validation/TRACKING.md): a pure
//! rendering of [`TrackingStudy`] into Markdown, the margins CSVs, the
//! Fig. 14 SVGs and track.json.

use std::fmt::Write as _;

use super::markdown::table;
use crate::error::OutputError;
use crate::model::NormalForce;
use crate::report::files::Files;
use crate::report::plot::{self, Panel, Series};
use crate::study::tracking::{Fig14, TrackingCase, TrackingStudy};
use crate::trace::csv::{csv_bytes, number};

/// The paper's Fig. 14 numbers over five cycles: (travel cm, max |T| N m, max θ rad, energy J).
const PAPER: [(&str, [f64; 4]); 2] =
    [("proposed", [20.7588, 0.4582, 1.2059, 0.5525]), ("PDC", [17.4865, 0.5037, 1.2775, 0.6435])];

fn nf_name(nf: NormalForce) -> &'static str {
    nf.name()
}

/// The files [`files`] writes for cases of these (scene, normal force),
/// known before the study runs (for the output's check before the work).
pub fn file_names(cases: &[(&str, NormalForce)]) -> Vec<String> {
    let mut names = vec![];
    for &(scene, nf) in cases {
        names.push(margins_name(scene, nf));
        if nf == NormalForce::Rigid {
            names.push(fig14_name(scene));
        }
    }
    names.push("track.json".into());
    names
}

fn margins_name(scene: &str, nf: NormalForce) -> String {
    format!("{scene}-{}-margins.csv", nf_name(nf))
}

fn fig14_name(scene: &str) -> String {
    format!("{scene}-fig14.svg")
}

/// The cases in the `rigid` variant (the reference for Fig. 14).
fn rigid_cases(st: &TrackingStudy) -> Vec<&TrackingCase> {
    st.cases.iter().filter(|c| c.normal_force == NormalForce::Rigid).collect()
}

/// The Markdown report.
pub fn markdown(st: &TrackingStudy) -> String {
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
    md.push_str(&runs_table(st));
    md.push_str(&liftoff_note(st));
    md.push_str(&paper_table(st));
    md.push_str(&constraints_table(st));
    md.push_str(&reading(st));
    // The figures `files` writes: one per scene, of its `rigid` case.
    for c in rigid_cases(st) {
        let _ = write!(md, "\n![Fig. 14: {}](report/tracking/{})\n", c.scene, fig14_name(&c.scene));
    }
    md
}

fn runs_table(st: &TrackingStudy) -> String {
    let mut rows = vec![];
    for c in &st.cases {
        for r in &c.runs {
            let Some(t) = r.total() else { continue };
            rows.push(vec![
                c.scene.clone(),
                nf_name(c.normal_force).into(),
                r.engine.name().into(),
                format!("{:.4}", t.displacement_m * 100.0),
                format!("{:.4}", t.max_abs_torque_nm),
                format!("{:.4}", t.max_abs_theta_rad),
                format!("{:.4}", t.abs_energy_j),
                format!("{:.4}", t.positive_work_j),
                format!("{:.2e}", t.rms_tracking_error_rad),
                format!("{:.3}", t.restoring_stick_fraction),
                format!("{:.1e}", r.energy_residual_rel),
            ]);
        }
    }
    table(
        &[
            "scene",
            "normal force",
            "engine",
            "travel [cm]",
            "max abs T [N m]",
            "max abs θ [rad]",
            "∫abs(Tθ̇) [J]",
            "positive work [J]",
            "RMS tracking error [rad]",
            "restoring-stage stick fraction",
            "energy residual",
        ],
        &rows,
    )
}

/// The runs that lifted off, said under the table: their rows hold the
/// whole cycles before it, or are missing when there was none.
fn liftoff_note(st: &TrackingStudy) -> String {
    let lifted = st.liftoffs();
    if lifted.is_empty() {
        return String::new();
    }
    let runs: Vec<String> = lifted
        .iter()
        .map(|(scene, nf, engine, t)| {
            format!("`{scene}` {}, {} engine, at t = {t:.6} s", nf_name(*nf), engine.name())
        })
        .collect();
    format!(
        "\n**Lift-off**: the normal force reached zero, where the model stops holding and the run stops: {}. Their rows cover the whole cycles before it; a run with none has no row.\n",
        runs.join("; ")
    )
}

fn paper_table(st: &TrackingStudy) -> String {
    let mut s =
        String::from("\n## The paper's Fig. 14 against capsim (5 cycles, ODE, `rigid`)\n\n");
    // By place, as PAPER lists the systems: a case without a total (a run
    // that lifted off in its first cycle) leaves its system's row out
    // rather than shifting the next system's under it.
    let cases = rigid_cases(st);
    let mut rows = vec![];
    for (i, (name, p)) in PAPER.iter().enumerate() {
        rows.push(vec![
            name.to_string(),
            "paper".into(),
            p[0].to_string(),
            p[1].to_string(),
            p[2].to_string(),
            p[3].to_string(),
        ]);
        let Some(c) = cases.get(i) else { continue };
        if let Some((r, t)) = c.ode().and_then(|r| r.total().map(|t| (r, t))) {
            // A run that lifted off covers fewer cycles: said in its row.
            let short = match r.liftoff_t_s {
                Some(_) => format!(" (lift-off: {} whole cycles)", r.cycles.len() - 1),
                None => String::new(),
            };
            rows.push(vec![
                name.to_string(),
                format!("capsim `{}`{short}", c.scene),
                format!("{:.4}", t.displacement_m * 100.0),
                format!("{:.4}", t.max_abs_torque_nm),
                format!("{:.4}", t.max_abs_theta_rad),
                format!("{:.4} (∫abs) / {:.4} (positive)", t.abs_energy_j, t.positive_work_j),
            ]);
        }
    }
    let headers = ["system", "", "travel [cm]", "max abs T [N m]", "max abs θ [rad]", "energy [J]"];
    s.push_str(&table(&headers, &rows));
    s
}

fn round3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn constraints_table(st: &TrackingStudy) -> String {
    let mut s = String::from(
        "\n## Constraints along the profile (cart held; eq. 9 normal force, eq. 11 friction cone in the restoring stage)\n\n",
    );
    s.push_str(
        "Margins over one cycle: `report/tracking/SCENE-VARIANT-margins.csv` (t_s, normal_force_n, cone_margin_n).\n\n",
    );
    let rows: Vec<Vec<String>> = st
        .cases
        .iter()
        .map(|case| {
            let c = &case.constraints;
            let verdict = if c.ok {
                "ok".to_string()
            } else {
                let spans = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
                    v.iter().map(|v| (round3(v.0), round3(v.1))).collect()
                };
                let mut broken = vec![];
                if !c.normal_violations.is_empty() {
                    broken.push(format!("N ≤ 0 at {:?} s", spans(&c.normal_violations)));
                }
                if !c.cone_violations.is_empty() {
                    broken.push(format!("cone at {:?} s", spans(&c.cone_violations)));
                }
                format!("**violated**: {}", broken.join("; "))
            };
            vec![
                case.scene.clone(),
                nf_name(case.normal_force).into(),
                format!("{:.4} N at t = {:.3} s", c.min_normal_n, c.min_normal_t_s),
                format!("{:.4} N at t = {:.3} s", c.min_cone_margin_n, c.min_cone_margin_t_s),
                verdict,
                if c.ok { String::new() } else { "reported, run anyway".into() },
            ]
        })
        .collect();
    let headers = ["scene", "normal force", "min N", "min cone margin μN − abs(F)", "verdict", ""];
    s.push_str(&table(&headers, &rows));
    s
}

/// Percentage change from `b` to `a`, as "saves x %" or "costs x % more".
fn saving(a: f64, b: f64) -> String {
    if a <= b {
        format!("saves {:.1} %", 100.0 * (1.0 - a / b))
    } else {
        format!("costs {:.1} % more", 100.0 * (a / b - 1.0))
    }
}

/// The largest relative difference of rapier's travel from the ODE's
/// (`rigid` cases: rapier is a rigid body) and where it occurs.
fn rapier_travel_gap(st: &TrackingStudy) -> Option<(f64, String)> {
    rigid_cases(st)
        .into_iter()
        .filter_map(|c| {
            // Over the same cycles only: not when either run lifted off.
            let (ode, rapier) = (c.ode()?, c.rapier()?);
            if ode.liftoff_t_s.is_some() || rapier.liftoff_t_s.is_some() {
                return None;
            }
            let a = ode.total()?.displacement_m;
            let b = rapier.total()?.displacement_m;
            Some(((b - a).abs() / a.abs().max(1e-12), c.scene.clone()))
        })
        .max_by(|x, y| x.0.total_cmp(&y.0))
}

fn reading(st: &TrackingStudy) -> String {
    // Both systems over their five cycles: no reading of a run cut short.
    let ode: Vec<_> = rigid_cases(st)
        .into_iter()
        .filter_map(|c| c.ode().filter(|r| r.liftoff_t_s.is_none()).and_then(|r| r.total()))
        .collect();
    let [a0, b0] = ode.as_slice() else { return String::new() };
    let mut md = String::from("\n## Reading\n\n");
    let (ta, tb) = (a0.displacement_m * 100.0, b0.displacement_m * 100.0);
    let same = (ta - tb).abs() <= 1e-6 * ta.abs().max(tb.abs());
    let _ = writeln!(
        md,
        "- **Travel is {} for both systems** ({ta:.4} cm and {tb:.4} cm): under exact tracking the cart's motion depends only on θ(t) (eqs. 5–6 with θ prescribed), not on k or c. The paper's 20.76 against 17.49 cm can only come from *different* profiles for the two systems; its PDC profile is not given.",
        if same { "the same" } else { "not the same" }
    );
    let broken = st.cases.iter().any(|c| !c.constraints.cone_violations.is_empty());
    let _ = writeln!(
        md,
        "- **Energy** on the same profile: the visco-elastic joint {} of ∫abs(Tθ̇) ({:.4} J against {:.4} J) and {} of positive work ({:.4} against {:.4} J) — the paper claims 16.46 %. Our absolute numbers are not the paper's: its θ0 and levels P1, P2, P3 are not given (we chose θ0 for its 1.2059 rad maximum), so ours is not its profile{}.",
        saving(a0.abs_energy_j, b0.abs_energy_j),
        a0.abs_energy_j,
        b0.abs_energy_j,
        saving(a0.positive_work_j, b0.positive_work_j),
        a0.positive_work_j,
        b0.positive_work_j,
        if broken { ", and our restoring stage breaks the friction cone (below)" } else { "" }
    );
    let _ = writeln!(
        md,
        "- **Which energy is the paper's?** Most likely the positive work: it calls 0.5525 J the energy \"necessary to perform the desired trajectory\", which is what a motor that cannot recover braking energy draws, ∫max(Tθ̇, 0) dt; ∫abs(Tθ̇) would also charge the braking phases. The numbers cannot settle it (its profile is not ours), so both are reported."
    );
    if let Some((gap, scene)) = rapier_travel_gap(st) {
        let verdict = if gap <= 0.05 { "reproduces" } else { "does not reproduce" };
        let _ = writeln!(
            md,
            "- **rapier** {verdict} the ODE's travel (`rigid`): the largest difference is {} % (`{scene}`; tests/tracking.rs holds it within 5 %).",
            percent(100.0 * gap)
        );
    }
    md
}

/// A percentage to three decimals, or in exponent form when that would
/// print 0.000 (rapier's travel differs by 2e-4 % at the defaults).
fn percent(v: f64) -> String {
    if v.abs() >= 0.01 { format!("{v:.3}") } else { crate::report::markdown::e(v) }
}

/// Margins CSVs, Fig. 14 SVGs (the `rigid` cases) and track.json.
pub fn files(st: &TrackingStudy) -> Result<Files, OutputError> {
    let mut files = Files::new();
    let mut json = vec![];
    for c in &st.cases {
        let nf = nf_name(c.normal_force);
        let name = margins_name(&c.scene, c.normal_force);
        let mut rows =
            vec![vec!["t_s".to_string(), "normal_force_n".into(), "cone_margin_n".into()]];
        for (t, n, m) in &c.constraints.margins {
            rows.push(vec![number(*t), number(*n), number(*m)]);
        }
        let csv = csv_bytes(&rows).map_err(OutputError::encode(&name))?;
        files.add(name, csv);
        json.push(
            serde_json::json!({"scene": c.scene, "normal_force": nf, "constraints": c.constraints}),
        );
        for r in &c.runs {
            json.push(serde_json::json!({"scene": c.scene, "normal_force": nf, "engine": r.engine.name(), "cycles": r.cycles, "energy_residual_rel": r.energy_residual_rel, "liftoff_t_s": r.liftoff_t_s}));
        }
        if c.normal_force == NormalForce::Rigid {
            let name = fig14_name(&c.scene);
            let svg = figure14(&name, &c.scene, &c.fig14)?;
            files.add(name, svg);
        }
    }
    let bytes = serde_json::to_vec_pretty(&json).map_err(OutputError::encode("track.json"))?;
    files.add("track.json", bytes);
    Ok(files)
}

/// Fig. 14 (a–d): displacement and torque over one and five cycles; θ_d against θ.
fn figure14(file: &str, scene: &str, f: &Fig14) -> Result<String, OutputError> {
    let n_one = f.t_s.iter().take_while(|&&t| t <= f.period_s).count();
    let pts = |ys: &[f64], k: f64, n: usize| -> Vec<(f64, f64)> {
        f.t_s.iter().zip(ys).take(n).map(|(&t, &y)| (t, y * k)).collect()
    };
    let line = Series::new;
    let panel =
        |title: String, y_label: &str, series| Panel::lines(title, "t [s]", y_label, series);
    let mut panels = vec![];
    for (span, n) in [("one cycle", n_one), ("five cycles", f.t_s.len())] {
        let curves = [
            ("displacement", "x [cm]", "x", &f.x_m, 100.0, plot::BLUE_),
            ("torque", "T [N m]", "T", &f.torque_nm, 1.0, plot::RED_),
        ];
        for (what, y_label, name, ys, k, color) in curves {
            let series = vec![line(name, pts(ys, k, n), color)];
            panels.push(panel(format!("{scene}: {what}, {span}"), y_label, series));
        }
    }
    panels.push(panel(
        format!("{scene}: desired and actual angle"),
        "theta [rad]",
        vec![
            line("theta_d", pts(&f.theta_profile_rad, 1.0, n_one), plot::GREEN_),
            line("theta", pts(&f.theta_rad, 1.0, n_one), plot::ORANGE_),
        ],
    ));
    plot::panels(file, &panels, 900)
}

#[cfg(test)]
mod tests {
    #[test]
    fn small_percentages_keep_their_digits() {
        assert_eq!(super::percent(1.0), "1.000");
        assert_eq!(super::percent(0.013), "0.013");
        assert_eq!(super::percent(2.377e-4), crate::report::markdown::e(2.377e-4));
    }
}
