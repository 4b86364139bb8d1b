//! Basins of attraction on a grid of initial conditions (θ(0), θ̇(0)): which
//! attractor each initial state reaches, identified by its period, its
//! section points and its average velocity. Runs in parallel; the result is
//! bit-identical for any thread count (each cell is independent, cells are
//! labelled afterwards in grid order).

use rayon::prelude::*;
use serde::Serialize;

use super::poincare::{Section, SectionOutcome, SectionSettings, section};
use crate::engine::Engine;
use crate::model::{Initial, Model};

/// One axis of the grid: `n` values from `from` to `to` inclusive (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Axis {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub n: usize,
}

impl Axis {
    /// The k-th value.
    pub fn at(&self, k: usize) -> f64 {
        if self.n <= 1 {
            self.from
        } else {
            self.from + (self.to - self.from) * k as f64 / (self.n - 1) as f64
        }
    }
}

/// How attractors are told apart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Identify {
    /// Section points of one attractor agree to this (dimensionless, max norm).
    pub point_tol: f64,
    /// Average velocities of one attractor agree to this, m/s.
    pub velocity_tol: f64,
}

impl Default for Identify {
    fn default() -> Self {
        // Far above the sections' convergence (period_tol 1e-6), far below
        // the O(0.1) distance between distinct orbits.
        Identify { point_tol: 1e-4, velocity_tol: 1e-5 }
    }
}

/// An attractor found on the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attractor {
    /// 0, 1, … in order of first appearance in the grid.
    pub id: usize,
    /// Forcing periods.
    pub period: usize,
    /// Its section points (θ rad, θ̇ rad/s, ẋ m/s), one per forcing period.
    pub points: Vec<[f64; 3]>,
    /// Mean capsule velocity, m/s.
    pub avg_velocity_m_s: f64,
    /// `forward`, `backward` or `none` (|v| below the velocity tolerance).
    pub direction: String,
    /// Grid cells that reach it.
    pub cells: usize,
}

/// One grid cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// Index along θ.
    pub i: usize,
    /// Index along θ̇.
    pub j: usize,
    /// θ(0), rad.
    pub theta_rad: f64,
    /// θ̇(0), rad/s.
    pub theta_dot_rad_s: f64,
    /// The attractor reached (None: aperiodic within the section's
    /// max_period, lift-off or a failed run; see `outcome`).
    pub attractor: Option<usize>,
    /// `periodic`, `aperiodic`, `liftoff` or `error`.
    pub outcome: String,
}

/// The basin map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Basins {
    /// θ axis.
    pub theta: Axis,
    /// θ̇ axis.
    pub theta_dot: Axis,
    /// Attractors in order of first appearance.
    pub attractors: Vec<Attractor>,
    /// Cells, θ̇ index fastest.
    pub cells: Vec<Cell>,
}

fn points_of(model: &Model, s: &Section, period: usize) -> Vec<[f64; 3]> {
    let sc = model.scale();
    let n = s.points.len();
    s.points[n.saturating_sub(period)..]
        .iter()
        .map(|q| {
            [q.theta_rad, q.theta_dot_rad_s / sc.omega_n(), q.x_dot_m_s / (sc.l_m * sc.omega_n())]
        })
        .collect()
}

fn same(
    a: &Attractor,
    period: usize,
    pts: &[[f64; 3]],
    v: f64,
    id: &Identify,
    model: &Model,
) -> bool {
    let sc = model.scale();
    let dimless = |p: &[f64; 3]| [p[0], p[1] / sc.omega_n(), p[2] / (sc.l_m * sc.omega_n())];
    a.period == period
        && (a.avg_velocity_m_s - v).abs() <= id.velocity_tol
        && pts.iter().all(|p| {
            a.points.iter().any(|q| {
                let q = dimless(q);
                (0..3).all(|c| (p[c] - q[c]).abs() <= id.point_tol)
            })
        })
}

/// The basin map of `model` over the grid, on `threads` threads (0 = all cores).
pub fn basins(
    model: &Model,
    theta: Axis,
    theta_dot: Axis,
    settings: &SectionSettings,
    id: &Identify,
    threads: usize,
) -> Result<Basins, rayon::ThreadPoolBuildError> {
    let sc = *model.scale();
    let x_d = model.initial().x_d;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let sections: Vec<Section> = pool.install(|| {
        (0..theta.n * theta_dot.n)
            .into_par_iter()
            .map(|k| {
                let (i, j) = (k / theta_dot.n, k % theta_dot.n);
                let ini = Initial {
                    theta: theta.at(i),
                    theta_d: theta_dot.at(j) / sc.omega_n(),
                    x: 0.0,
                    x_d,
                };
                section(&model.with_initial(ini), Engine::Ode, settings)
            })
            .collect()
    });
    let mut attractors: Vec<Attractor> = vec![];
    let mut cells = Vec::with_capacity(sections.len());
    for (k, s) in sections.iter().enumerate() {
        let (i, j) = (k / theta_dot.n, k % theta_dot.n);
        let (attractor, outcome) = match (&s.outcome, s.period) {
            (SectionOutcome::Ok, Some(p)) => {
                let pts = points_of(model, s, p);
                let v = s.avg_velocity_m_s;
                let found = attractors.iter().position(|a| same(a, p, &pts, v, id, model));
                let a = match found {
                    Some(a) => a,
                    None => {
                        let direction = if v > id.velocity_tol {
                            "forward"
                        } else if v < -id.velocity_tol {
                            "backward"
                        } else {
                            "none"
                        };
                        let si = s.points[s.points.len() - p..]
                            .iter()
                            .map(|q| [q.theta_rad, q.theta_dot_rad_s, q.x_dot_m_s])
                            .collect();
                        attractors.push(Attractor {
                            id: attractors.len(),
                            period: p,
                            points: si,
                            avg_velocity_m_s: v,
                            direction: direction.to_string(),
                            cells: 0,
                        });
                        attractors.len() - 1
                    }
                };
                attractors[a].cells += 1;
                (Some(a), "periodic")
            }
            (SectionOutcome::Ok, None) => (None, "aperiodic"),
            (SectionOutcome::Liftoff(_), _) => (None, "liftoff"),
            (SectionOutcome::Error(_), _) => (None, "error"),
        };
        cells.push(Cell {
            i,
            j,
            theta_rad: theta.at(i),
            theta_dot_rad_s: theta_dot.at(j),
            attractor,
            outcome: outcome.to_string(),
        });
    }
    Ok(Basins { theta, theta_dot, attractors, cells })
}
