//! The figures of one run (`capsim plot`): time histories, the pendulum's
//! phase portrait with its Poincaré points, the section alone, and the
//! capsule's (x, ẋ) portrait (the paper's Figs. 2, 4–7, 9–11).

use std::path::Path;

use crate::analysis::poincare::Section;
use crate::error::OutputError;
use crate::report::plot::{self, Panel, Series};
use crate::trace::Trace;

/// Write the figures of `trace` into `dir`: time histories, the pendulum's
/// phase portrait with the section's points, the section alone, the
/// capsule's (x, ẋ) portrait. `transient` is the number of forcing periods
/// before the marked points (for the title).
pub fn scene_figures(
    name: &str,
    trace: &Trace,
    section: Option<&Section>,
    transient: usize,
    dir: &Path,
) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| OutputError::Io { path: dir.to_path_buf(), source })?;
    let pts = |f: fn(&crate::trace::Sample) -> (f64, f64)| {
        trace.samples.iter().map(f).collect::<Vec<_>>()
    };
    let line = |name, points, color| Series { name, points, color };
    let p = dir.join("time_history.svg");
    let panels = [
        Panel {
            title: format!("{name}: capsule displacement"),
            x_label: "t [s]",
            y_label: "x [m]".into(),
            series: vec![line("x", pts(|s| (s.t_s, s.x_m)), plot::BLUE_)],
            log_y: false,
            dots: false,
        },
        Panel {
            title: format!("{name}: pendulum angle"),
            x_label: "t [s]",
            y_label: "theta [rad]".into(),
            series: vec![line("theta", pts(|s| (s.t_s, s.theta_rad)), plot::ORANGE_)],
            log_y: false,
            dots: false,
        },
    ];
    plot::panels(&p, &panels, 900)?;
    let marks = |f: fn(&crate::analysis::poincare::SectionPoint) -> (f64, f64)| {
        section.map_or(vec![], |s| s.points.iter().map(f).collect())
    };
    let p = dir.join("phase_pendulum.svg");
    let panels = [Panel {
        title: format!(
            "{name}: pendulum phase portrait, Poincaré points after {transient} periods"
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
    plot::panels(&p, &panels, 700)?;
    // The section marks are drawn as a second, dotted chart.
    let p = dir.join("poincare.svg");
    let panels = [Panel {
        title: format!("{name}: Poincaré section (theta, theta_dot)"),
        x_label: "theta [rad]",
        y_label: "theta_dot [rad/s]".into(),
        series: vec![line("section", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_)],
        log_y: false,
        dots: true,
    }];
    plot::panels(&p, &panels, 700)?;
    let p = dir.join("phase_capsule.svg");
    let panels = [Panel {
        title: format!("{name}: capsule (x, x_dot)"),
        x_label: "x [m]",
        y_label: "x_dot [m/s]".into(),
        series: vec![line("capsule", pts(|s| (s.x_m, s.x_dot_m_s)), plot::GREEN_)],
        log_y: false,
        dots: false,
    }];
    plot::panels(&p, &panels, 700)?;
    Ok(())
}
