//! The exact stick-slip driver: integrates the mode's smooth vector field,
//! watches the mode's guards on the dense interpolant, locates the first
//! guard crossing, switches mode there and restarts the integrator.
//!
//! Guards (all must stay > 0):
//! * slip s:  s·X' (the cart stops), n (lift-off) and the slip
//!   determinant (Painlevé's paradox: an error);
//! * stick:   μn − D and μn + D (the needed friction leaves the cone
//!   forwards / backwards) and n.
//!
//! A guard can dip below zero and come back within one step (a short stick
//! right after the cart stops, or a grazing contact); the endpoint signs miss
//! that. Each step therefore samples the guards at interior points of the
//! interpolant (more densely on the first step after a switch) and refines
//! any interior local minimum that comes close to zero.

use std::sync::atomic::AtomicBool;

use super::dop853::{Dop853, Stats, Tolerances};
use super::events::{locate_crossing, minimize};
use crate::control::{Input, InputState};
use crate::error::SimError;
use crate::model::{Dynamics, Equations, Guard, Mode, Model};

/// State layout: θ, θ', X, X', then the running integrals of motor work
/// ∫Tθ', damper loss ∫vθ'², friction loss ∫μn|X'| and ∫|Tθ'|.
pub const N: usize = 8;
/// Index of the pendulum angle θ, rad.
pub const THETA: usize = 0;
/// Index of the pendulum rate θ' (dimensionless).
pub const THETA_D: usize = 1;
/// Index of the cart position X = x/l.
pub const X: usize = 2;
/// Index of the cart velocity X'.
pub const X_D: usize = 3;
/// Index of the motor work ∫Tθ' dτ (units of m g l).
pub const WORK: usize = 4;
/// Index of the damper loss ∫vθ'² dτ (units of m g l).
pub const DAMPER: usize = 5;
/// Index of the friction loss ∫μn|X'| dτ (units of m g l).
pub const FRICTION: usize = 6;
/// Index of the absolute motor work ∫|Tθ'| dτ (units of m g l).
pub const ABS_WORK: usize = 7;
/// |Tθ'| has kinks; keep it out of the error norm.
const N_ERR: usize = 7;

/// Guard samples per step, and on the first step after a switch.
const SAMPLES: usize = 4;
const SAMPLES_AFTER_SWITCH: usize = 16;
/// Switching instants are located to this absolute precision in τ.
pub const EVENT_XTOL: f64 = 1e-13;
/// Consecutive zero-length modes before we call it chattering.
const MAX_ZERO_LENGTH: usize = 50;

/// One instant of the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Dimensionless time τ.
    pub tau: f64,
    /// State vector, laid out as the `THETA` … `ABS_WORK` indices.
    pub y: [f64; N],
    /// Contact mode in force at this instant.
    pub mode: Mode,
    /// Accelerations and contact forces at this instant.
    pub dynamics: Dynamics,
    /// Motor torque T, units of m g l.
    pub torque: f64,
}

/// A located mode switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// Dimensionless time of the switch.
    pub tau: f64,
    /// Mode before the switch.
    pub from: Mode,
    /// Mode after the switch.
    pub to: Mode,
}

#[derive(Debug, Clone, Copy, PartialEq)]
/// How a run ended.
pub enum Outcome {
    /// The run reached its end time.
    Completed,
    /// The normal force reached zero at this τ (constraint 9).
    Liftoff {
        /// Dimensionless time of lift-off.
        tau: f64,
    },
}

/// What a run produced besides its sampled points.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// Completed, or lift-off at a located instant.
    pub outcome: Outcome,
    /// The mode at τ = 0.
    pub initial_mode: Mode,
    /// Every located mode switch, in time order.
    pub switches: Vec<Switch>,
    /// Work done by the integrator.
    pub stats: Stats,
    /// The last instant of the solution.
    pub last: Point,
    /// Smallest normal force n seen at step ends and events at or after
    /// `OutputGrid::start` (dimensionless).
    pub min_normal: f64,
}

/// Where to sample: τ = start + k·step for k = 0, 1, … inside the run, plus
/// the final instant when `include_final`.
#[derive(Debug, Clone, Copy)]
pub struct OutputGrid {
    /// First sample instant, τ.
    pub start: f64,
    /// Spacing of the samples, τ (infinite: the start only).
    pub step: f64,
    /// Whether the run's final instant is also emitted.
    pub include_final: bool,
}

struct System<'a> {
    eq: Equations,
    input: &'a Input,
}

impl System<'_> {
    #[inline]
    fn eval(&self, mode: Mode, tau: f64, y: &[f64; N]) -> (Dynamics, f64) {
        let s = InputState { theta: y[THETA], theta_d: y[THETA_D], x: y[X], x_d: y[X_D], mode };
        let torque = self.input.torque(&self.eq, tau, &s);
        (self.eq.dynamics(mode, y[THETA], y[THETA_D], torque), torque)
    }

    #[inline]
    fn rhs(&self, mode: Mode, tau: f64, y: &[f64; N]) -> [f64; N] {
        let (d, t) = self.eval(mode, tau, y);
        let w = y[THETA_D];
        let p = t * w;
        // s·X' rather than |X'|: smooth across the stop, which steps overshoot.
        let fric = self.eq.friction.kinetic(mode) * d.normal * mode.sign() * y[X_D];
        [w, d.theta_dd, y[X_D], d.x_dd, p, self.eq.p.v * w * w, fric, p.abs()]
    }

    fn point(&self, mode: Mode, tau: f64, y: [f64; N]) -> Point {
        let (dynamics, torque) = self.eval(mode, tau, &y);
        Point { tau, y, mode, dynamics, torque }
    }

    /// Guard values in `mode` (all > 0 while the mode holds).
    #[inline]
    fn guards(&self, mode: Mode, tau: f64, y: &[f64; N]) -> ([f64; 3], &'static [Guard]) {
        let (d, _) = self.eval(mode, tau, y);
        (self.eq.guards(mode, &d, y[X_D]), Guard::of(mode))
    }

    /// The mode the cart takes at rest (X' = 0) in state y, or None on lift-off.
    fn mode_at_rest(&self, tau: f64, y: &[f64; N]) -> Option<Mode> {
        self.eq.mode_at_rest(&self.eval(Mode::Stick, tau, y).0)
    }
}

/// What the driver reports while it runs (engine state as data: the
/// driver owns an [`OdeState`] and tells the observer what happens to it).
pub trait Observer {
    /// A point of the output grid.
    fn point(&mut self, p: &Point);
    /// One of the extra instants asked for with `marks` (not a grid sample).
    fn mark(&mut self, _p: &Point) {}
    /// A point of the monitor grid (see [`Monitor`]), for figures that must
    /// not depend on the output grid.
    fn monitor(&mut self, _p: &Point) {}
    /// A located mode switch.
    fn switch(&mut self, _s: &Switch) {}
    /// Whether the run should stop now (asked once a step).
    fn stop(&self) -> bool {
        false
    }
    /// Whether every step is checked for events in full, the slip screen
    /// (`quiet_slip_step`, private) passed by: the reference the screen is tested
    /// against ([`simulate_unscreened`]).
    fn unscreened(&self) -> bool {
        false
    }
}

/// How a run ended, without the switch list (see [`RunInfo`] for that).
#[derive(Debug, Clone)]
pub struct RunEnd {
    /// Completed, or lift-off at a located instant.
    pub outcome: Outcome,
    /// The mode at τ = 0.
    pub initial_mode: Mode,
    /// Mode switches.
    pub n_switches: usize,
    /// Work done by the integrator.
    pub stats: Stats,
    /// The last instant of the solution.
    pub last: Point,
    /// Smallest normal force n at step ends and events at or after the grid
    /// start (dimensionless).
    pub min_normal: f64,
}

/// The driver's state between modes: where the solution is, in which mode,
/// and the counters. It can be copied and inspected.
#[derive(Debug, Clone, Copy)]
pub struct OdeState {
    /// Dimensionless time.
    pub tau: f64,
    /// θ, θ', X, X' and the energy integrals.
    pub y: [f64; N],
    /// The current contact mode.
    pub mode: Mode,
    /// Work done so far.
    pub stats: Stats,
    /// Smallest normal force seen (see [`RunEnd::min_normal`]).
    pub min_normal: f64,
    /// Switches so far.
    pub n_switches: usize,
    /// The last step size (the next mode starts with it).
    h_last: f64,
    /// Zero-length modes in a row (chattering check).
    zero_length: usize,
}

/// A fixed grid of instants, independent of the output grid, at which the
/// observer sees the solution (τ = k·step).
#[derive(Debug, Clone, Copy)]
pub struct Monitor {
    /// Spacing in τ.
    pub step: f64,
}

/// The grid points and marks still to emit.
struct Schedule<'a> {
    grid: OutputGrid,
    next_k: u64,
    marks: &'a [f64],
    next_mark: usize,
    monitor: Option<Monitor>,
    next_m: u64,
    tau_end: f64,
    /// A grid point within rounding of the end is the end itself.
    snap: f64,
}

impl Schedule<'_> {
    fn grid_at(&self, k: u64) -> f64 {
        // (k = 0 alone so that an infinite step means "the start only".)
        let g = &self.grid;
        let t = if k == 0 { g.start } else { g.start + k as f64 * g.step };
        if (t - self.tau_end).abs() <= self.snap { self.tau_end } else { t }
    }

    /// The next instant anything is due.
    fn next_due(&self) -> f64 {
        let m = self.marks.get(self.next_mark).copied().unwrap_or(f64::INFINITY);
        let mon = self.monitor.map_or(f64::INFINITY, |mo| self.next_m as f64 * mo.step);
        self.grid_at(self.next_k).min(m).min(mon)
    }

    /// Emit every grid point and mark up to `seg_end` from the interpolant.
    fn emit_until(&mut self, seg_end: f64, at: &dyn Fn(f64) -> Point, obs: &mut dyn Observer) {
        if let Some(mo) = self.monitor {
            while (self.next_m as f64 * mo.step) <= seg_end.min(self.tau_end) {
                obs.monitor(&at(self.next_m as f64 * mo.step));
                self.next_m += 1;
            }
        }
        while self.marks.get(self.next_mark).is_some_and(|&m| m <= seg_end) {
            obs.mark(&at(self.marks[self.next_mark]));
            self.next_mark += 1;
        }
        while self.grid_at(self.next_k) <= seg_end && self.grid_at(self.next_k) <= self.tau_end {
            obs.point(&at(self.grid_at(self.next_k)));
            self.next_k += 1;
        }
    }

    /// The last grid instant emitted (−∞ if none).
    fn last_emitted(&self) -> f64 {
        if self.next_k == 0 { f64::NEG_INFINITY } else { self.grid_at(self.next_k - 1) }
    }
}

/// How one mode's integration ended.
enum ModeEnd {
    /// The run's end was reached in this mode.
    Finished { tau: f64, y: [f64; N] },
    /// A guard fired at `tau` with state `y`.
    Event { tau: f64, y: [f64; N], guard: Guard },
}

impl OdeState {
    /// The state at τ = 0 in the mode the initial state takes, or None on
    /// lift-off at the start.
    fn start(sys: &System, y: [f64; N]) -> Option<OdeState> {
        let mode = if y[X_D] != 0.0 { Some(Mode::slip(y[X_D])) } else { sys.mode_at_rest(0.0, &y) };
        mode.map(|mode| OdeState {
            tau: 0.0,
            y,
            mode,
            stats: Stats::default(),
            min_normal: f64::INFINITY,
            n_switches: 0,
            h_last: f64::INFINITY,
            zero_length: 0,
        })
    }

    /// Integrate the current mode until a guard fires or `tau_end`,
    /// emitting what falls due on the way.
    fn integrate_mode(
        &mut self,
        sys: &System,
        tol: Tolerances,
        sched: &mut Schedule,
        obs: &mut dyn Observer,
    ) -> Result<ModeEnd, SimError> {
        let mode = self.mode;
        let tau_end = sched.tau_end;
        let mut rhs = |t: f64, s: &[f64; N]| sys.rhs(mode, t, s);
        let mut stepper = Dop853::restart(&mut rhs, self.tau, self.y, tol, N_ERR, self.h_last);
        let mode_start = self.tau;
        let mut first = true;
        // Guard values at the start of the current step.
        let (mut g_prev, kinds) = sys.guards(mode, self.tau, &self.y);
        if mode != Mode::Stick && g_prev[2] <= 0.0 {
            // Entering a slip whose equations have no unique solution.
            return Err(SimError::Painleve { tau: self.tau, det: g_prev[2] });
        }
        let n_idx = if mode == Mode::Stick { 2 } else { 1 };
        // Asked once a mode, not once a step.
        let screen = !obs.unscreened();
        let grid_start = sched.grid.start;
        while stepper.t < tau_end {
            if obs.stop() {
                return Err(SimError::Interrupted { tau: stepper.t });
            }
            let t0 = stepper.t;
            stepper.step(&mut rhs, tau_end)?;
            let t1 = stepper.t;
            let g_end = sys.guards(mode, t1, &stepper.y).0;
            let track_normal = |st: &mut OdeState, g: &[f64; 3]| {
                if t1 >= grid_start {
                    st.min_normal = st.min_normal.min(g[n_idx]);
                }
            };
            let quiet = !first && screen && quiet_slip_step(sys, mode, &stepper, t0, g_prev, g_end);
            if quiet && sched.next_due() > t1 {
                g_prev = g_end;
                track_normal(self, &g_prev);
                continue;
            }
            let dense = stepper.dense(&mut rhs);
            let interp = |t| dense.eval(t);
            // A step the screen passes is trusted to hold no event whether
            // or not a point is due in it: its points come from the
            // interpolant without the guard samples, as a run with no grid
            // passes it by. The events, and so the trajectory, are then the
            // same whatever the output grid (the screen itself is tested
            // against `simulate_unscreened`), and a sampled run does 5.5 %
            // fewer instructions (callgrind, `capsim run`'s main thread).
            let hit = if quiet {
                None
            } else {
                let n_samples = if first { SAMPLES_AFTER_SWITCH } else { SAMPLES };
                find_event(sys, mode, &interp, t0, t1, mode_start, g_prev, kinds, n_samples).0
            };
            let seg_end = hit.map_or(t1, |(t, _)| t);
            sched.emit_until(seg_end, &|t| sys.point(mode, t, dense.eval(t)), obs);
            if let Some((t_ev, guard)) = hit {
                self.stats = add(self.stats, stepper.stats);
                self.h_last = (stepper.t - t0).max(t_ev - t0);
                self.zero_length =
                    if t_ev - mode_start <= EVENT_XTOL { self.zero_length + 1 } else { 0 };
                if self.zero_length > MAX_ZERO_LENGTH {
                    return Err(SimError::Chattering { tau: t_ev });
                }
                return Ok(ModeEnd::Event { tau: t_ev, y: dense.eval(t_ev), guard });
            }
            g_prev = g_end;
            track_normal(self, &g_prev);
            first = false;
        }
        self.stats = add(self.stats, stepper.stats);
        Ok(ModeEnd::Finished { tau: stepper.t, y: stepper.y })
    }

    /// The mode after a guard fired at `tau` (None: lift-off), reporting the
    /// switch; the state moves to the event.
    fn switch_mode(
        &mut self,
        sys: &System,
        tau: f64,
        mut y: [f64; N],
        guard: Guard,
        obs: &mut dyn Observer,
    ) -> Result<Option<Mode>, SimError> {
        let next = match guard {
            Guard::Painleve => {
                let det = sys.eval(self.mode, tau, &y).0.det;
                return Err(SimError::Painleve { tau, det });
            }
            Guard::Liftoff => None,
            Guard::Stopped => {
                y[X_D] = 0.0;
                sys.mode_at_rest(tau, &y)
            }
            Guard::BreakForward => Some(Mode::SlipPos),
            Guard::BreakBackward => Some(Mode::SlipNeg),
        };
        self.tau = tau;
        self.y = y;
        if let Some(next) = next
            && next != self.mode
        {
            obs.switch(&Switch { tau, from: self.mode, to: next });
            self.n_switches += 1;
            self.mode = next;
        }
        Ok(next)
    }
}

/// Run `model` from τ = 0 to `tau_end`, telling `obs` about every grid
/// point, every mark (extra instants, ascending), every monitor point and
/// every switch.
pub fn drive(
    model: &Model,
    tau_end: f64,
    grid: OutputGrid,
    marks: &[f64],
    monitor: Option<Monitor>,
    obs: &mut dyn Observer,
) -> Result<RunEnd, SimError> {
    let sys = System { eq: model.equations(), input: model.input() };
    let tol = Tolerances {
        rtol: model.ode().rtol,
        atol: model.ode().atol,
        max_step: model.ode().max_step,
    };
    let ini = model.initial();
    let y0 = [ini.theta, ini.theta_d, ini.x, ini.x_d, 0.0, 0.0, 0.0, 0.0];
    // Relative: a run shorter than 1e-9 still samples its start (τ = 0).
    let snap = 1e-9 * tau_end.abs();
    let mut sched =
        Schedule { grid, next_k: 0, marks, next_mark: 0, monitor, next_m: 0, tau_end, snap };
    while sched.grid_at(sched.next_k) < 0.0 {
        sched.next_k += 1;
    }
    let Some(mut st) = OdeState::start(&sys, y0) else {
        let p = sys.point(Mode::Stick, 0.0, y0);
        obs.point(&p);
        let (outcome, min_normal) = (Outcome::Liftoff { tau: 0.0 }, p.dynamics.normal);
        let stats = Stats::default();
        return Ok(RunEnd {
            outcome,
            initial_mode: Mode::Stick,
            n_switches: 0,
            stats,
            last: p,
            min_normal,
        });
    };
    let initial_mode = st.mode;
    let end = |st: &OdeState, outcome, last: Point, min_normal| RunEnd {
        outcome,
        initial_mode,
        n_switches: st.n_switches,
        stats: st.stats,
        last,
        min_normal,
    };
    loop {
        // A step that overflowed says what in the model is the likely cause.
        let ended = st.integrate_mode(&sys, tol, &mut sched, obs).map_err(|e| match e {
            SimError::NonFinite { tau, .. } => {
                SimError::NonFinite { tau, cause: model.overflow_cause() }
            }
            other => other,
        });
        match ended? {
            ModeEnd::Finished { tau, y } => {
                let last = sys.point(st.mode, tau, y);
                if grid.include_final && sched.last_emitted() < tau_end {
                    obs.point(&last);
                }
                return Ok(end(&st, Outcome::Completed, last, st.min_normal));
            }
            ModeEnd::Event { tau, y, guard } => {
                let mode = st.mode;
                if st.switch_mode(&sys, tau, y, guard, obs)?.is_none() {
                    let last = sys.point(mode, tau, st.y);
                    if grid.include_final {
                        obs.point(&last);
                    }
                    return Ok(end(&st, Outcome::Liftoff { tau }, last, st.min_normal.min(0.0)));
                }
            }
        }
    }
}

/// How far along the negative real axis DOP853's stability region reaches
/// (h·|λ|): on a stiff decay its steps settle there whatever the tolerance
/// (`capsim run paper-fig3 --set params.v=1e6 --set run.duration_periods=10`:
/// 5.78e6 steps over 36.96 τ at |λ| = 1.06e6, h·|λ| = 6.8).
pub const STABLE_STEP_RATE: f64 = 6.8;

/// Steps per τ and per unit of the fastest rate of a tracked run (a
/// `[control]` scene), whose fast mode, the closed loop of a large gain,
/// every phase of the profile excites again: its steps follow the
/// oscillation (h·|λ| ≈ 0.3), not the stability reach. Measured on
/// `capsim run table1-tracking --set control.kp_per_s2=KP` (188.7 τ; the
/// summary's accepted and rejected steps over τ·|λ|): 0.75, 1.26, 1.95 and
/// 3.4 at KP = 1e9, 1e10, 3e10 and 1e11 (|λ| = 5.5e3 to 5.5e4). The largest,
/// so that the cost check refuses no run it could finish
/// (`tests/continuation.rs` holds the estimate at 1e11 within 2× of the
/// run's 54 s).
pub const TRACKED_STEPS_PER_RATE: f64 = 3.4;

/// Fewest steps DOP853 takes a forcing period where the forcing is fast
/// (`capsim run paper-fig3 --set params.omega=1e4 --set
/// run.duration_periods=1000`: 7.46 a period; 9.2 at 1e3, 12.9 at 1e2):
/// `params.omega = 1e12` over half a second is 3e12 steps, not 3 τ.
pub const MIN_STEPS_PER_PERIOD: f64 = 7.0;

/// The fastest rate of the dynamics at the initial state (1/τ): the largest
/// |eigenvalue| of the Jacobian of (θ, θ', X, X')' in the mode the run
/// starts in, by central differences (0 on lift-off at the start). An explicit integrator cannot step longer than about
/// [`STABLE_STEP_RATE`] / this, so it prices a stiff scene (a large damping
/// or tracking gain) that the length of the run in τ does not.
pub fn fastest_rate(model: &Model) -> f64 {
    let sys = System { eq: model.equations(), input: model.input() };
    let ini = model.initial();
    let y0 = [ini.theta, ini.theta_d, ini.x, ini.x_d, 0.0, 0.0, 0.0, 0.0];
    // The mode the run starts in: another's equations may not hold there
    // (a slip mode near Painlevé's det = 0 is finite but huge, while the
    // run sticks throughout: `params.mu = 10.0458946` was called stiff).
    let Some(mode) = OdeState::start(&sys, y0).map(|s| s.mode) else { return 0.0 };
    let mut j = nalgebra::Matrix4::<f64>::zeros();
    for c in 0..4 {
        let d = 1e-7 * y0[c].abs().max(1.0);
        let (mut up, mut down) = (y0, y0);
        up[c] += d;
        down[c] -= d;
        let (fu, fd) = (sys.rhs(mode, 0.0, &up), sys.rhs(mode, 0.0, &down));
        for r in 0..4 {
            j[(r, c)] = (fu[r] - fd[r]) / (2.0 * d);
        }
    }
    if !j.iter().all(|v| v.is_finite()) {
        return 0.0;
    }
    j.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max)
}

/// Collects switches for [`simulate`]; stops once `cancel` is set.
struct Collect<'a> {
    sink: &'a mut dyn FnMut(&Point),
    switches: Vec<Switch>,
    cancel: &'a AtomicBool,
    /// Every step checked in full ([`simulate_unscreened`]).
    unscreened: bool,
}

impl Observer for Collect<'_> {
    fn point(&mut self, p: &Point) {
        (self.sink)(p)
    }
    fn switch(&mut self, s: &Switch) {
        self.switches.push(*s);
    }
    fn stop(&self) -> bool {
        self.cancel.load(std::sync::atomic::Ordering::Relaxed)
    }
    fn unscreened(&self) -> bool {
        self.unscreened
    }
}

/// A flag nothing sets: [`simulate`] without a way to stop it.
static NEVER: AtomicBool = AtomicBool::new(false);

/// Run `model` from τ = 0 to `tau_end`, calling `sink` at every grid point;
/// the switches come back in the [`RunInfo`].
pub fn simulate(
    model: &Model,
    tau_end: f64,
    grid: OutputGrid,
    sink: &mut dyn FnMut(&Point),
) -> Result<RunInfo, SimError> {
    simulate_until(model, tau_end, grid, &NEVER, sink)
}

/// [`simulate`], stopped with [`SimError::Interrupted`] once `cancel` is set
/// (from another thread: a sweep's signal handler).
pub fn simulate_until(
    model: &Model,
    tau_end: f64,
    grid: OutputGrid,
    cancel: &AtomicBool,
    sink: &mut dyn FnMut(&Point),
) -> Result<RunInfo, SimError> {
    collect(model, tau_end, grid, Collect { sink, switches: vec![], cancel, unscreened: false })
}

/// [`simulate`] with every step checked for events in full: the slip
/// screen's reference (its tests compare the two), slower by the
/// interpolant and guard samples of every step.
#[doc(hidden)]
pub fn simulate_unscreened(
    model: &Model,
    tau_end: f64,
    grid: OutputGrid,
    sink: &mut dyn FnMut(&Point),
) -> Result<RunInfo, SimError> {
    let c = Collect { sink, switches: vec![], cancel: &NEVER, unscreened: true };
    collect(model, tau_end, grid, c)
}

/// Drive `model` into `c` and gather what it saw.
fn collect(
    model: &Model,
    tau_end: f64,
    grid: OutputGrid,
    mut c: Collect,
) -> Result<RunInfo, SimError> {
    let e = drive(model, tau_end, grid, &[], None, &mut c)?;
    Ok(RunInfo {
        outcome: e.outcome,
        initial_mode: e.initial_mode,
        switches: c.switches,
        stats: e.stats,
        last: e.last,
        min_normal: e.min_normal,
    })
}

/// Screens for a slip step that cannot hold an event, so that it needs no
/// guard evaluations inside (and no 7th-order interpolant unless a point is
/// due in it): the cubic Hermite of s·X' (error ~h⁴/384·|X⁽⁵⁾|, about 1e-6
/// here) stays above `VELOCITY_SCREEN` at every sample with no interior
/// minimum, and the normal force is above `NORMAL_SCREEN`·(λ+1) at both
/// ends. Anything closer goes through the full check.
fn quiet_slip_step(
    sys: &System,
    mode: Mode,
    stepper: &Dop853<N>,
    t0: f64,
    g0: [f64; 3],
    g1: [f64; 3],
) -> bool {
    if mode == Mode::Stick {
        return false;
    }
    // The normal force and the slip determinant both far from zero at the ends.
    let floor = NORMAL_SCREEN * (sys.eq.p.lambda + 1.0);
    if g0[1].min(g1[1]) <= floor || g0[2].min(g1[2]) <= floor {
        return false;
    }
    let herm = stepper.hermite();
    let (s, h) = (mode.sign(), stepper.t - t0);
    let mut v = [g0[0], 0.0, 0.0, 0.0, g1[0]];
    for (j, vj) in v.iter_mut().enumerate().take(SAMPLES).skip(1) {
        *vj = s * herm.eval(t0 + h * j as f64 / SAMPLES as f64)[X_D];
    }
    let interior_min = (1..SAMPLES).any(|j| v[j] < v[j - 1] && v[j] <= v[j + 1]);
    !interior_min && v.iter().all(|&x| x > VELOCITY_SCREEN)
}

/// See [`quiet_slip_step`]: margins far above the cubic's error.
const VELOCITY_SCREEN: f64 = 1e-4;
const NORMAL_SCREEN: f64 = 0.1;

fn add(a: Stats, b: Stats) -> Stats {
    Stats {
        rhs_evals: a.rhs_evals + b.rhs_evals,
        accepted: a.accepted + b.accepted,
        rejected: a.rejected + b.rejected,
    }
}

/// The first guard crossing inside the step [t0, t1] on the interpolant
/// `interp`, if any, and the smallest guard value sampled.
#[allow(clippy::too_many_arguments)]
fn find_event(
    sys: &System,
    mode: Mode,
    interp: &dyn Fn(f64) -> [f64; N],
    t0: f64,
    t1: f64,
    mode_start: f64,
    g0: [f64; 3],
    kinds: &[Guard],
    n_samples: usize,
) -> (Option<(f64, Guard)>, f64) {
    let g_at = |t: f64, i: usize| -> f64 {
        let y = interp(t);
        sys.guards(mode, t, &y).0[i]
    };
    let at_mode_start = t0 == mode_start;
    let samples = GuardSamples::<{ SAMPLES_AFTER_SWITCH + 1 }>::new(
        (t0, t1),
        g0,
        n_samples,
        at_mode_start,
        |t| sys.guards(mode, t, &interp(t)).0,
    );
    let gs = &samples.gs;
    let margin = (0..kinds.len())
        .map(|i| {
            let start = if at_mode_start { f64::INFINITY } else { gs[0][i] };
            gs[1..=n_samples].iter().map(|g| g[i]).fold(start, f64::min)
        })
        .fold(f64::INFINITY, f64::min);
    let best = samples.earliest_crossing(&g_at, kinds.len());
    (best.map(|(t, i)| (t, kinds[i])), margin)
}

/// Guard values at `n` + 1 evenly spaced instants of a step (in arrays of
/// `M` ≥ `n` + 1 entries), where the crossings are looked for. (Shared with
/// the continuation's variational flow, which switches by the same rules.)
pub(crate) struct GuardSamples<const M: usize> {
    ts: [f64; M],
    gs: [[f64; 3]; M],
    n: usize,
    /// The step starts its mode (a guard may be ≤ 0 at its first sample).
    at_mode_start: bool,
}

impl<const M: usize> GuardSamples<M> {
    /// `guards` over `[t0, t1]` (`g0`, given, at t0; t1 exactly).
    pub(crate) fn new(
        (t0, t1): (f64, f64),
        g0: [f64; 3],
        n: usize,
        at_mode_start: bool,
        guards: impl Fn(f64) -> [f64; 3],
    ) -> Self {
        let (mut ts, mut gs) = ([0.0; M], [[0.0; 3]; M]);
        ts[0] = t0;
        gs[0] = g0;
        for j in 1..=n {
            ts[j] = if j == n { t1 } else { t0 + (t1 - t0) * j as f64 / n as f64 };
            gs[j] = guards(ts[j]);
        }
        GuardSamples { ts, gs, n, at_mode_start }
    }

    /// The earliest crossing of any of the first `n_guards` guards, located
    /// to [`EVENT_XTOL`] on `g_at`: (τ, guard index).
    pub(crate) fn earliest_crossing(
        &self,
        g_at: &impl Fn(f64, usize) -> f64,
        n_guards: usize,
    ) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for i in 0..n_guards {
            if let Some((a, b, ga, gb)) = self.bracket(g_at, i) {
                // Only search where this guard could beat the best so far.
                if best.is_some_and(|(tb, _)| a >= tb) {
                    continue;
                }
                let t = if ga > 0.0 {
                    locate_crossing(|t| g_at(t, i), a, b, ga, gb, EVENT_XTOL)
                } else {
                    a
                };
                if best.is_none_or(|(tb, _)| t < tb) {
                    best = Some((t, i));
                }
            }
        }
        best
    }

    /// Each guard's smallest interior local minimum over the samples, refined
    /// by the parabola through it and its neighbours (∞ where it has none):
    /// how close the step came to a grazing.
    pub(crate) fn dips(&self) -> [f64; 3] {
        let mut out = [f64::INFINITY; 3];
        for (i, o) in out.iter_mut().enumerate() {
            for j in 1..self.n {
                let (gl, gm, gr) = (self.gs[j - 1][i], self.gs[j][i], self.gs[j + 1][i]);
                if gm < gl && gm <= gr {
                    let curv = gl - 2.0 * gm + gr;
                    let v = if curv > 0.0 { gm - (gr - gl) * (gr - gl) / (8.0 * curv) } else { gm };
                    *o = o.min(v);
                }
            }
        }
        out
    }

    /// A bracket [a, b] with g(a) > 0 ≥ g(b) for guard `i`, the earliest in
    /// the step; (a, a, g, g) with g ≤ 0 when the guard fails right at the start.
    fn bracket(&self, g_at: &impl Fn(f64, usize) -> f64, i: usize) -> Option<(f64, f64, f64, f64)> {
        let (ts, gs, at_mode_start) =
            (&self.ts[..=self.n], &self.gs[..=self.n], self.at_mode_start);
        let n = ts.len() - 1;
        let first_bad = (1..=n).find(|&j| gs[j][i] <= 0.0);
        if let Some(j) = first_bad {
            if gs[j - 1][i] > 0.0 {
                return Some((ts[j - 1], ts[j], gs[j - 1][i], gs[j][i]));
            }
            // j − 1 = 0 with g ≤ 0: the mode has just started on its boundary
            // (g = 0 up to rounding). Look for the short excursion into g > 0
            // between t0 and t_1, halving towards t0.
            debug_assert!(j == 1 && at_mode_start);
            let (t0, mut bad, mut g_bad) = (ts[0], ts[1], gs[1][i]);
            for m in 1..=48 {
                let t = t0 + (ts[1] - t0) * 0.5f64.powi(m);
                let g = g_at(t, i);
                if g > 0.0 {
                    return Some((t, bad, g, g_bad));
                }
                bad = t;
                g_bad = g;
            }
            return Some((t0, t0, g_bad, g_bad));
        }
        // No sample is bad: refine interior local minima that come close to zero
        // (a dip narrower than the sample spacing).
        for j in 1..n {
            let (gl, gm, gr) = (gs[j - 1][i], gs[j][i], gs[j + 1][i]);
            if gm < gl && gm <= gr && gm < 4.0 * (gl.max(gr) - gm) {
                let (tm, gmin) =
                    minimize(|t| g_at(t, i), ts[j - 1], ts[j + 1], 1e-10 * (ts[n] - ts[0]));
                if gmin <= 0.0 {
                    return Some((ts[j - 1], tm, gl, gmin));
                }
            }
        }
        None
    }
}
