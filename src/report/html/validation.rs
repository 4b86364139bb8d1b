//! The validation suite as HTML: `DIR/index.html` (the suite table) and one
//! page per case (both engines' animation, the overlays and error plots).

use super::{RunPage, RunView, Table, figures_page, num, run_page};
use crate::validate::{CaseResult, CrossCheck, metrics::Metrics};

/// The file name of a case's page inside its directory.
pub const CASE_PAGE: &str = "report.html";

/// Every scalar metric of `vs_rigid` and `vs_paper`, side by side.
fn metrics_table(r: &CaseResult) -> Table {
    let flat = |m: &Metrics| match serde_json::to_value(m) {
        Ok(serde_json::Value::Object(o)) => o,
        _ => serde_json::Map::new(),
    };
    let (a, b) = (flat(&r.vs_rigid), flat(&r.vs_paper));
    let cell = |v: Option<&serde_json::Value>| match v.and_then(|v| v.as_f64()) {
        Some(x) => num(x, 4),
        None => String::new(),
    };
    let rows = a
        .iter()
        .filter(|(_, v)| v.is_number())
        .map(|(k, v)| vec![k.clone(), cell(Some(v)), cell(b.get(k))])
        .collect();
    Table {
        caption: "Metrics (metrics.json): rapier against the ODE".into(),
        header: vec!["metric".into(), "vs ODE rigid (reference)".into(), "vs ODE paper".into()],
        rows,
    }
}

/// A case's page: rapier drawn as a ghost over the ODE (`rigid`), the plots,
/// the metrics and failures, and `figures` (the case's overlay, error and
/// mode SVGs).
pub fn case_page(r: &CaseResult, cc: &CrossCheck, figures: &[(&str, &str)]) -> String {
    let runs = [
        RunView { label: "ODE rigid", trace: &cc.rigid, summary: &r.ode_rigid },
        RunView { label: "rapier", trace: &cc.rapier, summary: &r.rapier },
    ];
    let mut rows = vec![vec![r.status().to_string(), r.why.clone()]];
    rows.extend(r.failures.iter().map(|f| vec!["failed".to_string(), f.to_string()]));
    let verdict =
        Table { caption: "Result".into(), header: vec!["result".into(), "why".into()], rows };
    let robot = cc.card.clone();
    run_page(&RunPage {
        title: &format!("capsim validate {}", r.case),
        runs: &runs,
        robot: &robot,
        figures,
        tables: &[verdict, metrics_table(r)],
        back: Some(("← the suite", "../index.html")),
    })
}

/// The suite table, each case linking its page.
pub fn suite_index(results: &[CaseResult]) -> String {
    let rows = results
        .iter()
        .map(|r| {
            let (a, b) = (&r.vs_rigid, &r.vs_paper);
            vec![
                format!("[{}]({}/{CASE_PAGE})", r.case, r.case),
                r.status().into(),
                num(a.max_theta_rad, 3),
                num(a.final_x_abs_m, 3),
                num(a.final_x_rel, 3),
                num(a.mode_agreement, 4),
                format!("{} / {}", num(b.max_theta_rad, 3), num(b.final_x_abs_m, 3)),
            ]
        })
        .collect();
    let passed = results.iter().filter(|r| r.passed()).count();
    let table = Table {
        caption: format!(
            "{passed} of {} cases pass (rapier against the ODE, rigid normal force)",
            results.len()
        ),
        header: [
            "case",
            "result",
            "max |Δθ| [rad]",
            "|Δx(T)| [m]",
            "rel Δx(T)",
            "mode agreement",
            "vs paper: max |Δθ| / |Δx(T)|",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    };
    figures_page("capsim validate: the cross-check suite", &[], &[table])
}
