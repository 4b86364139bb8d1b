//! The whole validation suite's report, `validation/REPORT.md`: cases, the
//! rigid-versus-paper finding, the convergence study and the friction section.

use std::fmt::Write as _;

use super::markdown;
use crate::validate::convergence;
use crate::validate::friction;
use crate::validate::{Case, CaseResult};

/// The report's opening: title, how to regenerate it, what a case is.
const INTRO: &str = concat!(
    "# capsim validation report\n\n",
    "Regenerate with:\n\n```sh\ncargo run --release -- validate --all --convergence paper-fig6-rho0.9 --out validation/report --report validation/REPORT.md\n```\n\n",
    "Every case runs its scene on the rigid-body engine (rapier) and on the analytic ODE model in both normal-force variants, sampled at the same instants. The `rigid` variant is the reference; tolerances apply to it. Cases and tolerances: `validation/cases.toml`.\n\n",
    "## Cases\n\n",
);

/// The whole suite's report (validation/REPORT.md).
pub fn suite_report(
    results: &[CaseResult],
    study: Option<&convergence::Study>,
    out: &std::path::Path,
    suite: &[Case],
    ci_only: bool,
) -> String {
    let rel = out.strip_prefix("validation").map_or(out.to_path_buf(), |p| p.to_path_buf());
    let prefix = format!("{}/", rel.display());
    let mut s = String::from(INTRO);
    s.push_str(&markdown::index(results, &prefix));
    let _ = writeln!(s, "\nWhy each tolerance is what it is:\n");
    for c in suite {
        let ran = results.iter().any(|r| r.case == c.name);
        let _ = writeln!(
            s,
            "- `{}`{}: {}",
            c.name,
            if !c.ci {
                " (not in CI)"
            } else if !ran && ci_only {
                " (skipped)"
            } else {
                ""
            },
            c.why
        );
    }
    s.push_str(&reference_section(results));
    if let Some(st) = study {
        let _ = writeln!(s, "## Convergence study\n");
        s.push_str(&accuracy_summary(st));
        s.push_str(&markdown::convergence(st));
        let _ = writeln!(s, "\n![convergence]({prefix}convergence/convergence.svg)\n");
    }
    s
}

/// The opening of the reference section, up to its table's rule.
const REFERENCE_INTRO: &str = concat!(
    "\n## Which reference does a rigid body agree with?\n\n",
    "rapier knows nothing of our equations: its normal force is whatever the contact solver needs to hold the shell on the floor. Here is its distance to the two ODE variants on every case.\n\n",
    "| case | max abs Δθ vs rigid | vs paper | abs Δx(T) vs rigid | vs paper | closer to |\n| --- | --- | --- | --- | --- | --- |\n",
);

/// Which ODE variant rapier is closer to, case by case, and the finding.
fn reference_section(results: &[CaseResult]) -> String {
    let mut s = String::from(REFERENCE_INTRO);
    let mut rigid_wins = 0;
    let mut differ = 0;
    for r in results {
        let (a, b) = (&r.vs_rigid, &r.vs_paper);
        let distinguishable = (a.final_x_abs_m - b.final_x_abs_m).abs() > 1e-9
            || (a.max_theta_rad - b.max_theta_rad).abs() > 1e-9;
        let closer = if !distinguishable {
            "(variants coincide)"
        } else if a.final_x_abs_m + a.max_theta_rad * 1e-3
            <= b.final_x_abs_m + b.max_theta_rad * 1e-3
        {
            rigid_wins += 1;
            differ += 1;
            "rigid"
        } else {
            differ += 1;
            "paper"
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.case,
            markdown::e(a.max_theta_rad),
            markdown::e(b.max_theta_rad),
            markdown::e(a.final_x_abs_m),
            markdown::e(b.final_x_abs_m),
            closer
        );
    }
    let _ = writeln!(
        s,
        "\n**Finding.** On {rigid_wins} of the {differ} cases where the variants differ, the rigid-body engine is closer to the `rigid` normal force N = (M+m)g − ml(sin θ θ̈ + cos θ θ̇²) than to the paper's eq. (6), which adds −(kθ + cθ̇) sin θ / l. The joint's spring and damper act between pendulum and cart and cancel in the vertical balance of the robot; a physical robot does not feel the paper's extra term. See `docs/model.md`.\n"
    );
    s
}

/// The accuracy target of the validation issue against the study's rows.
fn accuracy_summary(st: &convergence::Study) -> String {
    // Issue 12 §2: 10 s of the paper scene at dt = 1e-4 s.
    const THETA: f64 = 5e-5;
    const X: f64 = 2e-5;
    let mut s = String::new();
    let settings = st.settings_row.and_then(|i| st.rapier.get(i));
    if let Some(r) = settings {
        let _ = writeln!(
            s,
            "**Accuracy target** (10 s of `{}` at dt = 1e-4 s: max abs Δθ ≤ 5e-5 rad, abs Δx(10 s) ≤ 2e-5 m). At the defaults (dt = {:e} s, {} substep, torque `{:?}`): max abs Δθ = {} rad ({}), abs Δx(T) = {} m ({}), {:.0} steps/s.",
            st.scene,
            r.dt_s,
            r.substeps,
            r.torque,
            markdown::e(r.max_theta_rad),
            if r.max_theta_rad <= THETA { "met" } else { "not met" },
            markdown::e(r.final_x_abs_m),
            if r.final_x_abs_m <= X { "met" } else { "not met" },
            r.steps_per_s
        );
    }
    let best = st
        .rapier
        .iter()
        .filter(|r| r.max_theta_rad <= THETA && r.final_x_abs_m <= X)
        .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    if let Some(b) = best {
        let _ = writeln!(
            s,
            " The cheapest configuration meeting both: dt = {:e} s, {} substep(s), {} PGS iteration(s), torque `{:?}` (max abs Δθ {} rad, abs Δx(T) {} m, {:.0} steps/s).",
            b.dt_s,
            b.substeps,
            b.solver_iterations,
            b.torque,
            markdown::e(b.max_theta_rad),
            markdown::e(b.final_x_abs_m),
            b.steps_per_s
        );
    }
    let _ = write!(
        s,
        "\n**What limits the error.** Observed orders: θ {:.2}, x {:.2}.",
        st.order_theta, st.order_x
    );
    if let Some(r) = settings {
        // The other torque evaluations and substep counts at the defaults' dt.
        let like = |q: &convergence::RapierRow| {
            q.dt_s == r.dt_s
                && q.solver_iterations == r.solver_iterations
                && q.joint == r.joint
                && q.spring == r.spring
        };
        let ratio =
            |q: &convergence::RapierRow| q.max_theta_rad / r.max_theta_rad.max(f64::MIN_POSITIVE);
        let torques: Vec<String> = st
            .rapier
            .iter()
            .filter(|q| like(q) && q.substeps == r.substeps && q.torque != r.torque)
            .map(|q| format!("`{:?}` {:.1}×", q.torque, ratio(q)))
            .collect();
        if !torques.is_empty() {
            let _ = write!(
                s,
                " At dt = {:e} s, against `{:?}`, the other torque evaluations give θ errors of {}.",
                r.dt_s,
                r.torque,
                torques.join(", ")
            );
        }
        let others: Vec<&convergence::RapierRow> = st
            .rapier
            .iter()
            .filter(|q| like(q) && q.torque == r.torque && q.substeps != r.substeps)
            .collect();
        let substeps: Vec<String> =
            others.iter().map(|q| format!("{} substeps {:.1}×", q.substeps, ratio(q))).collect();
        if !substeps.is_empty() && others.iter().any(|q| ratio(q) <= 1.0) {
            let _ = write!(s, " Substeps: {}.", substeps.join(", "));
        } else if !substeps.is_empty() {
            let _ = write!(
                s,
                " Substeps: {} (the torque is held over the step while the hinge is re-solved per substep).",
                substeps.join(", ")
            );
        }
    }
    let _ = writeln!(
        s,
        " The errors that were first order in dt at the earlier defaults (rapier's relax pass re-projecting the bob's velocity onto the turned rod, the hinge's softness, the shell–cart weld, the friction that held the shell at rest through a reversal) and what removed each are in `docs/rigid.md`.\n"
    );
    s
}

/// The friction grid, threshold and anisotropy sweep for the suite report,
/// and its two plots (`friction/anisotropy.svg`, `friction/grid.svg`, for the
/// directory `out` that the report links to).
pub fn friction_section(
    out: &std::path::Path,
    st: &friction::FrictionStudy,
) -> Result<(String, crate::report::files::Files), crate::error::OutputError> {
    use crate::report::plot::{self, Panel, Series};
    let (rows, threshold, aniso) = (&st.grid, st.threshold, &st.anisotropy);
    let mut files = crate::report::files::Files::new();
    let panel = Panel::lines(
        "anisotropic floor: average velocity against mu- / mu+ (mu+ = 0.01)",
        "mu- / mu+",
        "avg velocity [m/s]",
        vec![Series::new("ODE", aniso.to_vec(), plot::BLUE_)],
    );
    files.add("friction/anisotropy.svg", plot::panels("friction/anisotropy.svg", &[panel], 800)?);
    let mut panels = vec![];
    for sc in friction::GRID_SCENES {
        for h in friction::GRID_H {
            let pick = |e: &str| -> Vec<(f64, f64)> {
                rows.iter()
                    .filter(|r| r.scene == sc && r.h == h && r.engine == e)
                    .map(|r| (r.mu, r.net_displacement_m))
                    .collect()
            };
            let title = format!(
                "{sc}, h = {h}: net displacement against mu ({} periods)",
                friction::GRID_PERIODS
            );
            let series = vec![
                Series::new("ODE", pick("ode"), plot::BLUE_),
                Series::new("rapier", pick("rapier"), plot::ORANGE_),
            ];
            panels.push(Panel::lines(title, "mu", "net x [m]", series));
        }
    }
    files.add("friction/grid.svg", plot::panels("friction/grid.svg", &panels, 800)?);
    let rel = out.strip_prefix("validation").map_or(out.to_path_buf(), |p| p.to_path_buf());
    let mut s = friction_markdown(
        rows,
        threshold,
        aniso,
        &format!("{}/friction/anisotropy.svg", rel.display()),
    );
    s.push_str(&format!("![friction grid]({}/friction/grid.svg)\n", rel.display()));
    Ok((s, files))
}

/// The friction section's text: the regression grid (ODE and rapier rows
/// side by side), the no-slip threshold and the anisotropy sweep.
pub fn friction_markdown(
    rows: &[friction::GridRow],
    threshold: f64,
    aniso: &[(f64, f64)],
    plot: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Friction\n");
    let _ = writeln!(
        s,
        "Regression grid ({} forcing periods, golden values in `{}`; `cargo run --release -- validate --update-golden` rewrites them, read the diff before committing):\n",
        friction::GRID_PERIODS,
        friction::GOLDEN_PATH
    );
    let grid: Vec<Vec<String>> = rows
        .chunks(2)
        .filter_map(|pair| match pair {
            [a, b] => Some(vec![
                a.scene.clone(),
                a.h.to_string(),
                a.mu.to_string(),
                format!("{:.6e}", a.net_displacement_m),
                format!("{:.6e}", b.net_displacement_m),
                format!("{:.2e}", (a.net_displacement_m - b.net_displacement_m).abs()),
                format!("{:.4} / {:.4}", a.stick_fraction, b.stick_fraction),
                format!("{} / {}", a.n_reversals, b.n_reversals),
            ]),
            _ => None,
        })
        .collect();
    s.push_str(&markdown::table(
        &[
            "scene",
            "h",
            "μ",
            "net x ODE [m]",
            "net x rapier [m]",
            "abs Δ [m]",
            "stick fraction ODE / rapier",
            "reversals ODE / rapier",
        ],
        &grid,
    ));
    let _ = writeln!(
        s,
        "\n**No-slip threshold** of `paper-fig6-rho0.9` from the static force balance along the held trajectory (max |D|/n): μ* = {threshold:.6}. Above it neither engine moves the capsule (tests/friction.rs checks 1.02 μ* and 0.98 μ* on both).\n"
    );
    let _ = writeln!(
        s,
        "**Anisotropy** (`paper-fig6-rho0.9`, μ+ = 0.01 forward, μ− backward, ODE, 50 + 50 periods): average velocity against μ−/μ+.\n"
    );
    let sweep: Vec<Vec<String>> = aniso
        .iter()
        .step_by(10)
        .map(|(r, v)| vec![format!("{r:.3}"), format!("{v:.4e}")])
        .collect();
    s.push_str(&markdown::table(&["μ−/μ+", "avg velocity [m/s]"], &sweep));
    let _ = writeln!(s, "\n![anisotropy]({plot})\n");
    s
}
