use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::CliError;
use capsim::study::optimize::{OptimizeSettings, optimize_study};

#[derive(Args)]
pub struct OptimizeArgs {
    /// Tracking scenes (default: table1-tracking pdc-tracking, each given the
    /// profile best suited to it).
    #[arg(value_parser = super::error::scene_text())]
    pub scenes: Vec<String>,
    /// Override a key of every scene, e.g. --set params.mu=0.02 (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Bound on |T|, N m (default: the paper's PDC maximum, 0.5037).
    #[arg(long, default_value_t = 0.5037, allow_negative_numbers = true, value_parser = super::error::number)]
    pub torque_limit_nm: f64,
    #[arg(long, value_enum, default_value = "travel-per-energy")]
    pub goal: capsim::analysis::optimize::Goal,
    /// With --goal travel: the bound on ∫|Tθ̇| dt per cycle, J, a number from
    /// 1e-300 to 1e12 (default 0.1105 J per cycle: the paper's 0.5525 J over
    /// its five cycles).
    #[arg(long, allow_negative_numbers = true, value_parser = super::error::number)]
    pub energy_limit_j: Option<f64>,
    /// Nelder–Mead iterations.
    #[arg(long, default_value_t = 300, allow_negative_numbers = true, value_parser = super::error::whole::<u64>("from 1 to 100000"))]
    pub iters: u64,
    /// Write the Markdown report here (e.g. validation/OPTIMIZE.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
}

pub fn optimize_cmd(a: OptimizeArgs) -> Result<ExitCode, CliError> {
    let settings = OptimizeSettings {
        torque_limit_nm: a.torque_limit_nm,
        goal: a.goal,
        energy_limit_j: a.energy_limit_j.unwrap_or(0.5525 / 5.0),
        iters: a.iters,
    };
    settings.validate()?;
    if a.energy_limit_j.is_some() && a.goal != capsim::analysis::optimize::Goal::Travel {
        return Err(CliError::usage(
            "--energy-limit-j bounds the energy of --goal travel only; add --goal travel (the default goal, travel-per-energy, has no bound)",
        ));
    }
    let _made =
        a.report.as_deref().map(|p| super::output::check_file("--report", p)).transpose()?;
    let mut models = vec![];
    for scene in super::track::default_tracking_scenes(&a.scenes)? {
        let m = capsim::scene::load(&scene, &a.set)?;
        capsim::study::tracking::check_tracking_model(&m)?;
        // The ODE in the loop, rapier on the optimum: both checked as `track`
        // checks them (ode.max_step = 1e-9 ran for hours; engine.dt_s = 1
        // gave a NaN cross-check).
        let both = [capsim::engine::Engine::Ode, capsim::engine::Engine::Rapier];
        capsim::plan::check_in_memory(&m, &both)?;
        models.push(m);
    }
    let study = optimize_study(&models, settings)?;
    let s = capsim::report::optimize::markdown(&study);
    super::output::print_or_write(a.report.as_deref(), &s)?;
    Ok(ExitCode::SUCCESS)
}
