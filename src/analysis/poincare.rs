//! Poincaré sections at the forcing phase (τ = 2πn/ω), period detection and
//! per-period averages (paper Sec. 3).

use serde::Serialize;

use crate::engine::Engine;
use crate::model::{Mode, Model};
use std::sync::atomic::AtomicBool;

use crate::ode::{Outcome as OdeOutcome, OutputGrid, simulate_until};
use crate::trace::{Status, Trace};

/// What a section records: transient, record, period detection.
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
    /// Stop the transient as soon as the section point repeats (to
    /// `period_tol`, with any period up to `max_period`); `transient_periods`
    /// is then the cap. ODE engine only (rapier runs the cap).
    pub auto_transient: bool,
}

impl Default for SectionSettings {
    fn default() -> Self {
        Self {
            transient_periods: 100,
            record_periods: 50,
            period_tol: 1e-6,
            max_period: 16,
            auto_transient: false,
        }
    }
}

/// One point on the section (t = kT), SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionPoint {
    /// Forcing period index (t = k T).
    pub k: usize,
    /// Time, s.
    pub t_s: f64,
    /// Pendulum angle, rad.
    pub theta_rad: f64,
    /// Pendulum angular velocity, rad/s.
    pub theta_dot_rad_s: f64,
    /// Capsule position, m.
    pub x_m: f64,
    /// Capsule velocity, m/s.
    pub x_dot_m_s: f64,
}

/// How the run behind a section ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", content = "detail", rename_all = "lowercase")]
pub enum SectionOutcome {
    /// Ran to the end.
    Ok,
    /// Lift-off at this time (s); the run stopped there.
    Liftoff(f64),
    /// The run could not be made (bad value, solver failure).
    Error(String),
}

impl SectionOutcome {
    /// `ok`, `liftoff` or `error` (the `outcome` column).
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
    /// How the run ended.
    pub outcome: SectionOutcome,
    /// The recorded section points.
    pub points: Vec<SectionPoint>,
    /// 1, 2, … forcing periods, or None (quasi-periodic or chaotic within K).
    pub period: Option<usize>,
    /// Over the recorded periods, m/s.
    pub avg_velocity_m_s: f64,
    /// Fraction of the recorded time the capsule sticks.
    pub stick_fraction: f64,
    /// Stick phases per recorded period.
    pub stick_phases_per_period: f64,
    /// Smallest normal force over the run, N.
    pub min_normal_force_n: f64,
    /// Forcing periods dropped before recording (fewer than the cap when
    /// the transient stopped itself).
    pub transient_periods: usize,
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
        transient_periods: s.transient_periods,
    }
}

/// The run a section of `model` integrates: transient and recorded periods
/// (None without a period). Its cost is what studies check before work.
pub fn section_run(model: &Model, s: &SectionSettings) -> Option<Model> {
    let period_tau = model.period_tau()?;
    Some(model.with_duration_tau(period_tau * (s.transient_periods + s.record_periods) as f64))
}

/// The section of `model` on `engine`.
pub fn section(model: &Model, engine: Engine, s: &SectionSettings) -> Section {
    section_until(model, engine, s, &AtomicBool::new(false))
}

/// [`section`], stopped once `cancel` is set (a sweep's signal): the result
/// is then an error row that the caller must not keep.
pub fn section_until(
    model: &Model,
    engine: Engine,
    s: &SectionSettings,
    cancel: &AtomicBool,
) -> Section {
    let (Some(period_tau), Some(m)) = (model.period_tau(), section_run(model, s)) else {
        return Section::failed("the input has no period (omega = 0)");
    };
    // A point that would not end in a bounded time (a tiny forcing
    // frequency, a tiny ode.max_step) is an error row, not a hang.
    if let Err(e) = crate::plan::check_cost(&m, engine) {
        return Section::failed(&e.to_string());
    }
    match engine {
        Engine::Ode if s.auto_transient => auto_section(&m, period_tau, s, cancel),
        Engine::Ode => ode_section_from(&m, period_tau, s, false, f64::INFINITY, cancel),
        Engine::Rapier => rapier_section(&m, period_tau, s, cancel),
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
            transient_periods: 0,
        }
    }
}

/// The section of a run from `m`'s initial state; `sticking` says that state
/// is inside a stick phase that began before the run (it is not counted as
/// a new one), `min_normal` is the smallest normal force before it.
fn ode_section_from(
    m: &Model,
    period_tau: f64,
    s: &SectionSettings,
    sticking: bool,
    min_normal: f64,
    cancel: &AtomicBool,
) -> Section {
    let sc = m.scale();
    let start = period_tau * s.transient_periods as f64;
    let grid = OutputGrid { start, step: period_tau, include_final: false };
    let mut points = Vec::with_capacity(s.record_periods + 1);
    let mut k = s.transient_periods;
    let info = simulate_until(m, m.duration_tau(), grid, cancel, &mut |p| {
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
    let (mut a, mut mode) = (if sticking { f64::NEG_INFINITY } else { 0.0 }, info.initial_mode);
    for sw in &info.switches {
        phases.push((sc.t_s(a), sc.t_s(sw.tau), mode));
        a = sw.tau;
        mode = sw.to;
    }
    phases.push((sc.t_s(a), sc.t_s(info.last.tau), mode));
    let (t0, t1) = (sc.t_s(start), sc.t_s(info.last.tau));
    let min_n = sc.force_n(info.min_normal).min(min_normal);
    summarise(m, points, &phases, (t0, t1), min_n, s, outcome)
}

/// Cap on `--transient auto` when none is given, in forcing periods.
pub const AUTO_TRANSIENT_CAP: usize = 1000;

/// True when the section points have settled on a cycle of some period
/// p ≤ `max_p`: the last p differences e_j = |P_j − P_{j−p}| (max norm) are
/// below `tol`, and so is the distance still to go estimated from their
/// decay over one cycle, e·r/(1 − r) with r = e_now/e_before. A repeat alone
/// is not enough: a slow drift (the capsule's mean speed decaying under
/// Coulomb friction) repeats to 1e-6 per period long before it has settled.
fn settled(pts: &[[f64; 3]], tol: f64, max_p: usize) -> bool {
    let n = pts.len();
    let diff =
        |j: usize, p: usize| (0..3).fold(0.0f64, |m, c| m.max((pts[j][c] - pts[j - p][c]).abs()));
    (1..=max_p.min(n.saturating_sub(1) / 3)).any(|p| {
        let now = (n - p..n).map(|j| diff(j, p)).fold(0.0, f64::max);
        let before = (n - 2 * p..n - p).map(|j| diff(j, p)).fold(0.0, f64::max);
        if now.is_nan() || now >= tol {
            return false;
        }
        if now == 0.0 {
            return true;
        }
        let r = now / before;
        r < 1.0 && now * r / (1.0 - r) < tol
    })
}

/// One forcing period of the auto transient: the section state after it.
enum Step {
    /// (θ, θ', X, X') and whether the capsule sticks there.
    At(crate::model::Initial, bool),
    /// The run stopped: lift-off at this τ of the period, or an error.
    Stopped(Section),
}

fn one_period(
    one: &Model,
    state: crate::model::Initial,
    period_tau: f64,
    min_n: &mut f64,
    cancel: &AtomicBool,
) -> Step {
    let mut last = None;
    let grid = OutputGrid { start: period_tau, step: period_tau, include_final: true };
    let m = one.with_initial(state);
    let info = match simulate_until(&m, period_tau, grid, cancel, &mut |p| last = Some(*p)) {
        Ok(i) => i,
        Err(e) => return Step::Stopped(Section::failed(&e.to_string())),
    };
    *min_n = min_n.min(one.scale().force_n(info.min_normal));
    if let OdeOutcome::Liftoff { tau } = info.outcome {
        let mut sec = Section::failed("");
        sec.outcome = SectionOutcome::Liftoff(one.scale().t_s(tau));
        sec.min_normal_force_n = *min_n;
        return Step::Stopped(sec);
    }
    let Some(p) = last else {
        return Step::Stopped(Section::failed(
            "auto transient: no section point at the period's end",
        ));
    };
    let sticking = p.mode == Mode::Stick;
    let x_d = if sticking { 0.0 } else { p.y[3] };
    Step::At(crate::model::Initial { theta: p.y[0], theta_d: p.y[1], x: p.y[2], x_d }, sticking)
}

fn max_diff(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).fold(0.0f64, |m, c| m.max((a[c] - b[c]).abs()))
}

/// Reduced-rank extrapolation of the fixed point of the section map from
/// its last five iterates (four differences d_j): the combination Σγ_j P_j,
/// Σγ_j = 1, that minimises |Σγ_j d_j| (exact for a linear map in 3-D).
fn extrapolate(p: &[[f64; 3]]) -> Option<[f64; 3]> {
    let n = p.len();
    let d: Vec<[f64; 3]> =
        (n - 5..n - 1).map(|j| std::array::from_fn(|c| p[j + 1][c] - p[j][c])).collect();
    let g = nalgebra::Matrix4::from_fn(|i, j| (0..3).map(|c| d[i][c] * d[j][c]).sum::<f64>());
    let reg = 1e-14 * g.trace();
    let y =
        (g + nalgebra::Matrix4::identity() * reg).lu().solve(&nalgebra::Vector4::repeat(1.0))?;
    let sum = y.sum();
    let x: [f64; 3] = std::array::from_fn(|c| (0..4).map(|j| y[j] / sum * p[n - 5 + j][c]).sum());
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// `--transient auto`: integrate one forcing period at a time from the
/// initial state until the section points settle on a cycle ([`settled`],
/// or the cap), then record `record_periods` from that section point.
/// Restarting at a section point is exact for a τ-periodic input (the phase
/// is the same). On a smoothly converging approach (one-period differences
/// below 1e-3 and shrinking) the fixed point is extrapolated from the last
/// five section points and the run jumps there; a jump that does not
/// converge faster is undone and not tried again. The record is the steady
/// state a long fixed transient reaches (to the tolerance).
fn auto_section(m: &Model, period_tau: f64, s: &SectionSettings, cancel: &AtomicBool) -> Section {
    let sc = m.scale();
    let one = m.with_duration_tau(period_tau);
    let ini = *m.initial();
    let (mut state, mut sticking) = (ini, false);
    let mut hist = vec![[ini.theta, ini.theta_d, ini.x_d]];
    let mut min_n = f64::INFINITY;
    let mut k0 = 0;
    let mut undo: Option<(crate::model::Initial, Vec<[f64; 3]>, f64)> = None;
    let mut jumps_allowed = true;
    while k0 < s.transient_periods && !settled(&hist, s.period_tol, s.max_period) {
        match one_period(&one, state, period_tau, &mut min_n, cancel) {
            Step::Stopped(mut sec) => {
                if let SectionOutcome::Liftoff(t) = &mut sec.outcome {
                    *t += sc.t_s(period_tau * k0 as f64);
                }
                sec.transient_periods = k0;
                return sec;
            }
            Step::At(st, stk) => (state, sticking) = (st, stk),
        }
        hist.push([state.theta, state.theta_d, state.x_d]);
        k0 += 1;
        let n = hist.len();
        let e = |j: usize| max_diff(&hist[j], &hist[j - 1]);
        if let Some((saved, saved_hist, e_before)) = undo.take() {
            // One period after a jump: keep it only if it helped.
            if e(n - 1) >= 0.5 * e_before {
                (state, hist, jumps_allowed) = (saved, saved_hist, false);
            }
            continue;
        }
        if jumps_allowed
            && n >= 6
            && e(n - 1) < 1e-3
            && e(n - 1) > s.period_tol
            && e(n - 1) < e(n - 2)
            && e(n - 2) < e(n - 3)
            && let Some(x) = extrapolate(&hist)
            && max_diff(&x, &hist[n - 1]) < 100.0 * e(n - 1)
        {
            undo = Some((state, hist.clone(), e(n - 1)));
            let x_d = if sticking { 0.0 } else { x[2] };
            state = crate::model::Initial { theta: x[0], theta_d: x[1], x: state.x, x_d };
            hist = vec![[x[0], x[1], x_d]];
        }
    }
    let rec = SectionSettings { transient_periods: 0, ..*s };
    let m_rec = m.with_initial(state).with_duration_tau(period_tau * s.record_periods as f64);
    let mut sec = ode_section_from(&m_rec, period_tau, &rec, sticking, min_n, cancel);
    let dt = sc.t_s(period_tau * k0 as f64);
    for q in &mut sec.points {
        q.k += k0;
        q.t_s += dt;
    }
    if let SectionOutcome::Liftoff(t) = &mut sec.outcome {
        *t += dt;
    }
    sec.transient_periods = k0;
    sec
}

/// Rapier samples every `RAPIER_SAMPLE_S`; section points are interpolated
/// linearly between samples (error ~ θ̈ h²/8, about 1e-6 rad at 1 ms).
pub const RAPIER_SAMPLE_S: f64 = 1e-3;

fn rapier_section(m: &Model, period_tau: f64, s: &SectionSettings, cancel: &AtomicBool) -> Section {
    let m = m.with_output_interval_tau(m.scale().tau(RAPIER_SAMPLE_S.max(m.engine().dt_s)));
    let trace = match crate::rigid::run_until(&m, cancel) {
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

    /// A linear contraction P_{k+1} = P* + J (P_k − P*) with a complex pair
    /// (a damped oscillation, as the pendulum's) and a real multiplier.
    fn linear_orbit(n: usize) -> (Vec<[f64; 3]>, [f64; 3]) {
        let star = [0.3, -1.2, 0.05];
        let (r, w, q) = (0.8, 0.9f64, 0.6);
        let mut e = [0.2, -0.1, 0.05];
        let mut pts = vec![];
        for _ in 0..n {
            pts.push(std::array::from_fn(|c| star[c] + e[c]));
            e = [
                r * (w.cos() * e[0] - w.sin() * e[1]),
                r * (w.sin() * e[0] + w.cos() * e[1]),
                q * e[2],
            ];
        }
        (pts, star)
    }

    #[test]
    fn the_fixed_point_of_a_linear_section_map_is_extrapolated_to_rounding() {
        let (pts, star) = linear_orbit(12);
        let x = extrapolate(&pts).unwrap();
        // The last difference is ~1e-2: a plain iteration is that far off.
        assert!(max_diff(&x, &star) < 1e-10, "{x:?}");
    }

    #[test]
    fn a_repeat_is_not_settled_while_the_distance_to_go_is_larger() {
        // Differences 1e-7 per step but contracting only by 0.99: about
        // 1e-5 still to go, so not settled at tol 1e-6.
        let slow: Vec<[f64; 3]> = (0..10).map(|k| [1e-5 * 0.99f64.powi(k), 0.0, 0.0]).collect();
        assert!(!settled(&slow, 1e-6, 4));
        let (fast, _) = linear_orbit(80);
        assert!(settled(&fast, 1e-6, 4));
    }
}
