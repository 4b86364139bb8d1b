//! A case's outputs (report.md, metrics.json, its SVG plots, report.html)
//! and a convergence study's, rendered.

use super::files::Files;
use super::markdown;
use super::plot::{self, Panel, Series};
use crate::error::OutputError;
use crate::trace::Trace;
use crate::validate::convergence::Study;
use crate::validate::{CaseResult, CrossCheck};

fn series<'a>(
    name: &'a str,
    t: &Trace,
    f: impl Fn(&crate::trace::Sample) -> f64,
    c: plot::RGBColor,
) -> Series<'a> {
    Series { name, points: t.samples.iter().map(|s| (s.t_s, f(s))).collect(), color: c }
}

/// `JSON_NAME` (every number) and the Markdown `MD_NAME` beside it.
fn json_md(
    (json_name, md_name): (&str, &str),
    value: &impl serde::Serialize,
    md: String,
) -> Result<Files, OutputError> {
    let mut files = Files::new();
    files.add(json_name, serde_json::to_vec_pretty(value).map_err(OutputError::encode(json_name))?);
    files.add(md_name, md);
    Ok(files)
}

/// The figures of a case's page (file, caption), in page order.
const CASE_FIGURES: [(&str, &str); 3] = [
    ("overlay.svg", "θ and x: ODE rigid, ODE paper, rapier"),
    ("error.svg", "errors against the ODE (rigid)"),
    ("modes.svg", "contact modes"),
];

/// The files [`case_files`] makes, in its order: what `validate` checks,
/// before the work, a `--report` is not (tests/exit_codes.rs compares them
/// with what a case writes).
pub const CASE_FILES: [&str; 6] = [
    "metrics.json",
    "report.md",
    CASE_FIGURES[0].0,
    CASE_FIGURES[1].0,
    CASE_FIGURES[2].0,
    super::html::validation::CASE_PAGE,
];

/// A case's `metrics.json`, `report.md`, its overlay, error and mode plots,
/// and its `report.html` with them inlined.
pub fn case_files(r: &CaseResult, cc: &CrossCheck) -> Result<Files, OutputError> {
    let mut files = json_md((CASE_FILES[0], CASE_FILES[1]), r, markdown::case_report(r))?;

    let engines = [
        ("ODE rigid", &cc.rigid, plot::BLUE_),
        ("ODE paper", &cc.paper, plot::GREEN_),
        ("rapier", &cc.rapier, plot::ORANGE_),
    ];
    let overlay = |what: &str, y_label: &str, f: fn(&crate::trace::Sample) -> f64| {
        let series = engines.iter().map(|(n, t, c)| series(n, t, f, *c)).collect();
        Panel::lines(format!("{}: {what}", r.case), "t [s]", y_label, series)
    };
    let theta = overlay("pendulum angle", "theta [rad]", |s| s.theta_rad);
    let x = overlay("capsule displacement", "x [m]", |s| s.x_m);
    files.add("overlay.svg", plot::panels(&format!("{}/overlay.svg", r.case), &[theta, x], 900)?);

    let diff = |f: fn(&crate::trace::Sample) -> f64, other: &Trace| -> Vec<(f64, f64)> {
        cc.rigid
            .samples
            .iter()
            .zip(&other.samples)
            .map(|(a, b)| (a.t_s, (f(a) - f(b)).abs()))
            .collect()
    };
    let err = |title: &str, unit: &str, f: fn(&crate::trace::Sample) -> f64| {
        let series = vec![
            Series::new("rapier - ODE rigid", diff(f, &cc.rapier), plot::ORANGE_),
            Series::new("ODE paper - ODE rigid", diff(f, &cc.paper), plot::GREEN_),
        ];
        Panel::lines(title, "t [s]", unit, series).log_y()
    };
    let errors = [
        err("error in theta", "|dtheta| [rad]", |s| s.theta_rad),
        err("error in x", "|dx| [m]", |s| s.x_m),
    ];
    files.add("error.svg", plot::panels(&format!("{}/error.svg", r.case), &errors, 900)?);

    let t_end = cc.rigid.last().map_or(1.0, |s| s.t_s);
    let rows = vec![
        ("ODE rigid", cc.rigid.phases()),
        ("ODE paper", cc.paper.phases()),
        ("rapier", cc.rapier.phases()),
    ];
    files.add("modes.svg", plot::mode_strip(&format!("{}/modes.svg", r.case), &rows, t_end)?);
    let figures = CASE_FIGURES
        .iter()
        .map(|(file, caption)| Ok((*caption, files.text(file)?)))
        .collect::<Result<Vec<_>, OutputError>>()?;
    let page = super::html::validation::case_page(r, cc, &figures);
    files.add(super::html::validation::CASE_PAGE, page);
    Ok(files)
}

/// A convergence study's `convergence.json`, `convergence.md` and plot.
pub fn convergence_files(st: &Study) -> Result<Files, OutputError> {
    let mut files = json_md(("convergence.json", "convergence.md"), st, markdown::convergence(st))?;
    let mut th = vec![];
    let mut xs = vec![];
    for (i, ss) in crate::validate::convergence::SUBSTEPS.iter().enumerate() {
        let rows: Vec<_> = st
            .rapier
            .iter()
            .filter(|r| {
                r.substeps == *ss
                    && r.torque == st.rapier[0].torque
                    && r.solver_iterations == st.rapier[0].solver_iterations
            })
            .collect();
        let name: &'static str = ["1 substep", "2 substeps", "4 substeps", "8 substeps"][i];
        th.push(Series {
            name,
            points: rows.iter().map(|r| (r.dt_s.log10(), r.max_theta_rad)).collect(),
            color: plot::PALETTE[i],
        });
        xs.push(Series {
            name,
            points: rows.iter().map(|r| (r.dt_s.log10(), r.final_x_abs_m)).collect(),
            color: plot::PALETTE[i],
        });
    }
    let x_label = "log10 dt [s]";
    let panels = [
        Panel::lines("rapier vs ODE: max |dtheta|", x_label, "max |dtheta| [rad]", th).log_y(),
        Panel::lines("rapier vs ODE: |dx(T)|", x_label, "|dx(T)| [m]", xs).log_y(),
    ];
    files.add("convergence.svg", plot::panels("convergence/convergence.svg", &panels, 800)?);
    Ok(files)
}
