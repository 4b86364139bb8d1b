use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use capsim::analysis::poincare::{SectionSettings, section};
use capsim::report::plot::{self, Panel, Series};

use super::run::SceneArgs;

#[derive(Args)]
pub struct PlotArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Forcing periods before the Poincaré points are marked (default: half the run).
    #[arg(long)]
    pub transient: Option<usize>,
}

/// The paper's Figs. 2, 4–7, 9–11: time histories, the pendulum's phase
/// portrait with its Poincaré points, and the capsule's (x, ẋ) portrait.
pub fn plot_cmd(p: PlotArgs) -> anyhow::Result<ExitCode> {
    let (transient_arg, a) = (p.transient, p.scene);
    let model = capsim::scene::load(&a.scene, &a.set)?;
    let out = a.out.unwrap_or_else(|| PathBuf::from("out").join(&model.name));
    for engine in a.engine.expand() {
        let trace = engine.run(&model)?;
        let dir = out.join(engine.name());
        std::fs::create_dir_all(&dir)?;
        let pts = |f: fn(&capsim::trace::Sample) -> (f64, f64)| {
            trace.samples.iter().map(f).collect::<Vec<_>>()
        };
        let err = |p: &std::path::Path, e: Box<dyn std::error::Error>| {
            anyhow::anyhow!("{}: {e}", p.display())
        };
        let line = |name, points, color| Series { name, points, color };
        let p = dir.join("time_history.svg");
        let panels = [
            Panel {
                title: format!("{}: capsule displacement", model.name),
                x_label: "t [s]",
                y_label: "x [m]".into(),
                series: vec![line("x", pts(|s| (s.t_s, s.x_m)), plot::BLUE_)],
                log_y: false,
                dots: false,
            },
            Panel {
                title: format!("{}: pendulum angle", model.name),
                x_label: "t [s]",
                y_label: "theta [rad]".into(),
                series: vec![line("theta", pts(|s| (s.t_s, s.theta_rad)), plot::ORANGE_)],
                log_y: false,
                dots: false,
            },
        ];
        plot::panels(&p, &panels, 900).map_err(|e| err(&p, e))?;

        let periods = model.input.period().map_or(0, |t| (model.duration_tau / t).floor() as usize);
        let transient = transient_arg.unwrap_or(periods / 2).min(periods);
        let settings = SectionSettings {
            transient_periods: transient,
            record_periods: periods - transient,
            ..Default::default()
        };
        // The ODE's section comes from its dense output; rapier's from a
        // run sampled every 1 ms (the scene's output interval beats with the
        // forcing period and makes the interpolated points scatter).
        let sec = model.input.period().map(|_| match engine {
            capsim::engine::Engine::Ode => section(&model, engine, &settings),
            _ => section(&model, engine, &SectionSettings { period_tol: 1e-4, ..settings }),
        });
        let marks = |f: fn(&capsim::analysis::poincare::SectionPoint) -> (f64, f64)| {
            sec.as_ref().map_or(vec![], |s| s.points.iter().map(f).collect())
        };
        let p = dir.join("phase_pendulum.svg");
        let panels = [Panel {
            title: format!(
                "{}: pendulum phase portrait, Poincaré points after {transient} periods",
                model.name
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
            title: format!("{}: Poincaré section (theta, theta_dot)", model.name),
            x_label: "theta [rad]",
            y_label: "theta_dot [rad/s]".into(),
            series: vec![line("section", marks(|q| (q.theta_rad, q.theta_dot_rad_s)), plot::RED_)],
            log_y: false,
            dots: true,
        }];
        plot::panels(&p, &panels, 700).map_err(|e| err(&p, e))?;
        let p = dir.join("phase_capsule.svg");
        let panels = [Panel {
            title: format!("{}: capsule (x, x_dot)", model.name),
            x_label: "x [m]",
            y_label: "x_dot [m/s]".into(),
            series: vec![line("capsule", pts(|s| (s.x_m, s.x_dot_m_s)), plot::GREEN_)],
            log_y: false,
            dots: false,
        }];
        plot::panels(&p, &panels, 700).map_err(|e| err(&p, e))?;
        if let Some(s) = &sec {
            println!(
                "{} [{}]: period {} on the section, avg velocity {:.6e} m/s after {transient} periods; plots in {}",
                model.name,
                engine.name(),
                s.period.map_or("none".into(), |p| p.to_string()),
                s.avg_velocity_m_s,
                dir.display()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
