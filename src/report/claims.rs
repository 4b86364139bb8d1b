//! The paper's Section 3 claims next to what capsim finds, for both
//! normal-force variants (`capsim claims`).

use std::fmt::Write;
use std::sync::atomic::AtomicBool;

use crate::analysis::locate::{Feature, Located, locate};
use crate::analysis::poincare::SectionSettings;
use crate::analysis::sweep::{SweepPoint, SweepSpec, linspace, run};
use crate::engine::Engine;
use crate::error::SceneError;
use crate::model::NormalForce;
use crate::trace::Summary;

struct Sweep {
    points: Vec<SweepPoint>,
    located: Vec<Located>,
}

fn sweep(
    scene: &str,
    sets: &[String],
    param: &str,
    a: f64,
    b: f64,
    n: usize,
) -> Result<Sweep, SceneError> {
    let spec = SweepSpec::new(
        scene,
        sets,
        param,
        linspace(a, b, n),
        Engine::Ode,
        SectionSettings::default(),
    )?;
    let never = AtomicBool::new(false);
    let points = run(&spec, 0..n, 0, &never, &|| {});
    let mut located = locate(&spec, &points, Feature::StickOnset, 1e-4);
    located.extend(locate(&spec, &points, Feature::PeriodChange, 1e-4));
    Ok(Sweep { points, located })
}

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

fn run_summary(scene: &str, nf: &str) -> Result<Summary, SceneError> {
    let m = crate::scene::load(scene, &[format!("model.normal_force={nf}")])?;
    let t = crate::ode::run(&m).map_err(|e| SceneError::Invalid {
        at: scene.to_string(),
        key: "run".into(),
        message: e.to_string(),
    })?;
    Ok(Summary::of(&t))
}

/// The claims report, in Markdown.
pub fn claims() -> Result<String, SceneError> {
    let variants = [NormalForce::Rigid, NormalForce::Paper];
    let nf = |v: NormalForce| if v == NormalForce::Rigid { "rigid" } else { "paper" };
    let mut s = String::new();
    let _ = writeln!(s, "# The paper's claims (Sec. 3) against capsim\n");
    let _ = writeln!(
        s,
        "Regenerate with `cargo run --release -- claims --out validation/PAPER_CLAIMS.md`. ODE engine, 100 transient + 50 recorded forcing periods per value, period tolerance 1e-6 on the section (θ, θ', X'). `rigid` is capsim's default normal force, `paper` the paper's eq. (6).\n"
    );
    let mut fig3 = vec![];
    let mut fig3h1 = vec![];
    let mut fig8 = vec![];
    for v in variants {
        let set = vec![format!("model.normal_force={}", nf(v))];
        fig3.push(sweep("paper-fig3", &set, "params.rho", 0.0, 5.1, 511)?);
        let mut set_h1 = set.clone();
        set_h1.push("params.h=1.0".into());
        fig3h1.push(sweep("paper-fig3", &set_h1, "params.rho", 0.0, 5.1, 511)?);
        fig8.push(sweep("paper-fig8", &set, "params.v", 0.01, 5.1, 510)?);
    }
    let _ =
        writeln!(s, "| paper's claim | capsim, `rigid` | capsim, `paper` |\n| --- | --- | --- |");
    let row = |s: &mut String, claim: &str, a: String, b: String| {
        let _ = writeln!(s, "| {claim} | {a} | {b} |");
    };
    let p1 = |i: usize| verdict(period_one_from(&fig3[i], 0.7915), not_period_one(&fig3[i]));
    row(&mut s, "Fig. 3 (h = 1.5): period-1 motion for ρ ∈ [0.7915, 5.1]", p1(0), p1(1));
    row(
        &mut s,
        "Fig. 3: a bifurcation at ρ = 0.7915",
        format!("stick onset/loss at ρ = {}", located(&fig3[0], Feature::StickOnset)),
        format!("stick onset/loss at ρ = {}", located(&fig3[1], Feature::StickOnset)),
    );
    row(
        &mut s,
        "(period changes on the section, 100 transient periods)",
        located(&fig3[0], Feature::PeriodChange),
        located(&fig3[1], Feature::PeriodChange),
    );
    let best = |sw: &Sweep, target: f64, tol: f64, name: &str| {
        let (r, v) = argmax(sw);
        verdict(
            (r - target).abs() <= tol,
            format!("max avg velocity {v:.4e} m/s at {name} = {r:.2}"),
        )
    };
    row(
        &mut s,
        "Fig. 3b (h = 1.5): fastest travel near ρ = 0.9",
        best(&fig3[0], 0.9, 0.05, "ρ"),
        best(&fig3[1], 0.9, 0.05, "ρ"),
    );
    row(
        &mut s,
        "Sec. 3.1/Fig. 6 (h = 1): the best ρ is 0.9",
        best(&fig3h1[0], 0.9, 0.05, "ρ"),
        best(&fig3h1[1], 0.9, 0.05, "ρ"),
    );
    let p1v =
        |i: usize| verdict(period_one_from(&fig8[i], f64::NEG_INFINITY), not_period_one(&fig8[i]));
    row(
        &mut s,
        "Fig. 8 (v ∈ [0.01, 5.1]; we use ρ = 0.9, h = 1): period 1 for every v",
        p1v(0),
        p1v(1),
    );
    row(
        &mut s,
        "Fig. 11: the best damping is v = 0.6",
        best(&fig8[0], 0.6, 0.1, "v"),
        best(&fig8[1], 0.6, 0.1, "v"),
    );
    let mut runs = vec![];
    for sc in [
        "paper-fig6-rho0.9",
        "paper-fig6-rho1.5",
        "paper-fig6-rho5.0",
        "paper-fig7-rho0.5",
        "paper-fig7-rho0.7",
    ] {
        runs.push((sc, run_summary(sc, "rigid")?, run_summary(sc, "paper")?));
    }
    let show = |i: usize, paper: bool| {
        let r = if paper { &runs[i].2 } else { &runs[i].1 };
        let best = if paper { &runs[0].2 } else { &runs[0].1 };
        let detail =
            format!("x(100 T) = {:.4e} m, v̄ = {:.3e} m/s", r.final_x_m, r.avg_velocity_m_s);
        match i {
            0 => verdict(
                runs.iter().all(|q| (if paper { &q.2 } else { &q.1 }).final_x_m <= r.final_x_m),
                detail,
            ),
            1 | 2 => verdict(r.final_x_m < best.final_x_m, detail),
            // "Only vibrates": drifts at under 10 % of the rho = 0.9 speed.
            _ => verdict(r.avg_velocity_m_s.abs() < 0.1 * best.avg_velocity_m_s.abs(), detail),
        }
    };
    for (i, claim) in [
        (0, "Fig. 6: ρ = 0.9 travels furthest of the five"),
        (1, "Fig. 6: ρ = 1.5 travels less than 0.9"),
        (2, "Fig. 6: ρ = 5.0 travels less than 0.9"),
        (3, "Fig. 7: ρ = 0.5 only vibrates (drift under 10 % of ρ = 0.9's)"),
        (4, "Fig. 7: ρ = 0.7 only vibrates (drift under 10 % of ρ = 0.9's)"),
    ] {
        row(&mut s, claim, show(i, false), show(i, true));
    }
    let _ = writeln!(
        s,
        "\nv̄ is the average velocity over the last 20 % of 100 forcing periods (`capsim run SCENE`).\n"
    );
    let _ = writeln!(s, "## Reading\n");
    let onset: Vec<f64> = fig3[0]
        .located
        .iter()
        .filter(|l| l.feature == Feature::StickOnset)
        .map(|l| l.value)
        .collect();
    let near = onset
        .iter()
        .copied()
        .min_by(|a, b| (a - 0.7915).abs().total_cmp(&(b - 0.7915).abs()))
        .unwrap_or(f64::NAN);
    let _ = writeln!(
        s,
        "- **The 0.7915 bifurcation.** On the section the motion is period 1 almost everywhere in both variants: we find no period doubling at 0.7915. What does change there is the contact: at ρ = {near:.4} (`rigid`) the steady state gains a stick phase per period (a grazing bifurcation: the capsule's velocity touches zero and the friction first holds it). The paper's 0.7915 is most likely this grazing point, seen as a kink in the bifurcation diagram."
    );
    let _ = writeln!(
        s,
        "- **Where travel happens.** The steady state travels only in a window of ρ below about 1.0; above it the period-1 orbit carries the capsule nowhere: the average velocity is below 1e-6 m/s in both variants (values in `sweep.csv` of the commands below). Near ρ ≈ 1.0 the section is not period 1 after 100 transient periods because the transient is slow (with 1000 transient periods it is period 1 again): not chaos."
    );
    let _ = writeln!(
        s,
        "- **The variants differ most in how far the robot goes**, not in the period structure: on `paper-fig6-rho0.9` the paper's normal force makes the robot travel {:.2}× as far as the rigid-body one ({:.3} m against {:.3} m in 100 periods); the rigid-body engine follows `rigid` (validation/REPORT.md). Compare the optimum rows above between the two columns: where the paper's optimum is reproduced at all, it is with its own normal force.",
        runs[0].2.final_x_m / runs[0].1.final_x_m,
        runs[0].2.final_x_m,
        runs[0].1.final_x_m
    );
    let _ = writeln!(
        s,
        "\nThe sweeps themselves: `cargo run --release -- sweep paper-fig3 --locate stick-onset --locate period-change [--set model.normal_force=paper]`, `... sweep paper-fig3 --set params.h=1.0`, `... sweep paper-fig8`."
    );
    Ok(s)
}
