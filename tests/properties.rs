//! Property tests: hostile scene documents and `--set` strings never panic
//! and either load or give a located error; random valid parameters in a
//! documented physical box either run with the ODE's energy residual ≤ 1e-8
//! (no NaN anywhere) or stop with a typed outcome (lift-off, Painlevé, a
//! solver error).
//!
//! CI runs a few dozen cases per property; the long run (≥ 10 minutes) is
//! `CAPSIM_PROPTEST_CASES=20000 cargo test --profile ci --test properties`
//! (scripts/long-properties).

use proptest::prelude::*;

use capsim::scene::{Override, Source, compile_source};

fn cases(default: u32) -> u32 {
    std::env::var("CAPSIM_PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Keys that exist, keys that do not, and values of every TOML type.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("params.rho".to_string()),
        Just("params.mu".to_string()),
        Just("params.M_kg".to_string()),
        Just("params.lambda".to_string()),
        Just("params.mu_static".to_string()),
        Just("params.mu_forward".to_string()),
        Just("initial.theta_rad".to_string()),
        Just("run.duration_s".to_string()),
        Just("run.duration_periods".to_string()),
        Just("run.output_interval_s".to_string()),
        Just("ode.rtol".to_string()),
        Just("engine.dt_s".to_string()),
        Just("engine.substeps".to_string()),
        Just("model.normal_force".to_string()),
        Just("control.t_s".to_string()),
        Just("name".to_string()),
        "[a-z_.]{0,20}",
    ]
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:e}")),
        (-1e3f64..1e3).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("true".to_string()),
        Just("\"paper\"".to_string()),
        Just("[0.1, 0.2]".to_string()),
        Just("{ a = 1 }".to_string()),
        "\\PC{0,12}",
    ]
}

fn document() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        (key(), value()).prop_map(|(k, v)| {
            let leaf = k.rsplit('.').next().unwrap_or("x").to_string();
            format!("{leaf} = {v}")
        }),
        prop_oneof![
            Just("[params]"),
            Just("[initial]"),
            Just("[run]"),
            Just("[ode]"),
            Just("[engine]"),
            Just("[model]"),
            Just("[control]"),
            Just("[sweep]"),
            Just("[nope]"),
        ]
        .prop_map(String::from),
        "\\PC{0,30}",
    ];
    prop::collection::vec(line, 0..12).prop_map(|lines| {
        let mut doc = String::from("name = \"prop\"\n");
        doc.push_str(&lines.join("\n"));
        doc
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn any_scene_document_loads_or_gives_a_located_error(doc in document()) {
        let src = Source { origin: "prop.toml".into(), text: doc };
        if let Err(e) = compile_source(&src, &[]) {
            let msg = e.to_string();
            prop_assert!(msg.contains("prop.toml"), "unlocated: {msg}");
        }
    }

    #[test]
    fn any_override_loads_or_names_itself(k in key(), v in value()) {
        let arg = format!("{k}={v}");
        match Override::parse(&arg) {
            Err(e) => prop_assert!(e.to_string().contains("--set"), "{e}"),
            Ok(o) => {
                let src = capsim::scene::resolve("paper-fig6-rho0.9").unwrap();
                if let Err(e) = compile_source(&src, &[o]) {
                    let msg = e.to_string();
                    prop_assert!(msg.contains("--set") || msg.contains("scenes/"), "{msg}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    /// The physical box: λ ∈ [0.5, 10], ρ ∈ [0, 5], v ∈ [0.01, 5],
    /// h ∈ [0, 2], ω ∈ [0.3, 3], μ ∈ [0, 0.5], θ0 ∈ [−1.5, 1.5], 10 periods.
    #[test]
    fn valid_parameters_run_with_a_closed_energy_balance_or_a_typed_stop(
        lambda in 0.5f64..10.0,
        rho in 0.0f64..5.0,
        v in 0.01f64..5.0,
        h in 0.0f64..2.0,
        omega in 0.3f64..3.0,
        mu in 0.0f64..0.5,
        theta0 in -1.5f64..1.5,
    ) {
        let sets: Vec<String> = vec![
            format!("params.lambda={lambda}"),
            format!("params.rho={rho}"),
            format!("params.v={v}"),
            format!("params.h={h}"),
            format!("params.omega={omega}"),
            format!("params.mu={mu}"),
            format!("initial.theta_rad={theta0}"),
            "run.duration_periods=10".into(),
            "run.output_interval_s=0.05".into(),
        ];
        let m = capsim::scene::load("paper-fig6-rho0.9", &sets).unwrap();
        match capsim::ode::run(&m) {
            Ok(t) => {
                let s = capsim::trace::Summary::of(&t);
                let finite = t.samples.iter().all(|p| {
                    p.theta_rad.is_finite() && p.x_m.is_finite() && p.normal_force_n.is_finite()
                });
                prop_assert!(finite, "NaN in the trace");
                prop_assert!(
                    s.energy_residual_rel <= 1e-8,
                    "energy residual {:.3e} with {sets:?}",
                    s.energy_residual_rel
                );
            }
            Err(e) => {
                // A typed stop with its instant; never NaN silently.
                let msg = e.to_string();
                prop_assert!(msg.contains("tau ="), "{msg}");
            }
        }
    }
}
