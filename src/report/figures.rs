//! The figures of one run (`capsim plot`): time histories, the pendulum's
//! phase portrait with its Poincaré points, the section alone, and the
//! capsule's (x, ẋ) portrait (the paper's Figs. 2, 4–7, 9–11).

use std::path::Path;

use crate::analysis::poincare::{Section, SectionSettings, section};
use crate::engine::Engine;
use crate::model::Model;
use crate::report::plot::{self, Panel, Series};
use crate::trace::Trace;

pub type ReportError = Box<dyn std::error::Error + Send + Sync>;

/// Write the figures of `trace` (from `engine`) into `dir`; Poincaré points
/// after `transient` forcing periods (default half the run). Returns the
/// section, if the input is periodic.
pub fn scene_figures(
    model: &Model,
    engine: Engine,
    trace: &Trace,
    transient: Option<usize>,
    dir: &Path,
) -> Result<(Option<Section>, usize), ReportError> {
    std::fs::create_dir_all(dir)?;
    let pts = |f: fn(&crate::trace::Sample) -> (f64, f64)| {
        trace.samples.iter().map(f).collect::<Vec<_>>()
    };
    let err = |p: &std::path::Path, e: Box<dyn std::error::Error>| -> ReportError {
        format!("{}: {e}", p.display()).into()
    };
    let line = |name, points, color| Series { name, points, color };
    let p = dir.join("time_history.svg");
    let panels = [
        Panel {
            title: format!("{}: capsule displacement", model.name()),
            x_label: "t [s]",
            y_label: "x [m]".into(),
            series: vec![line("x", pts(|s| (s.t_s, s.x_m)), plot::BLUE_)],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{}: pendulum angle", model.name()),
            x_label: "t [s]",
            y_label: "theta [rad]".into(),
            series: vec![line("theta", pts(|s| (s.t_s, s.theta_rad)), plot::ORANGE_)],
            log_y: false,
            dots: false,
        },
    ];
    plot::panels(&p, &panels, 900).map_err(|e| err(&p, e))?;

    let periods = model.period_tau().map_or(0, |t| (model.duration_tau() / t).floor() as usize);
    let transient = transient.unwrap_or(periods / 2).min(periods);
    let settings = SectionSettings {
        transient_periods: transient,
        record_periods: periods - transient,
        ..Default::default()
    };
    // The ODE's section comes from its dense output; rapier's from a
    // run sampled every 1 ms (the scene's output interval beats with the
    // forcing period and makes the interpolated points scatter).
    let sec = model.period_tau().map(|_| match engine {
        crate::engine::Engine::Ode => section(model, engine, &settings),
        _ => section(model, engine, &SectionSettings { period_tol: 1e-4, ..settings }),
    });
    let marks = |f: fn(&crate::analysis::poincare::SectionPoint) -> (f64, f64)| {
        sec.as_ref().map_or(vec![], |s| s.points.iter().map(f).collect())
    };
    let p = dir.join("phase_pendulum.svg");
    let panels = [Panel {
        title: format!(
            "{}: pendulum phase portrait, Poincaré points after {transient} periods",
            model.name()
        ),
        x_label: "theta [rad]",
        y_label: "theta_dot [rad/s]".into(),
        series: vec![
            line("trajectory", pts(|s| (s.theta_rad, s.theta_dot_rad_s)), plot::BLUE_),
            line("Poincaré", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_),
        ],
        log_y: false,
        dots: false,
    }];
    plot::panels(&p, &panels, 700).map_err(|e| err(&p, e))?;
    // The section marks are drawn as a second, dotted chart.
    let p = dir.join("poincare.svg");
    let panels = [Panel {
        title: format!("{}: Poincaré section (theta, theta_dot)", model.name()),
        x_label: "theta [rad]",
        y_label: "theta_dot [rad/s]".into(),
        series: vec![line("section", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_)],
        log_y: false,
        dots: true,
    }];
    plot::panels(&p, &panels, 700).map_err(|e| err(&p, e))?;
    let p = dir.join("phase_capsule.svg");
    let panels = [Panel {
        title: format!("{}: capsule (x, x_dot)", model.name()),
        x_label: "x [m]",
        y_label: "x_dot [m/s]".into(),
        series: vec![line("capsule", pts(|s| (s.x_m, s.x_dot_m_s)), plot::GREEN_)],
        log_y: false,
        dots: false,
    }];
    plot::panels(&p, &panels, 700).map_err(|e| err(&p, e))?;
    Ok((sec, transient))
}
