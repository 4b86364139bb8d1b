//! Poincaré sections at the forcing phase (τ = 2πn/ω), period detection and
//! per-period averages (paper Sec. 3).

use serde::Serialize;

use crate::engine::Engine;
use crate::model::{Mode, Model};
use crate::ode::{Outcome as OdeOutcome, OutputGrid, simulate};
use crate::trace::{Status, Trace};

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionSettings {
    /// Forcing periods dropped before recording.
    pub transient_periods: usize,
    /// Forcing periods recorded.
    pub record_periods: usize,
    /// Two section points are the same when (θ, θ', X') differ by less than
    /// this (dimensionless, max norm).
    pub period_tol: f64,
    /// Longest period looked for, in forcing periods.
    pub max_period: usize,
}

impl Default for SectionSettings {
    fn default() -> Self {
        Self { transient_periods: 100, record_periods: 50, period_tol: 1e-6, max_period: 16 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionPoint {
    /// Forcing period index (t = k T).
    pub k: usize,
    pub t_s: f64,
    pub theta_rad: f64,
    pub theta_dot_rad_s: f64,
    pub x_m: f64,
    pub x_dot_m_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", content = "detail", rename_all = "lowercase")]
pub enum SectionOutcome {
    Ok,
    /// Lift-off at this time (s); the run stopped there.
    Liftoff(f64),
    Error(String),
}

impl SectionOutcome {
    pub fn label(&self) -> &'static str {
        match self {
            SectionOutcome::Ok => "ok",
            SectionOutcome::Liftoff(_) => "liftoff",
            SectionOutcome::Error(_) => "error",
        }
    }
}

/// A run's steady state seen on the Poincaré section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    pub outcome: SectionOutcome,
    pub points: Vec<SectionPoint>,
    /// 1, 2, … forcing periods, or None (quasi-periodic or chaotic within K).
    pub period: Option<usize>,
    /// Over the recorded periods, m/s.
    pub avg_velocity_m_s: f64,
    /// Fraction of the recorded time the capsule sticks.
    pub stick_fraction: f64,
    /// Stick phases per recorded period.
    pub stick_phases_per_period: f64,
    pub min_normal_force_n: f64,
}

/// Smallest p ≤ max_period with P_{k+p} = P_k over the recorded points.
pub fn detect_period(pts: &[[f64; 3]], tol: f64, max_period: usize) -> Option<usize> {
    (1..=max_period.min(pts.len().saturating_sub(1))).find(|&p| {
        // Need at least two repeats of the candidate cycle.
        pts.len() >= 2 * p
            && (0..pts.len() - p).all(|k| (0..3).all(|c| (pts[k][c] - pts[k + p][c]).abs() < tol))
    })
}

fn summarise(
    model: &Model,
    points: Vec<SectionPoint>,
    phases: &[(f64, f64, Mode)],
    (t0, t1): (f64, f64),
    min_normal_force_n: f64,
    s: &SectionSettings,
    outcome: SectionOutcome,
) -> Section {
    let sc = model.scale();
    let dimless: Vec<[f64; 3]> = points
        .iter()
        .map(|p| {
            [p.theta_rad, p.theta_dot_rad_s / sc.omega_n(), p.x_dot_m_s / (sc.l_m * sc.omega_n())]
        })
        .collect();
    let period = if outcome == SectionOutcome::Ok {
        detect_period(&dimless, s.period_tol, s.max_period)
    } else {
        None
    };
    let (first, last) = (points.first(), points.last());
    let avg = match (first, last) {
        (Some(a), Some(b)) if b.t_s > a.t_s => (b.x_m - a.x_m) / (b.t_s - a.t_s),
        _ => 0.0,
    };
    let mut stick = 0.0;
    let mut n_stick = 0usize;
    for &(a, b, m) in phases {
        if m == Mode::Stick {
            let (lo, hi) = (a.max(t0), b.min(t1));
            if hi > lo {
                stick += hi - lo;
                if a >= t0 {
                    n_stick += 1;
                }
            }
        }
    }
    let span = (t1 - t0).max(f64::MIN_POSITIVE);
    Section {
        outcome,
        points,
        period,
        avg_velocity_m_s: avg,
        stick_fraction: stick / span,
        stick_phases_per_period: n_stick as f64 / s.record_periods.max(1) as f64,
        min_normal_force_n,
    }
}

/// The section of `model` on `engine`.
pub fn section(model: &Model, engine: Engine, s: &SectionSettings) -> Section {
    let Some(period_tau) = model.period_tau() else {
        return Section::failed("the input has no period (omega = 0)");
    };
    let m = model.with_duration_tau(period_tau * (s.transient_periods + s.record_periods) as f64);
    match engine {
        Engine::Ode => ode_section(&m, period_tau, s),
        Engine::Rapier => rapier_section(&m, period_tau, s),
    }
}

impl Section {
    /// A run that could not be made (bad value, solver failure).
    pub fn failed(msg: &str) -> Section {
        Section {
            outcome: SectionOutcome::Error(msg.to_string()),
            points: vec![],
            period: None,
            avg_velocity_m_s: f64::NAN,
            stick_fraction: f64::NAN,
            stick_phases_per_period: f64::NAN,
            min_normal_force_n: f64::NAN,
        }
    }
}

fn ode_section(m: &Model, period_tau: f64, s: &SectionSettings) -> Section {
    let sc = m.scale();
    let start = period_tau * s.transient_periods as f64;
    let grid = OutputGrid { start, step: period_tau, include_final: false };
    let mut points = Vec::with_capacity(s.record_periods + 1);
    let mut k = s.transient_periods;
    let info = simulate(m, m.duration_tau(), grid, &mut |p| {
        let ts = crate::ode::run::to_sample(sc, &m.equations(), p);
        points.push(SectionPoint {
            k,
            t_s: ts.t_s,
            theta_rad: ts.theta_rad,
            theta_dot_rad_s: ts.theta_dot_rad_s,
            x_m: ts.x_m,
            x_dot_m_s: ts.x_dot_m_s,
        });
        k += 1;
    });
    let info = match info {
        Ok(i) => i,
        Err(e) => return Section::failed(&e.to_string()),
    };
    let outcome = match info.outcome {
        OdeOutcome::Completed => SectionOutcome::Ok,
        OdeOutcome::Liftoff { tau } => SectionOutcome::Liftoff(sc.t_s(tau)),
    };
    let mut phases = Vec::with_capacity(info.switches.len() + 1);
    let (mut a, mut mode) = (0.0, info.initial_mode);
    for sw in &info.switches {
        phases.push((sc.t_s(a), sc.t_s(sw.tau), mode));
        a = sw.tau;
        mode = sw.to;
    }
    phases.push((sc.t_s(a), sc.t_s(info.last.tau), mode));
    let (t0, t1) = (sc.t_s(start), sc.t_s(info.last.tau));
    summarise(m, points, &phases, (t0, t1), sc.force_n(info.min_normal), s, outcome)
}

/// Rapier samples every `RAPIER_SAMPLE_S`; section points are interpolated
/// linearly between samples (error ~ θ̈ h²/8, about 1e-6 rad at 1 ms).
pub const RAPIER_SAMPLE_S: f64 = 1e-3;

fn rapier_section(m: &Model, period_tau: f64, s: &SectionSettings) -> Section {
    let m = m.with_output_interval_tau(m.scale().tau(RAPIER_SAMPLE_S.max(m.engine().dt_s)));
    let trace = match crate::rigid::run(&m) {
        Ok(t) => t,
        Err(e) => return Section::failed(&e.to_string()),
    };
    section_of_trace(&m, &trace, period_tau, s)
}

/// A section from any engine's trace, interpolating at the section instants.
pub fn section_of_trace(m: &Model, trace: &Trace, period_tau: f64, s: &SectionSettings) -> Section {
    let sc = m.scale();
    let period_s = sc.t_s(period_tau);
    let smp = &trace.samples;
    let mut points = vec![];
    for k in s.transient_periods..=(s.transient_periods + s.record_periods) {
        let t = k as f64 * period_s;
        let j = smp.partition_point(|p| p.t_s < t);
        if j == 0 || j >= smp.len() {
            if j < smp.len() && (smp[j].t_s - t).abs() < 1e-12 {
                let p = smp[j];
                points.push(SectionPoint {
                    k,
                    t_s: t,
                    theta_rad: p.theta_rad,
                    theta_dot_rad_s: p.theta_dot_rad_s,
                    x_m: p.x_m,
                    x_dot_m_s: p.x_dot_m_s,
                });
            }
            continue;
        }
        let (a, b) = (smp[j - 1], smp[j]);
        let w = (t - a.t_s) / (b.t_s - a.t_s);
        let lerp = |u: f64, v: f64| u + w * (v - u);
        points.push(SectionPoint {
            k,
            t_s: t,
            theta_rad: lerp(a.theta_rad, b.theta_rad),
            theta_dot_rad_s: lerp(a.theta_dot_rad_s, b.theta_dot_rad_s),
            x_m: lerp(a.x_m, b.x_m),
            x_dot_m_s: lerp(a.x_dot_m_s, b.x_dot_m_s),
        });
    }
    let outcome = match trace.status {
        Status::Ok => SectionOutcome::Ok,
        Status::Liftoff => SectionOutcome::Liftoff(trace.liftoff_t_s.unwrap_or(f64::NAN)),
    };
    let t0 = s.transient_periods as f64 * period_s;
    let t1 = trace.last().map_or(t0, |p| p.t_s);
    let min_n =
        smp.iter().filter(|p| p.t_s >= t0).map(|p| p.normal_force_n).fold(f64::INFINITY, f64::min);
    summarise(m, points, &trace.phases(), (t0, t1), min_n, s, outcome)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_are_detected() {
        let p1: Vec<[f64; 3]> = (0..10).map(|_| [0.1, 0.2, 0.3]).collect();
        assert_eq!(detect_period(&p1, 1e-9, 8), Some(1));
        let p2: Vec<[f64; 3]> = (0..10).map(|k| [(k % 2) as f64, 0.0, 0.0]).collect();
        assert_eq!(detect_period(&p2, 1e-9, 8), Some(2));
        let chaos: Vec<[f64; 3]> =
            (0..50).map(|k| [((k * k) % 17) as f64 * 0.37, 0.0, 0.0]).collect();
        assert_eq!(detect_period(&chaos, 1e-9, 8), None);
    }
}
