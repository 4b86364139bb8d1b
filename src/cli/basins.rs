//! `capsim basins`: which attractor each initial condition reaches.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use capsim::analysis::basins::{self, Axis, Identify};
use capsim::analysis::poincare::SectionSettings;
use capsim::report::basins as rep;

use super::CliError;
use super::error::require;

#[derive(Args)]
pub struct BasinsArgs {
    /// A built-in scene or scene file.
    #[arg(value_parser = super::error::scene_text())]
    pub scene: String,
    /// KEY=FROM:TO:N, once for theta_rad and once for theta_dot_rad_s.
    #[arg(long, value_name = "KEY=FROM:TO:N")]
    pub grid: Vec<String>,
    /// Forcing periods dropped before recording.
    #[arg(long, default_value_t = 100, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 1 to 100000"))]
    pub transient: usize,
    /// Forcing periods recorded on the section.
    #[arg(long, default_value_t = 32, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 2 to 10000"))]
    pub record: usize,
    /// Worker threads (0 = all cores); the result does not depend on it.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::error::whole::<usize>("from 0 (all cores) to 1024"))]
    pub threads: usize,
    /// Override a scene key, e.g. --set params.rho=1.5 (repeatable; not
    /// initial.theta_rad or initial.theta_dot_rad_s, which the grid sets).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory: basins.csv, attractors.csv, basins.svg, index.html
    /// (required).
    #[arg(long)]
    pub out: PathBuf,
}

const KEYS: [&str; 2] = ["theta_rad", "theta_dot_rad_s"];

fn parse_grid(s: &str) -> Result<(usize, Axis), CliError> {
    let usage = |m: &str| CliError::usage(format!("--grid {s}: {m}"));
    let (key, spec) = s
        .split_once('=')
        .ok_or_else(|| usage("takes KEY=FROM:TO:N, e.g. theta_rad=-1.5:1.5:40"))?;
    let k = KEYS
        .iter()
        .position(|&k| k == key.trim())
        .ok_or_else(|| usage("KEY must be theta_rad or theta_dot_rad_s"))?;
    let parts: Vec<&str> = spec.split(':').collect();
    let [a, b, n] = parts[..] else {
        return Err(usage("takes KEY=FROM:TO:N"));
    };
    use super::sweep_check::{BOUNDED, bounded};
    let num = |v: &str| match v.trim().parse::<f64>() {
        Ok(x) if bounded(x) => Ok(x),
        Ok(_) => Err(usage(&format!("FROM and TO must be {BOUNDED}"))),
        Err(_) if v.trim().is_empty() => Err(usage("FROM and TO must be numbers, not empty")),
        Err(_) => {
            Err(usage(&format!("`{}` is not a number (FROM:TO:N, e.g. -1.5:1.5:40)", v.trim())))
        }
    };
    let (a, b) = (num(a)?, num(b)?);
    let n: usize =
        n.trim().parse().map_err(|_| usage("N must be a whole number from 1 to 1000"))?;
    if !(1..=1000).contains(&n) {
        return Err(usage("N must be a whole number from 1 to 1000"));
    }
    if n > 1 && b <= a {
        return Err(usage("TO must be greater than FROM"));
    }
    // The cells are spaced as a sweep's points (`Axis::at`, `linspace`).
    if let Some(why) = capsim::analysis::sweep::repeated_values(a, b, n, "N =") {
        return Err(usage(&why));
    }
    Ok((k, Axis { from: a, to: b, n }))
}

pub fn basins_cmd(a: BasinsArgs) -> Result<ExitCode, CliError> {
    let mut axes: [Option<Axis>; 2] = [None, None];
    for g in &a.grid {
        let (k, ax) = parse_grid(g)?;
        if axes[k].replace(ax).is_some() {
            return Err(CliError::usage(format!("--grid {}: given twice", KEYS[k])));
        }
    }
    let [Some(theta), Some(theta_dot)] = axes else {
        return Err(CliError::usage(
            "give --grid theta_rad=FROM:TO:N and --grid theta_dot_rad_s=FROM:TO:M",
        ));
    };
    // The grid sets both at every cell: an override of either would be lost.
    for k in KEYS {
        if let Some(s) = capsim::scene::Override::first_setting(&a.set, &format!("initial.{k}")) {
            return Err(CliError::usage(format!(
                "--set {}: the grid sets initial.{k} at every cell (--grid {k}=FROM:TO:N); drop this --set",
                capsim::error::echo(s)
            )));
        }
    }
    require((1..=100_000).contains(&a.transient), "--transient", a.transient, "1 to 100000")?;
    require((2..=10_000).contains(&a.record), "--record", a.record, "2 to 10000")?;
    require(a.threads <= 1024, "--threads", a.threads, "0 (all cores) to 1024")?;
    let model = capsim::scene::load(&a.scene, &a.set)?;
    if model.period_tau().is_none() {
        return Err(super::error::no_period(&a.scene, "the stroboscopic section", ""));
    }
    let settings = SectionSettings {
        transient_periods: a.transient,
        record_periods: a.record,
        ..Default::default()
    };
    let cells = theta.n * theta_dot.n;
    let cores = if a.threads == 0 { rayon::current_num_threads() } else { a.threads };
    if let Some(m) = capsim::analysis::poincare::section_run(&model, &settings) {
        capsim::plan::check_cost(&m, capsim::engine::Engine::Ode)?;
        let s = capsim::plan::study_seconds(&m, capsim::engine::Engine::Ode, cells, cores);
        if let Some(note) = capsim::plan::study_note(
            s,
            &format!("{cells} cells on {cores} thread{}", if cores == 1 { "" } else { "s" }),
        ) {
            errln!("{note}");
        }
    }
    let unit = super::output::begin(&a.out, &super::output::file_parts(&rep::FILES))?;
    let b = basins::basins(&model, theta, theta_dot, &settings, &Identify::default(), a.threads)
        .map_err(|e| CliError::Failed(format!("thread pool: {e}")))?;
    let files = rep::files(&a.scene, &b)?;
    super::output::write_and_commit(unit, &files)?;
    for at in &b.attractors {
        outln!(
            "attractor {}: period {}, avg velocity {:.6e} m/s ({}), {} of {} cells",
            at.id,
            at.period,
            at.avg_velocity_m_s,
            at.direction,
            at.cells,
            b.cells.len()
        );
    }
    let unresolved = b.cells.iter().filter(|c| c.attractor.is_none()).count();
    outln!(
        "{} cells, {} attractors, {unresolved} unresolved -> {}",
        b.cells.len(),
        b.attractors.len(),
        super::console::path(&a.out)
    );
    if b.attractors.is_empty() && !b.cells.is_empty() {
        // Data, as for a sweep (lift-off everywhere is a result), but the
        // map has nothing to draw.
        errln!(
            "warning: no cell reached an attractor (lift-off, or no period found within --record); basins.csv says which"
        );
    }
    Ok(ExitCode::SUCCESS)
}
