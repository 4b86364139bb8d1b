//! The cross-check suite of validation/cases.toml, as CI runs it, and the
//! harness's own behaviour.

use rayon::prelude::*;

use capsim::validate::{Case, cases, run_case};

#[test]
fn every_ci_case_of_the_suite_passes() {
    let suite = cases::suite().unwrap();
    assert!(suite.len() >= 14);
    let failures: Vec<String> = suite
        .par_iter()
        .filter(|c| c.ci)
        .flat_map(|c| {
            let (r, _) = run_case(c).unwrap_or_else(|e| panic!("{e}"));
            r.failures.iter().map(|f| format!("case `{}`: {f}", c.name)).collect::<Vec<_>>()
        })
        .collect();
    assert!(failures.is_empty(), "validation failures:\n{}", failures.join("\n"));
}

#[test]
fn the_suite_holds_the_required_cases() {
    let suite = cases::suite().unwrap();
    let names: Vec<&str> = suite.iter().map(|c| c.name.as_str()).collect();
    for n in [
        "paper-fig6-rho0.9",
        "paper-fig6-rho1.5",
        "paper-fig6-rho5.0",
        "paper-fig7-rho0.5",
        "paper-fig7-rho0.7",
        "paper-fig11-v0.6",
        "paper-fig11-v3.5",
        "paper-fig11-v5.0",
        "table1-si",
        "sticking-mu0.1",
        "no-motion",
        "frictionless",
        "high-damping",
        "long-run",
    ] {
        assert!(names.contains(&n), "missing case {n}");
    }
    let no_motion = suite.iter().find(|c| c.name == "no-motion").unwrap();
    assert_eq!(no_motion.max.get("max_x_m"), Some(&1e-8));
}

#[test]
fn a_violated_tolerance_is_reported_with_metric_value_and_limit() {
    let mut case: Case = cases::suite().unwrap().into_iter().next().unwrap();
    case.set = vec!["run.duration_s=1".into()];
    case.max.clear();
    case.at_least.clear();
    case.max.insert("max_theta_rad".into(), 1e-12);
    let (r, _) = run_case(&case).unwrap();
    assert_eq!(r.failures.len(), 1);
    let msg = r.failures[0].to_string();
    assert!(msg.starts_with("max_theta_rad = ") && msg.ends_with("limit <= 1.0000e-12"), "{msg}");
}

#[test]
fn an_unknown_metric_in_a_tolerance_is_an_error() {
    let mut case: Case = cases::suite().unwrap().into_iter().next().unwrap();
    case.set = vec!["run.duration_s=0.1".into()];
    case.max.insert("max_thetaa".into(), 1.0);
    let e = run_case(&case).err().expect("an error").to_string();
    assert!(e.contains("unknown metric `max_thetaa`"), "{e}");
}
