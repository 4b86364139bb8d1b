//! `capsim._capsim`: the native half of the Python package. Each function
//! takes plain values (scene name or path, `--set` strings), calls the
//! library with the GIL released, and hands back JSON text (parsed by the
//! Python half, so the content is byte for byte what the CLI writes to
//! summary.json / metrics.json) and NumPy arrays (the trace's columns).
//!
//! Errors become `capsim.SceneError` / `capsim.SimulationError` with the
//! CLI's message (what it prints after `error: `).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use std::mem::{align_of, offset_of, size_of};

use numpy::ndarray::{ArrayView1, ShapeBuilder};
use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyList, PyTuple, PyType};

use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{self, SweepPoint, SweepSpec, linspace};
use capsim::engine::Engine;
use capsim::error::{SceneError as LibSceneError, SimError};
use capsim::model::Model;
use capsim::study::StudyError;
use capsim::trace::{Sample, Summary, Trace, TraceObserver};
use capsim::validate;

/// See python/Cargo.toml: freed trace memory stays mapped between calls.
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;

create_exception!(capsim, CapsimError, PyException, "Base class of capsim's errors.");
create_exception!(
    capsim,
    SceneError,
    CapsimError,
    "A scene, `set=` override or case that does not load (the CLI's exit 2). \
     Attributes: file, line, column, key, arg (None when not known)."
);
create_exception!(
    capsim,
    SimulationError,
    CapsimError,
    "An engine or study failed (the CLI's exit 1). Attributes: engine, scene, tau."
);

create_exception!(
    capsim,
    CostWarning,
    pyo3::exceptions::PyUserWarning,
    "A long computation is starting: its estimate, as the CLI prints it before the work \
     (`note: about 24 min of solving ...`)."
);

/// Warn, as the CLI notes on stderr, that a long computation starts
/// (attributed to the caller of capsim's function: stacklevel 2).
fn cost_warning(py: Python<'_>, note: Option<String>) -> PyResult<()> {
    let Some(note) = note else { return Ok(()) };
    let text = note.strip_prefix("note: ").unwrap_or(&note).replace('\0', " ");
    let text = std::ffi::CString::new(text).unwrap_or_default();
    PyErr::warn(py, py.get_type::<CostWarning>().as_any(), &text, 2)
}

/// `capsim.InputError`: an argument refused before any work (the CLI's exit
/// 2 for a bad flag). A `CapsimError` and a `ValueError` both, so either
/// `except` catches it; made at import (two bases: not `create_exception!`).
static INPUT_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn input_error(py: Python<'_>, msg: String) -> PyErr {
    match INPUT_ERROR.get(py) {
        Some(t) => PyErr::from_type(t.bind(py).clone(), msg),
        None => PyValueError::new_err(msg),
    }
}

/// `v` as a message shows it: its `repr`, cut at 40 characters.
fn shown(v: &Bound<'_, PyAny>) -> String {
    let r = v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    if r.chars().count() > 40 {
        format!("{}…", r.chars().take(40).collect::<String>())
    } else {
        r
    }
}

/// A bool, Python's or NumPy's: `np.True_` is no `bool` to Python, and it
/// converts to 1.0 through `__float__`, so it passed as a number.
fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    if v.is_instance_of::<PyBool>() {
        return true;
    }
    let t = v.get_type();
    let attr = |a: &str| t.getattr(a).ok().and_then(|m| m.extract::<String>().ok());
    if attr("__module__").as_deref() != Some("numpy") {
        return false;
    }
    match attr("__name__").as_deref() {
        Some("bool_" | "bool") => true,
        // A 0-d array of bools converts through `__float__` too (to 1.0).
        Some("ndarray") => v
            .getattr("dtype")
            .and_then(|d| d.getattr("kind"))
            .and_then(|k| k.extract::<String>())
            .is_ok_and(|k| k == "b"),
        _ => false,
    }
}

/// The whole-number argument `name` (an int, not a bool or a float) in
/// `min..=max`.
fn whole(
    py: Python<'_>,
    name: &str,
    v: &Bound<'_, PyAny>,
    min: usize,
    max: usize,
) -> PyResult<usize> {
    let n = if is_bool(v) { None } else { v.extract::<i128>().ok() };
    match n {
        Some(n) if (min as i128..=max as i128).contains(&n) => Ok(n as usize),
        _ => Err(input_error(
            py,
            format!("{name} = {}: must be a whole number from {min} to {max}", shown(v)),
        )),
    }
}

/// The number argument `name` (an int or a float, not a bool), finite and
/// within ±1e12 (the scene's bound on every number).
fn number(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    let x = if is_bool(v) { None } else { v.extract::<f64>().ok() };
    match x {
        Some(x) if sweep::bounded(x) => Ok(x),
        _ => Err(input_error(
            py,
            format!("{name} = {}: must be a number {}", shown(v), sweep::BOUNDED),
        )),
    }
}

/// A pair `(a, b)` of numbers given as `name` (a tuple or list of two).
fn pair(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    match items(v).as_deref() {
        Some([a, b]) => Ok((number(py, name, a)?, number(py, name, b)?)),
        _ => Err(input_error(
            py,
            format!("{name} = {}: must be a pair (FROM, TO) of numbers", shown(v)),
        )),
    }
}

/// The items of a sequence given for a pair: not of text or bytes, which
/// are sequences too (`range=b"01"` swept ρ over 48 and 49, its bytes).
fn items<'py>(v: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
    use pyo3::types::{PyByteArray, PyBytes, PyMemoryView, PyString};
    let text_or_bytes = v.is_instance_of::<PyString>()
        || v.is_instance_of::<PyBytes>()
        || v.is_instance_of::<PyByteArray>()
        || v.is_instance_of::<PyMemoryView>();
    if text_or_bytes { None } else { v.extract().ok() }
}

/// How often a sweep looks for Ctrl-C (Python's signal handlers), seconds.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

fn set_attrs(py: Python<'_>, err: &PyErr, attrs: &[(&str, Option<Py<PyAny>>)]) -> PyResult<()> {
    let v = err.value(py);
    for (k, val) in attrs {
        match val {
            Some(x) => v.setattr(*k, x)?,
            None => v.setattr(*k, py.None())?,
        }
    }
    Ok(())
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Option<Py<PyAny>> {
    v.into_py_any(py).ok()
}

/// `file:line:column` → its parts (None if `at` is not of that form).
fn split_location(at: &str) -> Option<(&str, usize, usize)> {
    let (rest, col) = at.rsplit_once(':')?;
    let (file, line) = rest.rsplit_once(':')?;
    Some((file, line.parse().ok()?, col.parse().ok()?))
}

/// A library scene error as `capsim.SceneError`, located where the library knows.
fn scene_error(py: Python<'_>, e: &LibSceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let (mut file, mut line, mut column, mut key, mut arg) = (None, None, None, None, None);
    match e {
        LibSceneError::Unknown { .. } => {}
        LibSceneError::Io { path, .. } => file = Some(path.display().to_string()),
        LibSceneError::Syntax { origin, line: l, column: c, .. } => {
            (file, line, column) = (Some(origin.clone()), Some(*l), Some(*c));
        }
        LibSceneError::Invalid { at, key: k, .. } => {
            key = Some(k.clone());
            if let Some(a) = at.strip_prefix("--set ") {
                arg = Some(a.to_string());
            } else if let Some((f, l, c)) = split_location(at) {
                (file, line, column) = (Some(f.to_string()), Some(l), Some(c));
            } else if std::path::Path::new(at).is_file() {
                // Else `at` names a study's own value ("params.rho = -1 (a
                // point of the sweep)"), not a file.
                file = Some(at.clone());
            }
        }
        LibSceneError::Override { arg: a, .. } => {
            arg = Some(a.clone());
            key = a.split_once('=').map(|(k, _)| k.trim().to_string());
        }
    }
    let attrs = [
        ("file", file.and_then(|v| obj(py, v))),
        ("line", line.and_then(|v| obj(py, v))),
        ("column", column.and_then(|v| obj(py, v))),
        ("key", key.and_then(|v| obj(py, v))),
        ("arg", arg.and_then(|v| obj(py, v))),
    ];
    match set_attrs(py, &err, &attrs) {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn sim_tau(e: &SimError) -> Option<f64> {
    match e {
        SimError::StepTooSmall { tau }
        | SimError::NonFinite { tau, .. }
        | SimError::Chattering { tau }
        | SimError::Painleve { tau, .. }
        | SimError::Interrupted { tau } => Some(*tau),
        SimError::Rigid(_) => None,
    }
}

/// An engine failure as `capsim.SimulationError`, worded as the CLI's.
fn sim_error(py: Python<'_>, engine: Engine, scene: &str, e: &SimError) -> PyErr {
    let msg = format!("{} engine on scene `{scene}`: {e}", engine.name());
    let err = SimulationError::new_err(msg);
    let attrs = [
        ("engine", obj(py, engine.name())),
        ("scene", obj(py, scene)),
        ("tau", sim_tau(e).and_then(|t| obj(py, t))),
    ];
    match set_attrs(py, &err, &attrs) {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn study_error(py: Python<'_>, e: &StudyError) -> PyErr {
    match e {
        StudyError::Scene(s) => scene_error(py, s),
        StudyError::Input(m) => input_error(py, m.clone()),
        StudyError::Output(o) => PyOSError::new_err(o.to_string()),
        StudyError::Sim { source, .. } => {
            study_sim_error(py, e.to_string(), sim_tau(source).and_then(|t| obj(py, t)))
        }
        StudyError::Numerics(m) | StudyError::Liftoff(m) => study_sim_error(py, m.clone(), None),
    }
}

/// A study's failed computation as `capsim.SimulationError`, with the
/// attributes every one has (`engine`, `scene`: a study's are many; `tau`
/// where known), None where unknown (a continuation's had none at all).
fn study_sim_error(py: Python<'_>, msg: String, tau: Option<Py<PyAny>>) -> PyErr {
    let err = SimulationError::new_err(msg);
    match set_attrs(py, &err, &[("engine", None), ("scene", None), ("tau", tau)]) {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn json_text<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// One engine by name; `both` is `run`'s alone, so `also` names it there.
fn parse_engine(py: Python<'_>, name: &str, also: &str) -> PyResult<Engine> {
    match name {
        "ode" => Ok(Engine::Ode),
        "rapier" => Ok(Engine::Rapier),
        other => {
            let other = capsim::error::echo(other);
            Err(input_error(py, format!("engine `{other}`: must be \"ode\"{also} or \"rapier\"")))
        }
    }
}

fn load_model(py: Python<'_>, scene: &str, sets: &[String]) -> PyResult<Model> {
    py.detach(|| capsim::scene::load(scene, sets)).map_err(|e| scene_error(py, &e))
}

/// A compiled built-in scene: its name, the overrides, the model.
type CachedModel = (String, Vec<String>, std::sync::Arc<Model>);

/// The last built-in scene compiled for `run`: a loop of runs of one scene
/// parses and checks it once. Only built-in scenes, which are part of the
/// binary; a file is read anew every call.
static LAST_BUILTIN: std::sync::Mutex<Option<CachedModel>> = std::sync::Mutex::new(None);

fn load_model_cached(
    py: Python<'_>,
    scene: &str,
    sets: &[String],
) -> PyResult<std::sync::Arc<Model>> {
    // A file of that name is read before the built-in (`scene::load`).
    let builtin = capsim::scene::catalog::BUILTIN.iter().any(|(n, _)| *n == scene)
        && !std::path::Path::new(scene).exists();
    if !builtin {
        return load_model(py, scene, sets).map(std::sync::Arc::new);
    }
    let hit = |c: &Option<CachedModel>| {
        c.as_ref().filter(|(n, s, _)| n == scene && s == sets).map(|(_, _, m)| m.clone())
    };
    if let Some(m) = LAST_BUILTIN.lock().ok().and_then(|c| hit(&c)) {
        return Ok(m);
    }
    let m = std::sync::Arc::new(load_model(py, scene, sets)?);
    if let Ok(mut c) = LAST_BUILTIN.lock() {
        *c = Some((scene.to_string(), sets.to_vec(), m.clone()));
    }
    Ok(m)
}

/// The names of the built-in scenes.
#[pyfunction]
fn scenes() -> Vec<&'static str> {
    capsim::scene::catalog::BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// Load and validate a scene; its resolved parameters as JSON text.
#[pyfunction]
fn load_scene(py: Python<'_>, scene: &str, sets: Vec<String>) -> PyResult<String> {
    let model = load_model(py, scene, &sets)?;
    json_text(&capsim::export::model_json(&model))
}

/// Owns a trace's samples; the trace's NumPy columns are read-only strided
/// views into them (no copy: copying 18 columns out of the samples was the
/// largest cost of a Python `run` after the solve).
#[pyclass(frozen)]
struct Samples(Vec<Sample>);

/// Byte offsets of the [`capsim::export::NUMERIC_COLUMNS`] fields in a sample
/// (same order; python/tests compare every column with the CLI's trace.csv).
const NUMERIC_OFFSETS: [usize; 18] = [
    offset_of!(Sample, t_s),
    offset_of!(Sample, tau),
    offset_of!(Sample, theta_rad),
    offset_of!(Sample, theta_dot_rad_s),
    offset_of!(Sample, x_m),
    offset_of!(Sample, x_dot_m_s),
    offset_of!(Sample, x_dimless),
    offset_of!(Sample, normal_force_n),
    offset_of!(Sample, friction_force_n),
    offset_of!(Sample, torque_nm),
    offset_of!(Sample, power_w),
    offset_of!(Sample, kinetic_energy_j),
    offset_of!(Sample, potential_energy_j),
    offset_of!(Sample, spring_energy_j),
    offset_of!(Sample, motor_work_j),
    offset_of!(Sample, damper_loss_j),
    offset_of!(Sample, friction_loss_j),
    offset_of!(Sample, abs_motor_work_j),
];
// A sample is a whole number of f64s, so a column is an f64 array with a stride.
const _: () = assert!(size_of::<Sample>().is_multiple_of(size_of::<f64>()));
const _: () = assert!(align_of::<Sample>() >= align_of::<f64>());

/// The numeric columns as read-only NumPy views into `samples` (kept alive
/// by the arrays' base object).
fn column_views<'py>(py: Python<'py>, samples: Vec<Sample>) -> PyResult<Bound<'py, PyDict>> {
    let cols = PyDict::new(py);
    let n = samples.len();
    let names = capsim::export::NUMERIC_COLUMNS;
    if n == 0 {
        for name in names {
            cols.set_item(name, PyArray1::<f64>::from_vec(py, vec![]))?;
        }
        return Ok(cols);
    }
    let owner = Bound::new(py, Samples(samples))?;
    let base = owner.get().0.as_ptr().cast::<u8>();
    let stride = size_of::<Sample>() / size_of::<f64>();
    for (name, off) in names.iter().zip(NUMERIC_OFFSETS) {
        // SAFETY: `off` is the offset of an f64 field of `Sample`, so element
        // k of the view (base + off + k * size_of::<Sample>(), k < n) is that
        // field of sample k: inside the Vec's allocation and aligned. The Vec
        // is never changed or moved (a frozen pyclass without methods) and
        // lives as long as `owner`, the base object of every view; the views
        // are made read-only before Python sees them.
        let arr = unsafe {
            let view =
                ArrayView1::from_shape_ptr((n,).strides((stride,)), base.add(off).cast::<f64>());
            PyArray1::borrow_from_array(&view, owner.clone().into_any())
        };
        // Read-only before Python sees it: the flag itself, not through
        // rust-numpy's borrow tracking (a global table looked up per array;
        // 18 of them were a third of the call's cost outside the solve).
        // SAFETY: `arr` is a live array made just above and not yet shared;
        // clearing NPY_ARRAY_WRITEABLE is what `make_nonwriteable` does.
        unsafe {
            (*numpy::npyffi::_PyArray_GET_ITEM_DATA(arr.as_array_ptr())).flags &=
                !numpy::npyffi::NPY_ARRAY_WRITEABLE;
        }
        cols.set_item(*name, arr)?;
    }
    Ok(cols)
}

/// One engine's trace as a dict: the summary (a dict), the switches
/// (arrays), the numeric columns (read-only float64 views by name) and the
/// mode codes (int8).
fn trace_dict<'py>(
    py: Python<'py>,
    run: WithCodes,
    summary: &Summary,
) -> PyResult<Bound<'py, PyDict>> {
    let WithCodes { trace, codes } = run;
    let d = PyDict::new(py);
    // As a dict made in Rust (the text of summary.json, parsed again by
    // Python's json, cost as much as the rest of the call outside the
    // solve), in summary.json's key order; a non-finite figure is None, as
    // it is null in summary.json (only the top level has plain floats: the
    // nested values are JSON values already).
    let dict = pythonize::pythonize(py, summary)?.cast_into::<PyDict>()?;
    let non_finite: Vec<_> = dict
        .iter()
        .filter(|(_, v)| {
            v.is_instance_of::<pyo3::types::PyFloat>()
                && v.extract::<f64>().is_ok_and(|x| !x.is_finite())
        })
        .map(|(k, _)| k)
        .collect();
    for k in non_finite {
        dict.set_item(k, py.None())?;
    }
    d.set_item("summary", dict)?;
    // The switches as three arrays (t_s, from and to as mode codes); the
    // Python side makes its list of dicts on first use.
    let sw = &trace.switches;
    d.set_item("switch_t_s", PyArray1::from_vec(py, sw.iter().map(|s| s.t_s).collect()))?;
    let code = capsim::export::mode_code;
    d.set_item("switch_from", PyArray1::from_vec(py, sw.iter().map(|s| code(s.from)).collect()))?;
    d.set_item("switch_to", PyArray1::from_vec(py, sw.iter().map(|s| code(s.to)).collect()))?;
    d.set_item("mode_code", PyArray1::from_vec(py, codes))?;
    d.set_item("columns", column_views(py, trace.samples)?)?;
    Ok(d)
}

/// A run collected in memory, with the mode column as codes made as the
/// samples pass (a second pass over the samples touches a megabyte again).
struct WithCodes {
    trace: Trace,
    codes: Vec<i8>,
}

impl TraceObserver for WithCodes {
    fn sample(&mut self, s: &Sample) {
        self.trace.sample(s);
        self.codes.push(capsim::export::mode_code(s.mode));
    }
    fn switch(&mut self, s: &capsim::trace::ModeSwitch) {
        self.trace.switch(s);
    }
}

/// Run a scene on the given engines (in order, on one loaded model, as
/// `capsim run --engine ...`); a list of per-engine dicts.
#[pyfunction]
fn run_engines<'py>(
    py: Python<'py>,
    scene: &str,
    sets: Vec<String>,
    engines: Vec<String>,
) -> PyResult<Bound<'py, PyList>> {
    let engines =
        engines.iter().map(|e| parse_engine(py, e, ", \"both\"")).collect::<PyResult<Vec<_>>>()?;
    let model = load_model_cached(py, scene, &sets)?;
    // The traces are kept in memory: their size and cost checked first.
    capsim::plan::check_in_memory(&model, &engines).map_err(|e| study_error(py, &e))?;
    cost_warning(py, capsim::plan::run_note(&model, &engines))?;
    // The calling script's arguments stand for the command line.
    let argv: Vec<String> = py
        .import("sys")
        .and_then(|m| m.getattr("argv"))
        .and_then(|a| a.extract())
        .unwrap_or_default();
    let out = PyList::empty(py);
    let cancel = AtomicBool::new(false);
    for engine in engines {
        let (run, interrupt) = interruptible(py, &cancel, || {
            // The trace and its summary in one pass, as `capsim run`.
            let rows = capsim::plan::trace_rows(&model, engine);
            let inner = WithCodes {
                trace: Trace::collect_with_room(model.name(), engine.name(), rows),
                codes: Vec::with_capacity(capsim::trace::room(rows)),
            };
            // The engine stops at its next step once `cancel` is set.
            let inner = capsim::trace::Until { inner, cancel: &cancel };
            capsim::trace::recorder::run_observed(&model, engine, inner).map(
                |(capsim::trace::Until { inner: mut run, .. }, meta, mut s)| {
                    s.provenance = Some(capsim::trace::summary::provenance(&model, &argv));
                    run.trace = run.trace.finish(meta);
                    (run, s)
                },
            )
        })?;
        if let Some(e) = interrupt {
            return Err(e);
        }
        let (trace, summary) = run.map_err(|e| sim_error(py, engine, model.name(), &e))?;
        out.append(trace_dict(py, trace, &summary)?)?;
    }
    Ok(out)
}

/// `sweep.csv`'s and `poincare.csv`'s columns of the finished points.
fn sweep_dict<'py>(
    py: Python<'py>,
    points: &[SweepPoint],
    param: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("param", param)?;
    let f = |g: fn(&SweepPoint) -> f64| PyArray1::from_vec(py, points.iter().map(g).collect());
    let t = PyDict::new(py);
    t.set_item("index", PyArray1::from_vec(py, points.iter().map(|p| p.index as i64).collect()))?;
    t.set_item("value", f(|p| p.value))?;
    let outcome: Vec<&str> = points.iter().map(|p| p.section.outcome.label()).collect();
    t.set_item("outcome", outcome)?;
    let period: Vec<Option<usize>> = points.iter().map(|p| p.section.period).collect();
    t.set_item("period", period)?;
    t.set_item("avg_velocity_m_s", f(|p| p.section.avg_velocity_m_s))?;
    t.set_item("stick_fraction", f(|p| p.section.stick_fraction))?;
    t.set_item("stick_phases_per_period", f(|p| p.section.stick_phases_per_period))?;
    t.set_item("min_normal_force_n", f(|p| p.section.min_normal_force_n))?;
    let n: Vec<i64> = points.iter().map(|p| p.section.points.len() as i64).collect();
    t.set_item("n_points", PyArray1::from_vec(py, n))?;
    // The same words as sweep.csv's `message` column.
    let message: Vec<String> = points
        .iter()
        .map(|p| capsim::analysis::sweep::outcome_message(&p.section.outcome))
        .collect();
    t.set_item("message", message)?;
    let transient: Vec<i64> = points.iter().map(|p| p.section.transient_periods as i64).collect();
    t.set_item("transient_periods", PyArray1::from_vec(py, transient))?;
    d.set_item("table", t)?;

    let rows: Vec<(&SweepPoint, &capsim::analysis::poincare::SectionPoint)> =
        points.iter().flat_map(|p| p.section.points.iter().map(move |q| (p, q))).collect();
    let pc = PyDict::new(py);
    pc.set_item("index", PyArray1::from_vec(py, rows.iter().map(|r| r.0.index as i64).collect()))?;
    pc.set_item("value", PyArray1::from_vec(py, rows.iter().map(|r| r.0.value).collect()))?;
    pc.set_item("k", PyArray1::from_vec(py, rows.iter().map(|r| r.1.k as i64).collect()))?;
    for (name, g) in [
        ("t_s", (|q| q.t_s) as fn(&capsim::analysis::poincare::SectionPoint) -> f64),
        ("theta_rad", |q| q.theta_rad),
        ("theta_dot_rad_s", |q| q.theta_dot_rad_s),
        ("x_m", |q| q.x_m),
        ("x_dot_m_s", |q| q.x_dot_m_s),
    ] {
        pc.set_item(name, PyArray1::from_vec(py, rows.iter().map(|r| g(r.1)).collect()))?;
    }
    d.set_item("poincare", pc)?;
    Ok(d)
}

/// Run `work` on a worker thread, looking for Ctrl-C every 50 ms with the
/// GIL released in between; on KeyboardInterrupt set `cancel` (which `work`
/// watches: a sweep finishes the points in progress, an engine stops at its
/// next step), wait for it, and hand back the error beside its result.
fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    std::thread::scope(|s| {
        let (tx, mut rx) = mpsc::channel();
        s.spawn(move || {
            let _ = tx.send(work());
        });
        let mut interrupt = None;
        loop {
            let (got, back) = py.detach(move || (rx.recv_timeout(SIGNAL_POLL), rx));
            rx = back;
            match got {
                Ok(v) => return Ok((v, interrupt)),
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if interrupt.is_none()
                        && let Err(e) = py.check_signals()
                    {
                        cancel.store(true, Ordering::Relaxed);
                        interrupt = Some(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(PyRuntimeError::new_err("capsim's worker thread panicked"));
                }
            }
        }
    })
}

/// A Poincaré sweep, as `capsim sweep` (defaults from the scene's `[sweep]`
/// table). Returns (dict, KeyboardInterrupt or None).
#[pyfunction]
#[pyo3(signature = (scene, sets, param, range, steps, engine, transient, record, period_tol, threads, shard))]
#[allow(clippy::too_many_arguments)]
fn run_sweep<'py>(
    py: Python<'py>,
    scene: &str,
    sets: Vec<String>,
    param: Option<String>,
    range: Option<Bound<'py, PyAny>>,
    steps: Option<Bound<'py, PyAny>>,
    engine: &str,
    transient: Bound<'py, PyAny>,
    record: Bound<'py, PyAny>,
    period_tol: Option<Bound<'py, PyAny>>,
    threads: Bound<'py, PyAny>,
    shard: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Option<PyErr>)> {
    use capsim::analysis::sweep::{MAX_RECORD, MAX_STEPS, MAX_THREADS, MAX_TRANSIENT};
    // Every argument checked before the scene is compiled (as `capsim sweep`).
    let engine = parse_engine(py, engine, "")?;
    let range = range.map(|r| pair(py, "range", &r)).transpose()?;
    let steps = steps.map(|n| whole(py, "steps", &n, 1, MAX_STEPS)).transpose()?;
    // A count, or "auto" / "auto:CAP" as `--transient` takes them.
    let (transient, auto) = match transient.extract::<String>() {
        Ok(text) => {
            let t = text.trim();
            let cap = capsim::analysis::poincare::AUTO_TRANSIENT_CAP;
            let counted = t.strip_prefix("auto:").and_then(|c| c.trim().parse::<usize>().ok());
            match (t, counted) {
                ("auto", _) => (cap, true),
                (_, Some(c)) if (1..=MAX_TRANSIENT).contains(&c) => (c, true),
                _ => {
                    return Err(input_error(
                        py,
                        format!(
                            "transient = {text:?}: must be a whole number from 0 to {MAX_TRANSIENT}, \"auto\" or \"auto:CAP\" (CAP from 1 to {MAX_TRANSIENT})"
                        ),
                    ));
                }
            }
        }
        Err(_) => (whole(py, "transient", &transient, 0, MAX_TRANSIENT)?, false),
    };
    if auto && engine != Engine::Ode {
        return Err(input_error(py, "transient = \"auto\": only with engine=\"ode\"".into()));
    }
    let record = whole(py, "record", &record, 1, MAX_RECORD)?;
    let period_tol = match period_tol {
        None => None,
        Some(t) => match t.extract::<f64>() {
            Ok(x) if !is_bool(&t) && sweep::valid_period_tol(x) => Some(x),
            _ => {
                return Err(input_error(
                    py,
                    format!(
                        "period_tol = {}: must be a number from 1e-300 to 1 (e.g. 1e-6)",
                        shown(&t)
                    ),
                ));
            }
        },
    };
    let threads = whole(py, "threads", &threads, 0, MAX_THREADS)?;
    let shard = match shard {
        None => None,
        Some(t) => match items(&t).as_deref() {
            Some([i, n]) => Some((
                whole(py, "shard's I", i, 0, usize::MAX >> 1)?,
                whole(py, "shard's N", n, 1, usize::MAX >> 1)?,
            )),
            _ => {
                return Err(input_error(
                    py,
                    format!("shard = {}: must be a pair (I, N) of whole numbers", shown(&t)),
                ));
            }
        },
    };
    let base = load_model(py, scene, &sets)?;
    let defaults = base.sweep();
    let param = param
        .or(defaults.map(|d| d.param.clone()))
        .ok_or_else(|| input_error(py, "give param= (the scene has no [sweep] table)".into()))?
        .trim()
        .to_string();
    // As the CLI's --param: SECTION.KEY (`""` read as an override `=0.5`).
    let parts: Vec<&str> = param.trim().split('.').collect();
    if parts.len() != 2 || parts.iter().any(|p| p.is_empty()) {
        return Err(input_error(
            py,
            format!("param = {param:?}: give the swept key as SECTION.KEY, e.g. \"params.rho\""),
        ));
    }
    sweep::check_param(&param).map_err(|m| input_error(py, format!("param = {m}")))?;
    // The sweep sets it at every point: an override of it would be lost (as
    // `capsim sweep` refuses it).
    if let Some(s) = capsim::scene::Override::first_setting(&sets, &param) {
        return Err(input_error(
            py,
            format!(
                "set {}: the sweep sets {param} at every point; drop it from set=",
                capsim::error::echo(s)
            ),
        ));
    }
    let (from, to) = match range {
        Some(r) => r,
        None => defaults.map(|d| (d.from, d.to)).ok_or_else(|| {
            input_error(py, "give range=(FROM, TO) (the scene has no [sweep] table)".into())
        })?,
    };
    let steps = steps
        .or(defaults.map(|d| d.steps))
        .ok_or_else(|| input_error(py, "give steps= (the scene has no [sweep] table)".into()))?;
    // Equal ends, or ends closer than `steps` doubles, would compute points
    // again (as the CLI refuses).
    if let Some(why) = sweep::repeated_values(from, to, steps, "steps =") {
        return Err(input_error(py, format!("range = ({from}, {to}) with steps = {steps}: {why}")));
    }
    let indices = match shard {
        Some((i, n)) => sweep::shard_range(i, n, steps).ok_or_else(|| {
            input_error(
                py,
                format!("shard = ({i}, {n}): need 0 <= I < N <= {} (the points)", steps.max(1)),
            )
        })?,
        None => 0..steps,
    };
    // Every point's section points are kept for the result (the CLI streams
    // them to poincare.csv): bounded as run's samples in memory are, before
    // any work (a million points of 1000 periods only warned, then would
    // have filled the memory hours later).
    // (record + 1 points each: the first and every recorded period's end.)
    let kept = indices.len() as f64 * (record as f64 + 1.0);
    if kept > capsim::plan::MAX_MEMORY_ROWS {
        return Err(input_error(
            py,
            format!(
                "steps = {steps} with record = {record} keeps {kept:.3e} section points in memory; \
                 the limit is {:e}: give fewer steps or a smaller record, split it with shard=, \
                 or run `capsim sweep`, which streams them to poincare.csv",
                capsim::plan::MAX_MEMORY_ROWS
            ),
        ));
    }
    let settings = SectionSettings {
        transient_periods: transient,
        record_periods: record,
        period_tol: period_tol.unwrap_or(if engine == Engine::Ode { 1e-6 } else { 1e-4 }),
        auto_transient: auto,
        ..SectionSettings::default()
    };
    let spec = py
        .detach(|| {
            SweepSpec::new(scene, &sets, &param, linspace(from, to, steps), engine, settings)
        })
        .map_err(|e| scene_error(py, &e))?;
    spec.check_cost().map_err(|e| study_error(py, &e))?;
    let todo: Vec<usize> = indices.clone().collect();
    cost_warning(py, spec.estimate_note(&todo, threads))?;
    let cancel = AtomicBool::new(false);
    let (points, interrupt) =
        interruptible(py, &cancel, || sweep::run(&spec, indices, threads, &cancel, &|| {}))?;
    Ok((sweep_dict(py, &points, &param)?, interrupt))
}

/// Cross-check one suite case (or an ad-hoc scene, no tolerances) as
/// `capsim validate NAME`; the case's metrics.json as JSON text.
#[pyfunction]
fn validate_case(py: Python<'_>, name: &str, sets: Vec<String>) -> PyResult<String> {
    let suite = capsim::validate::cases::suite().map_err(|e| scene_error(py, &e))?;
    let case = capsim::validate::cases::select(
        name,
        &suite,
        &sets,
        Default::default(),
        Default::default(),
    );
    let cancel = AtomicBool::new(false);
    let (result, interrupt) =
        interruptible(py, &cancel, || validate::run_case_until(&case, &cancel).map(|(r, _)| r))?;
    if let Some(e) = interrupt {
        return Err(e);
    }
    json_text(&result.map_err(|e| study_error(py, &e))?)
}

/// Continue a periodic orbit as `capsim continue`: the contents of
/// `branch.csv` and `events.csv` as CSV text.
#[pyfunction]
#[pyo3(signature = (scene, sets, param, from, to, period, transient))]
#[allow(clippy::too_many_arguments)]
fn continue_branch<'py>(
    py: Python<'py>,
    scene: &str,
    sets: Vec<String>,
    param: &str,
    from: Bound<'py, PyAny>,
    to: Bound<'py, PyAny>,
    period: Bound<'py, PyAny>,
    transient: Bound<'py, PyAny>,
) -> PyResult<(String, String, Option<String>, Option<String>)> {
    use capsim::analysis::continuation::{self as cont, Problem, Settings};
    let (from, to) = (number(py, "from_", &from)?, number(py, "to", &to)?);
    if from == to {
        return Err(input_error(py, format!("to = {to}: must differ from from_")));
    }
    let period = whole(py, "period", &period, 1, cont::MAX_PERIOD)?;
    let transient = whole(py, "transient", &transient, 0, cont::MAX_TRANSIENT)?;
    cont::check_param(param).map_err(|m| input_error(py, format!("param = {m}")))?;
    // The continuation sets it at every point: an override would be lost (as
    // `capsim continue` refuses it).
    if let Some(s) = capsim::scene::Override::first_setting(&sets, param) {
        return Err(input_error(
            py,
            format!(
                "set {}: the continuation sets {param} at every point; drop it from set=",
                capsim::error::echo(s)
            ),
        ));
    }
    let pr = Problem::new(scene, &sets, param, period).map_err(|e| scene_error(py, &e))?;
    cont::check_ends(&pr, &pr.param, [("from_", from), ("to", to)])
        .map_err(|e| study_error(py, &e))?;
    cont::check_moves(&pr, from, to).map_err(|e| study_error(py, &e))?;
    pr.check_start(from, transient).map_err(|e| study_error(py, &StudyError::from(e)))?;
    pr.check_end(to).map_err(|e| study_error(py, &StudyError::from(e)))?;
    let settings = Settings { transient, ..Settings::for_range(from, to) };
    let seconds = pr.estimate_seconds(from, to, transient);
    let factor = cont::ESTIMATE_FACTOR;
    cost_warning(py, capsim::plan::study_note_within(seconds, "the branch", factor))?;
    // The problem's own flag: every integration in it (Newton's too) stops.
    let (branch, interrupt) =
        interruptible(py, pr.cancel_flag(), || pr.continue_branch(from, to, &settings))?;
    if let Some(e) = interrupt {
        return Err(e);
    }
    let branch = branch.map_err(|e| {
        match StudyError::from(e) {
            // A value the range makes invalid stays bad input (the CLI's exit 2).
            StudyError::Numerics(m) => {
                study_sim_error(py, format!("continuation failed: {m}"), None)
            }
            other => study_error(py, &other),
        }
    })?;
    let branch_csv = capsim::report::continuation::branch_csv(&branch)
        .map_err(|e| PyOSError::new_err(e.to_string()))?;
    let events_csv = capsim::report::continuation::events_csv(&branch)
        .map_err(|e| PyOSError::new_err(e.to_string()))?;
    let note = capsim::report::continuation::turned_back(&branch, param, to, ["from_", "to ="]);
    Ok((
        String::from_utf8_lossy(&branch_csv).into_owned(),
        String::from_utf8_lossy(&events_csv).into_owned(),
        branch.stopped.clone(),
        note,
    ))
}

/// For python/bench_run.py: load the scene once, then time `repeats` calls
/// of the ODE solve with the trace sampled (`capsim::ode::run`, what `capsim
/// bench ode` times) with `clock` (a Python callable giving seconds, e.g.
/// `time.perf_counter` or `time.thread_time`); seconds each.
#[pyfunction]
fn bench_solve(
    py: Python<'_>,
    scene: &str,
    sets: Vec<String>,
    repeats: Bound<'_, PyAny>,
    clock: Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let repeats = whole(py, "repeats", &repeats, 1, 1000)?;
    let model = load_model(py, scene, &sets)?;
    capsim::plan::check_in_memory(&model, &[Engine::Ode]).map_err(|e| study_error(py, &e))?;
    let mut out = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let a: f64 = clock.call0()?.extract()?;
        py.detach(|| capsim::ode::run(&model))
            .map_err(|e| sim_error(py, Engine::Ode, model.name(), &e))?;
        let b: f64 = clock.call0()?.extract()?;
        out.push(b - a);
    }
    Ok(out)
}

/// The native module `capsim._capsim`.
#[pymodule]
fn _capsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CapsimError", py.get_type::<CapsimError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("CostWarning", py.get_type::<CostWarning>())?;
    let bases = PyTuple::new(
        py,
        [py.get_type::<CapsimError>().into_any(), py.get_type::<PyValueError>().into_any()],
    )?;
    let body = PyDict::new(py);
    body.set_item("__module__", "capsim")?;
    body.set_item(
        "__doc__",
        "An argument refused before any work (the CLI's exit 2 for a bad flag): \
         a CapsimError and a ValueError.",
    )?;
    let input = py
        .import("builtins")?
        .getattr("type")?
        .call1(("InputError", bases, body))?
        .cast_into::<PyType>()?;
    let _ = INPUT_ERROR.set(py, input.clone().unbind());
    m.add("InputError", input)?;
    m.add("COLUMNS", capsim::trace::csv::COLUMNS.to_vec())?;
    m.add_function(wrap_pyfunction!(scenes, m)?)?;
    m.add_function(wrap_pyfunction!(load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(run_engines, m)?)?;
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(validate_case, m)?)?;
    m.add_function(wrap_pyfunction!(continue_branch, m)?)?;
    m.add_function(wrap_pyfunction!(bench_solve, m)?)?;
    Ok(())
}
