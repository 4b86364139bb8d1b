//! Markdown tables of the validation results.

use std::fmt::Write;

use crate::validate::convergence::Study;
use crate::validate::{CaseResult, Metrics};

/// A Markdown table: the header row, the `| --- |` rule, then the rows.
pub fn table<R: AsRef<[String]>>(headers: &[&str], rows: &[R]) -> String {
    let mut s = String::new();
    // An empty header cell is written `| |`, an empty body cell `|  |`.
    let line = |s: &mut String, cells: &mut dyn Iterator<Item = &str>, header: bool| {
        s.push('|');
        for c in cells {
            if !(header && c.is_empty()) {
                s.push(' ');
            }
            s.push_str(c);
            s.push_str(" |");
        }
        s.push('\n');
    };
    line(&mut s, &mut headers.iter().copied(), true);
    line(&mut s, &mut headers.iter().map(|_| "---"), true);
    for r in rows {
        line(&mut s, &mut r.as_ref().iter().map(String::as_str), false);
    }
    s
}

/// A number in short scientific notation (`0` for zero).
pub fn e(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v:.3e}") }
}

fn metrics_rows(out: &mut String, m: &Metrics) {
    let rows: [(&str, String); 16] = [
        ("max / RMS abs error θ [rad]", format!("{} / {}", e(m.max_theta_rad), e(m.rms_theta_rad))),
        (
            "max / RMS abs error θ̇ [rad/s]",
            format!("{} / {}", e(m.max_theta_dot_rad_s), e(m.rms_theta_dot_rad_s)),
        ),
        ("max / RMS abs error x [m]", format!("{} / {}", e(m.max_x_m), e(m.rms_x_m))),
        ("max / RMS abs error ẋ [m/s]", format!("{} / {}", e(m.max_x_dot_m_s), e(m.rms_x_dot_m_s))),
        ("final x: reference / rapier [m]", format!("{} / {}", e(m.final_x_ref_m), e(m.final_x_m))),
        ("final x error abs [m] / rel", format!("{} / {}", e(m.final_x_abs_m), e(m.final_x_rel))),
        (
            "avg velocity: reference / abs error [m/s]",
            format!("{} / {}", e(m.avg_velocity_ref_m_s), e(m.avg_velocity_abs_m_s)),
        ),
        ("contact-mode agreement (fraction of samples)", format!("{:.5}", m.mode_agreement)),
        (
            "switches: reference / rapier / matched",
            format!("{} / {} / {}", m.switches_ref, m.switches_other, m.switches_matched),
        ),
        (
            "matched switch offset max / median [s]",
            format!("{} / {}", e(m.switch_offset_max_s), e(m.switch_offset_median_s)),
        ),
        (
            "unmatched switches: reference / rapier",
            format!("{} / {}", m.n_unmatched_ref, m.n_unmatched_other),
        ),
        (
            "energy input: reference [J] / abs error [J]",
            format!("{} / {}", e(m.energy_input_ref_j), e(m.energy_input_abs_j)),
        ),
        ("energy input error rel (to ∫|Tθ̇|)", e(m.energy_input_rel)),
        (
            "min normal force: reference / rapier [N]",
            format!("{:.6} / {:.6}", m.min_normal_ref_n, m.min_normal_other_n),
        ),
        ("rapier energy-balance residual (rel)", e(m.energy_residual_other_rel)),
        ("samples compared / up to t [s]", format!("{} / {:.4}", m.n_samples, m.t_end_s)),
    ];
    for (k, v) in rows {
        let _ = writeln!(out, "| {k} | {v} |");
    }
}

/// The Markdown report of one validation case.
pub fn case_report(r: &CaseResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Cross-check `{}`\n", r.case);
    let _ = writeln!(
        s,
        "Scene `{}` with `{}`.\n",
        r.scene,
        if r.set.is_empty() { "no overrides".to_string() } else { r.set.join(" ") }
    );
    let _ = writeln!(s, "**{}**. Tolerances: {}\n", r.status().to_uppercase(), r.why);
    for f in &r.failures {
        let _ = writeln!(s, "- FAIL {f}");
    }
    let _ =
        writeln!(s, "\n## rapier against the ODE, `rigid` (the reference) and `paper` variants\n");
    let _ = writeln!(s, "| metric | vs rigid | vs paper |\n| --- | --- | --- |");
    let mut a = String::new();
    let mut b = String::new();
    metrics_rows(&mut a, &r.vs_rigid);
    metrics_rows(&mut b, &r.vs_paper);
    for (la, lb) in a.lines().zip(b.lines()) {
        let va = la.rsplit(" | ").next().unwrap_or("").trim_end_matches(" |");
        let vb = lb.rsplit(" | ").next().unwrap_or("").trim_end_matches(" |");
        let key = la.split(" | ").next().unwrap_or("").trim_start_matches("| ");
        let _ = writeln!(s, "| {key} | {va} | {vb} |");
    }
    let _ = writeln!(s, "\n## Error growth over the run (rapier vs rigid)\n");
    let _ = writeln!(
        s,
        "| window ends at [s] | max abs error θ in window [rad] | abs error x at its end [m] |\n| --- | --- | --- |"
    );
    for (t, th, dx) in &r.vs_rigid.error_growth {
        let _ = writeln!(s, "| {t:.3} | {} | {} |", e(*th), e(*dx));
    }
    if !r.vs_rigid.unmatched_ref.is_empty() || !r.vs_rigid.unmatched_other.is_empty() {
        let _ = writeln!(s, "\n## Unmatched switches (first 20 of each)\n");
        for u in &r.vs_rigid.unmatched_ref {
            let _ = writeln!(s, "- ODE only: {:.6} s {} → {}", u.t_s, u.from, u.to);
        }
        for u in &r.vs_rigid.unmatched_other {
            let _ = writeln!(s, "- rapier only: {:.6} s {} → {}", u.t_s, u.from, u.to);
        }
    }
    let _ = writeln!(
        s,
        "\n## Plots\n\n![theta and x](overlay.svg)\n\n![error](error.svg)\n\n![modes](modes.svg)"
    );
    s
}

/// One line per case.
pub fn index(results: &[CaseResult], link_prefix: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| case | result | max abs Δθ [rad] | abs Δx(T) [m] | rel Δx(T) | mode agreement | vs paper: max abs Δθ / abs Δx(T) |\n| --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in results {
        let (a, b) = (&r.vs_rigid, &r.vs_paper);
        let _ = writeln!(
            s,
            "| [{}]({link_prefix}{}/report.md) | {} | {} | {} | {} | {:.4} | {} / {} |",
            r.case,
            r.case,
            if r.status() == "FAIL" { "**FAIL**" } else { r.status() },
            e(a.max_theta_rad),
            e(a.final_x_abs_m),
            e(a.final_x_rel),
            a.mode_agreement,
            e(b.max_theta_rad),
            e(b.final_x_abs_m)
        );
    }
    s
}

/// The Markdown report of a convergence study.
pub fn convergence(st: &Study) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Scene `{}`, {} s; reference: the ODE (`rigid`) at rtol {:e}.\n",
        st.scene, st.duration_s, st.reference_rtol
    );
    let _ = writeln!(
        s,
        "Observed order (substeps 1, default torque evaluation, least squares over all dt): θ {:.2}, x {:.2}.\n",
        st.order_theta, st.order_x
    );
    let rows: Vec<Vec<String>> = st
        .rapier
        .iter()
        .map(|r| {
            vec![
                format!("{:e}", r.dt_s),
                r.substeps.to_string(),
                r.solver_iterations.to_string(),
                format!("{:?}", r.torque),
                format!("{:?}", r.joint).to_lowercase(),
                format!("{:?}", r.spring).to_lowercase(),
                e(r.max_theta_rad),
                e(r.max_x_m),
                e(r.final_x_abs_m),
                format!("{:.4}", r.mode_agreement),
                format!("{:.3}", r.wall_s),
                format!("{:.0}", r.steps_per_s),
            ]
        })
        .collect();
    s.push_str(&table(
        &[
            "dt [s]",
            "substeps",
            "PGS iterations",
            "torque",
            "joint",
            "spring",
            "max abs Δθ [rad]",
            "max abs Δx [m]",
            "abs Δx(T) [m]",
            "mode agreement",
            "wall [s]",
            "steps/s",
        ],
        &rows,
    ));
    let _ = writeln!(
        s,
        "\nThe ODE against itself at rtol 1e-13:\n\n| rtol | max abs Δθ [rad] | abs Δx(T) [m] | RHS evaluations |\n| --- | --- | --- | --- |"
    );
    for r in &st.ode {
        let _ = writeln!(
            s,
            "| {:e} | {} | {} | {} |",
            r.rtol,
            e(r.max_theta_rad),
            e(r.final_x_abs_m),
            r.rhs_evals
        );
    }
    s
}
