//! Periodic orbits of the forced capsule on the stroboscopic section:
//! shooting (Newton), pseudo-arclength continuation through folds, Floquet
//! multipliers from the variational equations with saltation matrices, and
//! location of folds, period doublings, tori and grazing (the switching
//! structure changes). Derivation: `docs/continuation.md`.

pub mod arclength;
pub mod floquet;
pub mod flow;
pub mod shooting;

use serde::Serialize;

use crate::error::{SceneError, num};
use crate::model::Model;
use crate::scene::{Override, Source, compile_source, resolve_with};
use crate::study::StudyError;
use arclength::{Located, Point};
use floquet::Multiplier;
use flow::FlowError;

/// Why a continuation could not go on.
#[derive(Debug, thiserror::Error)]
pub enum ContError {
    /// The scene or an override does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The input has no period.
    #[error("the input has no period (omega = 0): there is no stroboscopic map")]
    NoPeriod,
    /// The map failed at this parameter value.
    #[error("at the parameter value {}: {source}", crate::error::num(*value))]
    Flow {
        /// Parameter value.
        value: f64,
        /// Why.
        source: FlowError,
    },
    /// The integration asked for would not end in a bounded time
    /// ([`crate::plan::check_cost`]: a tiny forcing frequency, a long transient).
    #[error("at the parameter value {}: {message}", crate::error::num(*value))]
    TooLong {
        /// Parameter value.
        value: f64,
        /// What is too long, and what would be valid.
        message: String,
    },
    /// Newton did not converge.
    #[error("Newton did not converge at the parameter value {}", crate::error::num(*value))]
    NoConvergence {
        /// Parameter value.
        value: f64,
    },
    /// A singular Newton matrix (a multiplier at +1 without a fold).
    #[error("singular Newton matrix at the parameter value {}", crate::error::num(*value))]
    Singular {
        /// Parameter value.
        value: f64,
    },
    /// The map is the identity to rounding: over one forcing period the
    /// state does not move (a forcing far faster than every rate of the
    /// dynamics), so no orbit, multiplier or bifurcation there means anything.
    #[error(
        "at the parameter value {}: {INERT}; continue where the forcing period is not so short",
        crate::error::num(*value)
    )]
    Inert {
        /// Parameter value.
        value: f64,
    },
}

/// What [`ContError::Inert`] and a branch that reaches such a map say.
const INERT: &str = "the stroboscopic map is the identity to within 1e-9 (all three multipliers \
                     are 1: over one forcing period the state does not move)";

/// How far from 1 every multiplier of an [`inert`] map is at most.
const INERT_TOL: f64 = 1e-9;

/// Whether `p`'s map is the identity to rounding ([`ContError::Inert`]).
fn inert(p: &arclength::Point) -> bool {
    p.mult.iter().all(|m| (m.re - 1.0).abs() <= INERT_TOL && m.im.abs() <= INERT_TOL)
}

impl From<ContError> for StudyError {
    fn from(e: ContError) -> StudyError {
        match e {
            ContError::Scene(s) => StudyError::Scene(s),
            ContError::NoPeriod | ContError::TooLong { .. } => StudyError::Input(e.to_string()),
            ContError::Flow { source: FlowError::Liftoff { .. }, .. } => StudyError::Liftoff(
                format!("{e} (the normal force reaches zero: there is no contact orbit)"),
            ),
            other => StudyError::Numerics(other.to_string()),
        }
    }
}

/// Most forcing periods per orbit (`--period`).
pub const MAX_PERIOD: usize = 16;
/// Most transient periods before the first Newton solve (`--transient`).
pub const MAX_TRANSIENT: usize = 100_000;

/// What a continuation without forcing is told.
pub const NO_ORBIT: &str =
    "the input has no period (omega = 0): there is no periodic orbit to continue";

/// Whether `param` = `v` takes the forcing away: said before the scene's
/// own refusal, which advises a run's length (run.duration_s) that a
/// continuation does not take.
pub fn unforced(param: &str, v: f64) -> bool {
    param.trim() == "params.omega" && v == 0.0
}

/// The checks of a continuation request that need the scene: both ends are
/// valid values of the key, the input is harmonic with a period. `ends`
/// pairs each value with how the caller names it (`--from`, `from_`), and
/// `label` names the key (`--param params.rho`, `params.rho`): one check
/// and one message for the CLI and Python (each had its own).
pub fn check_ends(pr: &Problem, label: &str, ends: [(&str, f64); 2]) -> Result<(), StudyError> {
    let at = |name: &str, v: f64, said: &str| {
        StudyError::Input(format!("{label} with {name} {}: {said}", num(v)))
    };
    for (name, v) in ends {
        if unforced(&pr.param, v) {
            return Err(at(name, v, NO_ORBIT));
        }
        let m = pr.model_at(v).map_err(|e| match &e {
            // About the key itself (unknown, the value out of its range):
            // the message alone, the key and value said once (they were
            // named three times).
            SceneError::Invalid { key, message, .. } if *key == pr.param => at(name, v, message),
            _ => at(name, v, &e.to_string()),
        })?;
        if m.period_tau().is_none() {
            // The scene's forcing, not this end (the message blamed it).
            return Err(StudyError::Input(format!(
                "{}: the input has no period (params.omega = 0), and a periodic orbit needs \
                 one: set params.omega to a value > 0",
                m.name()
            )));
        }
        if !matches!(m.input(), crate::control::Input::Harmonic) {
            return Err(StudyError::Input(
                "continue needs a harmonic input (T = h cos(omega tau))".into(),
            ));
        }
    }
    Ok(())
}

/// The key must change the model between the two ends: `params.mu` beside
/// the four directional coefficients (or `mu_static`/`mu_kinetic`) that
/// take its place gave a flat branch, exit 0.
pub fn check_moves(pr: &Problem, from: f64, to: f64) -> Result<(), StudyError> {
    let (a, b) = (pr.model_at(from)?, pr.model_at(to)?);
    if a == b {
        return Err(StudyError::Input(format!(
            "{} changes nothing in this scene between {} and {}: other keys take its place \
             (e.g. params.mu where the directional or static/kinetic coefficients are all \
             set); continue a key the model uses",
            pr.param,
            crate::error::num(from),
            crate::error::num(to)
        )));
    }
    Ok(())
}

/// Whether `param` can be continued: a physical parameter, a key under
/// `[params]` (the periodic orbit does not move with run., initial., ode.
/// or model. keys); the message says what would be valid.
pub fn check_param(param: &str) -> Result<(), String> {
    let shown = match param.is_empty() {
        true => "\"\"".into(),
        false => crate::error::echo(param),
    };
    if param.chars().any(char::is_control) {
        // (It was named as the --set the continuation makes of it.)
        return Err(format!(
            "{shown}: a key is one line of text, without control characters, e.g. params.rho"
        ));
    }
    let key = param.trim();
    if let Some(name) = key.strip_prefix("params.") {
        // One name after the table (params.rho.x was blamed on a --set of
        // it that the user never gave).
        if name.is_empty() || name.contains('.') || name.contains('=') {
            return Err(format!(
                "{shown}: a key is params.NAME, one name under [params] (e.g. params.rho, params.v)"
            ));
        }
        Ok(())
    } else {
        Err(format!(
            "{shown}: continue a physical parameter, a key under [params] (e.g. params.rho, \
             params.v, params.mu); run., initial., ode. and model. keys do not move the \
             periodic orbit continuously"
        ))
    }
}

/// The kinds of events located on a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// A real multiplier through +1 where the branch turns in p.
    Fold,
    /// A real multiplier through +1 where the branch does not turn: a branch
    /// point (in this mirror-symmetric model, the symmetry-breaking pitchfork
    /// where the forward and backward orbits split off the symmetric one).
    BranchPoint,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair through the unit circle (Neimark–Sacker).
    Torus,
    /// The switching structure changes (a stick phase appears or vanishes).
    Grazing,
}

impl EventKind {
    /// The label in `events.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            EventKind::Fold => "fold",
            EventKind::BranchPoint => "branch-point",
            EventKind::PeriodDoubling => "period-doubling",
            EventKind::Torus => "torus",
            EventKind::Grazing => "grazing",
        }
    }
}

/// One continuation problem: a scene, its overrides, the parameter key and
/// the period n of the orbit (fixed points of Pⁿ).
#[derive(Debug, Clone)]
pub struct Problem {
    source: Source,
    sets: Vec<Override>,
    /// Dotted scene key, e.g. `params.rho`.
    pub param: String,
    /// Forcing periods per orbit.
    pub period: usize,
    /// DOP853 tolerances of the map.
    pub rtol: f64,
    /// See `rtol`.
    pub atol: f64,
    /// Relative step of the central difference ∂Pⁿ/∂p.
    pub dp_step: f64,
    /// Set (Python's Ctrl-C) to stop every integration of this problem at
    /// its next step: Newton's solves and the events' as well as the
    /// transient (a first solve at a small `ode.max_step` ignored it for
    /// minutes). Clones share it.
    cancel: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl Problem {
    /// Load the scene once (errors name the offending override).
    pub fn new(
        scene: &str,
        sets: &[String],
        param: &str,
        period: usize,
    ) -> Result<Problem, SceneError> {
        let (source, sets) = resolve_with(scene, sets)?;
        let pr = Problem {
            source,
            sets,
            param: param.to_string(),
            period,
            rtol: 1e-12,
            atol: 1e-14,
            dp_step: 1e-6,
            cancel: Default::default(),
        };
        compile_source(&pr.source, &pr.sets)?;
        Ok(pr)
    }

    /// The model at parameter value `p`.
    pub fn model_at(&self, p: f64) -> Result<Model, SceneError> {
        crate::scene::load::compile_with_values(
            &self.source,
            &self.sets,
            &[(self.param.as_str(), p)],
            "on the branch",
        )
    }

    /// The section state after `periods` forcing periods from the scene's
    /// initial state at p (the attractor when `periods` is long enough).
    /// Stopped by [`Problem::cancel_flag`].
    pub fn attractor(&self, p: f64, periods: usize) -> Result<[f64; 3], ContError> {
        let m = self.model_at(p)?;
        let ini = m.initial();
        let z0 = [ini.theta, ini.theta_d, ini.x_d];
        if periods == 0 {
            return Ok(z0);
        }
        check_length(&m, p, periods)?;
        let flow = flow::Flow::new(&m, self.rtol, self.atol).ok_or(ContError::NoPeriod)?;
        let image = flow.map_until(z0, periods, false, &self.cancel);
        Ok(image.map_err(|source| ContError::Flow { value: p, source })?.z)
    }

    /// The flag that stops this problem's work (Python sets it on Ctrl-C):
    /// every integration ends at its next step with `FlowError::Cancelled`,
    /// and [`Problem::continue_branch`] returns the branch so far.
    pub fn cancel_flag(&self) -> &std::sync::atomic::AtomicBool {
        &self.cancel
    }
}

/// Branch points a continuation over a range typically makes, and forcing
/// periods of integration each costs (at `plan::ode_seconds`' pace): shooting's
/// corrector solves with the variational equations, the multipliers and
/// the located events. Measured on `paper-fig3`: 143 points at ~86
/// periods each (params.rho 0.5 → 1.0, 0.46 s), 69 at ~38 (params.omega
/// 1.7 → 0.5, 0.16 s): `time capsim continue paper-fig3 --param params.rho
/// --from 0.5 --to 1.0 --sweep-steps 0 --out /tmp/c`.
const TYPICAL_POINTS: f64 = 100.0;
const PERIODS_PER_POINT: f64 = 60.0;
/// How far [`Problem::estimate_seconds`] may be off (the two cases above
/// take 2× and 0.43× its figure).
pub const ESTIMATE_FACTOR: u32 = 3;

impl Problem {
    /// Estimated seconds of solving a branch from `from` to `to` after
    /// `transient` periods at `from`: the typical branch's points spread
    /// evenly over the range, each at its own period (which grows as 1/ω:
    /// a branch down to ω = 1e-6 takes hours), at its own pace
    /// (`plan::ode_seconds`: a stiff point, `params.v = 1e6`, steps at its
    /// stability limit). Within [`ESTIMATE_FACTOR`] where the period sets
    /// the pace.
    pub fn estimate_seconds(&self, from: f64, to: f64, transient: usize) -> f64 {
        let seconds = |p: f64, periods: f64| match self.model_at(p) {
            Ok(m) => m.period_tau().map_or(0.0, |t| crate::plan::ode_seconds(&m, periods * t)),
            Err(_) => 0.0,
        };
        let n = 101;
        let per_point = TYPICAL_POINTS * PERIODS_PER_POINT * self.period as f64;
        let branch: f64 = (0..n)
            .map(|j| seconds(from + (to - from) * j as f64 / (n - 1) as f64, per_point))
            .sum::<f64>()
            / n as f64;
        seconds(from, transient as f64) + branch
    }

    /// Before any work: the transient and one orbit at the start value `p`
    /// are integrations that end in a bounded time.
    pub fn check_start(&self, p: f64, transient: usize) -> Result<(), ContError> {
        let m = self.model_at(p)?;
        check_length(&m, p, transient.max(self.period))
    }

    /// Before any work: one orbit at the end value `p` is an integration
    /// that ends in a bounded time (`--to 1e-12` in ω, 1e12 periods of τ,
    /// was found only when the branch got there, after hours).
    pub fn check_end(&self, p: f64) -> Result<(), ContError> {
        check_length(&self.model_at(p)?, p, self.period)
    }
}

/// `periods` forcing periods of `m` (at parameter value `p`) must be an
/// integration that ends in a bounded time.
pub(crate) fn check_length(m: &Model, p: f64, periods: usize) -> Result<(), ContError> {
    let Some(period_tau) = m.period_tau() else { return Err(ContError::NoPeriod) };
    let m = m.with_duration_tau(period_tau * periods as f64);
    crate::plan::check_cost(&m, crate::engine::Engine::Ode)
        .map_err(|e| ContError::TooLong { value: p, message: e.to_string() })
}

/// How far and how finely to continue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settings {
    /// Forcing periods of transient before the first Newton solve.
    pub transient: usize,
    /// Largest arclength step.
    pub ds_max: f64,
    /// Smallest arclength step before giving up.
    pub ds_min: f64,
    /// Most branch points.
    pub max_points: usize,
}

impl Settings {
    /// Defaults for a range [a, b]: steps up to |b − a|/40, down to 1e-7 of
    /// it or of the start's own size (at least 1), whichever is less: a wide
    /// range (`--to 1e12`) could not step below 1e5 and stopped at its first
    /// point where `--to 3` follows the branch.
    pub fn for_range(a: f64, b: f64) -> Settings {
        let w = (b - a).abs().max(1e-9);
        let ds_min = (w * 1e-7).min(1e-7 * a.abs().max(1.0));
        Settings { transient: 300, ds_max: w / 40.0, ds_min, max_points: 2000 }
    }
}

/// A branch point in SI units for output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// Parameter value.
    pub value: f64,
    /// Forcing periods per orbit.
    pub period: usize,
    /// All |λ| < 1.
    pub stable: bool,
    /// Largest |λ|.
    pub max_abs_multiplier: f64,
    /// Largest modulus first.
    pub multipliers: [Multiplier; 3],
    /// θ on the section, rad.
    pub theta_rad: f64,
    /// θ̇ on the section, rad/s.
    pub theta_dot_rad_s: f64,
    /// ẋ on the section, m/s.
    pub x_dot_m_s: f64,
    /// Mean capsule velocity over the orbit, m/s.
    pub avg_velocity_m_s: f64,
    /// Stick phases per forcing period.
    pub stick_phases_per_period: f64,
    /// The event located at this point, if any.
    pub event: Option<EventKind>,
}

/// A located event with the multipliers on both sides.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchEvent {
    /// Parameter value (the middle of the final bracket; a fold's, the
    /// extreme value of p fitted along the branch).
    pub value: f64,
    /// How finely `value` is known from the branch's points: the final
    /// bracket's width in the parameter; for a fold, the fit's largest
    /// misfit (see [`arclength::Located::spread`]). Not the error from the
    /// integration (`scripts/bifurcation-check` measures that).
    pub bracket: f64,
    /// What.
    pub kind: EventKind,
    /// Multipliers on the side the continuation came from…
    pub before: [Multiplier; 3],
    /// …and beyond.
    pub after: [Multiplier; 3],
    /// Stick phases per period before and after.
    pub stick_phases: (usize, usize),
    /// The sequence of contact modes over the orbit before and after.
    pub modes: (String, String),
    /// Net travel per orbit (dimensionless ΔX) at the branch points either
    /// side: a fold where it changes sign joins a forward and a backward orbit.
    pub drift: (f64, f64),
    /// On a branch of even period n: the orbit here is the period-n/2 orbit
    /// traversed twice (the event is the period doubling this branch grows
    /// from; the period-n/2 branch has its multiplier −1 here).
    pub doubled_from: Option<usize>,
}

impl BranchEvent {
    /// The `detail` column: the multipliers either side.
    pub fn detail(&self) -> String {
        let joins = if self.kind == EventKind::Fold && self.drift.0 * self.drift.1 < 0.0 {
            "; the mean velocity changes sign: the forward and backward (mirror) orbits meet here, \
             a symmetry-breaking pitchfork of the symmetric orbit"
        } else {
            ""
        };
        let origin = match self.doubled_from {
            Some(half) => format!(
                "; the orbit is the period-{half} orbit traversed twice: the period doubling \
                 this branch grows from (multiplier -1 on the period-{half} branch)"
            ),
            None => String::new(),
        };
        format!(
            "multipliers before: {}; after: {}; stick phases {} -> {}; modes {} -> {}{joins}{origin}",
            floquet::list(&self.before),
            floquet::list(&self.after),
            self.stick_phases.0,
            self.stick_phases.1,
            self.modes.0,
            self.modes.1
        )
    }
}

fn modes(p: &Point) -> String {
    p.image.structure().iter().map(|m| m.as_str()).collect::<Vec<_>>().join(" ")
}

/// A continued branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    /// Parameter key.
    pub param: String,
    /// Forcing periods per orbit.
    pub period: usize,
    /// Points in continuation order (located events included).
    pub points: Vec<BranchPoint>,
    /// Events in continuation order.
    pub events: Vec<BranchEvent>,
    /// Why the continuation stopped before the end of the range, if it did.
    pub stopped: Option<String>,
}

impl Branch {
    /// Where a branch that did not stop early ends, when that is short of
    /// `to` (it turned back at a fold and left the range at the `from`
    /// end); None when it reached `to` (to the location tolerance).
    pub fn ends_short_of(&self, to: f64) -> Option<f64> {
        let end = self.points.last()?.value;
        let reached = (end - to).abs() <= arclength::LOCATE_TOL * to.abs().max(1.0);
        (self.stopped.is_none() && !reached).then_some(end)
    }
}

impl Problem {
    /// The SI branch point of a corrected point.
    pub fn branch_point(
        &self,
        pt: &Point,
        event: Option<EventKind>,
    ) -> Result<BranchPoint, ContError> {
        let m = self.model_at(pt.p())?;
        let sc = m.scale();
        let span = m.period_tau().ok_or(ContError::NoPeriod)? * self.period as f64;
        Ok(BranchPoint {
            value: pt.p(),
            period: self.period,
            stable: floquet::is_stable(&pt.mult),
            max_abs_multiplier: floquet::spectral_radius(&pt.mult),
            multipliers: pt.mult,
            theta_rad: pt.u[0],
            theta_dot_rad_s: sc.rate(pt.u[1]),
            x_dot_m_s: sc.velocity_m_s(pt.u[2]),
            avg_velocity_m_s: sc.velocity_m_s(pt.image.dx / span),
            stick_phases_per_period: pt.image.stick_phases() as f64 / self.period as f64,
            event,
        })
    }

    /// Whether the orbit through `pt` closes after half its periods already,
    /// with a multiplier −1 of the half-period map: then a +1 multiplier
    /// (fold or branch point) of this branch is where it grows out of the
    /// half-period orbit by period doubling. Away from that point the half
    /// period misses by O(1); at the located event by ~1e-4 (the branch is a
    /// parabola there, so its state is located to about the square root of
    /// the bracket in the parameter).
    fn doubled_from(&self, kind: EventKind, pt: &Point) -> Option<usize> {
        let plus_one = matches!(kind, EventKind::Fold | EventKind::BranchPoint);
        if !plus_one || !self.period.is_multiple_of(2) {
            return None;
        }
        let half = Problem { period: self.period / 2, ..self.clone() };
        let z = [pt.u[0], pt.u[1], pt.u[2]];
        let image = half.image(z, pt.p(), true).ok()?;
        let closes = (0..3).all(|i| (image.z[i] - z[i]).abs() <= 1e-2 * z[i].abs().max(1.0));
        let flips = floquet::multipliers(&image.jac)
            .iter()
            .any(|m| m.im.abs() < 1e-6 && (m.re + 1.0).abs() < 1e-2);
        (closes && flips).then_some(half.period)
    }

    fn event_of(&self, l: &Located, cur: &Point, next: &Point) -> BranchEvent {
        let doubled_from = self.doubled_from(l.kind, &l.after);
        BranchEvent {
            value: l.value,
            bracket: l.spread,
            // The period doubling seen from the doubled branch.
            kind: if doubled_from.is_some() { EventKind::PeriodDoubling } else { l.kind },
            doubled_from,
            before: l.before.mult,
            after: l.after.mult,
            stick_phases: (l.before.image.stick_phases(), l.after.image.stick_phases()),
            modes: (modes(&l.before), modes(&l.after)),
            drift: (cur.image.dx, next.image.dx),
        }
    }

    /// The first point: Newton at p = `from` from the attractor reached after
    /// the transient, its tangent pointing towards `to`.
    pub fn start(&self, from: f64, to: f64, s: &Settings) -> Result<Point, ContError> {
        let z0 = self.attractor(from, s.transient)?;
        let (z, _) = self.newton(z0, from)?;
        let dir = if to >= from { 1.0 } else { -1.0 };
        self.correct([z[0], z[1], z[2], from], &[0.0, 0.0, 0.0, dir])
    }

    /// Continue from `from` to `to` (the branch may turn at folds; it ends
    /// where it leaves the range, or at `to` exactly). Once
    /// [`Problem::cancel_flag`] is set (Python's Ctrl-C) it ends at the next
    /// branch point with the branch so far, `stopped` saying so, or with the
    /// integration's `Cancelled` if that comes first.
    pub fn continue_branch(&self, from: f64, to: f64, s: &Settings) -> Result<Branch, ContError> {
        let cancel = self.cancel_flag();
        let (lo, hi) = (from.min(to), from.max(to));
        let mut cur = self.start(from, to, s)?;
        if inert(&cur) {
            return Err(ContError::Inert { value: cur.p() });
        }
        let mut points = vec![self.branch_point(&cur, None)?];
        let mut events = vec![];
        let mut ds = s.ds_max / 4.0;
        let mut stopped = None;
        while points.len() < s.max_points {
            if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                stopped = Some("interrupted".to_string());
                break;
            }
            let next = match self.at_step(&cur, ds) {
                Ok(p) => p,
                Err(e) => {
                    ds *= 0.5;
                    if ds < s.ds_min {
                        stopped = Some(self.stop_reason(&e, &cur, s.ds_min));
                        break;
                    }
                    continue;
                }
            };
            // Beyond, every point would be a fold or a branch point of
            // nothing (`--param params.omega --to 1e12` wrote 129 of them).
            if inert(&next) {
                stopped = Some(format!("{INERT} from {} = {} on", self.param, next.p()));
                break;
            }
            for kind in arclength::detect(&cur, &next) {
                let sig = cur.image.structure();
                let side: Box<dyn Fn(&Point) -> bool> = match kind {
                    EventKind::Grazing => Box::new(move |p: &Point| p.image.structure() == sig),
                    k => Box::new(arclength::side(k)),
                };
                if let Ok(l) = self.locate(kind, &cur, &next, ds, &*side) {
                    let event = self.event_of(&l, &cur, &next);
                    points.push(self.branch_point(&l.after, Some(event.kind))?);
                    events.push(event);
                }
            }
            let outside = next.p() > hi || next.p() < lo;
            if outside {
                // End exactly on the range's edge when the branch crosses it.
                let edge = if next.p() > hi { hi } else { lo };
                let w = (edge - cur.p()) / (next.p() - cur.p());
                let z = [0, 1, 2].map(|i| cur.u[i] + w * (next.u[i] - cur.u[i]));
                if let Ok((z, _)) = self.newton(z, edge) {
                    let t = cur.tangent;
                    if let Ok(pt) = self.correct([z[0], z[1], z[2], edge], &t) {
                        points.push(self.branch_point(&pt, None)?);
                    }
                }
                break;
            }
            points.push(self.branch_point(&next, None)?);
            // On the range's far end already (to 1e-9): the branch is done
            // (at mu = 0 it would go on along the family of drifting orbits).
            if (next.p() - to).abs() <= arclength::LOCATE_TOL * to.abs().max(1.0) {
                break;
            }
            cur = next;
            ds = (ds * 1.5).min(s.ds_max);
        }
        Ok(Branch { param: self.param.clone(), period: self.period, points, events, stopped })
    }

    /// Why the branch ends at `cur`, where steps down to `ds_min` failed
    /// with `e`: the edge of the key's valid values (the step left them,
    /// e.g. mu < 0), or a point the corrector cannot pass, with the guard
    /// that came closest to zero there (a grazing makes the map non-smooth).
    fn stop_reason(&self, e: &ContError, cur: &Point, ds_min: f64) -> String {
        if let ContError::Scene(e) = e {
            return format!(
                "the branch reaches the edge of {}'s valid values at {} (beyond it: {e})",
                self.param,
                cur.p()
            );
        }
        let closest = match cur.image.closest.filter(|(_, v)| v.is_finite()) {
            Some((g, v)) => format!(
                "; the guard closest to zero inside a mode: {}, within {:.1e} of zero",
                g.describe(),
                v.abs()
            ),
            None => String::new(),
        };
        format!(
            "{e}, with steps down to {ds_min:.1e} in arclength; the last point on the branch: \
             {} = {:.9}, modes {}, multipliers {}{closest}",
            self.param,
            cur.p(),
            modes(cur),
            floquet::list(&cur.mult)
        )
    }

    fn at_step(&self, base: &Point, ds: f64) -> Result<Point, ContError> {
        let t = base.tangent;
        let pred = [0, 1, 2, 3].map(|i| base.u[i] + ds * t[i]);
        let p = self.correct(pred, &t)?;
        // Reject a step that jumped far from its prediction (another branch).
        let dist = (0..4).map(|i| (p.u[i] - pred[i]).abs()).fold(0.0, f64::max);
        if dist > ds.max(1e-12) {
            return Err(ContError::NoConvergence { value: p.p() });
        }
        Ok(p)
    }
}

/// One normal-force variant of the paper-claim study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimVariant {
    /// `rigid` or `paper`.
    pub variant: String,
    /// Range continued.
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// The continued period-1 branch.
    pub branch: Branch,
}

/// What happens near ρ = 0.7835 / 0.7839 on `paper-fig3` (both variants).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimStudy {
    /// Scene.
    pub scene: String,
    /// Forcing amplitude h of the scene.
    pub h: f64,
    /// The CLI command that reproduces one variant's branch.
    pub command: String,
    /// Rigid and paper normal force.
    pub variants: Vec<ClaimVariant>,
}

/// Continue the period-1 orbit of `paper-fig3` in ρ over [from, to] for both
/// normal-force variants and locate what happens.
pub fn claim_study(from: f64, to: f64) -> Result<ClaimStudy, StudyError> {
    let scene = "paper-fig3";
    let mut variants = vec![];
    let mut h = f64::NAN;
    for nf in ["rigid", "paper"] {
        let sets = [format!("model.normal_force={nf}")];
        let pr = Problem::new(scene, &sets, "params.rho", 1)?;
        h = pr.model_at(from)?.params().h;
        let branch = pr.continue_branch(from, to, &Settings::for_range(from, to))?;
        variants.push(ClaimVariant { variant: nf.to_string(), from, to, branch });
    }
    let command = format!(
        "capsim continue {scene} --param params.rho --from {from} --to {to} [--set model.normal_force=paper] --out DIR"
    );
    Ok(ClaimStudy { scene: scene.to_string(), h, command, variants })
}
