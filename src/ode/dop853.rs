//! Dormand–Prince 8(5,3) with its 7th-order dense output (Hairer, Nørsett &
//! Wanner, *Solving ODEs I*; coefficients as in Hairer's DOP853 and SciPy).
//!
//! Why our own stepper and not a crate: the stick-slip driver needs to stop
//! exactly at events, restart in another vector field, sample the dense
//! interpolant between steps to catch short excursions, and run allocation-free
//! on a fixed-size state in sweeps of thousands of runs. The crates looked at
//! (ode_solvers, differential-equations, diffsol) either lack event location on
//! the dense output or allocate per step; the method itself is ~200 lines.

// The tables keep the published digits (more than f64 holds) so that they can
// be checked against the source by eye.
// Index loops over stages and components read like the method's formulas.
#![allow(clippy::excessive_precision, clippy::needless_range_loop)]

/// Error tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance per component (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance per component, in the state's units.
    pub atol: f64,
    /// Largest step allowed (the event sampling assumes steps resolve the motion).
    pub max_step: f64,
}

const N_STAGES: usize = 12;

const C: [f64; 16] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
];

/// Runge–Kutta matrix, rows 1..=15 as sparse (column, value) lists. Row 12 is
/// the 8th-order solution weights B; rows 13–15 the extra dense-output stages.
const A: [&[(usize, f64)]; 16] = [
    &[],
    &[(0, 5.26001519587677318785587544488e-2)],
    &[(0, 1.97250569845378994544595329183e-2), (1, 5.91751709536136983633785987549e-2)],
    &[(0, 2.95875854768068491816892993775e-2), (2, 8.87627564304205475450678981324e-2)],
    &[
        (0, 2.41365134159266685502369798665e-1),
        (2, -8.84549479328286085344864962717e-1),
        (3, 9.24834003261792003115737966543e-1),
    ],
    &[
        (0, 3.7037037037037037037037037037e-2),
        (3, 1.70828608729473871279604482173e-1),
        (4, 1.25467687566822425016691814123e-1),
    ],
    &[
        (0, 3.7109375e-2),
        (3, 1.70252211019544039314978060272e-1),
        (4, 6.02165389804559606850219397283e-2),
        (5, -1.7578125e-2),
    ],
    &[
        (0, 3.70920001185047927108779319836e-2),
        (3, 1.70383925712239993810214054705e-1),
        (4, 1.07262030446373284651809199168e-1),
        (5, -1.53194377486244017527936158236e-2),
        (6, 8.27378916381402288758473766002e-3),
    ],
    &[
        (0, 6.24110958716075717114429577812e-1),
        (3, -3.36089262944694129406857109825),
        (4, -8.68219346841726006818189891453e-1),
        (5, 2.75920996994467083049415600797e1),
        (6, 2.01540675504778934086186788979e1),
        (7, -4.34898841810699588477366255144e1),
    ],
    &[
        (0, 4.77662536438264365890433908527e-1),
        (3, -2.48811461997166764192642586468),
        (4, -5.90290826836842996371446475743e-1),
        (5, 2.12300514481811942347288949897e1),
        (6, 1.52792336328824235832596922938e1),
        (7, -3.32882109689848629194453265587e1),
        (8, -2.03312017085086261358222928593e-2),
    ],
    &[
        (0, -9.3714243008598732571704021658e-1),
        (3, 5.18637242884406370830023853209),
        (4, 1.09143734899672957818500254654),
        (5, -8.14978701074692612513997267357),
        (6, -1.85200656599969598641566180701e1),
        (7, 2.27394870993505042818970056734e1),
        (8, 2.49360555267965238987089396762),
        (9, -3.0467644718982195003823669022),
    ],
    &[
        (0, 2.27331014751653820792359768449),
        (3, -1.05344954667372501984066689879e1),
        (4, -2.00087205822486249909675718444),
        (5, -1.79589318631187989172765950534e1),
        (6, 2.79488845294199600508499808837e1),
        (7, -2.85899827713502369474065508674),
        (8, -8.87285693353062954433549289258),
        (9, 1.23605671757943030647266201528e1),
        (10, 6.43392746015763530355970484046e-1),
    ],
    &[
        (0, 5.42937341165687622380535766363e-2),
        (5, 4.45031289275240888144113950566),
        (6, 1.89151789931450038304281599044),
        (7, -5.8012039600105847814672114227),
        (8, 3.1116436695781989440891606237e-1),
        (9, -1.52160949662516078556178806805e-1),
        (10, 2.01365400804030348374776537501e-1),
        (11, 4.47106157277725905176885569043e-2),
    ],
    &[
        (0, 5.61675022830479523392909219681e-2),
        (6, 2.53500210216624811088794765333e-1),
        (7, -2.46239037470802489917441475441e-1),
        (8, -1.24191423263816360469010140626e-1),
        (9, 1.5329179827876569731206322685e-1),
        (10, 8.20105229563468988491666602057e-3),
        (11, 7.56789766054569976138603589584e-3),
        (12, -8.298e-3),
    ],
    &[
        (0, 3.18346481635021405060768473261e-2),
        (5, 2.83009096723667755288322961402e-2),
        (6, 5.35419883074385676223797384372e-2),
        (7, -5.49237485713909884646569340306e-2),
        (10, -1.08347328697249322858509316994e-4),
        (11, 3.82571090835658412954920192323e-4),
        (12, -3.40465008687404560802977114492e-4),
        (13, 1.41312443674632500278074618366e-1),
    ],
    &[
        (0, -4.28896301583791923408573538692e-1),
        (5, -4.69762141536116384314449447206),
        (6, 7.68342119606259904184240953878),
        (7, 4.06898981839711007970213554331),
        (8, 3.56727187455281109270669543021e-1),
        (12, -1.39902416515901462129418009734e-3),
        (13, 2.9475147891527723389556272149),
        (14, -9.15095847217987001081870187138),
    ],
];

/// 5th-order error weights (stages 0..12).
const E5: [(usize, f64); 8] = [
    (0, 0.1312004499419488073250102996e-1),
    (5, -0.1225156446376204440720569753e1),
    (6, -0.4957589496572501915214079952),
    (7, 0.1664377182454986536961530415e1),
    (8, -0.3503288487499736816886487290),
    (9, 0.3341791187130174790297318841),
    (10, 0.8192320648511571246570742613e-1),
    (11, -0.2235530786388629525884427845e-1),
];

/// 3rd-order error weights: B minus these corrections.
const E3_CORR: [(usize, f64); 3] = [
    (0, 0.244094488188976377952755905512),
    (8, 0.733846688281611857341361741547),
    (11, 0.220588235294117647058823529412e-1),
];

/// Dense-output coefficients for the 4 highest interpolation terms (16 stages).
const D: [[f64; 16]; 4] = [
    [
        -0.84289382761090128651353491142e1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.56671495351937776962531783590,
        -0.30689499459498916912797304727e1,
        0.23846676565120698287728149680e1,
        0.21170345824450282767155149946e1,
        -0.87139158377797299206789907490,
        0.22404374302607882758541771650e1,
        0.63157877876946881815570249290,
        -0.88990336451333310820698117400e-1,
        0.18148505520854727256656404962e2,
        -0.91946323924783554000451984436e1,
        -0.44360363875948939664310572000e1,
    ],
    [
        0.10427508642579134603413151009e2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.24228349177525818288430175319e3,
        0.16520045171727028198505394887e3,
        -0.37454675472269020279518312152e3,
        -0.22113666853125306036270938578e2,
        0.77334326684722638389603898808e1,
        -0.30674084731089398182061213626e2,
        -0.93321305264302278729567221706e1,
        0.15697238121770843886131091075e2,
        -0.31139403219565177677282850411e2,
        -0.93529243588444783865713862664e1,
        0.35816841486394083752465898540e2,
    ],
    [
        0.19985053242002433820987653617e2,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.38703730874935176555105901742e3,
        -0.18917813819516756882830838328e3,
        0.52780815920542364900561016686e3,
        -0.11573902539959630126141871134e2,
        0.68812326946963000169666922661e1,
        -0.10006050966910838403183860980e1,
        0.77771377980534432092869265740,
        -0.27782057523535084065932004339e1,
        -0.60196695231264120758267380846e2,
        0.84320405506677161018159903784e2,
        0.11992291136182789328035130030e2,
    ],
    [
        -0.25693933462703749003312586129e2,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.15418974869023643374053993627e3,
        -0.23152937917604549567536039109e3,
        0.35763911791061412378285349910e3,
        0.93405324183624310003907691704e2,
        -0.37458323136451633156875139351e2,
        0.10409964950896230045147246184e3,
        0.29840293426660503123344363579e2,
        -0.43533456590011143754432175058e2,
        0.96324553959188282948394950600e2,
        -0.39177261675615439165231486172e2,
        -0.14972683625798562581422125276e3,
    ],
];

/// The stages with nonzero dense-output weights (columns 1–4 of D are zero).
const D_NONZERO: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 6.0;

/// Why a step could not be taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFailure {
    /// The step size fell below what floating point can resolve at `t`.
    StepTooSmall {
        /// Time of the failure.
        t: f64,
    },
    /// The right-hand side returned NaN or infinity at `t`.
    NonFinite {
        /// Time of the failure.
        t: f64,
    },
}

/// A failed step is the run's failure at that instant (τ is the stepper's t).
impl From<StepFailure> for crate::error::SimError {
    fn from(e: StepFailure) -> Self {
        match e {
            StepFailure::StepTooSmall { t } => Self::StepTooSmall { tau: t },
            StepFailure::NonFinite { t } => Self::NonFinite { tau: t, cause: String::new() },
        }
    }
}

/// The 7th-order interpolant of one accepted step.
#[derive(Debug, Clone)]
pub struct DenseStep<const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// Step size.
    pub h: f64,
    y0: [f64; N],
    f: [[f64; N]; 7],
}

impl<const N: usize> DenseStep<N> {
    /// End of the step, t0 + h.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// State at `t` in [t0, t0 + h].
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        let x = (t - self.t0) / self.h;
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = self.component_at(x, i);
        }
        y
    }

    /// One component at `t`, without evaluating the others.
    #[inline]
    pub fn component(&self, t: f64, i: usize) -> f64 {
        self.component_at((t - self.t0) / self.h, i)
    }

    #[inline]
    fn component_at(&self, x: f64, i: usize) -> f64 {
        // Horner-like scheme in x and (1 − x), as in Hairer's CONTD8.
        let mut acc = 0.0;
        for (j, f) in self.f.iter().rev().enumerate() {
            acc += f[i];
            acc *= if j % 2 == 0 { x } else { 1.0 - x };
        }
        acc + self.y0[i]
    }
}

/// Cubic Hermite interpolant of one step.
#[derive(Debug, Clone)]
pub struct Hermite<const N: usize> {
    t0: f64,
    h: f64,
    y0: [f64; N],
    f0: [f64; N],
    y1: [f64; N],
    f1: [f64; N],
}

impl<const N: usize> Hermite<N> {
    #[inline]
    /// State at `t` in [t0, t0 + h].
    pub fn eval(&self, t: f64) -> [f64; N] {
        let x = (t - self.t0) / self.h;
        let (x2, x3) = (x * x, x * x * x);
        let (h00, h10, h01, h11) =
            (2.0 * x3 - 3.0 * x2 + 1.0, x3 - 2.0 * x2 + x, -2.0 * x3 + 3.0 * x2, x3 - x2);
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = h00 * self.y0[i]
                + h10 * self.h * self.f0[i]
                + h01 * self.y1[i]
                + h11 * self.h * self.f1[i];
        }
        y
    }
}

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps.
    pub rejected: u64,
}

/// An adaptive DOP853 integrator advancing one state. The right-hand side is
/// passed to each call so that the caller can switch vector fields at events.
#[derive(Debug, Clone)]
pub struct Dop853<const N: usize> {
    /// Current time.
    pub t: f64,
    /// Current state.
    pub y: [f64; N],
    /// f(t, y).
    pub f: [f64; N],
    h: f64,
    tol: Tolerances,
    /// Only the first `n_err` components enter the error norm (quadratures of
    /// non-smooth integrands stay out).
    n_err: usize,
    // Last accepted step, for dense output.
    t_old: f64,
    y_old: [f64; N],
    h_old: f64,
    k: [[f64; N]; 16],
    extra_done: bool,
    /// Work done so far.
    pub stats: Stats,
}

impl<const N: usize> Dop853<N> {
    /// Start at (t0, y0) with Hairer's initial step-size estimate; `n_err` components enter the error norm.
    pub fn new<F>(rhs: &mut F, t0: f64, y0: [f64; N], tol: Tolerances, n_err: usize) -> Self
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let mut s = Self::at(rhs, t0, y0, tol, n_err);
        s.h = s.initial_step(rhs);
        s
    }

    /// A restart after an event with the step size `h_max` of the last step
    /// (or [`Dop853::new`]'s estimate when there is none).
    pub fn restart<F>(
        rhs: &mut F,
        t0: f64,
        y0: [f64; N],
        tol: Tolerances,
        n_err: usize,
        h_max: f64,
    ) -> Self
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        if !h_max.is_finite() {
            return Self::new(rhs, t0, y0, tol, n_err);
        }
        // The solution is smooth across the switch, only its second
        // derivative jumps: the last step size is a better start than
        // Hairer's estimate, which starts far too small and ramps up.
        let mut s = Self::at(rhs, t0, y0, tol, n_err);
        s.h = h_max.min(tol.max_step);
        s
    }

    /// The integrator at (t0, y0) with no step size chosen yet.
    fn at<F>(rhs: &mut F, t0: f64, y0: [f64; N], tol: Tolerances, n_err: usize) -> Self
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        Dop853 {
            t: t0,
            y: y0,
            f: rhs(t0, &y0),
            h: 0.0,
            tol,
            n_err: n_err.min(N),
            t_old: t0,
            y_old: y0,
            h_old: 0.0,
            k: [[0.0; N]; 16],
            extra_done: false,
            stats: Stats { rhs_evals: 1, ..Default::default() },
        }
    }

    #[inline]
    fn scale(&self, a: f64, b: f64) -> f64 {
        self.tol.atol + self.tol.rtol * a.abs().max(b.abs())
    }

    /// Hairer's starting step (HINIT), order 8.
    fn initial_step<F>(&mut self, rhs: &mut F) -> f64
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let n = self.n_err.max(1) as f64;
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..self.n_err {
            let sc = self.scale(self.y[i], self.y[i]);
            d0 += (self.y[i] / sc).powi(2);
            d1 += (self.f[i] / sc).powi(2);
        }
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(self.tol.max_step);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = self.y[i] + h0 * self.f[i];
        }
        let f1 = rhs(self.t + h0, &y1);
        self.stats.rhs_evals += 1;
        let mut d2 = 0.0;
        for i in 0..self.n_err {
            let sc = self.scale(self.y[i], self.y[i]);
            d2 += ((f1[i] - self.f[i]) / sc).powi(2);
        }
        let d2 = (d2 / n).sqrt() / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / 8.0)
        };
        (100.0 * h0).min(h1).min(self.tol.max_step)
    }

    /// Take one accepted step, not past `t_bound`.
    pub fn step<F>(&mut self, rhs: &mut F, t_bound: f64) -> Result<(), StepFailure>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let mut rejected = false;
        // Whether the last trial overflowed: a step that cannot be shortened
        // any further after one is a blow-up, not a tolerance not met.
        let mut overflowed = false;
        loop {
            let min_step = 10.0 * f64::EPSILON * self.t.abs().max(1.0);
            let mut h = self.h.min(self.tol.max_step);
            let mut last = false;
            if self.t + h >= t_bound {
                h = t_bound - self.t;
                last = true;
            }
            if h < min_step && !last {
                return Err(match overflowed {
                    true => StepFailure::NonFinite { t: self.t },
                    false => StepFailure::StepTooSmall { t: self.t },
                });
            }
            // Stages 1..12, then f at the new point as stage 12.
            self.k[0] = self.f;
            for s in 1..N_STAGES {
                let yi = self.stage_state(s, h);
                self.k[s] = rhs(self.t + C[s] * h, &yi);
            }
            let y_new = self.stage_state(N_STAGES, h);
            let t_new = if last { t_bound } else { self.t + h };
            let f_new = rhs(t_new, &y_new);
            self.k[N_STAGES] = f_new;
            self.stats.rhs_evals += N_STAGES as u64;
            // A trial too long for the dynamics (a stiff decay, params.v =
            // 4e5, overshoots to infinity on the first step) is rejected like
            // any other, as scipy's solve_ivp does, not the end of the run.
            if y_new.iter().chain(f_new.iter()).any(|v| !v.is_finite()) {
                self.h = h * MIN_FACTOR;
                rejected = true;
                overflowed = true;
                self.stats.rejected += 1;
                continue;
            }
            overflowed = false;
            let err = self.error_norm(h, &y_new);
            if err < 1.0 {
                let factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * err.powf(-1.0 / 8.0)).min(MAX_FACTOR)
                };
                let factor = if rejected { factor.min(1.0) } else { factor };
                self.t_old = self.t;
                self.y_old = self.y;
                self.h_old = t_new - self.t;
                self.t = t_new;
                self.y = y_new;
                self.f = f_new;
                self.h = h * factor;
                self.extra_done = false;
                self.stats.accepted += 1;
                return Ok(());
            }
            self.h = h * (SAFETY * err.powf(-1.0 / 8.0)).max(MIN_FACTOR);
            rejected = true;
            self.stats.rejected += 1;
        }
    }

    #[inline]
    fn stage_state(&self, s: usize, h: f64) -> [f64; N] {
        let mut y = self.y;
        for &(j, a) in A[s] {
            for i in 0..N {
                y[i] += h * a * self.k[j][i];
            }
        }
        y
    }

    fn error_norm(&self, h: f64, y_new: &[f64; N]) -> f64 {
        let (mut e5, mut e3) = (0.0, 0.0);
        for i in 0..self.n_err {
            let mut r5 = 0.0;
            for &(j, w) in &E5 {
                r5 += w * self.k[j][i];
            }
            // E3 = B − corrections; B is row 12 of A.
            let mut r3 = 0.0;
            for &(j, b) in A[N_STAGES] {
                r3 += b * self.k[j][i];
            }
            for &(j, w) in &E3_CORR {
                r3 -= w * self.k[j][i];
            }
            let sc = self.scale(self.y[i], y_new[i]);
            e5 += (r5 / sc).powi(2);
            e3 += (r3 / sc).powi(2);
        }
        if e5 == 0.0 && e3 == 0.0 {
            return 0.0;
        }
        h.abs() * e5 / (((e5 + 0.01 * e3) * self.n_err as f64).sqrt())
    }

    /// The cubic Hermite interpolant of the last step from its end values and
    /// slopes: free, O(h⁴) accurate; good enough to rule events out.
    pub fn hermite(&self) -> Hermite<N> {
        Hermite {
            t0: self.t_old,
            h: self.h_old,
            y0: self.y_old,
            f0: self.k[0],
            y1: self.y,
            f1: self.f,
        }
    }

    /// Dense output of the last accepted step (three extra stages, once).
    pub fn dense<F>(&mut self, rhs: &mut F) -> DenseStep<N>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let h = self.h_old;
        if !self.extra_done {
            for s in 13..16 {
                let mut yi = self.y_old;
                for &(j, a) in A[s] {
                    for i in 0..N {
                        yi[i] += h * a * self.k[j][i];
                    }
                }
                self.k[s] = rhs(self.t_old + C[s] * h, &yi);
            }
            self.stats.rhs_evals += 3;
            self.extra_done = true;
        }
        let mut f = [[0.0; N]; 7];
        let f_old = self.k[0];
        for i in 0..N {
            let dy = self.y[i] - self.y_old[i];
            f[0][i] = dy;
            f[1][i] = h * f_old[i] - dy;
            f[2][i] = 2.0 * dy - h * (self.f[i] + f_old[i]);
            for r in 0..4 {
                let mut acc = 0.0;
                for &s in &D_NONZERO {
                    acc += D[r][s] * self.k[s][i];
                }
                f[3 + r][i] = h * acc;
            }
        }
        DenseStep { t0: self.t_old, h, y0: self.y_old, f }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: Tolerances = Tolerances { rtol: 1e-10, atol: 1e-12, max_step: f64::INFINITY };

    fn integrate<const N: usize>(
        rhs: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        y0: [f64; N],
        t1: f64,
        tol: Tolerances,
    ) -> Dop853<N> {
        let mut s = Dop853::new(rhs, 0.0, y0, tol, N);
        while s.t < t1 {
            s.step(rhs, t1).unwrap();
        }
        s
    }

    #[test]
    fn exponential_decay() {
        let s = integrate(&mut |_t, y: &[f64; 1]| [-y[0]], [1.0], 10.0, TOL);
        assert!((s.y[0] / (-10.0f64).exp() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn harmonic_oscillator_and_dense_output() {
        let mut rhs = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        let mut s = Dop853::new(&mut rhs, 0.0, [1.0, 0.0], TOL, 2);
        let mut worst = 0.0f64;
        while s.t < 50.0 {
            s.step(&mut rhs, 50.0).unwrap();
            let d = s.dense(&mut rhs);
            for j in 0..=10 {
                let t = d.t0 + d.h * j as f64 / 10.0;
                let y = d.eval(t);
                worst = worst.max((y[0] - t.cos()).abs()).max((y[1] + t.sin()).abs());
            }
        }
        assert!((s.y[0] - 50f64.cos()).abs() < 1e-9);
        assert!(worst < 1e-9, "dense output error {worst}");
    }

    /// Global error falls with the tolerance at roughly the method's order.
    #[test]
    fn error_scales_with_tolerance() {
        let mut rhs = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        let mut errs = vec![];
        for rtol in [1e-6, 1e-9, 1e-12] {
            let tol = Tolerances { rtol, atol: rtol * 1e-2, max_step: f64::INFINITY };
            let s = integrate(&mut rhs, [1.0, 0.0], 20.0, tol);
            errs.push((s.y[0] - 20f64.cos()).abs());
        }
        assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
        assert!(errs[2] < 1e-10);
    }

    #[test]
    fn nonfinite_is_reported() {
        let mut rhs = |_t: f64, y: &[f64; 1]| [y[0] * y[0]];
        let mut s = Dop853::new(&mut rhs, 0.0, [1.0], TOL, 1);
        let mut failed = false;
        for _ in 0..100000 {
            if s.step(&mut rhs, 2.0).is_err() {
                failed = true;
                break;
            }
        }
        assert!(failed, "blow-up at t = 1 must fail, reached t = {}", s.t);
        let e = loop {
            if let Err(e) = s.step(&mut rhs, 2.0) {
                break e;
            }
        };
        // At the singularity, by overflow or by the step's floor.
        let t = match e {
            StepFailure::NonFinite { t } | StepFailure::StepTooSmall { t } => t,
        };
        assert!((t - 1.0).abs() < 1e-6, "{e:?}");
    }

    /// A stiff decay whose start hides its rate (v' = −1e6 v − x from v = 0:
    /// the starting step is long), with a right-hand side that is NaN away
    /// from the solution (as the model's overflows): the first trials are not
    /// finite and are rejected, as any failed step is, and the run goes on
    /// (it ended there, as `params.v = 4e5` ended at τ = 0).
    #[test]
    fn an_overflowing_trial_step_is_rejected_not_fatal() {
        let mut rhs = |_t: f64, y: &[f64; 2]| match y[0].abs() < 10.0 && y[1].abs() < 10.0 {
            true => [y[1], -1e6 * y[1] - y[0]],
            false => [f64::NAN; 2],
        };
        let s = integrate(&mut rhs, [1.0, 0.0], 1e-3, TOL);
        assert!(s.stats.rejected >= 1, "{:?}", s.stats);
        // The slow mode: x' ≈ −x/1e6.
        assert!((s.y[0] - (-1e-9f64).exp()).abs() < 1e-9, "{}", s.y[0]);
    }
}
