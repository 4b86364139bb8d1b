//! Writing a case's outputs: report.md, metrics.json and its SVG plots.

use std::path::Path;

use super::markdown;
use super::plot::{self, Panel, Series};
use crate::error::OutputError;
use crate::trace::Trace;
use crate::trace::csv::write_atomic;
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

/// `DIR/JSON_NAME` (every number) and the Markdown `DIR/MD_NAME` beside it.
fn write_json_md(
    dir: &Path,
    (json_name, md_name): (&str, &str),
    value: &impl serde::Serialize,
    md: &str,
) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| OutputError::Io { path: dir.to_path_buf(), source })?;
    let json_path = dir.join(json_name);
    let json = serde_json::to_vec_pretty(value)
        .map_err(|source| OutputError::Json { path: json_path.clone(), source })?;
    write_atomic(&json_path, &json)?;
    write_atomic(&dir.join(md_name), md.as_bytes())
}

/// Write a case's `metrics.json`, `report.md` and its overlay and error plots into `dir`.
pub fn write_case(dir: &Path, r: &CaseResult, cc: &CrossCheck) -> Result<(), OutputError> {
    write_json_md(dir, ("metrics.json", "report.md"), r, &markdown::case_report(r))?;

    let p = dir.join("overlay.svg");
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
    plot::panels(&p, &[theta, x], 900)?;

    let p = dir.join("error.svg");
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
    plot::panels(
        &p,
        &[
            err("error in theta", "|dtheta| [rad]", |s| s.theta_rad),
            err("error in x", "|dx| [m]", |s| s.x_m),
        ],
        900,
    )?;

    let p = dir.join("modes.svg");
    let t_end = cc.rigid.last().map_or(1.0, |s| s.t_s);
    let rows = vec![
        ("ODE rigid", cc.rigid.phases()),
        ("ODE paper", cc.paper.phases()),
        ("rapier", cc.rapier.phases()),
    ];
    plot::mode_strip(&p, &rows, t_end)?;
    Ok(())
}

/// Write a convergence study's `convergence.json`, `convergence.md` and plot into `dir`.
pub fn write_convergence(dir: &Path, st: &Study) -> Result<(), OutputError> {
    write_json_md(dir, ("convergence.json", "convergence.md"), st, &markdown::convergence(st))?;
    let p = dir.join("convergence.svg");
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
    plot::panels(&p, &panels, 800)?;
    Ok(())
}
