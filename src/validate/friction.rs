//! Regression on friction parameters: a grid of μ and torque amplitudes on
//! two scenes and both engines, its golden values, the no-slip threshold from
//! the static force balance, and the anisotropy sweep.

use std::sync::atomic::AtomicBool;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::poincare::SectionSettings;
use crate::analysis::sweep::{SweepSpec, linspace, run};
use crate::engine::Engine;
use crate::scene::load;
use crate::study::StudyError;
use crate::trace::Summary;

/// Friction coefficients μ of the grid (dimensionless).
pub const GRID_MU: [f64; 8] = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5];
/// Torque amplitudes h of the grid (dimensionless, units of m g l).
pub const GRID_H: [f64; 2] = [1.0, 1.5];
/// Built-in scenes the grid runs.
pub const GRID_SCENES: [&str; 2] = ["paper-fig6-rho0.9", "paper-fig11-v0.6"];
/// Forcing periods per grid run (long enough to reach the steady state's
/// stick-slip pattern, short enough for CI on both engines).
pub const GRID_PERIODS: f64 = 20.0;
/// Path of the golden grid values in the repository.
pub const GOLDEN_PATH: &str = "validation/golden/friction_grid.csv";
/// The golden grid values, compiled in.
pub const GOLDEN: &str = include_str!("../../validation/golden/friction_grid.csv");

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// One run of the friction grid: its inputs and steady-state figures.
pub struct GridRow {
    /// Built-in scene name.
    pub scene: String,
    /// Torque amplitude h (dimensionless).
    pub h: f64,
    /// Friction coefficient μ (dimensionless).
    pub mu: f64,
    /// Engine name (`ode` or `rapier`).
    pub engine: String,
    /// Final minus initial cart position, m.
    pub net_displacement_m: f64,
    /// Average cart velocity over the run's averaging window, m/s.
    pub avg_velocity_m_s: f64,
    /// Fraction of the run spent in stick (dimensionless).
    pub stick_fraction: f64,
    /// Number of stick phases.
    pub n_stick_phases: usize,
    /// Number of changes of slip direction (slip+ ↔ slip−, with or without stick between).
    pub n_reversals: usize,
    /// Smallest normal force over the run, N.
    pub min_normal_force_n: f64,
}

/// Errors of the friction studies.
pub type GridError = StudyError;

fn row(scene: &str, h: f64, mu: f64, engine: Engine) -> Result<GridRow, GridError> {
    let sets = [
        format!("params.h={h}"),
        format!("params.mu={mu}"),
        format!("run.duration_periods={GRID_PERIODS}"),
    ];
    let m = load(scene, &sets)?;
    let t = engine
        .run(&m)
        .map_err(|e| StudyError::sim(format!("{scene} h={h} mu={mu} {}", engine.name()), e))?;
    let s = Summary::of(&t);
    Ok(GridRow {
        scene: scene.into(),
        h,
        mu,
        engine: engine.name().into(),
        net_displacement_m: s.final_x_m - t.samples[0].x_m,
        avg_velocity_m_s: s.avg_velocity_m_s,
        stick_fraction: s.stick_time_s / s.duration_s,
        n_stick_phases: s.n_stick_phases,
        n_reversals: s.n_reversals,
        min_normal_force_n: s.min_normal_force_n,
    })
}

/// Every grid point on both engines, in a fixed order.
pub fn grid() -> Result<Vec<GridRow>, GridError> {
    let mut jobs = vec![];
    for sc in GRID_SCENES {
        for h in GRID_H {
            for mu in GRID_MU {
                for e in [Engine::Ode, Engine::Rapier] {
                    jobs.push((sc, h, mu, e));
                }
            }
        }
    }
    jobs.par_iter().map(|&(sc, h, mu, e)| row(sc, h, mu, e)).collect()
}

/// The rows as CSV bytes, with a header.
pub fn to_csv(rows: &[GridRow]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.serialize(r).expect("grid rows serialise");
    }
    w.into_inner().expect("in-memory writer")
}

/// The golden rows parsed from [`GOLDEN`].
pub fn golden() -> Result<Vec<GridRow>, GridError> {
    parse_golden(GOLDEN_PATH, GOLDEN)
}

/// A golden grid's text (`origin` names it in the error).
pub fn parse_golden(origin: &str, text: &str) -> Result<Vec<GridRow>, GridError> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    r.deserialize()
        .collect::<Result<_, _>>()
        .map_err(|e| StudyError::Input(format!("{origin}: {e}")))
}

/// Rows and metrics that moved against the golden values: floats beyond
/// 1e-6 relative (+1e-9 absolute), counts at all. The ODE's own error at
/// rtol 1e-10 is ~1e-10 m on these runs (convergence study), so a change of
/// the integrator's step-size heuristics moves values by ~1e-8 relative: the
/// limit is 100× that, and any change of the physics moves them by far more.
pub fn moved(golden: &[GridRow], now: &[GridRow]) -> Vec<String> {
    let mut out = vec![];
    if golden.len() != now.len() {
        out.push(format!("| (grid) | rows | {} | {} | |", golden.len(), now.len()));
    }
    for (g, n) in golden.iter().zip(now) {
        let key = format!("{} h={} mu={} {}", n.scene, n.h, n.mu, n.engine);
        if (g.scene.as_str(), g.h, g.mu, g.engine.as_str())
            != (n.scene.as_str(), n.h, n.mu, n.engine.as_str())
        {
            out.push(format!(
                "| {key} | (row key) | {} h={} mu={} {} | | |",
                g.scene, g.h, g.mu, g.engine
            ));
            continue;
        }
        let floats = [
            ("net_displacement_m", g.net_displacement_m, n.net_displacement_m),
            ("avg_velocity_m_s", g.avg_velocity_m_s, n.avg_velocity_m_s),
            ("stick_fraction", g.stick_fraction, n.stick_fraction),
            ("min_normal_force_n", g.min_normal_force_n, n.min_normal_force_n),
        ];
        for (name, a, b) in floats {
            if (a - b).abs() > 1e-6 * a.abs().max(b.abs()) + 1e-9 {
                out.push(format!("| {key} | {name} | {a:e} | {b:e} | {:+.3e} |", b - a));
            }
        }
        for (name, a, b) in [
            ("n_stick_phases", g.n_stick_phases, n.n_stick_phases),
            ("n_reversals", g.n_reversals, n.n_reversals),
        ] {
            if a != b {
                out.push(format!("| {key} | {name} | {a} | {b} | {:+} |", b as i64 - a as i64));
            }
        }
    }
    out
}

/// The smallest μ that holds the capsule for the whole run, from the static
/// force balance along the held (forced-pendulum) trajectory: max |D| / n.
pub fn no_slip_threshold(scene: &str, sets: &[String]) -> Result<f64, GridError> {
    let mut all = sets.to_vec();
    all.push("params.mu=1e3".into());
    all.push("run.output_interval_s=0.0005".into());
    let m = load(scene, &all)?;
    let t = crate::ode::run(&m).map_err(|e| StudyError::sim(scene, e))?;
    Ok(t.samples.iter().map(|s| s.friction_force_n.abs() / s.normal_force_n).fold(0.0, f64::max))
}

/// Average velocity against μ−/μ+ (μ+ = `mu_forward` fixed) on the ODE engine.
pub fn anisotropy_sweep(
    scene: &str,
    mu_forward: f64,
    ratios: &[f64],
) -> Result<Vec<(f64, f64)>, GridError> {
    let s = SectionSettings { transient_periods: 50, record_periods: 50, ..Default::default() };
    let spec = SweepSpec::new(
        scene,
        &[format!("params.mu_forward={mu_forward}")],
        "params.mu_backward",
        ratios.iter().map(|r| r * mu_forward).collect(),
        Engine::Ode,
        s,
    )?;
    let never = AtomicBool::new(false);
    Ok(run(&spec, 0..ratios.len(), 0, &never, &|| {})
        .iter()
        .map(|p| (p.value / mu_forward, p.section.avg_velocity_m_s))
        .collect())
}

/// The friction section's numbers: the regression grid, the no-slip
/// threshold and the anisotropy sweep.
#[derive(Debug, Clone, Serialize)]
pub struct FrictionStudy {
    /// Every grid point on both engines.
    pub grid: Vec<GridRow>,
    /// μ* of `paper-fig6-rho0.9`.
    pub threshold: f64,
    /// (μ−/μ+, average velocity m/s).
    pub anisotropy: Vec<(f64, f64)>,
}

/// Compute the friction section.
pub fn friction_study() -> Result<FrictionStudy, StudyError> {
    Ok(FrictionStudy {
        grid: grid()?,
        threshold: no_slip_threshold("paper-fig6-rho0.9", &[])?,
        anisotropy: anisotropy_sweep("paper-fig6-rho0.9", 0.01, &ratios())?,
    })
}

/// The μ−/μ+ ratios of the anisotropy sweep.
pub fn ratios() -> Vec<f64> {
    linspace(0.25, 4.0, 61)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moved_reports_a_changed_value_and_count_but_not_noise() {
        let g = golden().unwrap();
        let mut now = g.clone();
        assert!(moved(&g, &now).is_empty());
        now[3].net_displacement_m *= 1.0 + 1e-9;
        assert!(moved(&g, &now).is_empty(), "integration noise is not a regression");
        now[3].net_displacement_m *= 1.01;
        now[5].n_reversals += 1;
        let m = moved(&g, &now);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(m[0].contains("net_displacement_m") && m[1].contains("n_reversals"));
    }
}
