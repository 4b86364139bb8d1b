//! The paper's Section 3 claims next to what capsim finds, for both
//! normal-force variants (`capsim claims`).

use std::fmt::Write;

use super::markdown::table;
use crate::analysis::locate::Feature;
use crate::study::claims::{ClaimSweep as Sweep, ClaimsStudy};

fn argmax(s: &Sweep) -> (f64, f64) {
    s.points
        .iter()
        .filter(|p| p.section.avg_velocity_m_s.is_finite())
        .map(|p| (p.value, p.section.avg_velocity_m_s))
        .fold((f64::NAN, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
}

/// Parameter ranges where the section is not period 1.
fn not_period_one(s: &Sweep) -> String {
    let bad: Vec<f64> =
        s.points.iter().filter(|p| p.section.period != Some(1)).map(|p| p.value).collect();
    if bad.is_empty() {
        return "period 1 at every value".into();
    }
    format!(
        "period 1 except at {} of {} values, in [{:.4}, {:.4}]",
        bad.len(),
        s.points.len(),
        bad[0],
        bad[bad.len() - 1]
    )
}

fn located(s: &Sweep, f: Feature) -> String {
    let v: Vec<String> = s
        .located
        .iter()
        .filter(|l| l.feature == f)
        .map(|l| format!("{:.4} ({} → {})", l.value, l.from, l.to))
        .collect();
    if v.is_empty() { "none".into() } else { v.join(", ") }
}

fn verdict(ok: bool, detail: String) -> String {
    format!("{}: {detail}", if ok { "**agrees**" } else { "**differs**" })
}

fn period_one_from(s: &Sweep, from: f64) -> bool {
    s.points.iter().filter(|p| p.value >= from).all(|p| p.section.period == Some(1))
}

/// The claims report, in Markdown: a pure rendering of the study.
pub fn markdown(st: &ClaimsStudy) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The paper's claims (Sec. 3) against capsim\n");
    let sec = &st.section;
    let _ = writeln!(
        s,
        "Regenerate with `cargo run --release -- claims --out validation/PAPER_CLAIMS.md`. ODE engine, {} transient + {} recorded forcing periods per value, period tolerance {:e} on the section (θ, θ', X'). `rigid` is capsim's default normal force, `paper` the paper's eq. (6).\n",
        sec.transient_periods, sec.record_periods, sec.period_tol
    );
    let mut rows = sweep_rows(st);
    rows.extend(run_rows(st));
    s.push_str(&table(&["paper's claim", "capsim, `rigid`", "capsim, `paper`"], &rows));
    let _ = writeln!(
        s,
        "\nv̄ is the average velocity over the last 20 % of 100 forcing periods (`capsim run SCENE`).\n"
    );
    s.push_str(&reading(st));
    let _ = writeln!(s);
    s.push_str(&super::continuation::claim_markdown(&st.continuation));
    let _ = writeln!(
        s,
        "\nThe sweeps themselves: `cargo run --release -- sweep paper-fig3 --locate stick-onset --locate period-change [--set model.normal_force=paper]`, `... sweep paper-fig3 --set params.h=1.0`, `... sweep paper-fig8`."
    );
    s
}

fn best(sw: &Sweep, target: f64, tol: f64, name: &str) -> String {
    let (r, v) = argmax(sw);
    verdict((r - target).abs() <= tol, format!("max avg velocity {v:.4e} m/s at {name} = {r:.2}"))
}

/// The claims checked on the sweeps (Figs. 3 and 8).
fn sweep_rows(st: &ClaimsStudy) -> Vec<Vec<String>> {
    let (fig3, fig3h1, fig8) = (&st.fig3, &st.fig3_h1, &st.fig8);
    let both = |f: &dyn Fn(usize) -> String| [f(0), f(1)];
    let row = |claim: &str, [a, b]: [String; 2]| vec![claim.to_string(), a, b];
    vec![
        row(
            "Fig. 3 (h = 1.5): period-1 motion for ρ ∈ [0.7915, 5.1]",
            both(&|i| verdict(period_one_from(&fig3[i], 0.7915), not_period_one(&fig3[i]))),
        ),
        row(
            "Fig. 3: a bifurcation at ρ = 0.7915",
            both(&|i| {
                format!("stick onset/loss at ρ = {}", located(&fig3[i], Feature::StickOnset))
            }),
        ),
        row(
            &format!(
                "(period changes on the section, {} transient periods)",
                st.section.transient_periods
            ),
            both(&|i| located(&fig3[i], Feature::PeriodChange)),
        ),
        row(
            "Fig. 3b (h = 1.5): fastest travel near ρ = 0.9",
            both(&|i| best(&fig3[i], 0.9, 0.05, "ρ")),
        ),
        row(
            "Sec. 3.1/Fig. 6 (h = 1): the best ρ is 0.9",
            both(&|i| best(&fig3h1[i], 0.9, 0.05, "ρ")),
        ),
        row(
            "Fig. 8 (v ∈ [0.01, 5.1]; we use ρ = 0.9, h = 1): period 1 for every v",
            both(&|i| {
                verdict(period_one_from(&fig8[i], f64::NEG_INFINITY), not_period_one(&fig8[i]))
            }),
        ),
        row("Fig. 11: the best damping is v = 0.6", both(&|i| best(&fig8[i], 0.6, 0.1, "v"))),
    ]
}

/// The claims checked on single runs (Figs. 6 and 7).
fn run_rows(st: &ClaimsStudy) -> Vec<Vec<String>> {
    let pick = |i: usize, paper: bool| {
        let r = &st.runs[i];
        if paper { &r.paper } else { &r.rigid }
    };
    let show = |i: usize, paper: bool| {
        let (r, best) = (pick(i, paper), pick(0, paper));
        let detail =
            format!("x(100 T) = {:.4e} m, v̄ = {:.3e} m/s", r.final_x_m, r.avg_velocity_m_s);
        match i {
            0 => {
                verdict((0..st.runs.len()).all(|q| pick(q, paper).final_x_m <= r.final_x_m), detail)
            }
            1 | 2 => verdict(r.final_x_m < best.final_x_m, detail),
            // "Only vibrates": drifts at under 10 % of the rho = 0.9 speed.
            _ => verdict(r.avg_velocity_m_s.abs() < 0.1 * best.avg_velocity_m_s.abs(), detail),
        }
    };
    let claims = [
        "Fig. 6: ρ = 0.9 travels furthest of the five",
        "Fig. 6: ρ = 1.5 travels less than 0.9",
        "Fig. 6: ρ = 5.0 travels less than 0.9",
        "Fig. 7: ρ = 0.5 only vibrates (drift under 10 % of ρ = 0.9's)",
        "Fig. 7: ρ = 0.7 only vibrates (drift under 10 % of ρ = 0.9's)",
    ];
    claims
        .iter()
        .enumerate()
        .filter(|(i, _)| *i < st.runs.len())
        .map(|(i, c)| vec![c.to_string(), show(i, false), show(i, true)])
        .collect()
}

/// Where the steady state stops travelling: the largest value with
/// |v̄| > `still`, and the largest |v̄| above `from`.
fn travel_window(sw: &Sweep, still: f64, from: f64) -> (f64, f64) {
    let moving = sw
        .points
        .iter()
        .filter(|p| p.section.avg_velocity_m_s.abs() > still)
        .map(|p| p.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let above = sw
        .points
        .iter()
        .filter(|p| p.value >= from)
        .map(|p| p.section.avg_velocity_m_s.abs())
        .fold(0.0, f64::max);
    (moving, above)
}

fn reading(st: &ClaimsStudy) -> String {
    let mut s = String::from("## Reading\n\n");
    let fig3 = &st.fig3;
    let near = fig3[0]
        .located
        .iter()
        .filter(|l| l.feature == Feature::StickOnset)
        .map(|l| l.value)
        .min_by(|a, b| (a - 0.7915).abs().total_cmp(&(b - 0.7915).abs()))
        .unwrap_or(f64::NAN);
    let pd_near = fig3
        .iter()
        .flat_map(|f| &f.located)
        .any(|l| l.feature == Feature::PeriodChange && (l.value - 0.7915).abs() < 0.05);
    let cont = &st.continuation;
    let smooth = cont
        .variants
        .iter()
        .flat_map(|v| &v.branch.events)
        .any(|e| e.kind != crate::analysis::continuation::EventKind::Grazing);
    let stable = cont.variants.iter().all(|v| v.branch.points.iter().all(|p| p.stable));
    let conclusion = if !smooth && stable {
        format!(
            "Continuation of the periodic orbit (below) settles it: on [{}, {}] the orbit stays stable in both variants with no fold, period doubling or torus, and the first event is this grazing-sliding point, with the multipliers continuous across it. The paper's 0.7915 is this grazing point, seen as a kink in the bifurcation diagram.",
            crate::study::claims::CONTINUATION_RANGE.0,
            crate::study::claims::CONTINUATION_RANGE.1
        )
    } else {
        "Continuation (below) also finds a smooth bifurcation or an unstable stretch in this range: see its table.".to_string()
    };
    let _ = writeln!(
        s,
        "- **The 0.7915 bifurcation.** On the section the motion is period 1 almost everywhere in both variants: we find {} at 0.7915. What does change there is the contact: at ρ = {near:.4} (`rigid`) the steady state gains a stick phase per period (a grazing bifurcation: the capsule's velocity touches zero and the friction first holds it). {conclusion}",
        if pd_near { "a change of period within 0.05 of it" } else { "no period doubling" }
    );
    s.push_str(&travel_reading(st));
    let r0 = &st.runs[0];
    let _ = writeln!(
        s,
        "- **The variants differ most in how far the robot goes**, not in the period structure: on `{}` the paper's normal force makes the robot travel {:.2}× as far as the rigid-body one ({:.3} m against {:.3} m in 100 periods); the rigid-body engine follows `rigid` (validation/REPORT.md). Compare the optimum rows above between the two columns: where the paper's optimum is reproduced at all, it is with its own normal force.",
        r0.scene,
        r0.paper.final_x_m / r0.rigid.final_x_m,
        r0.paper.final_x_m,
        r0.rigid.final_x_m
    );
    s
}

/// Where travel happens, and what the non-period-1 points near its end are.
fn travel_reading(st: &ClaimsStudy) -> String {
    const STILL: f64 = 1e-6;
    let w: Vec<(f64, f64)> = st.fig3.iter().map(|f| travel_window(f, STILL, 1.05)).collect();
    let end = w.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max);
    let above = w.iter().map(|x| x.1).fold(0.0, f64::max);
    let recheck = &st.long_transient;
    let settled = recheck.iter().filter(|p| p.period == Some(1)).count();
    let mut s = format!(
        "- **Where travel happens.** The steady state travels only in a window of ρ up to {end:.2} (|v̄| > {STILL:e} m/s); from ρ = 1.05 on the period-1 orbit carries the capsule nowhere: the largest |v̄| there is {above:.1e} m/s in either variant (values in `sweep.csv` of the commands below)."
    );
    if !recheck.is_empty() {
        let (lo, hi) = recheck
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.value), b.max(p.value)));
        // Counted per variant: one ρ may be re-checked in both.
        let rigid = recheck.iter().filter(|p| p.variant == 0).count();
        s.push_str(&format!(
            " The {} sweep points with ρ ∈ [{lo:.2}, {hi:.2}] that are not period 1 after {} transient periods ({rigid} in `rigid`, {} in `paper`) were run again with {} transient periods: {settled} of them are then period 1{}.",
            recheck.len(),
            st.section.transient_periods,
            recheck.len() - rigid,
            crate::study::claims::LONG_TRANSIENT,
            if settled == recheck.len() { " (a slow transient, not chaos)" } else { "" }
        ));
    }
    s.push('\n');
    s
}
