//! The Markdown renderers of src/report/ on small hand-made results (no
//! simulation): insta snapshots of the whole text, and the computed
//! sentences checked to follow the numbers.

use std::path::Path;

use capsim::analysis::optimize::{Candidate, Goal, OptimizeResult};
use capsim::analysis::tracking::{ConstraintCheck, CycleMetrics};
use capsim::engine::Engine;
use capsim::model::{Mode, NormalForce};
use capsim::report::{markdown, optimize, suite, tracking};
use capsim::rigid::{JointKind, SpringModel, TorqueEval};
use capsim::study::optimize::{OptimizeSettings, OptimizeStudy, OptimizedScene};
use capsim::study::tracking::{Fig14, TrackingCase, TrackingRun, TrackingStudy};
use capsim::trace::{Status, Summary};
use capsim::validate::convergence::{OdeRow, RapierRow, Study};
use capsim::validate::friction::GridRow;
use capsim::validate::metrics::Unmatched;
use capsim::validate::{Case, CaseResult, Failure, Metrics};

/// Metrics whose every number is a multiple of `k`.
fn metrics(k: f64) -> Metrics {
    Metrics {
        n_samples: 1001,
        t_end_s: 10.0,
        max_theta_rad: 2e-5 * k,
        rms_theta_rad: 1e-5 * k,
        max_theta_dot_rad_s: 3e-4 * k,
        rms_theta_dot_rad_s: 1.5e-4 * k,
        max_x_m: 4e-5 * k,
        rms_x_m: 2e-5 * k,
        max_x_dot_m_s: 5e-4 * k,
        rms_x_dot_m_s: 2.5e-4 * k,
        final_x_ref_m: 0.125,
        final_x_m: 0.125 + 3e-5 * k,
        final_x_abs_m: 3e-5 * k,
        final_x_rel: 2.4e-4 * k,
        avg_velocity_ref_m_s: 0.0125,
        avg_velocity_abs_m_s: 1e-6 * k,
        mode_agreement: 0.9998,
        switches_ref: 40,
        switches_other: 41,
        switches_matched: 40,
        switch_offset_max_s: 2e-4,
        switch_offset_median_s: 5e-5,
        stick_phases_ref: 10,
        stick_phases_other: 10,
        stick_phases_rel: 0.0,
        reversals_ref: 20,
        reversals_other: 20,
        reversals_rel: 0.0,
        stick_time_ref_s: 1.5,
        stick_time_other_s: 1.5,
        stick_time_rel: 0.0,
        n_unmatched_ref: 0,
        n_unmatched_other: 1,
        unmatched_ref: vec![],
        unmatched_other: vec![Unmatched { t_s: 3.25, from: Mode::SlipPos, to: Mode::Stick }],
        energy_input_ref_j: 1.75,
        energy_input_abs_j: 1e-4 * k,
        energy_input_rel: 5e-5 * k,
        min_normal_ref_n: 5.123456,
        min_normal_other_n: 5.1,
        energy_residual_other_rel: 1e-3,
        error_growth: vec![(5.0, 1e-5 * k, 1e-5 * k), (10.0, 2e-5 * k, 3e-5 * k)],
    }
}

fn summary(engine: &str) -> Summary {
    Summary {
        scene: "paper-fig6-rho0.9".into(),
        engine: engine.into(),
        status: Status::Ok,
        duration_s: 10.0,
        final_x_m: 0.125,
        final_X: 0.125 / 0.3,
        final_theta_rad: 0.5,
        avg_velocity_m_s: 0.0125,
        stick_time_s: 1.5,
        n_stick_phases: 10,
        n_reversals: 20,
        n_switches: 40,
        min_normal_force_n: 5.1,
        liftoff_t_s: None,
        energy_input_j: 1.75,
        abs_energy_input_j: 2.0,
        damper_loss_j: 0.5,
        friction_loss_j: 1.25,
        energy_residual_rel: 1e-9,
        engine_stats: serde_json::Value::Null,
        provenance: None,
    }
}

/// A case whose `rigid` and `paper` distances are scaled by `kr` and `kp`.
fn case(name: &str, kr: f64, kp: f64, failures: Vec<Failure>) -> CaseResult {
    CaseResult {
        case: name.into(),
        scene: "paper-fig6-rho0.9".into(),
        set: vec![],
        why: "rapier against the rigid ODE on the paper's best case".into(),
        vs_rigid: metrics(kr),
        vs_paper: metrics(kp),
        rapier: summary("rapier"),
        ode_rigid: summary("ode"),
        ode_paper: summary("ode"),
        failures,
        checked: true,
    }
}

fn suite_case(name: &str, ci: bool) -> Case {
    Case {
        name: name.into(),
        scene: "paper-fig6-rho0.9".into(),
        set: vec![],
        why: format!("why {name}"),
        max: Default::default(),
        at_least: Default::default(),
        ci,
        checked: true,
        builtin: true,
    }
}

fn rapier_row(dt_s: f64, substeps: usize, iters: usize, theta: f64, x: f64) -> RapierRow {
    RapierRow {
        dt_s,
        substeps,
        solver_iterations: iters,
        torque: TorqueEval::Leapfrog,
        joint: JointKind::Impulse,
        spring: SpringModel::Torque,
        max_theta_rad: theta,
        max_x_m: 2.0 * x,
        final_x_abs_m: x,
        mode_agreement: 0.9995,
        wall_s: 0.5 / dt_s * 1e-4 * substeps as f64 * iters as f64,
        steps_per_s: 250_000.0 / substeps as f64,
    }
}

/// A convergence study whose default row (dt 1e-4, 1 substep, 1 PGS
/// iteration) has errors `theta` and `x`.
fn study(theta: f64, x: f64) -> Study {
    Study {
        scene: "paper-fig6-rho0.9".into(),
        duration_s: 10.0,
        rapier: vec![
            rapier_row(1e-4, 1, 1, theta, x),
            rapier_row(5e-5, 1, 1, theta / 2.0, x / 3.0),
            rapier_row(1e-4, 2, 1, theta * 1.5, x),
            rapier_row(1e-4, 1, 4, theta, x / 10.0),
        ],
        order_theta: 1.01,
        order_x: 0.37,
        ode: vec![
            OdeRow { rtol: 1e-8, max_theta_rad: 3e-9, final_x_abs_m: 1e-9, rhs_evals: 12000 },
            OdeRow { rtol: 1e-10, max_theta_rad: 4e-11, final_x_abs_m: 2e-11, rhs_evals: 30000 },
        ],
        reference_rtol: 1e-13,
        settings_row: Some(0),
    }
}

fn suite_md(results: &[CaseResult], st: Option<&Study>, ci_only: bool) -> String {
    let cases = [suite_case("best", true), suite_case("slow", false), suite_case("other", true)];
    suite::suite_report(results, st, Path::new("validation/report"), &cases, ci_only)
}

#[test]
fn suite_report_snapshot() {
    let results = [case("best", 1.0, 2.0, vec![])];
    insta::assert_snapshot!(suite_md(&results, Some(&study(5e-5, 1e-5)), true));
}

#[test]
fn suite_finding_counts_the_cases_closer_to_rigid() {
    // Closer to rigid, closer to paper, and variants that coincide.
    let results =
        [case("a", 1.0, 2.0, vec![]), case("b", 3.0, 2.0, vec![]), case("c", 1.0, 1.0, vec![])];
    let s = suite_md(&results, None, false);
    assert!(s.contains("| a | 2.000e-5 | 4.000e-5 | 3.000e-5 | 6.000e-5 | rigid |"), "{s}");
    assert!(s.contains("| b | 6.000e-5 | 4.000e-5 | 9.000e-5 | 6.000e-5 | paper |"), "{s}");
    assert!(s.contains("| c | 2.000e-5 | 2.000e-5 | 3.000e-5 | 3.000e-5 | (variants coincide) |"));
    assert!(s.contains("On 1 of the 2 cases where the variants differ"), "{s}");
    assert!(!s.contains("## Convergence study"), "no study, no section");
    // Not ci_only: a case that did not run is not marked skipped.
    assert!(s.contains("- `other`: why other\n") && s.contains("- `slow` (not in CI): why slow"));
    let ci = suite_md(&results[..1], None, true);
    assert!(ci.contains("- `other` (skipped): why other"), "{ci}");
}

#[test]
fn suite_accuracy_target_follows_the_errors() {
    let met = suite_md(&[], Some(&study(5e-5, 1e-5)), true);
    assert!(met.contains("max abs Δθ = 5.000e-5 rad (met), abs Δx(T) = 1.000e-5 m (met)"), "{met}");
    // The cheapest configuration meeting both is the default row itself.
    assert!(
        met.contains("The cheapest configuration meeting both: dt = 1e-4 s, 1 substep(s), 1 PGS")
    );
    let missed = suite_md(&[], Some(&study(2e-4, 1e-4)), true);
    assert!(missed.contains("(not met), abs Δx(T) = 1.000e-4 m (not met)"), "{missed}");
    // Only the halved dt meets θ, and nothing meets both.
    assert!(!missed.contains("The cheapest configuration"), "{missed}");
    let x_only = suite_md(&[], Some(&study(8e-5, 1.5e-5)), true);
    assert!(x_only.contains("rad (not met), abs Δx(T) = 1.500e-5 m (met)"), "{x_only}");
    assert!(
        x_only.contains("The cheapest configuration meeting both: dt = 5e-5 s"),
        "halved dt meets both: {x_only}"
    );
    // The substep comparison is computed from the rows (2 substeps: 1.5× θ).
    assert!(met.contains("Substeps: 2 substeps 1.5×"), "{met}");
}

#[test]
fn case_report_snapshot() {
    let f = Failure { metric: "max_theta_rad".into(), value: 2e-4, limit: 1e-4, kind: "max" };
    let r = case("best", 1.0, 2.0, vec![f]);
    let md = markdown::case_report(&r);
    assert!(md.contains("**FAIL**. Tolerances:"), "{md}");
    assert!(markdown::case_report(&case("best", 1.0, 2.0, vec![])).contains("**PASS**."));
    insta::assert_snapshot!(md);
}

#[test]
fn convergence_snapshot() {
    insta::assert_snapshot!(markdown::convergence(&study(5e-5, 1e-5)));
}

fn grid_row(scene: &str, h: f64, mu: f64, engine: &str, x: f64) -> GridRow {
    GridRow {
        scene: scene.into(),
        h,
        mu,
        engine: engine.into(),
        net_displacement_m: x,
        avg_velocity_m_s: x / 20.0,
        stick_fraction: 0.25,
        n_stick_phases: 12,
        n_reversals: 24,
        min_normal_force_n: 5.0,
    }
}

#[test]
fn friction_report_snapshot() {
    let rows = [
        grid_row("paper-fig6-rho0.9", 1.0, 0.1, "ode", 0.0123),
        grid_row("paper-fig6-rho0.9", 1.0, 0.1, "rapier", 0.0124),
        grid_row("paper-fig6-rho0.9", 1.0, 0.3, "ode", -0.002),
        grid_row("paper-fig6-rho0.9", 1.0, 0.3, "rapier", -0.0021),
    ];
    let aniso: Vec<(f64, f64)> =
        (0..21).map(|i| (0.25 + 0.1 * i as f64, 1e-3 * i as f64)).collect();
    insta::assert_snapshot!(suite::friction_markdown(
        &rows,
        0.4321,
        &aniso,
        "report/friction/anisotropy.svg"
    ));
}

fn cycle(cycle: usize, travel_m: f64, abs_j: f64, pos_j: f64) -> CycleMetrics {
    CycleMetrics {
        cycle,
        displacement_m: travel_m,
        max_abs_torque_nm: 0.45,
        max_abs_theta_rad: 1.2059,
        abs_energy_j: abs_j,
        positive_work_j: pos_j,
        net_work_j: pos_j * 0.5,
        rms_tracking_error_rad: 1.5e-4,
        restoring_stick_fraction: 0.875,
    }
}

fn constraints(nf: NormalForce, cone_violated: bool) -> ConstraintCheck {
    ConstraintCheck {
        normal_force: nf,
        min_normal_n: 3.5,
        min_normal_t_s: 0.25,
        min_cone_margin_n: if cone_violated { -0.0123 } else { 0.0456 },
        min_cone_margin_t_s: 0.75,
        normal_violations: vec![],
        cone_violations: if cone_violated { vec![(0.70012, 0.80049)] } else { vec![] },
        ok: !cone_violated,
        margins: vec![],
    }
}

fn tracking_case(
    scene: &str,
    nf: NormalForce,
    (ode_m, rapier_m): (f64, f64),
    (abs_j, pos_j): (f64, f64),
    cone_violated: bool,
) -> TrackingCase {
    let run = |engine, travel| TrackingRun {
        engine,
        cycles: vec![cycle(0, travel, abs_j, pos_j), cycle(1, travel / 5.0, abs_j / 5.0, pos_j)],
        energy_residual_rel: 2e-7,
        liftoff_t_s: None,
    };
    TrackingCase {
        scene: scene.into(),
        normal_force: nf,
        constraints: constraints(nf, cone_violated),
        runs: vec![run(Engine::Ode, ode_m), run(Engine::Rapier, rapier_m)],
        fig14: Fig14 {
            period_s: 1.0,
            t_s: vec![],
            x_m: vec![],
            torque_nm: vec![],
            theta_rad: vec![],
            theta_profile_rad: vec![],
        },
    }
}

/// Two systems in both variants; the proposed one's rapier travel is off by
/// `gap` (relative), its energy is `abs_j`.
fn tracking_study(pdc_travel_m: f64, gap: f64, abs_j: f64, cone_violated: bool) -> TrackingStudy {
    let t = 0.2;
    let mut cases = vec![];
    for nf in [NormalForce::Rigid, NormalForce::Paper] {
        cases.push(tracking_case(
            "table1-tracking",
            nf,
            (t, t * (1.0 + gap)),
            (abs_j, 0.4),
            cone_violated,
        ));
        cases.push(tracking_case(
            "pdc-tracking",
            nf,
            (pdc_travel_m, pdc_travel_m),
            (0.6, 0.45),
            false,
        ));
    }
    TrackingStudy { cases }
}

#[test]
fn tracking_snapshot() {
    insta::assert_snapshot!(tracking::markdown(&tracking_study(0.2, 0.01, 0.5, true)));
}

#[test]
fn tracking_reading_follows_the_numbers() {
    let md = tracking::markdown(&tracking_study(0.2, 0.01, 0.5, false));
    assert!(md.contains("**Travel is the same for both systems**"), "{md}");
    assert!(md.contains("the visco-elastic joint saves 16.7 % of ∫abs(Tθ̇)"), "{md}");
    assert!(md.contains("so ours is not its profile."), "no cone violation: {md}");
    assert!(md.contains(
        "- **rapier** reproduces the ODE's travel (`rigid`): the largest difference is 1.000 %"
    ));
    let md = tracking::markdown(&tracking_study(0.19, 0.06, 0.7, true));
    assert!(md.contains("**Travel is not the same for both systems**"), "{md}");
    assert!(md.contains("the visco-elastic joint costs 16.7 % more of ∫abs(Tθ̇)"), "{md}");
    assert!(md.contains(", and our restoring stage breaks the friction cone (below)."), "{md}");
    assert!(md.contains("**violated**: cone at [(0.7, 0.8)] s"), "{md}");
    assert!(md.contains("- **rapier** does not reproduce the ODE's travel"), "{md}");
    assert!(!md.contains("Lift-off"), "{md}");
}

/// A run that lifted off is named under the table (its row is missing
/// when it had no whole cycle), and the figures linked are the ones the
/// study made.
#[test]
fn a_tracked_run_that_lifts_off_is_named() {
    let mut st = tracking_study(0.2, 0.01, 0.5, false);
    st.cases.retain(|c| c.scene == "table1-tracking");
    let run = &mut st.cases[0].runs[1];
    run.liftoff_t_s = Some(0.1179);
    run.cycles.clear();
    assert_eq!(st.liftoffs().len(), 1);
    let md = tracking::markdown(&st);
    assert!(
        md.contains("**Lift-off**: the normal force reached zero, where the model stops holding and the run stops: `table1-tracking` rigid, rapier engine, at t = 0.117900 s."),
        "{md}"
    );
    assert_eq!(md.matches("| table1-tracking | rigid | rapier |").count(), 0, "{md}");
    assert!(md.contains("![Fig. 14: table1-tracking](report/tracking/table1-tracking-fig14.svg)"));
    assert!(!md.contains("pdc-tracking-fig14.svg"), "{md}");
    // Both systems, the first one's ODE run lifted off in its first cycle:
    // the second system's row stays under its own name, and the readings
    // that compare whole runs are not made.
    let mut st = tracking_study(0.2, 0.01, 0.5, false);
    let ode = &mut st.cases[0].runs[0];
    ode.liftoff_t_s = Some(0.1);
    ode.cycles.clear();
    let md = tracking::markdown(&st);
    assert!(!md.contains("| proposed | capsim"), "{md}");
    assert!(md.contains("| PDC | capsim `pdc-tracking` |"), "{md}");
    assert!(!md.contains("**Travel is"), "{md}");
    assert!(!md.contains("- **rapier**"), "{md}");
}

fn candidate(travel_m: f64, energy_j: f64, feasible: bool) -> Candidate {
    Candidate {
        theta0_rad: 1.2059,
        p2_over_p1: 0.5,
        t_s: [0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0],
        cycle: cycle(2, travel_m, energy_j, energy_j * 0.8),
        constraints: constraints(NormalForce::Rigid, !feasible),
        travel_per_energy_m_j: travel_m / energy_j,
        feasible,
    }
}

fn optimize_study(goal: Goal, best_travel_m: f64, feasible: bool, two: bool) -> OptimizeStudy {
    let scene = |name: &str, start: f64| OptimizedScene {
        scene: name.into(),
        result: OptimizeResult {
            start: candidate(start, 0.1, true),
            best: candidate(best_travel_m, 0.1, feasible),
            evaluations: 321,
        },
        rapier_start_cm: start * 100.0 * 1.01,
        rapier_best_cm: best_travel_m * 100.0 * 1.01,
        // 1e-5 of a 0.3 m pendulum.
        no_travel_m: 3e-6,
    };
    let mut results = vec![scene("table1-tracking", 0.04)];
    if two {
        results.push(scene("pdc-tracking", 0.035));
    }
    OptimizeStudy {
        scenes: results.iter().map(|r| r.scene.clone()).collect(),
        settings: OptimizeSettings { torque_limit_nm: 0.5, goal, energy_limit_j: 0.12, iters: 200 },
        results,
    }
}

#[test]
fn optimize_snapshot() {
    insta::assert_snapshot!(optimize::markdown(&optimize_study(
        Goal::TravelPerEnergy,
        0.05,
        true,
        true
    )));
}

#[test]
fn optimize_sentences_follow_the_numbers() {
    let up = optimize::markdown(&optimize_study(Goal::Travel, 0.05, true, false));
    assert!(up.contains("the optimum raises travel per unit energy by a factor 1.25."), "{up}");
    assert!(up.contains(
        "--goal travel --report FILE`. Objective: travel per cycle with ∫abs(Tθ̇) dt ≤ 0.1200 J"
    ));
    assert!(!up.contains("Each with its own best profile"), "one scene: {up}");
    let down = optimize::markdown(&optimize_study(Goal::Travel, 0.03, false, false));
    assert!(down.contains(
        "lowers travel per unit energy by a factor 0.75; **the optimum is not feasible**"
    ));
    // No factor between travels of other directions, or with one nil (at
    // μ = 0 it printed "a factor -89.84", a ratio of rounding noise).
    let back = optimize::markdown(&optimize_study(Goal::Travel, -0.02, true, false));
    assert!(
        back.contains(
            "the optimum takes travel per unit energy from 4.000e-1 m/J to -2.000e-1 m/J."
        ),
        "{back}"
    );
    let nil = optimize::markdown(&optimize_study(Goal::Travel, 3e-10, true, false));
    assert!(
        nil.contains("from 4.000e-1 m/J to 3.000e-9 m/J (no travel: under 3 µm a cycle)."),
        "{nil}"
    );
    assert!(!nil.contains("factor"), "{nil}");
    // The threshold is the robot's: 1 µm a cycle is travel for one a
    // thousand times smaller (the report said "no travel" for any robot).
    let mut small = optimize_study(Goal::Travel, 1e-6, true, false);
    assert!(optimize::markdown(&small).contains("(no travel: under 3 µm a cycle)"));
    small.results[0].no_travel_m = 3e-9;
    let small = optimize::markdown(&small);
    assert!(small.contains("lowers travel per unit energy by a factor"), "{small}");
}

mod claims {
    use capsim::analysis::continuation::floquet::Multiplier;
    use capsim::analysis::continuation::{
        Branch, BranchEvent, BranchPoint, ClaimStudy, ClaimVariant, EventKind,
    };
    use capsim::analysis::locate::{Feature, Located};
    use capsim::analysis::poincare::{Section, SectionOutcome, SectionSettings};
    use capsim::analysis::sweep::SweepPoint;
    use capsim::report::claims;
    use capsim::study::claims::{ClaimRun, ClaimSweep, ClaimsStudy, Recheck};

    /// A sweep over `values`: period 1 except at `not_p1`, fastest at `best`.
    fn sweep(values: &[f64], best: f64, not_p1: &[f64], located: Vec<Located>) -> ClaimSweep {
        let points = values
            .iter()
            .enumerate()
            .map(|(index, &value)| SweepPoint {
                index,
                value,
                value2: None,
                section: Section {
                    outcome: SectionOutcome::Ok,
                    points: vec![],
                    period: if not_p1.contains(&value) { Some(2) } else { Some(1) },
                    avg_velocity_m_s: if value <= 1.0 {
                        1e-3 / (1.0 + (value - best).abs())
                    } else {
                        0.0
                    },
                    stick_fraction: 0.1,
                    stick_phases_per_period: 1.0,
                    min_normal_force_n: 5.0,
                    transient_periods: 100,
                },
            })
            .collect();
        ClaimSweep { points, located }
    }

    fn located(feature: Feature, value: f64, from: &str, to: &str) -> Located {
        Located {
            feature,
            lo: value - 1e-4,
            hi: value + 1e-4,
            value,
            from: from.into(),
            to: to.into(),
            evaluations: 12,
        }
    }

    fn mult(re: f64, im: f64) -> [Multiplier; 3] {
        [Multiplier { re, im }, Multiplier { re, im: -im }, Multiplier { re: 0.0, im: 0.0 }]
    }

    fn point(value: f64, stable: bool) -> BranchPoint {
        BranchPoint {
            value,
            period: 1,
            stable,
            max_abs_multiplier: if stable { 0.2 } else { 1.2 },
            multipliers: mult(-0.07, 0.19),
            theta_rad: 0.5,
            theta_dot_rad_s: 1.0,
            x_dot_m_s: 0.01,
            avg_velocity_m_s: 1e-3,
            stick_phases_per_period: 0.0,
            event: None,
        }
    }

    fn event(kind: EventKind, value: f64) -> BranchEvent {
        BranchEvent {
            value,
            bracket: 1e-9,
            kind,
            before: mult(-0.07, 0.19),
            after: mult(-0.07, 0.19),
            stick_phases: (0, 1),
            modes: ("slip+ slip-".into(), "slip+ stick slip-".into()),
            drift: (1e-3, 1e-3),
            doubled_from: None,
        }
    }

    fn summary(x: f64) -> capsim::trace::Summary {
        capsim::trace::Summary {
            final_x_m: x,
            avg_velocity_m_s: x / 100.0,
            ..super::summary("ode")
        }
    }

    /// The study; `fold` adds a fold to the continued branch, `pd_near`
    /// puts a period change next to 0.7915.
    fn study(fold: bool, pd_near: bool) -> ClaimsStudy {
        let rho = [0.5, 0.7, 0.8, 0.9, 1.0, 1.5, 5.0];
        let onset = || vec![located(Feature::StickOnset, 0.7835, "no-stick", "sticks")];
        let mut fig3_located = onset();
        if pd_near {
            fig3_located.push(located(Feature::PeriodChange, 0.78, "period-1", "period-2"));
        }
        let fig3 = [sweep(&rho, 0.9, &[1.5], fig3_located), sweep(&rho, 0.8, &[], onset())];
        let fig3_h1 = [sweep(&rho, 0.9, &[], vec![]), sweep(&rho, 1.0, &[], vec![])];
        let v = [0.01, 0.3, 0.6, 1.0, 5.1];
        let fig8 = [sweep(&v, 0.6, &[], vec![]), sweep(&v, 0.3, &[], vec![])];
        let runs = [
            ("paper-fig6-rho0.9", 0.3),
            ("rho1.5", 0.2),
            ("rho5", 0.1),
            ("rho0.5", 1e-3),
            ("rho0.7", 0.05),
        ]
        .iter()
        .map(|&(scene, x)| ClaimRun {
            scene: scene.into(),
            rigid: summary(x),
            paper: summary(2.0 * x),
        })
        .collect();
        let mut events = vec![event(EventKind::Grazing, 0.7839)];
        if fold {
            events.push(event(EventKind::Fold, 0.79));
        }
        let branch = Branch {
            param: "params.rho".into(),
            period: 1,
            points: vec![point(0.77, true), point(0.785, true), point(0.80, true)],
            events,
            stopped: None,
        };
        let variants = ["rigid", "paper"]
            .iter()
            .map(|v| ClaimVariant {
                variant: v.to_string(),
                from: 0.77,
                to: 0.80,
                branch: branch.clone(),
            })
            .collect();
        ClaimsStudy {
            fig3,
            fig3_h1,
            fig8,
            runs,
            // One ρ re-checked in both variants: two points, not two values.
            long_transient: vec![
                Recheck { variant: 0, value: 1.5, period: Some(1) },
                Recheck { variant: 1, value: 1.5, period: Some(1) },
            ],
            section: SectionSettings {
                transient_periods: if fold { 200 } else { 100 },
                ..SectionSettings::default()
            },
            continuation: ClaimStudy {
                scene: "paper-fig3".into(),
                h: 1.5,
                command: "capsim continue paper-fig3 --param params.rho --from 0.77 --to 0.80"
                    .into(),
                variants,
            },
        }
    }

    #[test]
    fn claims_snapshot() {
        insta::assert_snapshot!(claims::markdown(&study(false, false)));
    }

    #[test]
    fn claims_reading_follows_the_numbers() {
        let calm = claims::markdown(&study(false, false));
        assert!(calm.contains("Continuation of the periodic orbit (below) settles it"), "{calm}");
        assert!(calm.contains("we find no period doubling at 0.7915"), "{calm}");
        assert!(
            calm.contains("The 2 sweep points with ρ ∈ [1.50, 1.50] that are not period 1 after 100 transient periods (1 in `rigid`, 1 in `paper`)"),
            "{calm}"
        );
        assert!(calm.contains("2 of them are then period 1 (a slow transient, not chaos)."));
        let fold = claims::markdown(&study(true, true));
        assert!(fold.contains("Continuation (below) also finds a smooth bifurcation"), "{fold}");
        assert!(fold.contains("we find a change of period within 0.05 of it at 0.7915"), "{fold}");
        // The transient is the study's, in the header, the table and the reading.
        assert_eq!(fold.matches("200 transient").count(), 3, "{fold}");
        // The best ρ of Fig. 3b: 0.9 in `rigid` (agrees), 0.8 in `paper` (differs).
        assert!(calm.contains("**agrees**: max avg velocity 1.0000e-3 m/s at ρ = 0.90"), "{calm}");
        assert!(calm.contains("**differs**: max avg velocity 1.0000e-3 m/s at ρ = 0.80"), "{calm}");
        assert!(calm.contains("travel 2.00× as far as the rigid-body one"), "{calm}");
    }
}

mod sweep_dir {
    use capsim::analysis::poincare::{Section, SectionOutcome};
    use capsim::analysis::sweep::{Manifest, SweepPoint};
    use capsim::report::sweep::SweepOutput;

    fn manifest(complete: bool) -> Manifest {
        Manifest {
            capsim_version: "0.1.0".into(),
            scene: "paper-fig3".into(),
            params_hash: "abc".into(),
            param: "params.rho".into(),
            range: [0.5, 1.5],
            steps: 2,
            param2: Some("params.v".into()),
            range2: Some([0.2, 2.0]),
            steps2: Some(2),
            engine: "ode".into(),
            transient: "100".into(),
            record: 50,
            period_tol: 1e-6,
            shard: [0, 1],
            points: [0, 4],
            done: 4,
            complete,
        }
    }

    /// A 2 × 2 map; `period(i)` is point i's period.
    fn points(period: impl Fn(usize) -> Option<usize>) -> Vec<SweepPoint> {
        (0..4)
            .map(|index| SweepPoint {
                index,
                value: [0.5, 1.5][index / 2],
                value2: Some([0.2, 2.0][index % 2]),
                section: Section {
                    outcome: if index == 3 {
                        SectionOutcome::Error("step too small at tau = 1".into())
                    } else {
                        SectionOutcome::Ok
                    },
                    points: vec![],
                    period: period(index),
                    avg_velocity_m_s: 1e-3 * index as f64,
                    stick_fraction: 0.25,
                    stick_phases_per_period: 1.0,
                    min_normal_force_n: 5.5,
                    transient_periods: 100,
                },
            })
            .collect()
    }

    /// The map directory's files, rendered in memory (nothing on disk).
    fn render(period: impl Fn(usize) -> Option<usize>) -> capsim::report::files::Files {
        let (m, pts) = (manifest(true), points(period));
        let grid: (&[f64], &[f64]) = (&[0.5, 1.5], &[0.2, 2.0]);
        SweepOutput { manifest: &m, points: &pts, grid: Some(grid) }.files().unwrap()
    }

    #[test]
    fn map_csvs_snapshot() {
        let files = render(|i| if i == 0 { None } else { Some(i) });
        insta::assert_snapshot!("map_sweep_csv", files.text("sweep.csv").unwrap());
        insta::assert_snapshot!("map_map_csv", files.text("map.csv").unwrap());
    }

    #[test]
    fn heat_map_caption_follows_the_values() {
        let files = render(|i| if i == 0 { None } else { Some(i) });
        let svg = files.text("map_period.svg").unwrap();
        assert!(
            svg.contains(
                "period [forcing periods]: 1.0000e0 (dark) to 3.0000e0 (yellow); grey = none"
            ),
            "{svg}"
        );
        let index = files.text("index.html").unwrap();
        assert!(index.contains("capsim regime map: params.rho × params.v (paper-fig3)"));
        // The page inlines the very SVG the directory holds.
        let body = svg.find("<svg").and_then(|k| svg[k..].find('>').map(|e| k + e + 1)).unwrap();
        let inlined = &svg[body..body + 300];
        assert!(index.contains(inlined), "index.html does not inline map_period.svg");
        let names: Vec<&str> = files.names().collect();
        assert_eq!(
            names,
            [
                "manifest.json",
                "sweep.csv",
                "poincare.csv",
                "map.csv",
                "map_avg_velocity.svg",
                "map_stick_fraction.svg",
                "map_period.svg",
                "index.html"
            ]
        );
        let files = render(|_| None);
        let svg = files.text("map_period.svg").unwrap();
        assert!(svg.contains("period [forcing periods]: no finite values"), "{svg}");
    }
}
