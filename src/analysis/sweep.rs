//! Parameter sweeps: one Poincaré section per parameter value, in parallel
//! and bit-identical for any thread count (each point is independent and
//! results are kept in index order).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, mpsc};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::poincare::{Section, SectionOutcome, SectionSettings, section_until};
use crate::engine::Engine;
use crate::error::SceneError;
use crate::scene::{Override, Source, compile_source, resolve_with};
use crate::study::StudyError;

/// A second swept key for a regime map (`--param2 --range2 --steps2`).
#[derive(Debug, Clone)]
pub struct Axis {
    /// Dotted scene key, e.g. `params.v`.
    pub param: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// What to sweep.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// The scene the sweep starts from.
    pub source: Source,
    /// `--set` overrides applied before the swept value.
    pub sets: Vec<Override>,
    /// Dotted scene key, e.g. `params.rho`.
    pub param: String,
    /// The swept values, in order.
    pub values: Vec<f64>,
    /// The engine each point runs on.
    pub engine: Engine,
    /// Transient, record and period detection.
    pub settings: SectionSettings,
    /// The second key of a regime map; point `i` is (values[i / n2], second[i % n2]).
    pub second: Option<Axis>,
}

impl SweepSpec {
    /// A one-parameter sweep of `scene`; the scene and the key are checked here.
    pub fn new(
        scene: &str,
        sets: &[String],
        param: &str,
        values: Vec<f64>,
        engine: Engine,
        settings: SectionSettings,
    ) -> Result<SweepSpec, SceneError> {
        let (source, sets) = resolve_with(scene, sets)?;
        let spec = SweepSpec {
            source,
            sets,
            // As --set reads a key: `" params.rho "` is params.rho.
            param: param.trim().to_string(),
            values,
            engine,
            settings,
            second: None,
        };
        // The base scene and the key are checked up front; a value out of
        // range only makes its own row an error.
        compile_source(&spec.source, &spec.sets)?;
        spec.check_first()?;
        Ok(spec)
    }

    /// The same sweep over a (param, param2) grid: a regime map.
    pub fn with_second(mut self, param: &str, values: Vec<f64>) -> Result<SweepSpec, SceneError> {
        self.second = Some(Axis { param: param.trim().to_string(), values });
        self.check_first()?;
        Ok(self)
    }

    /// The key and the first point's values must compile; a value out of
    /// range is an error row, unless the last point's is too (then every
    /// point of the sweep likely fails: refused before any work).
    fn check_first(&self) -> Result<(), SceneError> {
        if self.is_empty() {
            return Ok(());
        }
        let at = |i: usize| {
            let (v, v2) = self.coords(i);
            self.model_at_point(v, v2)
        };
        match at(0) {
            Ok(_) => Ok(()),
            Err(e @ SceneError::Invalid { .. }) => match at(self.len() - 1) {
                Ok(_) => Ok(()),
                Err(SceneError::Invalid { .. }) => Err(e),
                Err(other) => Err(other),
            },
            Err(e) => Err(e),
        }
    }

    /// Before any work: the first or the last point must be an integration
    /// that ends in a bounded time ([`crate::plan::check_cost`]); when both
    /// are not, every point likely is not, and the sweep is refused (one
    /// point that is not becomes an error row).
    pub fn check_cost(&self) -> Result<(), StudyError> {
        if self.is_empty() {
            return Ok(());
        }
        let at = |i: usize| -> Result<(), StudyError> {
            let (v, v2) = self.coords(i);
            // A point that does not compile is an error row of its own.
            let Some(m) = self.point_run(i) else { return Ok(()) };
            crate::plan::check_cost(&m, self.engine).map_err(|e| {
                let mut at = format!("{} = {}", self.param, crate::error::num(v));
                if let (Some(a), Some(v2)) = (&self.second, v2) {
                    at += &format!(", {} = {}", a.param, crate::error::num(v2));
                }
                StudyError::Input(format!("{at} (a point of the sweep): {e}"))
            })
        };
        match at(0) {
            Err(e) if at(self.len() - 1).is_err() => Err(e),
            _ => Ok(()),
        }
    }

    /// The note a sweep of `indices` on `threads` (0: all cores) prints
    /// before it starts (the CLI on stderr, Python as a `CostWarning`), if it
    /// is estimated to take longer than `plan::WARN_SECONDS`: shared by as
    /// many workers as run at once (no more than the cores, nor the points).
    /// With `--transient auto` every point is counted at the cap, so it says
    /// "at most" (a 100 × 100 map of paper-fig3 was estimated at 3 min and
    /// took 7 s).
    pub fn estimate_note(&self, indices: &[usize], threads: usize) -> Option<String> {
        let cores = rayon::current_num_threads();
        let threads = if threads == 0 { cores } else { threads.min(cores) };
        let threads = threads.min(indices.len()).max(1);
        let seconds = self.estimate_seconds(indices, threads)?;
        let what = format!("{} points on {threads} threads", indices.len());
        if !self.settings.auto_transient {
            return crate::plan::study_note(seconds, &what);
        }
        (seconds > crate::plan::WARN_SECONDS).then(|| {
            format!(
                "note: at most about {} of solving ({what}; every point's transient counted at \
                 the auto cap of {} periods: most stop far sooner)",
                crate::plan::duration_text(seconds),
                self.settings.transient_periods
            )
        })
    }

    /// Estimated seconds of solving the points `indices` of this sweep on
    /// `threads` cores (`--transient auto` counted at its cap, so at most
    /// that). Each point's own cost, summed, since it changes over a range
    /// (a period grows as 1/ω: a sweep of ω down to 1e-6 was estimated at
    /// its first point's cost, seconds for hours). Beyond [`ESTIMATE_POINTS`]
    /// points (~10 µs each), the mean of that many stands for the rest:
    /// spread evenly over `indices` for a 1-D sweep, and over both axes of
    /// a map (a stride through its rows would see some columns only). A
    /// point refused as too long costs nothing (an error row at once), one
    /// that does not compile is left out. `None` if no point compiles.
    pub fn estimate_seconds(&self, indices: &[usize], threads: usize) -> Option<f64> {
        let n = indices.len();
        let spread = |k: usize, len: usize| {
            (0..k).map(move |j| if k > 1 { j * (len - 1) / (k - 1) } else { 0 })
        };
        let sample: Vec<usize> = match &self.second {
            Some(axis) if n > ESTIMATE_POINTS => {
                // The rows `indices` spans (a shard is a run of rows; a
                // resume's subset is costed as its span).
                let n2 = axis.values.len().max(1);
                let lo = indices.iter().min().map_or(0, |i| i / n2);
                let rows = indices.iter().max().map_or(0, |i| i / n2) - lo + 1;
                let k1 = rows.min(ESTIMATE_POINTS.isqrt());
                let k2 = n2.min(ESTIMATE_POINTS / k1.max(1));
                spread(k1, rows)
                    .flat_map(|i| spread(k2, n2).map(move |j| (lo + i) * n2 + j))
                    .collect()
            }
            _ => spread(n.min(ESTIMATE_POINTS), n).map(|j| indices[j]).collect(),
        };
        let costs: Vec<f64> = sample
            .into_iter()
            .filter_map(|i| self.point_run(i))
            .map(|m| match crate::plan::check_cost(&m, self.engine) {
                Ok(()) => crate::plan::study_seconds(&m, self.engine, 1, 1),
                Err(_) => 0.0,
            })
            .collect();
        if costs.is_empty() {
            return None;
        }
        let mean = costs.iter().sum::<f64>() / costs.len() as f64;
        Some(mean * n as f64 / threads.max(1) as f64)
    }

    /// The run point `i` integrates (None if its values do not compile or
    /// the input has no period).
    fn point_run(&self, i: usize) -> Option<crate::model::Model> {
        let (v, v2) = self.coords(i);
        super::poincare::section_run(&self.model_at_point(v, v2).ok()?, &self.settings)
    }

    /// Number of points (values × values2 for a map).
    pub fn len(&self) -> usize {
        self.values.len() * self.second.as_ref().map_or(1, |a| a.values.len())
    }

    /// True when there is nothing to compute.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter value(s) of linear point index `i` (< `len()`).
    pub fn coords(&self, i: usize) -> (f64, Option<f64>) {
        match &self.second {
            None => (self.values[i], None),
            Some(a) => {
                let n2 = a.values.len().max(1);
                (self.values[i / n2], Some(a.values[i % n2]))
            }
        }
    }

    /// The model at one value of the (first) parameter.
    pub fn model_at(&self, value: f64) -> Result<crate::model::Model, SceneError> {
        self.model_at_point(value, None)
    }

    /// The model at a value of the first parameter and, for a map, the second.
    pub fn model_at_point(
        &self,
        value: f64,
        value2: Option<f64>,
    ) -> Result<crate::model::Model, SceneError> {
        let mut values = vec![(self.param.as_str(), value)];
        if let (Some(a), Some(v2)) = (&self.second, value2) {
            values.push((a.param.as_str(), v2));
        }
        crate::scene::load::compile_with_values(
            &self.source,
            &self.sets,
            &values,
            "a point of the sweep",
        )
    }

    /// The section at one parameter value; invalid values become an error outcome.
    pub fn eval(&self, value: f64) -> Section {
        self.eval_point(value, None)
    }

    /// The section at one grid point; invalid values become an error outcome.
    pub fn eval_point(&self, value: f64, value2: Option<f64>) -> Section {
        self.eval_point_until(value, value2, &AtomicBool::new(false))
    }

    /// [`SweepSpec::eval_point`], stopped once `cancel` is set: the result
    /// is then not the point's, and is not to be kept.
    pub fn eval_point_until(
        &self,
        value: f64,
        value2: Option<f64>,
        cancel: &AtomicBool,
    ) -> Section {
        match self.model_at_point(value, value2) {
            Ok(m) => section_until(&m, self.engine, &self.settings, cancel),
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

/// A swept key's section must change what a point computes
/// ([`crate::scene::check_swept_key`], which a scene's `[sweep] param`
/// passes at load too).
pub fn check_param(key: &str) -> Result<(), String> {
    crate::scene::check_swept_key(key)
}

/// Why [`linspace`]`(a, b, n)` will not do, when it repeats a value: the
/// ends equal, or fewer doubles between them than points (`1:1.0000000000000002`
/// in 1000 steps held 2 values), or drops one (one point of two different
/// ends); None when all differ. A sweep or a basins
/// grid refuses such a range: it would compute points again. `count` is how
/// the front end names the number of points (`--steps`, `steps=`, `N =`).
pub fn repeated_values(a: f64, b: f64, n: usize, count: &str) -> Option<String> {
    // One point is the first end alone: a second end was ignored, while the
    // manifest kept the range.
    if n == 1 && a != b {
        return Some(format!(
            "one point is the first end alone, and the second would be ignored; give equal ends \
             for one point, or {count} 2 or more"
        ));
    }
    let v = linspace(a, b, n);
    if v.windows(2).all(|w| w[0] != w[1]) {
        return None;
    }
    if a == b {
        return Some(format!(
            "the ends are equal, so every point is the same; give two different ends, or {count} 1"
        ));
    }
    let mut distinct = v;
    distinct.dedup();
    let k = distinct.len();
    Some(format!(
        "only {k} different numbers lie on that range, so points repeat; give a wider range, or {count} {k}"
    ))
}

/// One computed point of a sweep or map.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Linear point index (row-major over (value, value2) for a map).
    pub index: usize,
    /// The first parameter's value.
    pub value: f64,
    /// The second parameter's value (maps only).
    pub value2: Option<f64>,
    /// The steady state there.
    pub section: Section,
}

/// Most points whose cost [`SweepSpec::estimate_seconds`] computes.
pub const ESTIMATE_POINTS: usize = 2000;

/// Most worker threads `run_indices` accepts.
pub const MAX_THREADS: usize = 1024;
/// Most values per swept axis (`--steps`, `--steps2`).
pub const MAX_STEPS: usize = crate::scene::load::MAX_SWEEP_STEPS;
/// Most points of a regime map (`--steps` × `--steps2`).
pub const MAX_MAP_POINTS: usize = 10_000_000;
/// Most transient periods (`--transient N` or `auto:N`).
pub const MAX_TRANSIENT: usize = 1_000_000;
/// Most recorded periods (`--record`).
pub const MAX_RECORD: usize = 100_000;
/// Largest magnitude of a swept, continued or gridded value: the scene's own
/// bound, far beyond any physical parameter or state, and small enough that
/// differences of two values and the plots' axes stay finite (at 1e308 a
/// map's heat-map axis never finished its tick marks).
pub const MAX_ABS_VALUE: f64 = crate::scene::load::MAX_MAGNITUDE;

/// Whether `v` is a value a range, grid or `--from`/`--to` may take: the
/// scene's own bounds on every number (finite, within [`MAX_ABS_VALUE`],
/// not below 1e-300 in size unless 0); [`BOUNDED`] says so in a message.
pub fn bounded(v: f64) -> bool {
    let a = v.abs();
    a <= MAX_ABS_VALUE && (a == 0.0 || a >= crate::scene::load::MIN_MAGNITUDE)
}

/// What [`bounded`] asks for, for messages.
pub const BOUNDED: &str = "within ±1e12 (finite) and, unless 0, at least 1e-300 in size";

/// Whether a period tolerance is valid: a number in [1e-300, 1] (as every
/// number of a scene: a subnormal one carries a few bits).
pub fn valid_period_tol(x: f64) -> bool {
    (crate::scene::load::MIN_MAGNITUDE..=1.0).contains(&x)
}

/// The linear point indices of shard `i` of `n` over `points` points (the
/// same split as `--shard I/N`); `None` unless 0 ≤ i < n ≤ max(points, 1).
pub fn shard_range(i: usize, n: usize, points: usize) -> Option<std::ops::Range<usize>> {
    if n == 0 || i >= n || n > points.max(1) {
        return None;
    }
    // n ≤ points ≤ MAX_MAP_POINTS: the products cannot overflow.
    let (i, n, p) = (i as u128, n as u128, points as u128);
    Some((i * p / n) as usize..((i + 1) * p / n) as usize)
}

/// Evaluate the points with these indices on `threads` threads (0 = all
/// cores). Points not started when `cancel` is set are left out. Kept for
/// callers that cannot fail: a thread pool that cannot be built falls back
/// to rayon's global pool.
pub fn run(
    spec: &SweepSpec,
    indices: std::ops::Range<usize>,
    threads: usize,
    cancel: &AtomicBool,
    on_done: &(dyn Fn() + Sync),
) -> Vec<SweepPoint> {
    let idx: Vec<usize> = indices.collect();
    match run_indices(spec, &idx, threads, cancel, on_done) {
        Ok(p) => p,
        Err(_) => eval_all(spec, &idx, cancel, on_done),
    }
}

/// Point `i` of `spec`, or `None` when `cancel` was set before it started
/// or while it ran: a point the signal cut short is left out, as one not
/// started (`--resume` computes it).
fn computed(spec: &SweepSpec, i: usize, cancel: &AtomicBool) -> Option<SweepPoint> {
    if cancel.load(Ordering::Relaxed) {
        return None;
    }
    let (value, value2) = spec.coords(i);
    let section = spec.eval_point_until(value, value2, cancel);
    (!cancel.load(Ordering::Relaxed)).then_some(SweepPoint { index: i, value, value2, section })
}

/// Every point on the current (rayon's global) pool, in index order.
fn eval_all(
    spec: &SweepSpec,
    indices: &[usize],
    cancel: &AtomicBool,
    on_done: &(dyn Fn() + Sync),
) -> Vec<SweepPoint> {
    indices
        .par_iter()
        .filter_map(|&i| {
            let point = computed(spec, i, cancel);
            if point.is_some() {
                on_done();
            }
            point
        })
        .collect()
}

/// Evaluate the points with these indices (each `< spec.len()`) on `threads`
/// threads (0 = all cores, at most [`MAX_THREADS`]), in index order.
pub fn run_indices(
    spec: &SweepSpec,
    indices: &[usize],
    threads: usize,
    cancel: &AtomicBool,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepPoint>, StudyError> {
    let mut points = Vec::with_capacity(indices.len());
    run_ordered(spec, indices, threads, cancel, on_done, &mut |p| {
        points.push(p);
        Ok(())
    })?;
    Ok(points)
}

/// Bytes of section points a sweep lets wait for their turn in
/// [`run_ordered`] (within the bounds of [`reorder_window`]).
const REORDER_BYTES: usize = 32 << 20;

/// How many points past the oldest unfinished one the workers may start:
/// enough to keep every thread busy past a slow point, few enough that the
/// points waiting for their turn stay small (64 per thread at the default
/// record of 50 periods, down to 2 per thread at the longest records).
fn reorder_window(spec: &SweepSpec, threads: usize) -> usize {
    let per_point =
        (spec.settings.record_periods + 1) * std::mem::size_of::<super::poincare::SectionPoint>();
    (REORDER_BYTES / per_point.max(1)).clamp(2 * threads, 64 * threads)
}

/// Evaluate the points with these indices (each `< spec.len()`) on `threads`
/// threads (0 = all cores, at most [`MAX_THREADS`]) and hand each to `sink`
/// on the calling thread in the order of `indices`, as soon as it and all
/// before it are done: a writer streams them while the rest are computed.
/// Workers take the indices in order and start at most a window of points
/// ahead of the oldest unfinished one, so few points wait. Points not
/// started when `cancel` is set are left out; after `sink` fails no point is
/// started and its error is returned.
pub fn run_ordered(
    spec: &SweepSpec,
    indices: &[usize],
    threads: usize,
    cancel: &AtomicBool,
    on_done: &(dyn Fn() + Sync),
    sink: &mut dyn FnMut(SweepPoint) -> Result<(), StudyError>,
) -> Result<(), StudyError> {
    if threads > MAX_THREADS {
        return Err(StudyError::Input(format!(
            "--threads {threads}: at most {MAX_THREADS} (0 = all cores)"
        )));
    }
    if let Some(&i) = indices.iter().find(|&&i| i >= spec.len()) {
        return Err(StudyError::Input(format!("point {i} is outside the sweep's {}", spec.len())));
    }
    // No more workers than points (1024 threads for 3 points took 2 s to
    // start); the results do not depend on the count.
    let wanted = if threads == 0 { rayon::current_num_threads() } else { threads };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(wanted.min(indices.len().max(1)))
        .build()
        .map_err(|e| StudyError::Numerics(format!("cannot start {threads} worker threads: {e}")))?;
    let workers = pool.current_num_threads();
    let order = Order {
        next: AtomicUsize::new(0),
        written: Mutex::new(0),
        turn: Condvar::new(),
        stop: AtomicBool::new(false),
        window: reorder_window(spec, workers),
    };
    let (tx, rx) = mpsc::channel::<(usize, Option<SweepPoint>)>();
    pool.in_place_scope(|s| {
        for _ in 0..workers {
            let tx = tx.clone();
            let order = &order;
            s.spawn(move |_| {
                let _stop_on_panic = StopOnPanic(order);
                loop {
                    if cancel.load(Ordering::Relaxed) || order.stopped() {
                        return;
                    }
                    let pos = order.next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = indices.get(pos) else { return };
                    order.wait_turn(pos);
                    // Every position taken is reported, computed or not, so
                    // that the writer never waits for one that will not come.
                    let point = if order.stopped() { None } else { computed(spec, i, cancel) };
                    if point.is_some() {
                        on_done();
                    }
                    if tx.send((pos, point)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        order.write_in_order(rx, sink)
    })
}

/// What the workers of [`run_ordered`] share with its writer.
struct Order {
    /// The next position of `indices` to take.
    next: AtomicUsize,
    /// Positions handed to the sink (or skipped) so far.
    written: Mutex<usize>,
    /// Signalled when `written` grows or `stop` is set.
    turn: Condvar,
    /// The sink failed or a worker panicked: start nothing more.
    stop: AtomicBool,
    /// Positions a worker may be ahead of `written`.
    window: usize,
}

impl Order {
    fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    fn halt(&self) {
        self.stop.store(true, Ordering::Relaxed);
        let _guard = self.written.lock();
        self.turn.notify_all();
    }

    /// Block until position `pos` is within the window (or the run stops).
    fn wait_turn(&self, pos: usize) {
        let mut w = self.written.lock().unwrap_or_else(|e| e.into_inner());
        while pos >= *w + self.window && !self.stopped() {
            w = self.turn.wait(w).unwrap_or_else(|e| e.into_inner());
        }
    }

    /// Hand the points to `sink` by position as they come (a point done
    /// early waits in `early`), then what is left once the workers end.
    fn write_in_order(
        &self,
        rx: mpsc::Receiver<(usize, Option<SweepPoint>)>,
        sink: &mut dyn FnMut(SweepPoint) -> Result<(), StudyError>,
    ) -> Result<(), StudyError> {
        // A sink that panics stops the workers too: none waits for a turn
        // that would never come (the scope then raises the panic).
        let _stop_on_panic = StopOnPanic(self);
        let mut early: BTreeMap<usize, Option<SweepPoint>> = BTreeMap::new();
        let mut expected = 0;
        let mut result = Ok(());
        for (pos, point) in rx {
            if result.is_err() {
                continue;
            }
            early.insert(pos, point);
            while let Some(point) = early.remove(&expected) {
                expected += 1;
                if let Some(p) = point
                    && let Err(e) = sink(p)
                {
                    result = Err(e);
                    self.halt();
                    break;
                }
            }
            *self.written.lock().unwrap_or_else(|e| e.into_inner()) = expected;
            self.turn.notify_all();
        }
        // Only a panicking worker leaves a gap: its panic is raised by the
        // scope after this returns.
        if result.is_ok() && !self.stopped() {
            for p in early.into_values().flatten() {
                sink(p)?;
            }
        }
        result
    }
}

/// Stops the run when a worker (or the writer) unwinds, so that no other
/// worker waits for the position it held.
struct StopOnPanic<'a>(&'a Order);

impl Drop for StopOnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.halt();
        }
    }
}

/// The columns of `sweep.csv`; a map adds [`SWEEP_MAP_COLUMNS`] after them.
pub const SWEEP_COLUMNS: [&str; 12] = [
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
    "transient_periods",
];

/// Extra `sweep.csv` columns of a regime map.
pub const SWEEP_MAP_COLUMNS: [&str; 2] = ["param2", "value2"];

/// The columns of `map.csv`.
pub const MAP_COLUMNS: [&str; 8] = [
    "value",
    "value2",
    "period",
    "avg_velocity_m_s",
    "stick_fraction",
    "stick_phases_per_period",
    "min_normal_force_n",
    "outcome",
];

/// The message column of a point: empty when ok.
pub fn outcome_message(o: &SectionOutcome) -> String {
    match o {
        SectionOutcome::Ok => String::new(),
        SectionOutcome::Liftoff(t) => {
            format!("lift-off at t = {} s", crate::trace::csv::number(*t))
        }
        SectionOutcome::Error(m) => m.clone(),
    }
}

fn period_text(p: Option<usize>) -> String {
    p.map_or("none".to_string(), |k| k.to_string())
}

/// The steady state's cells that `sweep.csv` and `map.csv` share, in their
/// column order: period, avg_velocity_m_s, stick_fraction,
/// stick_phases_per_period, min_normal_force_n.
fn steady_cells(s: &Section) -> [String; 5] {
    [
        period_text(s.period),
        crate::trace::csv::number(s.avg_velocity_m_s),
        crate::trace::csv::number(s.stick_fraction),
        crate::trace::csv::number(s.stick_phases_per_period),
        crate::trace::csv::number(s.min_normal_force_n),
    ]
}

/// `sweep.csv`'s header: [`SWEEP_COLUMNS`], and [`SWEEP_MAP_COLUMNS`] for a
/// map (`param2` given).
pub fn sweep_header(param2: Option<&str>) -> Vec<&'static str> {
    let mut header: Vec<&str> = SWEEP_COLUMNS.to_vec();
    if param2.is_some() {
        header.extend(SWEEP_MAP_COLUMNS);
    }
    header
}

/// One point's `sweep.csv` row (its section points counted, not written).
pub fn sweep_row(p: &SweepPoint, param: &str, param2: Option<&str>) -> Vec<String> {
    let s = &p.section;
    let mut rec = vec![
        p.index.to_string(),
        param.to_string(),
        crate::trace::csv::number(p.value),
        s.outcome.label().to_string(),
    ];
    rec.extend(steady_cells(s));
    rec.extend([
        s.points.len().to_string(),
        outcome_message(&s.outcome),
        s.transient_periods.to_string(),
    ]);
    if let Some(q) = param2 {
        rec.push(q.to_string());
        rec.push(p.value2.map_or(String::new(), crate::trace::csv::number));
    }
    rec
}

/// One point's `map.csv` row, columns [`MAP_COLUMNS`].
pub fn map_row(p: &SweepPoint) -> Vec<String> {
    let s = &p.section;
    let mut rec = vec![
        crate::trace::csv::number(p.value),
        p.value2.map_or(String::new(), crate::trace::csv::number),
    ];
    rec.extend(steady_cells(s));
    rec.push(s.outcome.label().to_string());
    rec
}

/// `poincare.csv`'s header; `map`: the points carry a `value2` (last column).
pub fn poincare_header(map: bool) -> Vec<&'static str> {
    let mut header =
        vec!["index", "value", "k", "t_s", "theta_rad", "theta_dot_rad_s", "x_m", "x_dot_m_s"];
    if map {
        header.push("value2");
    }
    header
}

/// One point's `poincare.csv` rows, one per section point.
pub fn poincare_rows(p: &SweepPoint, map: bool) -> impl Iterator<Item = Vec<String>> + '_ {
    p.section.points.iter().map(move |q| {
        let mut rec = vec![
            p.index.to_string(),
            crate::trace::csv::number(p.value),
            q.k.to_string(),
            crate::trace::csv::number(q.t_s),
            crate::trace::csv::number(q.theta_rad),
            crate::trace::csv::number(q.theta_dot_rad_s),
            crate::trace::csv::number(q.x_m),
            crate::trace::csv::number(q.x_dot_m_s),
        ];
        if map {
            rec.push(p.value2.map_or(String::new(), crate::trace::csv::number));
        }
        rec
    })
}

/// `sweep.csv`: one row per value.
pub fn sweep_csv(points: &[SweepPoint], param: &str) -> Result<Vec<u8>, csv::Error> {
    sweep_csv_with(points, param, None)
}

/// `sweep.csv` of a sweep (`param2` None) or a map (the point's `value2`
/// in the last column).
pub fn sweep_csv_with(
    points: &[SweepPoint],
    param: &str,
    param2: Option<&str>,
) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(sweep_header(param2))?;
    for p in points {
        w.write_record(sweep_row(p, param, param2))?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `map.csv`: one row per grid point, columns [`MAP_COLUMNS`].
pub fn map_csv(points: &[SweepPoint]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(MAP_COLUMNS)?;
    for p in points {
        w.write_record(map_row(p))?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `poincare.csv`: one row per section point (a map adds `value2` last).
pub fn poincare_csv(points: &[SweepPoint]) -> Result<Vec<u8>, csv::Error> {
    let map = points.iter().any(|p| p.value2.is_some());
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(poincare_header(map))?;
    for p in points {
        for rec in poincare_rows(p, map) {
            w.write_record(rec)?;
        }
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// What produced a sweep directory (`manifest.json`): shards of one sweep
/// agree on everything but `shard`, `points`, `done` and `complete`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The capsim version that wrote it.
    pub capsim_version: String,
    /// The scene's name.
    pub scene: String,
    /// FNV-1a 64 of the resolved base model (scene + `--set`), hex.
    pub params_hash: String,
    /// The swept key.
    pub param: String,
    /// FROM, TO.
    pub range: [f64; 2],
    /// Number of values.
    pub steps: usize,
    /// The second key of a map.
    pub param2: Option<String>,
    /// FROM2, TO2 of a map.
    pub range2: Option<[f64; 2]>,
    /// Number of second values of a map.
    pub steps2: Option<usize>,
    /// `ode` or `rapier`.
    pub engine: String,
    /// Transient periods, or `auto:CAP`.
    pub transient: String,
    /// Recorded periods.
    pub record: usize,
    /// Period tolerance.
    pub period_tol: f64,
    /// Shard I of N (0 of 1 when unsharded).
    pub shard: [usize; 2],
    /// This shard's linear point indices, FROM..TO (TO excluded).
    pub points: [usize; 2],
    /// Points finished.
    pub done: usize,
    /// True when every point of the shard is finished.
    pub complete: bool,
}

impl Manifest {
    /// The first field that holds what no sweep writes (the file was
    /// edited by hand), with what a sweep writes there; `None` if every
    /// field could be a sweep's. The counts (`steps`, `steps2`) and the
    /// shard's place are checked where the manifest is read and merged.
    pub fn invalid(&self) -> Option<String> {
        let bad = |key: &str, value: String, valid: &str| {
            Some(format!("`{key}` = {value}, which no sweep writes ({valid})"))
        };
        if self.engine != "ode" && self.engine != "rapier" {
            return bad("engine", format!("{:?}", self.engine), "ode or rapier");
        }
        let transient = match self.transient.strip_prefix("auto:") {
            Some(cap) => cap.parse::<usize>().ok().filter(|c| (1..=MAX_TRANSIENT).contains(c)),
            None => self.transient.parse::<usize>().ok().filter(|t| *t <= MAX_TRANSIENT),
        };
        if transient.is_none() || (self.transient.starts_with("auto:") && self.engine != "ode") {
            let valid = format!("0 to {MAX_TRANSIENT}, or auto:CAP with the ode engine");
            return bad("transient", format!("{:?}", self.transient), &valid);
        }
        if !(1..=MAX_RECORD).contains(&self.record) {
            return bad("record", self.record.to_string(), &format!("1 to {MAX_RECORD}"));
        }
        if !valid_period_tol(self.period_tol) {
            return bad("period_tol", self.period_tol.to_string(), "1e-300 to 1");
        }
        for (key, range) in [("range", Some(self.range)), ("range2", self.range2)] {
            if let Some(r) = range.filter(|r| !(bounded(r[0]) && bounded(r[1]))) {
                return bad(key, format!("{r:?}"), BOUNDED);
            }
        }
        for (key, p) in [("param", Some(&self.param)), ("param2", self.param2.as_ref())] {
            if let Some(p) = p
                && let Err(why) = crate::scene::load::check_swept_key(p)
            {
                return bad(key, format!("{p:?}"), &why);
            }
        }
        let map = [self.param2.is_some(), self.range2.is_some(), self.steps2.is_some()];
        if map.iter().any(|&m| m != map[0]) {
            return Some(
                "`param2`, `range2` and `steps2` are not all given or all absent, as a sweep writes them"
                    .into(),
            );
        }
        if self.param2.as_ref() == Some(&self.param) {
            return bad("param2", format!("{:?}", self.param), "another key than `param`");
        }
        // (A shard or points no sweep writes is named where shards are
        // merged, with what it should be.)
        let placed = self.shard[0] < self.shard[1] && self.points[0] <= self.points[1];
        let size = self.points[1].saturating_sub(self.points[0]);
        if placed && (self.done > size || self.complete != (self.done == size)) {
            return Some(format!(
                "`done` = {} and `complete` = {} of a shard of {size} points (complete is done = {size})",
                self.done, self.complete
            ));
        }
        None
    }

    /// The first field in which two manifests describe different sweeps
    /// (shard index, points and progress aside), as `field: a vs b`.
    pub fn mismatch(&self, other: &Manifest, same_shard: bool) -> Option<String> {
        let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
            (serde_json::to_value(self), serde_json::to_value(other))
        else {
            return Some("manifests cannot be compared".into());
        };
        // In the order a user would look for the cause.
        let keys = [
            "scene",
            "param",
            "param2",
            "params_hash",
            "range",
            "steps",
            "range2",
            "steps2",
            "engine",
            "transient",
            "record",
            "period_tol",
            "capsim_version",
        ];
        for k in keys {
            let (va, vb) = (a.get(k), b.get(k));
            if va != vb {
                let show =
                    |v: Option<&serde_json::Value>| v.map_or("none".into(), |v| v.to_string());
                return Some(format!("{k}: {} vs {}", show(va), show(vb)));
            }
        }
        if same_shard && self.shard != other.shard {
            return Some(format!(
                "shard: {}/{} vs {}/{}",
                self.shard[0], self.shard[1], other.shard[0], other.shard[1]
            ));
        }
        if self.shard[1] != other.shard[1] {
            return Some(format!("shard count: {} vs {}", self.shard[1], other.shard[1]));
        }
        None
    }
}

/// FNV-1a, 64 bits: a stable fingerprint across runs, machines and Rust
/// versions (std's hasher promises none of that; a cryptographic hash is not
/// needed to tell sweeps apart).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x100_0000_01b3))
}

/// The fingerprint of the resolved base model of `spec`.
pub fn params_hash(spec: &SweepSpec) -> Result<String, SceneError> {
    let m = compile_source(&spec.source, &spec.sets)?;
    Ok(format!("{:016x}", fnv1a64(format!("{m:?}").as_bytes())))
}
