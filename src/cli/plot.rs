use std::process::ExitCode;

use capsim::analysis::poincare::SectionOutcome;
use clap::Args;

use super::CliError;
use super::run::SceneArgs;
use capsim::report::figures::SCENE_FIGURES as FIGURES;
use capsim::trace::Status;

#[derive(Args)]
pub struct PlotArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Forcing periods before the Poincaré points are marked (default: half the run).
    #[arg(long, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 0 to one less than the run's forcing periods"))]
    pub transient: Option<usize>,
}

/// The paper's Figs. 2, 4–7, 9–11: time histories, the pendulum's phase
/// portrait with its Poincaré points, and the capsule's (x, ẋ) portrait.
pub fn plot_cmd(p: PlotArgs) -> Result<ExitCode, CliError> {
    let (transient_arg, a) = (p.transient, p.scene);
    let model = capsim::scene::load(&a.scene, &a.set)?;
    let out = super::run::out_dir(a.out.as_deref(), model.name());
    for engine in a.engine.expand() {
        capsim::study::figures::check(&model, engine, transient_arg)?;
    }
    let _out = super::output::prepare("--out", &out)?;
    // What is in the way of a figure is refused now, not after the run.
    let engines = a.engine.expand();
    let places: Vec<String> = engines
        .iter()
        .flat_map(|e| FIGURES.iter().map(move |f| format!("{}/{f}", e.name())))
        .collect();
    capsim::trace::csv::check_places(&out, places.iter().map(String::as_str))?;
    let mut code = ExitCode::SUCCESS;
    for engine in engines {
        let figs = capsim::study::figures::scene_figures(&model, engine, transient_arg)?;
        let dir = out.join(engine.name());
        let files = capsim::report::figures::scene_figures(
            model.name(),
            &figs.trace,
            figs.section.as_ref(),
            figs.transient,
        )?;
        super::output::write_files(&dir, &files)?;
        if let Some(s) = &figs.section
            && s.points.len() < 2
        {
            // Fewer than two points recorded: no period, and no velocity to
            // average (a lone point gave "avg velocity 0").
            let why = match &s.outcome {
                SectionOutcome::Liftoff(t) => format!("the run lifted off at t = {t:.6} s"),
                SectionOutcome::Error(e) => format!("the run failed: {e}"),
                SectionOutcome::Ok => "the run is too short".into(),
            };
            outln!(
                "{} [{}]: {} section point{} after {} periods ({why}): no period or average velocity; plots in {}",
                model.name(),
                engine.name(),
                if s.points.is_empty() { "no".to_string() } else { s.points.len().to_string() },
                if s.points.len() == 1 { "" } else { "s" },
                figs.transient,
                super::console::path(&dir)
            );
        } else if let Some(s) = &figs.section {
            outln!(
                "{} [{}]: period {} on the section, avg velocity {:.6e} m/s after {} periods; plots in {}",
                model.name(),
                engine.name(),
                s.period.map_or("none".into(), |p| p.to_string()),
                s.avg_velocity_m_s,
                figs.transient,
                super::console::path(&dir)
            );
        }
        if figs.trace.status == Status::Liftoff {
            super::run::warn_liftoff(figs.trace.liftoff_t_s);
            code = ExitCode::from(super::EXIT_LIFTOFF);
        }
    }
    Ok(code)
}
