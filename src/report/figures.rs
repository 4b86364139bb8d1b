//! The figures of one run (`capsim plot`): time histories, the pendulum's
//! phase portrait with its Poincaré points, the section alone, and the
//! capsule's (x, ẋ) portrait (the paper's Figs. 2, 4–7, 9–11).

use crate::analysis::poincare::Section;
use crate::error::OutputError;
use crate::report::files::Files;
use crate::report::plot::{self, Panel, Series};
use crate::trace::Trace;

/// The files [`scene_figures`] makes (`capsim plot` writes them into an
/// engine's directory beside its trace.csv and summary.json).
pub const SCENE_FIGURES: [&str; 4] =
    ["time_history.svg", "phase_pendulum.svg", "poincare.svg", "phase_capsule.svg"];

/// The figures of `trace`: time histories, the pendulum's phase portrait
/// with the section's points, the section alone, the capsule's (x, ẋ)
/// portrait. `transient` is the number of forcing periods before the marked
/// points (for the title).
pub fn scene_figures(
    name: &str,
    trace: &Trace,
    section: Option<&Section>,
    transient: usize,
) -> Result<Files, OutputError> {
    let mut files = Files::new();
    let mut put = |file: &str, panels: &[Panel], width| -> Result<(), OutputError> {
        files.add(file, plot::panels(file, panels, width)?);
        Ok(())
    };
    let pts = |f: fn(&crate::trace::Sample) -> (f64, f64)| {
        trace.samples.iter().map(f).collect::<Vec<_>>()
    };
    let line = Series::new;
    let panels = [
        Panel::lines(
            format!("{name}: capsule displacement"),
            "t [s]",
            "x [m]",
            vec![line("x", pts(|s| (s.t_s, s.x_m)), plot::BLUE_)],
        ),
        Panel::lines(
            format!("{name}: pendulum angle"),
            "t [s]",
            "theta [rad]",
            vec![line("theta", pts(|s| (s.t_s, s.theta_rad)), plot::ORANGE_)],
        ),
    ];
    put("time_history.svg", &panels, 900)?;
    let marks = |f: fn(&crate::analysis::poincare::SectionPoint) -> (f64, f64)| {
        section.map_or(vec![], |s| s.points.iter().map(f).collect())
    };
    let (theta, theta_dot) = ("theta [rad]", "theta_dot [rad/s]");
    let panels = [Panel::lines(
        format!("{name}: pendulum phase portrait, Poincaré points after {transient} periods"),
        theta,
        theta_dot,
        vec![
            line("trajectory", pts(|s| (s.theta_rad, s.theta_dot_rad_s)), plot::BLUE_),
            line("Poincaré", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_),
        ],
    )];
    put("phase_pendulum.svg", &panels, 700)?;
    // The section marks are drawn as a second, dotted chart.
    let section = vec![line("section", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_)];
    let title = format!("{name}: Poincaré section (theta, theta_dot)");
    put("poincare.svg", &[Panel::lines(title, theta, theta_dot, section).dots()], 700)?;
    let capsule = vec![line("capsule", pts(|s| (s.x_m, s.x_dot_m_s)), plot::GREEN_)];
    let title = format!("{name}: capsule (x, x_dot)");
    put("phase_capsule.svg", &[Panel::lines(title, "x [m]", "x_dot [m/s]", capsule)], 700)?;
    Ok(files)
}
