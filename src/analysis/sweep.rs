//! Parameter sweeps: one Poincaré section per parameter value, in parallel
//! and bit-identical for any thread count (each point is independent and
//! results are kept in index order).

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use super::poincare::{Section, SectionOutcome, SectionSettings, section};
use crate::engine::Engine;
use crate::error::SceneError;
use crate::scene::{Override, Source, compile_source, resolve};

/// What to sweep.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub source: Source,
    pub sets: Vec<Override>,
    /// Dotted scene key, e.g. `params.rho`.
    pub param: String,
    pub values: Vec<f64>,
    pub engine: Engine,
    pub settings: SectionSettings,
}

impl SweepSpec {
    pub fn new(
        scene: &str,
        sets: &[String],
        param: &str,
        values: Vec<f64>,
        engine: Engine,
        settings: SectionSettings,
    ) -> Result<SweepSpec, SceneError> {
        let source = resolve(scene)?;
        let sets = sets.iter().map(|s| Override::parse(s)).collect::<Result<Vec<_>, _>>()?;
        let spec = SweepSpec { source, sets, param: param.to_string(), values, engine, settings };
        // The base scene and the key are checked up front; a value out of
        // range only makes its own row an error.
        compile_source(&spec.source, &spec.sets)?;
        if let Some(&v) = spec.values.first() {
            match spec.model_at(v) {
                Ok(_) | Err(SceneError::Invalid { .. }) => {}
                Err(e) => return Err(e),
            }
        }
        Ok(spec)
    }

    pub fn model_at(&self, value: f64) -> Result<crate::model::Model, SceneError> {
        let mut sets = self.sets.clone();
        sets.push(Override::parse(&format!("{}={value:e}", self.param))?);
        compile_source(&self.source, &sets)
    }

    /// The section at one parameter value; invalid values become an error outcome.
    pub fn eval(&self, value: f64) -> Section {
        match self.model_at(value) {
            Ok(m) => section(&m, self.engine, &self.settings),
            Err(e) => Section::failed(&e.to_string()),
        }
    }
}

/// `n` values from `a` to `b` inclusive.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![a],
        _ => (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect(),
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    pub index: usize,
    pub value: f64,
    pub section: Section,
}

/// Evaluate the points with these indices on `threads` threads (0 = all
/// cores). Points not started when `cancel` is set are left out.
pub fn run(
    spec: &SweepSpec,
    indices: std::ops::Range<usize>,
    threads: usize,
    cancel: &AtomicBool,
    on_done: &(dyn Fn() + Sync),
) -> Vec<SweepPoint> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    pool.install(|| {
        indices
            .into_par_iter()
            .filter_map(|i| {
                if cancel.load(Ordering::Relaxed) {
                    return None;
                }
                let section = spec.eval(spec.values[i]);
                on_done();
                Some(SweepPoint { index: i, value: spec.values[i], section })
            })
            .collect()
    })
}

/// `sweep.csv`: one row per value.
pub fn sweep_csv(points: &[SweepPoint], param: &str) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "index",
        "param",
        "value",
        "outcome",
        "period",
        "avg_velocity_m_s",
        "stick_fraction",
        "stick_phases_per_period",
        "min_normal_force_n",
        "n_points",
        "message",
    ])?;
    for p in points {
        let s = &p.section;
        let msg = match &s.outcome {
            SectionOutcome::Ok => String::new(),
            SectionOutcome::Liftoff(t) => format!("lift-off at t = {t} s"),
            SectionOutcome::Error(m) => m.clone(),
        };
        w.write_record([
            p.index.to_string(),
            param.to_string(),
            p.value.to_string(),
            s.outcome.label().to_string(),
            s.period.map_or("none".to_string(), |k| k.to_string()),
            s.avg_velocity_m_s.to_string(),
            s.stick_fraction.to_string(),
            s.stick_phases_per_period.to_string(),
            s.min_normal_force_n.to_string(),
            s.points.len().to_string(),
            msg,
        ])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `poincare.csv`: one row per section point.
pub fn poincare_csv(points: &[SweepPoint]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "index",
        "value",
        "k",
        "t_s",
        "theta_rad",
        "theta_dot_rad_s",
        "x_m",
        "x_dot_m_s",
    ])?;
    for p in points {
        for q in &p.section.points {
            w.write_record([
                p.index.to_string(),
                p.value.to_string(),
                q.k.to_string(),
                q.t_s.to_string(),
                q.theta_rad.to_string(),
                q.theta_dot_rad_s.to_string(),
                q.x_m.to_string(),
                q.x_dot_m_s.to_string(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| e.into_error().into())
}
