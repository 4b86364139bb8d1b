//! The event-exact stroboscopic map τ ↦ τ + nT on the section state
//! z = (θ, θ', X') with its Jacobian: the variational equations Φ' = J Φ
//! integrated with the flow, and a saltation matrix at every mode switch
//! (derivation in `docs/continuation.md`).
//!
//! The switching logic is the one of `crate::ode::stick_slip` (same guards,
//! same mode at rest, same sampling of the dense output for short
//! excursions); the state carries Φ as well, so it is a separate driver.

// Index loops over matrix rows and columns read like the formulas.
#![allow(clippy::needless_range_loop)]

use crate::control::{Input, InputState};
use crate::error::SimError;
use crate::model::{Dynamics, Equations, Guard, Mode, Model};
use crate::ode::dop853::{Dop853, Tolerances};
use crate::ode::stick_slip::GuardSamples;

/// State: θ, θ', X', X, then Φ row-major (Φ_ij = ∂z_i/∂z0_j).
pub const NV: usize = 13;
const PHI: usize = 4;
/// Guard samples per step, and on the first step after a switch.
const SAMPLES: usize = 8;
const SAMPLES_AFTER_SWITCH: usize = 16;
/// Switching instants are located to this precision in τ (as stick_slip).
const EVENT_XTOL: f64 = 1e-13;
/// Consecutive zero-length modes before we call it chattering.
const MAX_ZERO_LENGTH: usize = 50;
/// Relative step of the central differences of the vector field (error
/// ~ f'''h²/6 + ε|f|/h ≈ 1e-11 at h = 1e-5).
const FD_STEP: f64 = 1e-5;

/// Why the map could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// The integrator failed (step underflow, non-finite state, Painlevé).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The normal force reached zero (constraint 9): no contact orbit.
    #[error("lift-off at tau = {}", crate::error::num(*tau))]
    Liftoff {
        /// Where.
        tau: f64,
    },
    /// Stopped by its cancel flag (Python's Ctrl-C) before the end.
    #[error("interrupted")]
    Cancelled,
}

/// One located switch inside the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchEvent {
    /// τ of the switch.
    pub tau: f64,
    /// Mode before.
    pub from: Mode,
    /// Mode after.
    pub to: Mode,
    /// The denominator of the saltation matrix, dg/dτ along the old flow
    /// (→ 0 at a grazing contact).
    pub transversality: f64,
}

/// The map's image of one section state.
#[derive(Debug, Clone, PartialEq)]
pub struct MapImage {
    /// z(nT) = (θ, θ', X').
    pub z: [f64; 3],
    /// X(nT) − X(0).
    pub dx: f64,
    /// ∂z(nT)/∂z(0) (identity when the variational part was not asked for).
    pub jac: [[f64; 3]; 3],
    /// Mode at τ = 0.
    pub initial_mode: Mode,
    /// Every switch, in order.
    pub switches: Vec<SwitchEvent>,
    /// The guard that came closest to zero inside a mode without crossing
    /// (its smallest interior dip over the guard samples), and its value:
    /// the map stops being smooth where one reaches zero (a grazing).
    pub closest: Option<(Guard, f64)>,
}

impl MapImage {
    /// Stick phases on the orbit (entries into stick; 1 if it sticks throughout).
    pub fn stick_phases(&self) -> usize {
        let n = self.switches.iter().filter(|s| s.to == Mode::Stick).count();
        if n == 0 && self.switches.is_empty() && self.initial_mode == Mode::Stick { 1 } else { n }
    }

    /// The sequence of modes visited from τ = 0.
    pub fn signature(&self) -> Vec<Mode> {
        let mut v = vec![self.initial_mode];
        v.extend(self.switches.iter().map(|s| s.to));
        v
    }

    /// The orbit's switching structure: the cyclic sequence of modes, in
    /// its lexicographically smallest rotation (a switch passing through the
    /// section instant τ = 0 does not change it).
    pub fn structure(&self) -> Vec<Mode> {
        let mut v = self.signature();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        let key = |r: usize| -> Vec<&'static str> {
            (0..v.len()).map(|k| v[(r + k) % v.len()].as_str()).collect()
        };
        let best = (0..v.len()).min_by_key(|&r| key(r)).unwrap_or(0);
        (0..v.len()).map(|k| v[(best + k) % v.len()]).collect()
    }
}

/// The map of one model (one parameter set).
pub struct Flow<'a> {
    eq: Equations,
    input: &'a Input,
    tol: Tolerances,
    /// Forcing period T in τ.
    pub period: f64,
}

impl<'a> Flow<'a> {
    /// The map of `model` at tolerances `rtol`/`atol`; None if its input has
    /// no period.
    pub fn new(model: &'a Model, rtol: f64, atol: f64) -> Option<Flow<'a>> {
        let period = model.period_tau()?;
        let tol = Tolerances { rtol, atol, max_step: model.ode().max_step };
        Some(Flow { eq: model.equations(), input: model.input(), tol, period })
    }

    #[inline]
    fn dynamics(&self, mode: Mode, tau: f64, z: [f64; 3]) -> Dynamics {
        let s = InputState { theta: z[0], theta_d: z[1], x: 0.0, x_d: z[2], mode };
        let torque = self.input.torque(&self.eq, tau, &s);
        self.eq.dynamics(mode, z[0], z[1], torque)
    }

    /// The vector field (θ', θ'', X'') of `mode`.
    #[inline]
    pub fn field(&self, mode: Mode, tau: f64, z: [f64; 3]) -> [f64; 3] {
        let d = self.dynamics(mode, tau, z);
        [z[1], d.theta_dd, d.x_dd]
    }

    /// ∂field/∂z by central differences (X' is absent from a stick phase's
    /// reduced state: its row and column are zero).
    pub fn field_jacobian(&self, mode: Mode, tau: f64, z: [f64; 3]) -> [[f64; 3]; 3] {
        let mut j = [[0.0; 3]; 3];
        for (c, zp, zm, h) in perturbations(mode, z) {
            let (fp, fm) = (self.field(mode, tau, zp), self.field(mode, tau, zm));
            for r in 0..3 {
                j[r][c] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        if mode == Mode::Stick {
            j[2] = [0.0; 3];
        }
        j
    }

    fn rhs(&self, mode: Mode, tau: f64, y: &[f64; NV], var: bool) -> [f64; NV] {
        let z = [y[0], y[1], y[2]];
        let f = self.field(mode, tau, z);
        let mut out = [0.0; NV];
        out[..3].copy_from_slice(&f);
        out[3] = y[2];
        if var {
            let j = self.field_jacobian(mode, tau, z);
            for r in 0..3 {
                for c in 0..3 {
                    out[PHI + 3 * r + c] = (0..3).map(|k| j[r][k] * y[PHI + 3 * k + c]).sum();
                }
            }
        }
        out
    }

    /// Guard values in `mode` (all > 0 while it holds): the model's rules.
    fn guards(&self, mode: Mode, tau: f64, z: [f64; 3]) -> ([f64; 3], &'static [Guard]) {
        let d = self.dynamics(mode, tau, z);
        (self.eq.guards(mode, &d, z[2]), Guard::of(mode))
    }

    fn mode_at_rest(&self, tau: f64, z: [f64; 3]) -> Option<Mode> {
        self.eq.mode_at_rest(&self.dynamics(Mode::Stick, tau, z))
    }

    /// The mode a section state starts in (slip by the sign of X', else the mode at rest).
    pub fn initial_mode(&self, tau: f64, z: [f64; 3]) -> Result<Mode, FlowError> {
        if z[2] != 0.0 {
            Ok(Mode::slip(z[2]))
        } else {
            self.mode_at_rest(tau, z).ok_or(FlowError::Liftoff { tau })
        }
    }

    /// Saltation matrix S = I + (f⁺ − f⁻) ∇gᵀ / (dg/dτ) at a switch on guard
    /// `i` of `from`, and dg/dτ.
    fn saltation(
        &self,
        from: Mode,
        to: Mode,
        i: usize,
        tau: f64,
        z: [f64; 3],
    ) -> ([[f64; 3]; 3], f64) {
        let fm = self.field(from, tau, z);
        let fp = self.field(to, tau, z);
        let g = |t: f64, zz: [f64; 3]| self.guards(from, t, zz).0[i];
        let mut grad = [0.0; 3];
        for (c, zp, zm, h) in perturbations(from, z) {
            grad[c] = (g(tau, zp) - g(tau, zm)) / (2.0 * h);
        }
        let h = FD_STEP;
        let g_tau = (g(tau + h, z) - g(tau - h, z)) / (2.0 * h);
        let den = grad.iter().zip(&fm).map(|(a, b)| a * b).sum::<f64>() + g_tau;
        let mut s = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                s[r][c] = f64::from(u8::from(r == c)) + (fp[r] - fm[r]) * grad[c] / den;
            }
        }
        (s, den)
    }

    /// z after `periods` forcing periods from z0 at τ = 0, with the Jacobian when `var`.
    pub fn map(&self, z0: [f64; 3], periods: usize, var: bool) -> Result<MapImage, FlowError> {
        self.map_until(z0, periods, var, &std::sync::atomic::AtomicBool::new(false))
    }

    /// [`Flow::map`], ended with [`FlowError::Cancelled`] at the first step
    /// after `cancel` is set (a long transient answers Ctrl-C at once; the
    /// steps are the same, so is the result when it is not set).
    pub fn map_until(
        &self,
        z0: [f64; 3],
        periods: usize,
        var: bool,
        cancel: &std::sync::atomic::AtomicBool,
    ) -> Result<MapImage, FlowError> {
        let tau_end = self.period * periods as f64;
        let mut y = [0.0; NV];
        y[..3].copy_from_slice(&z0);
        for k in 0..3 {
            y[PHI + 4 * k] = 1.0;
        }
        let mut mode = self.initial_mode(0.0, z0)?;
        let initial_mode = mode;
        if mode == Mode::Stick {
            y[2] = 0.0;
            // The reduced state forgets X' (no perturbation of it survives).
            for c in 0..3 {
                y[PHI + 6 + c] = 0.0;
            }
        }
        let n_err = if var { NV } else { 4 };
        let mut switches = Vec::new();
        let (mut tau, mut h_last, mut zero_length) = (0.0, f64::INFINITY, 0usize);
        let mut closest: Option<(Guard, f64)> = None;
        'modes: loop {
            let mut rhs = |t: f64, s: &[f64; NV]| self.rhs(mode, t, s, var);
            let mut st = Dop853::restart(&mut rhs, tau, y, self.tol, n_err, h_last);
            let mode_start = tau;
            let zof = |s: &[f64; NV]| [s[0], s[1], s[2]];
            let (mut g_prev, kinds) = self.guards(mode, tau, zof(&y));
            if mode != Mode::Stick && g_prev[2] <= 0.0 {
                return Err(SimError::Painleve { tau, det: g_prev[2] }.into());
            }
            let mut first = true;
            while st.t < tau_end {
                if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                    return Err(FlowError::Cancelled);
                }
                let t0 = st.t;
                st.step(&mut rhs, tau_end).map_err(SimError::from)?;
                let dense = st.dense(&mut rhs);
                let n = if first { SAMPLES_AFTER_SWITCH } else { SAMPLES };
                let interp = |t| zof(&dense.eval(t));
                let (hit, dips) = self.find_event(mode, &interp, t0, st.t, g_prev, kinds, n);
                for (k, &g) in kinds.iter().zip(&dips) {
                    if closest.is_none_or(|(_, c)| g < c) {
                        closest = Some((*k, g));
                    }
                }
                let Some((t_ev, i)) = hit else {
                    g_prev = self.guards(mode, st.t, zof(&st.y)).0;
                    first = false;
                    continue;
                };
                h_last = (st.t - t0).max(t_ev - t0);
                let mut y_ev = dense.eval(t_ev);
                zero_length = if t_ev - mode_start <= EVENT_XTOL { zero_length + 1 } else { 0 };
                if zero_length > MAX_ZERO_LENGTH {
                    return Err(SimError::Chattering { tau: t_ev }.into());
                }
                let next = match kinds[i] {
                    Guard::Painleve => {
                        let det = self.dynamics(mode, t_ev, zof(&y_ev)).det;
                        return Err(SimError::Painleve { tau: t_ev, det }.into());
                    }
                    Guard::Liftoff => return Err(FlowError::Liftoff { tau: t_ev }),
                    Guard::Stopped => {
                        y_ev[2] = 0.0;
                        self.mode_at_rest(t_ev, zof(&y_ev))
                            .ok_or(FlowError::Liftoff { tau: t_ev })?
                    }
                    Guard::BreakForward => Mode::SlipPos,
                    Guard::BreakBackward => Mode::SlipNeg,
                };
                let (s, den) = self.saltation(mode, next, i, t_ev, zof(&y_ev));
                if var {
                    apply(&s, &mut y_ev);
                }
                if next != mode {
                    switches.push(SwitchEvent {
                        tau: t_ev,
                        from: mode,
                        to: next,
                        transversality: den,
                    });
                }
                mode = next;
                tau = t_ev;
                y = y_ev;
                continue 'modes;
            }
            let mut jac = [[0.0; 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    jac[r][c] = st.y[PHI + 3 * r + c];
                }
            }
            let z = zof(&st.y);
            return Ok(MapImage { z, dx: st.y[3], jac, initial_mode, switches, closest });
        }
    }

    /// The first guard crossing in [t0, t1] on the interpolant, as (τ, guard
    /// index), and each guard's closest dip towards zero in the step.
    #[allow(clippy::too_many_arguments)]
    fn find_event(
        &self,
        mode: Mode,
        interp: &dyn Fn(f64) -> [f64; 3],
        t0: f64,
        t1: f64,
        g0: [f64; 3],
        kinds: &[Guard],
        n: usize,
    ) -> (Option<(f64, usize)>, [f64; 3]) {
        let g_at = |t: f64, i: usize| self.guards(mode, t, interp(t)).0[i];
        // As a mode that starts on its boundary: a short excursion is searched
        // for, interior dips close to zero are refined (the driver's rule).
        let samples =
            GuardSamples::<{ SAMPLES_AFTER_SWITCH + 1 }>::new((t0, t1), g0, n, true, |t| {
                self.guards(mode, t, interp(t)).0
            });
        (samples.earliest_crossing(&g_at, kinds.len()), samples.dips())
    }
}

/// The central-difference points of `z` in each coordinate of `mode`'s state
/// (X' is absent from a stick phase's): (coordinate, z + h e_c, z − h e_c, h).
fn perturbations(
    mode: Mode,
    z: [f64; 3],
) -> impl Iterator<Item = (usize, [f64; 3], [f64; 3], f64)> {
    let cols = if mode == Mode::Stick { 2 } else { 3 };
    (0..cols).map(move |c| {
        let h = FD_STEP * z[c].abs().max(1.0);
        let (mut zp, mut zm) = (z, z);
        zp[c] += h;
        zm[c] -= h;
        (c, zp, zm, h)
    })
}

/// Φ ← S Φ on the packed state.
fn apply(s: &[[f64; 3]; 3], y: &mut [f64; NV]) {
    let mut phi = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            phi[r][c] = (0..3).map(|k| s[r][k] * y[PHI + 3 * k + c]).sum();
        }
    }
    for r in 0..3 {
        for c in 0..3 {
            y[PHI + 3 * r + c] = phi[r][c];
        }
    }
}
