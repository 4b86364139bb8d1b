//! Metrics of a tracked run (paper Sec. 5, Fig. 14) and the constraint check
//! of a profile (Sec. 4.2, eqs. 9 and 11).

use serde::Serialize;

use crate::control::{Input, Profile};
use crate::model::{Mode, Model};
use crate::trace::Trace;

#[derive(Debug, Clone, Serialize)]
/// Travel, torque, tracking error and energy of one cycle of a tracked run.
pub struct CycleMetrics {
    /// 1-based; 0 for the whole run.
    pub cycle: usize,
    /// Net cart displacement over the cycle, m.
    pub displacement_m: f64,
    /// Peak absolute motor torque, N m.
    pub max_abs_torque_nm: f64,
    /// Peak absolute pendulum angle, rad.
    pub max_abs_theta_rad: f64,
    /// ∫ |T θ̇| dt.
    pub abs_energy_j: f64,
    /// ∫ max(T θ̇, 0) dt.
    pub positive_work_j: f64,
    /// ∫ T θ̇ dt.
    pub net_work_j: f64,
    /// RMS of θ minus the desired profile angle over the cycle, rad.
    pub rms_tracking_error_rad: f64,
    /// Fraction of the restoring stage [t3, t7) in stick.
    pub restoring_stick_fraction: f64,
}

/// The desired profile of a tracking scene, or `None` for other inputs.
pub fn profile_of(model: &Model) -> Option<&Profile> {
    match &model.input() {
        Input::Tracking(c) => Some(&c.profile),
        _ => None,
    }
}

/// Per cycle and over the run, from the trace samples (trapezoidal sums).
pub fn cycle_metrics(model: &Model, trace: &Trace) -> Vec<CycleMetrics> {
    let Some(profile) = profile_of(model) else { return vec![] };
    let period_s = model.scale().t_s(profile.period());
    let smp = &trace.samples;
    // A run's last sample can fall short of the cycle end by up to half a
    // step (rapier rounds the run to whole steps): count it and allow the
    // same slack at every cycle boundary.
    let slack = match smp.len() {
        0 | 1 => 1e-12,
        n => 0.5 * (smp[n - 1].t_s - smp[n - 2].t_s) + 1e-12,
    };
    let n_cycles = ((smp.last().map_or(0.0, |s| s.t_s) + slack) / period_s).floor() as usize;
    let mut out = vec![];
    for c in 0..=n_cycles {
        let (t0, t1) = if c == 0 {
            (0.0, n_cycles as f64 * period_s)
        } else {
            ((c - 1) as f64 * period_s, c as f64 * period_s)
        };
        let pts: Vec<_> =
            smp.iter().filter(|s| s.t_s >= t0 - slack && s.t_s < t1 + slack).collect();
        if pts.len() < 2 {
            continue;
        }
        let (mut pos, mut err2, mut dur) = (0.0, 0.0, 0.0);
        let (mut rest, mut rest_stick) = (0usize, 0usize);
        for w in pts.windows(2) {
            let dt = w[1].t_s - w[0].t_s;
            pos += 0.5 * dt * (w[0].power_w.max(0.0) + w[1].power_w.max(0.0));
            let e = |s: &crate::trace::Sample| s.theta_rad - profile.eval(s.tau).0;
            err2 += 0.5 * dt * (e(w[0]).powi(2) + e(w[1]).powi(2));
            dur += dt;
        }
        for s in &pts {
            if profile.phase_at(s.tau) >= 4 {
                rest += 1;
                rest_stick += usize::from(s.mode == Mode::Stick);
            }
        }
        let (a, b) = (pts[0], pts[pts.len() - 1]);
        out.push(CycleMetrics {
            cycle: c,
            displacement_m: b.x_m - a.x_m,
            max_abs_torque_nm: pts.iter().map(|s| s.torque_nm.abs()).fold(0.0, f64::max),
            max_abs_theta_rad: pts.iter().map(|s| s.theta_rad.abs()).fold(0.0, f64::max),
            abs_energy_j: b.abs_motor_work_j - a.abs_motor_work_j,
            positive_work_j: pos,
            net_work_j: b.motor_work_j - a.motor_work_j,
            rms_tracking_error_rad: (err2 / dur.max(f64::MIN_POSITIVE)).sqrt(),
            restoring_stick_fraction: rest_stick as f64 / rest.max(1) as f64,
        });
    }
    out
}

/// Margins of constraints (9) and (11) along the desired profile, assuming
/// the cart is held (stick), in the model's normal-force variant.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintCheck {
    /// The normal-force variant the margins were computed in.
    pub normal_force: crate::model::NormalForce,
    /// min n over the cycle (eq. 9 wants > 0), in N.
    pub min_normal_n: f64,
    /// Time of the minimum normal force within the cycle, s.
    pub min_normal_t_s: f64,
    /// min over the restoring stage of μ_s N − |needed friction| (eq. 11 wants ≥ 0), N.
    pub min_cone_margin_n: f64,
    /// Time of the minimum friction-cone margin within the cycle, s.
    pub min_cone_margin_t_s: f64,
    /// Intervals (s) where a constraint is violated.
    pub normal_violations: Vec<(f64, f64)>,
    /// Intervals (s) where the friction cone (eq. 11) is violated.
    pub cone_violations: Vec<(f64, f64)>,
    /// True when neither constraint is violated anywhere.
    pub ok: bool,
    /// Over one cycle: (t s, normal force N, cone margin N or NaN outside the
    /// restoring stage).
    #[serde(skip)]
    pub margins: Vec<(f64, f64, f64)>,
}

/// Check constraints (9) and (11) along one cycle of the profile at `samples_per_cycle` points; `None` if not a tracking scene.
pub fn check_constraints(model: &Model, samples_per_cycle: usize) -> Option<ConstraintCheck> {
    let profile = profile_of(model)?;
    let eq = model.equations();
    let sc = model.scale();
    let n = samples_per_cycle.max(10);
    let mut min_n = (f64::INFINITY, 0.0);
    let mut min_c = (f64::INFINITY, 0.0);
    let mut nv: Vec<(f64, f64)> = vec![];
    let mut cv: Vec<(f64, f64)> = vec![];
    let push = |v: &mut Vec<(f64, f64)>, t: f64, dt: f64| match v.last_mut() {
        Some(last) if (t - last.1) <= 1.5 * dt => last.1 = t,
        _ => v.push((t, t)),
    };
    let dt_s = sc.t_s(profile.period()) / n as f64;
    let mut margins = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let tau = profile.period() * i as f64 / n as f64;
        let (th, w, a) = profile.eval(tau.min(profile.period() * (1.0 - 1e-12)));
        let torque = eq.inverse_torque(Mode::Stick, th, w, a);
        let d = eq.dynamics(Mode::Stick, th, w, torque);
        let t_s = sc.t_s(tau);
        let normal = sc.force_n(d.normal);
        if normal < min_n.0 {
            min_n = (normal, t_s);
        }
        if normal <= 0.0 {
            push(&mut nv, t_s, dt_s);
        }
        let mut cone = f64::NAN;
        if profile.phase_at(tau) >= 4 {
            let f = &eq.friction;
            let margin = sc.force_n(
                (f.static_fwd * d.normal - d.drive).min(f.static_bwd * d.normal + d.drive),
            );
            cone = margin;
            if margin < min_c.0 {
                min_c = (margin, t_s);
            }
            if margin < 0.0 {
                push(&mut cv, t_s, dt_s);
            }
        }
        margins.push((t_s, normal, cone));
    }
    Some(ConstraintCheck {
        normal_force: model.normal_force(),
        min_normal_n: min_n.0,
        min_normal_t_s: min_n.1,
        min_cone_margin_n: min_c.0,
        min_cone_margin_t_s: min_c.1,
        ok: nv.is_empty() && cv.is_empty(),
        normal_violations: nv,
        cone_violations: cv,
        margins,
    })
}
