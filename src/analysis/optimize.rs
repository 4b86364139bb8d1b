//! Choose the profile parameters (θ0, P2/P1, the seven phase durations) to
//! maximise travel per unit energy, subject to the contact constraints (9),
//! (11) and a torque bound, with the ODE engine in the loop (argmin's
//! Nelder–Mead on a penalised objective).

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use serde::Serialize;

use super::tracking::{
    ConstraintCheck, CycleMetrics, check_constraints, cycle_metrics, profile_of,
};
use crate::control::{Input, Profile};
use crate::model::{Initial, Model};

/// Penalty per newton of constraint violation (and per unit of relative
/// torque excess), in the objective's units (m/J).
const PENALTY: f64 = 10.0;

#[derive(Debug, Clone, Serialize)]
/// One evaluated profile: its parameters, cycle metrics and constraint margins.
pub struct Candidate {
    /// Peak pendulum angle θ0 of the profile, rad.
    pub theta0_rad: f64,
    /// Ratio r = P2/P1 of the profile's rate levels (dimensionless).
    pub p2_over_p1: f64,
    /// Phase end times t1 … t7, s.
    pub t_s: [f64; 7],
    /// Cycle 2 of a two-cycle run.
    pub cycle: CycleMetrics,
    /// Contact constraints (9) and (11) along the desired profile.
    pub constraints: ConstraintCheck,
    /// Travel per cycle per unit ∫|Tθ̇| dt, m/J.
    pub travel_per_energy_m_j: f64,
    /// True when the constraints hold and the peak torque is within the limit.
    pub feasible: bool,
}

/// What to maximise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Goal {
    /// Travel per cycle per unit ∫|Tθ̇| dt.
    TravelPerEnergy,
    /// Travel per cycle with ∫|Tθ̇| dt per cycle bounded.
    Travel,
}

struct Objective<'a> {
    base: &'a Model,
    torque_limit_nm: f64,
    goal: Goal,
    energy_limit_j: f64,
    count: std::sync::atomic::AtomicU64,
}

/// The model with profile (θ0, r, t in s), run for two cycles.
pub fn with_profile(base: &Model, theta0: f64, r: f64, t_s: [f64; 7]) -> Option<Model> {
    let Input::Tracking(c) = &base.input() else { return None };
    let wn = base.scale().omega_n();
    let profile = Profile::new(t_s.map(|t| t * wn), theta0, r).ok()?;
    let mut c2 = c.as_ref().clone();
    c2.profile = profile;
    let initial = Initial { theta: c2.profile.eval(0.0).0, ..*base.initial() };
    let period = c2.profile.period();
    Some(
        base.with_initial(initial)
            .with_duration_tau(2.0 * period)
            .with_output_interval_tau(base.scale().tau(2e-3))
            .with_input(Input::Tracking(Box::new(c2))),
    )
}

/// Run the profile (θ0, r, phase end times in s) for two cycles and score cycle 2; `None` if it does not run.
pub fn evaluate(
    base: &Model,
    theta0: f64,
    r: f64,
    t_s: [f64; 7],
    torque_limit_nm: f64,
) -> Option<Candidate> {
    let m = with_profile(base, theta0, r, t_s)?;
    let constraints = check_constraints(&m, 2000)?;
    let trace = crate::ode::run(&m).ok()?;
    let cycle = cycle_metrics(&m, &trace).get(2)?.clone();
    let tpe = cycle.displacement_m / cycle.abs_energy_j.max(1e-12);
    let feasible = constraints.ok && cycle.max_abs_torque_nm <= torque_limit_nm;
    Some(Candidate {
        theta0_rad: theta0,
        p2_over_p1: r,
        t_s,
        cycle,
        constraints,
        travel_per_energy_m_j: tpe,
        feasible,
    })
}

/// x = [θ0, r, ln d1 … ln d7] → (θ0, r, t1 … t7).
fn decode(x: &[f64]) -> (f64, f64, [f64; 7]) {
    let mut t = [0.0; 7];
    let mut acc = 0.0;
    for i in 0..7 {
        acc += x[2 + i].exp();
        t[i] = acc;
    }
    (x[0], x[1], t)
}

fn penalty(c: &Candidate, limit: f64) -> f64 {
    let k = &c.constraints;
    (-k.min_cone_margin_n).max(0.0)
        + (-k.min_normal_n).max(0.0)
        + ((c.cycle.max_abs_torque_nm - limit) / limit).max(0.0)
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let (th, r, t) = decode(x);
        if !(0.05..=1.5).contains(&th) || !(0.0..=1.0).contains(&r) {
            return Ok(1e6);
        }
        self.count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Ok(match evaluate(self.base, th, r, t, self.torque_limit_nm) {
            Some(c) => {
                let p = PENALTY * penalty(&c, self.torque_limit_nm);
                match self.goal {
                    Goal::TravelPerEnergy => -c.travel_per_energy_m_j + p,
                    // Travel in m; the energy excess is penalised per joule.
                    Goal::Travel => {
                        -c.cycle.displacement_m
                            + p
                            + PENALTY * (c.cycle.abs_energy_j - self.energy_limit_j).max(0.0)
                    }
                }
            }
            None => 1e6,
        })
    }
}

#[derive(Debug, Clone, Serialize)]
/// Outcome of [`optimize`]: the starting profile, the best found, and the cost.
pub struct OptimizeResult {
    /// The scene's own profile, evaluated.
    pub start: Candidate,
    /// The best profile found.
    pub best: Candidate,
    /// Number of objective evaluations (engine runs) made.
    pub evaluations: u64,
}

/// Nelder–Mead from the scene's own profile.
pub fn optimize(
    base: &Model,
    torque_limit_nm: f64,
    goal: Goal,
    energy_limit_j: f64,
    max_iters: u64,
) -> Result<OptimizeResult, String> {
    let p = profile_of(base).ok_or("not a tracking scene (no [control] table)")?;
    let wn = base.scale().omega_n();
    let t0: [f64; 7] = p.t.map(|t| t / wn);
    let r0 = p.p2 / p.p1;
    let start = evaluate(base, p.theta0, r0, t0, torque_limit_nm)
        .ok_or("the scene's own profile does not run")?;
    let mut x0 = vec![p.theta0, r0];
    let mut prev = 0.0;
    for t in t0 {
        x0.push((t - prev).ln());
        prev = t;
    }
    // Initial simplex: the start and one 10 % step along each coordinate.
    let mut simplex = vec![x0.clone()];
    for i in 0..x0.len() {
        let mut v = x0.clone();
        v[i] += if i < 2 { 0.1 * v[i].abs().max(0.1) } else { 0.1 };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-7).map_err(|e| e.to_string())?;
    let obj = Objective { base, torque_limit_nm, goal, energy_limit_j, count: Default::default() };
    let res = Executor::new(obj, solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map_err(|e| e.to_string())?;
    let evaluations = res
        .problem
        .problem
        .as_ref()
        .map_or(0, |o| o.count.load(std::sync::atomic::Ordering::Relaxed));
    let state = res.state();
    let x = state.get_best_param().cloned().unwrap_or(x0);
    let (th, r, t) = decode(&x);
    let best = evaluate(base, th, r, t, torque_limit_nm).ok_or("the optimum does not run")?;
    Ok(OptimizeResult { start, best, evaluations })
}
