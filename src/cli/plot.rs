use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;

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
pub fn plot_cmd(p: PlotArgs) -> Result<ExitCode, CliError> {
    let (transient_arg, a) = (p.transient, p.scene);
    let model = capsim::scene::load(&a.scene, &a.set)?;
    let out = a.out.unwrap_or_else(|| PathBuf::from("out").join(model.name()));
    for engine in a.engine.expand() {
        let trace = engine.run(&model).map_err(|source| CliError::Sim {
            context: format!("{} engine on scene `{}`", engine.name(), model.name()),
            source,
        })?;
        let dir = out.join(engine.name());
        let (sec, transient) =
            capsim::report::figures::scene_figures(&model, engine, &trace, transient_arg, &dir)
                .map_err(|e| CliError::Failed(e.to_string()))?;
        if let Some(s) = &sec {
            println!(
                "{} [{}]: period {} on the section, avg velocity {:.6e} m/s after {transient} periods; plots in {}",
                model.name(),
                engine.name(),
                s.period.map_or("none".into(), |p| p.to_string()),
                s.avg_velocity_m_s,
                dir.display()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
