//! Scene file → validated [`Model`]: the one boundary where user input is
//! checked. Errors name the file, line and column of the offending key (or
//! the `--set` argument that introduced it).

use std::path::Path;

use serde::Deserialize;

use super::catalog;
use super::overrides::Override;
use super::schema::SceneFile;
use crate::control::Input;
use crate::error::SceneError;
use crate::model::{
    Dimensionless, Friction, Initial, Model, ModelParts, Physical, Scale, SweepDefaults,
};

/// Default run length when a scene gives neither duration.
pub const DEFAULT_PERIODS: f64 = 100.0;
/// Trace sampling interval when a scene gives none, s.
pub const DEFAULT_OUTPUT_INTERVAL_S: f64 = 0.01;
/// μ when a scene gives none (Table 1).
pub const DEFAULT_MU: f64 = 0.01;
/// Most values a sweep takes on one axis (`[sweep] steps`, `--steps`).
pub const MAX_SWEEP_STEPS: usize = 1_000_000;

/// A scene's text and where it came from.
#[derive(Debug, Clone)]
pub struct Source {
    /// A path for messages: the file given, or `scenes/NAME.toml`.
    pub origin: String,
    /// The scene's TOML text.
    pub text: String,
}

/// The largest scene file read (a scene is a few hundred bytes; this keeps
/// a wrong path to a huge file from filling memory).
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// A file path if it exists, else a built-in scene name.
pub fn resolve(name_or_path: &str) -> Result<Source, SceneError> {
    let path = Path::new(name_or_path);
    // A directory is never a scene file, so it does not hide the built-in
    // scene of its name (`--out paper-fig3`, then `capsim run paper-fig3`).
    if path.is_dir()
        && let Some(text) = catalog::find(name_or_path)
    {
        return Ok(Source {
            origin: format!("scenes/{name_or_path}.toml"),
            text: text.to_string(),
        });
    }
    if path.is_dir() {
        return Err(SceneError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(
                "is a directory; give a scene file (.toml) or a built-in scene name",
            ),
        });
    }
    let io = |message: String| SceneError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(message),
    };
    if path.is_file() {
        // At most one byte past the limit is read, however large the file.
        let mut bytes = vec![];
        std::io::Read::read_to_end(
            &mut std::io::Read::take(
                std::fs::File::open(path)
                    .map_err(|source| SceneError::Io { path: path.to_path_buf(), source })?,
                MAX_SCENE_BYTES + 1,
            ),
            &mut bytes,
        )
        .map_err(|source| SceneError::Io { path: path.to_path_buf(), source })?;
        if bytes.len() as u64 > MAX_SCENE_BYTES {
            return Err(io(format!(
                "is larger than 1 MiB; a scene file is at most {MAX_SCENE_BYTES} bytes"
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let ok = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let (line, column) = line_col(&String::from_utf8_lossy(ok), ok.len());
            SceneError::Syntax {
                origin: name_or_path.to_string(),
                line,
                column,
                message: "not UTF-8 text (a scene file is TOML in UTF-8)".into(),
            }
        })?;
        let src = Source { origin: name_or_path.to_string(), text };
        check_underflow(&src)?;
        check_sweep_param(&src)?;
        return Ok(src);
    }
    if let Some(text) = catalog::find(name_or_path) {
        return Ok(Source {
            origin: format!("scenes/{name_or_path}.toml"),
            text: text.to_string(),
        });
    }
    if path.exists() {
        // A FIFO, a device, a socket: reading it could block or never end.
        return Err(io(
            "is not a regular file; give a scene file (.toml) or a built-in scene name".into(),
        ));
    }
    if std::fs::symlink_metadata(path).is_ok() {
        // (Reported as "unknown scene" or "no such file" before.)
        return Err(io(
            "is a symbolic link that leads to no file (its target is missing, or it loops)".into(),
        ));
    }
    if name_or_path.ends_with(".toml") || name_or_path.contains('/') {
        return Err(SceneError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Err(SceneError::Unknown {
        name: name_or_path.to_string(),
        nearest: catalog::nearest(name_or_path),
    })
}

/// Resolve, apply `--set` overrides (`section.key=value`), validate.
pub fn load(name_or_path: &str, overrides: &[String]) -> Result<Model, SceneError> {
    let (src, ov) = resolve_with(name_or_path, overrides)?;
    compile_source(&src, &ov)
}

/// [`load`] of the built-in scene `name`, whatever file of that name the
/// current directory holds (a validation suite case's scene).
pub fn load_builtin(name: &str, overrides: &[String]) -> Result<Model, SceneError> {
    let text = catalog::find(name).ok_or_else(|| SceneError::Unknown {
        name: name.to_string(),
        nearest: catalog::nearest(name),
    })?;
    let src = Source { origin: format!("scenes/{name}.toml"), text: text.to_string() };
    let ov = overrides.iter().map(|s| Override::parse(s)).collect::<Result<Vec<_>, _>>()?;
    compile_source(&src, &ov)
}

/// The scene's text and its parsed `overrides`, not yet compiled: what a
/// study that compiles the scene once per parameter value keeps.
pub fn resolve_with(
    name_or_path: &str,
    overrides: &[String],
) -> Result<(Source, Vec<Override>), SceneError> {
    let src = resolve(name_or_path)?;
    let ov = overrides.iter().map(|s| Override::parse(s)).collect::<Result<Vec<_>, _>>()?;
    Ok((src, ov))
}

/// Compile a scene's text with the overrides applied into a validated model.
pub fn compile_source(src: &Source, overrides: &[Override]) -> Result<Model, SceneError> {
    // The file alone first, so that its own errors carry its own positions;
    // without overrides that is all (one parse instead of three).
    let mut file =
        toml::from_str::<SceneFile>(&src.text).map_err(|e| syntax(&src.origin, &src.text, &e))?;
    if overrides.is_empty() {
        return compile_file(&file, src, overrides);
    }
    let mut table: toml::Table =
        toml::from_str(&src.text).map_err(|e| syntax(&src.origin, &src.text, &e))?;
    for o in overrides {
        o.apply(&mut table);
        file = SceneFile::deserialize(toml::Value::Table(table.clone())).map_err(|e| {
            let message = no_default(e.message())
                .unwrap_or_else(|| super::wrong_type::explain(e.message(), &src.text, &o.dotted()));
            // An unknown key named with its table, as in a file.
            let message =
                match message.strip_prefix("unknown field `").and_then(|r| r.split_once('`')) {
                    Some((name, rest)) if o.path.last().is_some_and(|l| l == name) => {
                        format!("unknown key `{}`{rest}", o.dotted())
                    }
                    _ => message,
                };
            SceneError::Override { arg: o.arg.clone(), message: short_numbers(&message) }
        })?;
    }
    compile_file(&file, src, overrides)
}

/// Compile `src` with the user's `overrides` and a study's own `values`
/// (key, value: a sweep's point, a continuation's parameter) set on top. An
/// error about one of those names it as `key = value (what)`, not as a
/// `--set` the user never gave.
pub fn compile_with_values(
    src: &Source,
    overrides: &[Override],
    values: &[(&str, f64)],
    what: &str,
) -> Result<Model, SceneError> {
    let mut sets = overrides.to_vec();
    let args: Vec<String> =
        values.iter().map(|(k, v)| format!("{k}={}", toml_number(*v))).collect();
    for arg in &args {
        sets.push(Override::parse(arg)?);
    }
    // Which of the study's values `arg` is, as the message shows it.
    let shown = |arg: &str| {
        let i = args.iter().position(|a| a == arg)?;
        let (k, v) = values[i];
        Some((k, format!("{k} = {} ({what})", crate::error::num(v))))
    };
    compile_source(src, &sets).map_err(|e| match e {
        SceneError::Invalid { at, key, message } => {
            let at = at.strip_prefix("--set ").and_then(shown).map_or(at.clone(), |(_, s)| s);
            SceneError::Invalid { at, key, message }
        }
        SceneError::Override { arg, message } => match shown(&arg) {
            Some((k, at)) => SceneError::Invalid { at, key: k.to_string(), message },
            None => SceneError::Override { arg, message },
        },
        other => other,
    })
}

/// `v` as a TOML number: a whole number as an integer, so that a study can
/// set a whole-number key (a sweep of `engine.substeps` was refused as
/// "not floating point `1.0`"); a real key reads the integer as the same
/// f64. Beyond 2^53 an f64 is whole anyway: written in exponent form.
fn toml_number(v: f64) -> String {
    const EXACT: f64 = 9_007_199_254_740_992.0;
    // (-0 stays -0e0: as an integer it would read back as +0.)
    if v.fract() == 0.0 && v.abs() < EXACT && !(v == 0.0 && v.is_sign_negative()) {
        format!("{}", v as i64)
    } else {
        format!("{v:e}")
    }
}

/// Compile a parsed scene; a rejected key is named where it was set (the
/// override, or the file's line and column).
fn compile_file(
    file: &SceneFile,
    src: &Source,
    overrides: &[Override],
) -> Result<Model, SceneError> {
    compile(file).map_err(|(key, message)| {
        // `control.t_s[0]` was set by the override of `control.t_s`.
        let base = key.split('[').next().unwrap_or(&key).to_string();
        // A derived value's other keys, when the one it is blamed on was
        // not overridden but one of those was.
        let others = DERIVED_FROM.iter().find(|(k, _)| *k == base).map_or(&[][..], |d| d.1);
        let set = |k: &str| overrides.iter().rev().find(|o| o.dotted() == k);
        let (key, base) = match (set(&base), others.iter().find(|k| set(k).is_some())) {
            (None, Some(k)) => (k.to_string(), k.to_string()),
            _ if base == PROFILE => ("control.t_s".to_string(), "control.t_s".to_string()),
            _ => (key, base),
        };
        let at = match overrides.iter().rev().find(|o| o.dotted() == base) {
            Some(o) => format!("--set {}", crate::error::echo(&o.arg)),
            None => match locate(&src.text, &key) {
                Some((l, c)) => format!("{}:{l}:{c}", src.origin),
                None => src.origin.clone(),
            },
        };
        SceneError::Invalid { at, key, message }
    })
}

/// `message` with each number of more than 24 digits (serde writes a float
/// such as 1e308 in full) in exponent form.
fn short_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        match run.parse::<f64>() {
            Ok(v) if run.len() > 24 => out.push_str(&format!("{v:e}")),
            _ => out.push_str(run),
        }
        run.clear();
    };
    for c in message.chars() {
        if c.is_ascii_digit() || (c == '.' && !run.is_empty()) {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

/// serde's "missing field `k`" as a scene's reader needs it: the key has no
/// default, and where every table's keys are listed.
fn no_default(message: &str) -> Option<String> {
    let key = message.strip_prefix("missing field `")?.strip_suffix('`')?;
    Some(format!(
        "missing key `{key}`, which has no default (README, Scenes, lists every table's keys)"
    ))
}

fn syntax(origin: &str, text: &str, e: &toml::de::Error) -> SceneError {
    let (line, column) = e.span().map_or((1, 1), |s| line_col(text, s.start));
    let mut message = short_numbers(e.message().trim());
    // A value of the wrong type: name its key and what the key takes.
    if let Some((key, found)) = e.span().and_then(|s| super::wrong_type::key_at(text, s.start)) {
        let why = match found {
            super::wrong_type::Found::TableArray => super::wrong_type::table_array(&key),
            super::wrong_type::Found::Value => super::wrong_type::explain(&message, text, &key),
            // serde calls a date-time a table: said as what it is.
            super::wrong_type::Found::Datetime => super::wrong_type::explain(&message, text, &key)
                .replace("not a table", "not a date-time"),
        };
        message = format!("`{key}`: {why}");
    }
    if let Some(m) = no_default(&message) {
        message = m;
    }
    // An unknown key named with its table (`foo` said no table).
    if let Some(rest) = message.strip_prefix("unknown field `")
        && let Some((name, rest)) = rest.split_once('`')
        && let Some(key) = e.span().and_then(|s| super::wrong_type::key_named_at(text, s.start))
        && key.rsplit('.').next() == Some(name)
    {
        message = format!("unknown key `{key}`{rest}");
    }
    // Name the key of a duplicate (the span covers it).
    if message == "duplicate key"
        && let Some(key) = e.span().and_then(|s| text.get(s)).map(str::trim)
        && !key.is_empty()
    {
        message = format!("duplicate key `{key}` (each key may appear once in its table)");
    }
    SceneError::Syntax { origin: origin.to_string(), line, column, message }
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A scene file's number so small it reads as 0 (`rho = 1e-400`), refused
/// where it is written as any number under the smallest size is (it ran as
/// 0). Once per file read, not per compile (a sweep compiles per point);
/// a file that does not parse is left to the compile, which says where.
fn check_underflow(src: &Source) -> Result<(), SceneError> {
    use toml::de::{DeTable, DeValue};
    fn walk(t: &DeTable<'_>, at: &str, found: &mut Option<(String, usize, String)>) {
        for (k, v) in t.iter() {
            let key = if at.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{at}.{}", k.get_ref())
            };
            let mut values = vec![v];
            while let Some(v) = values.pop() {
                match v.get_ref() {
                    DeValue::Float(f) if found.is_none() => {
                        let raw = f.as_str();
                        if raw.parse::<f64>().is_ok_and(|x| x == 0.0)
                            && super::overrides::underflows(raw)
                        {
                            *found = Some((key.clone(), v.span().start, raw.to_string()));
                        }
                    }
                    DeValue::Array(a) => values.extend(a.iter()),
                    DeValue::Table(inner) => walk(inner, &key, found),
                    _ => {}
                }
            }
        }
    }
    let Ok(doc) = DeTable::parse(&src.text) else { return Ok(()) };
    let mut found = None;
    walk(doc.get_ref(), "", &mut found);
    match found {
        None => Ok(()),
        Some((key, offset, raw)) => {
            let (l, c) = line_col(&src.text, offset);
            Err(SceneError::Invalid {
                at: format!("{}:{l}:{c}", src.origin),
                key,
                message: format!(
                    "{raw} is too small to compute with (it reads as 0): a number must be, \
                     unless 0, at least {MIN_MAGNITUDE:e} in size"
                ),
            })
        }
    }
}

/// A scene file's `[sweep] param` must be a key of a scene: an unknown one
/// loaded, and `sweep` failed on it at the first point without the file's
/// line. Once per file read (one more parse); the key's form and section
/// are the compile's checks.
fn check_sweep_param(src: &Source) -> Result<(), SceneError> {
    let Ok(table) = toml::from_str::<toml::Table>(&src.text) else { return Ok(()) };
    let param = table.get("sweep").and_then(|t| t.get("param")).and_then(|p| p.as_str());
    let Some(o) = param.and_then(|p| Override::parse(&format!("{p}=0")).ok()) else {
        return Ok(());
    };
    let mut with = table.clone();
    o.apply(&mut with);
    match SceneFile::deserialize(toml::Value::Table(with)) {
        Err(e) if e.message().starts_with("unknown field") => {
            let at = match locate(&src.text, "sweep.param") {
                Some((l, c)) => format!("{}:{l}:{c}", src.origin),
                None => src.origin.clone(),
            };
            Err(SceneError::Invalid {
                at,
                key: "sweep.param".into(),
                message: format!(
                    "`{}` is not a key of a scene; give a SECTION.KEY it has, e.g. params.rho",
                    o.dotted()
                ),
            })
        }
        _ => Ok(()),
    }
}

/// Position of a dotted key (`params.rho`) in the source, if it is there.
fn locate(text: &str, dotted: &str) -> Option<(usize, usize)> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let parts: Vec<&str> = dotted.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let (k, v) = table.iter().find(|(k, _)| k.get_ref().as_ref() == *part)?;
        if i + 1 == parts.len() {
            return Some(line_col(text, k.span().start));
        }
        match v.get_ref() {
            toml::de::DeValue::Table(t) => table = t,
            _ => return Some(line_col(text, k.span().start)),
        }
    }
    None
}

type Invalid = (String, String);

/// `[control]` → the tracking input, in τ units.
fn tracking(
    c: &super::schema::ControlTable,
    p: &super::schema::ParamsTable,
    scale: &Scale,
) -> Result<Input, Invalid> {
    for (k, v) in [("h", p.h), ("omega", p.omega), ("A_nm", p.A_nm), ("Omega_rad_s", p.Omega_rad_s)]
    {
        if v.is_some() {
            return Err((
                format!("params.{k}"),
                "a scene with [control] is driven by the tracking controller; the harmonic torque keys do not apply".into(),
            ));
        }
    }
    let t: [f64; 7] = c.t_s.as_slice().try_into().map_err(|_| {
        (
            "control.t_s".to_string(),
            format!("needs the 7 phase end times t1 … t7, got {}", c.t_s.len()),
        )
    })?;
    if t[0] <= 0.0 || t.windows(2).any(|w| w[1] <= w[0]) || t.iter().any(|v| !v.is_finite()) {
        return Err((
            "control.t_s".to_string(),
            format!(
                "{t:?} s: the phase end times t1 … t7 must be finite and increase strictly from > 0 s"
            ),
        ));
    }
    let theta0 = check("control.theta0_rad", c.theta0_rad, c.theta0_rad > 0.0, "must be > 0")?;
    let r = c.p2_over_p1.unwrap_or(0.3);
    check("control.p2_over_p1", r, (0.0..=1.0).contains(&r), "must be in [0, 1]")?;
    let wn = scale.omega_n();
    let t_tau = t.map(|x| x * wn);
    // What is left for the profile to refuse is its accelerations: phases
    // too short for the swing.
    let profile =
        crate::control::Profile::new(t_tau, theta0, r).map_err(|m| (PROFILE.to_string(), m))?;
    let kp = c.kp_per_s2.unwrap_or(400.0);
    let kd = c.kd_per_s.unwrap_or(40.0);
    check("control.kp_per_s2", kp, kp >= 0.0, "must be >= 0")?;
    check("control.kd_per_s", kd, kd >= 0.0, "must be >= 0")?;
    let limit = match c.torque_limit_nm {
        Some(l) => Some(
            check("control.torque_limit_nm", l, l > 0.0, "must be > 0")?
                / (scale.m_kg * scale.g_m_s2 * scale.l_m),
        ),
        None => None,
    };
    Ok(Input::Tracking(Box::new(crate::control::Tracking {
        profile,
        kp: kp / (wn * wn),
        kd: kd / wn,
        limit,
    })))
}

fn check(key: &str, v: f64, ok: bool, rule: &str) -> Result<f64, Invalid> {
    match (v.is_finite(), ok) {
        (true, true) => Ok(v),
        // "NaN must be >= 0" read as if NaN were merely too small.
        (false, _) => Err((key.to_string(), format!("{v} is not a finite number: it {rule}"))),
        (true, false) => Err((key.to_string(), format!("{} {rule}", crate::error::num(v)))),
    }
}

/// The bounds on every number a scene gives, defined with the model that
/// relies on them (the control layer checks its derived numbers too).
pub use crate::model::{MAX_MAGNITUDE, MIN_MAGNITUDE};

/// Every number of the scene within ±[`MAX_MAGNITUDE`] and, unless 0, at
/// least [`MIN_MAGNITUDE`] in size (NaN and the infinities are left to each
/// key's own rule, which says what it takes).
fn check_magnitudes(f: &SceneFile) -> Result<(), Invalid> {
    for (key, v) in f.numbers() {
        if v.is_finite() && (v.abs() > MAX_MAGNITUDE || (v != 0.0 && v.abs() < MIN_MAGNITUDE)) {
            return Err((
                key.into_owned(),
                format!(
                    "{v:e} is beyond what capsim computes with: give a value within ±{MAX_MAGNITUDE:e} and, unless 0, at least {MIN_MAGNITUDE:e} in size"
                ),
            ));
        }
    }
    Ok(())
}

/// Longest scene name.
pub const MAX_NAME_LEN: usize = 100;

/// A scene name is a single safe path component: it names the default
/// output folder `out/NAME`, so it must not leave it.
fn check_name(name: &str) -> Result<(), Invalid> {
    let bad = |why: &str| Err(("name".to_string(), format!("{name:?} {why}")));
    if name.is_empty() || name.len() > MAX_NAME_LEN {
        return bad(&format!("must have 1 to {MAX_NAME_LEN} characters"));
    }
    if !name.chars().next().is_some_and(|c| c.is_ascii_alphanumeric()) {
        return bad("must start with an ASCII letter or digit (a-z, A-Z, 0-9)");
    }
    if let Some(c) = name.chars().find(|c| !(c.is_ascii_alphanumeric() || "._-".contains(*c))) {
        return bad(&format!(
            "contains {c:?}; a scene name may use only ASCII letters, digits, '.', '_' and '-' (it names the output folder)"
        ));
    }
    Ok(())
}

/// The SI key each derived value is blamed on, and every key it comes
/// from: an override of any of them is named as its cause (`--set
/// params.M_kg=1e12` was blamed on the file's line of `m_kg`).
const DERIVED_FROM: [(&str, &[&str]); 7] = [
    ("params.m_kg", &["params.M_kg"]),
    ("params.k_nm_per_rad", &["params.m_kg", "params.g_m_s2", "params.l_m"]),
    ("params.c_nms_per_rad", &["params.m_kg", "params.g_m_s2", "params.l_m"]),
    ("params.A_nm", &["params.m_kg", "params.g_m_s2", "params.l_m"]),
    ("params.Omega_rad_s", &["params.g_m_s2", "params.l_m"]),
    ("params.l_m", &["params.g_m_s2"]),
    // The profile's accelerations (phases too short for the swing): its
    // own pseudo-key, so that only this error of `control.t_s` is blamed on
    // the others (the count and order of t_s were blamed on theta0).
    (
        PROFILE,
        &["control.t_s", "control.theta0_rad", "control.p2_over_p1", "params.l_m", "params.g_m_s2"],
    ),
];

/// The key of the profile's own error, named as `control.t_s` where none
/// of the keys it comes from was overridden.
const PROFILE: &str = "control.profile";

/// The dimensionless values an SI parameter set gives must be finite and
/// within ±[`MAX_MAGNITUDE`] (e.g. m_kg = 1e-13 makes λ = M/m = 5e12): name
/// the SI key responsible.
fn check_derived(d: &Dimensionless, s: &Scale) -> Result<(), Invalid> {
    let wn = s.omega_n();
    let checks = [
        ("lambda = M_kg/m_kg", d.lambda, DERIVED_FROM[0].0),
        ("rho = k/(m g l)", d.rho, DERIVED_FROM[1].0),
        ("v = c ω_n/(m g l)", d.v, DERIVED_FROM[2].0),
        ("h = A/(m g l)", d.h, DERIVED_FROM[3].0),
        ("omega = Ω/ω_n", d.omega, DERIVED_FROM[4].0),
        ("ω_n = sqrt(g/l)", wn, DERIVED_FROM[5].0),
    ];
    for (what, v, key) in checks {
        // (Below the smallest size too: rho = 3e-304 from k = 1e-300 N m
        // with m = 1e3 kg ran, with quotients near overflow.)
        if !v.is_finite() || v.abs() > MAX_MAGNITUDE || (v != 0.0 && v.abs() < MIN_MAGNITUDE) {
            return Err((
                key.to_string(),
                format!(
                    "gives {what} = {v:e}: the SI values are out of any usable range (the derived value must be a finite number within ±{MAX_MAGNITUDE:e} and, unless 0, at least {MIN_MAGNITUDE:e} in size)"
                ),
            ));
        }
    }
    Ok(())
}

/// A swept key's section must change what a point computes: a sweep sets
/// each point's run itself (its transient and recorded periods), so `run.*`
/// keys, and the `[sweep]` defaults, change nothing (a sweep over
/// run.duration_periods gave the same row at every value). `key` is
/// SECTION.KEY, checked as such by the caller.
pub fn check_swept_key(key: &str) -> Result<(), String> {
    if key.chars().any(char::is_control) {
        // (It was named as the --set the sweep makes of it.)
        return Err(format!(
            "{}: a key is one line of text, without control characters, e.g. params.rho",
            crate::error::echo(key)
        ));
    }
    match key.trim().split('.').next().map(str::trim) {
        Some(section @ ("run" | "sweep")) => Err(format!(
            "{}: a sweep sets each point's run itself (its transient and recorded periods), so \
             [{section}] keys change nothing; sweep a key of [params], [initial], [ode], \
             [engine] or [control]",
            key.trim()
        )),
        _ => Ok(()),
    }
}

/// Semantic checks and unit conversion: the raw file becomes a `Model`.
pub fn compile(f: &SceneFile) -> Result<Model, Invalid> {
    check_name(&f.name)?;
    check_magnitudes(f)?;
    let p = &f.params;
    let (si, dl) = (p.si_keys(), p.dimensionless_keys());
    if !si.is_empty() && !dl.is_empty() {
        // Blamed on the fewer kind's first key: the odd one out, often a
        // --set's (it was blamed on the table's line in the file).
        let odd = if si.len() <= dl.len() { si[0] } else { dl[0] };
        return Err((
            format!("params.{odd}"),
            format!(
                "mixes SI keys ({}) with dimensionless keys ({}); give one set",
                si.join(", "),
                dl.join(", ")
            ),
        ));
    }
    let param_err = |e: crate::error::ParamError| {
        (format!("params.{}", e.key), format!("{} {}", crate::error::num(e.value), e.rule))
    };
    let (params, scale) = if !si.is_empty() {
        let d = Physical::default();
        let phys = Physical {
            big_m_kg: p.M_kg.unwrap_or(d.big_m_kg),
            m_kg: p.m_kg.unwrap_or(d.m_kg),
            l_m: p.l_m.unwrap_or(d.l_m),
            g_m_s2: p.g_m_s2.unwrap_or(d.g_m_s2),
            k_nm_per_rad: p.k_nm_per_rad.unwrap_or(d.k_nm_per_rad),
            c_nms_per_rad: p.c_nms_per_rad.unwrap_or(d.c_nms_per_rad),
            a_nm: p.A_nm.unwrap_or(d.a_nm),
            omega_rad_s: p.Omega_rad_s.unwrap_or(d.omega_rad_s),
        };
        phys.validate().map_err(param_err)?;
        let (d, s) = phys.to_dimensionless();
        check_derived(&d, &s)?;
        (d, s)
    } else {
        let (d, s) = (Dimensionless::default(), Scale::default());
        let scale = Scale {
            m_kg: p.m_kg.unwrap_or(s.m_kg),
            l_m: p.l_m.unwrap_or(s.l_m),
            g_m_s2: p.g_m_s2.unwrap_or(s.g_m_s2),
        };
        scale.validate().map_err(param_err)?;
        let dims = Dimensionless {
            lambda: p.lambda.unwrap_or(d.lambda),
            rho: p.rho.unwrap_or(d.rho),
            v: p.v.unwrap_or(d.v),
            h: p.h.unwrap_or(d.h),
            omega: p.omega.unwrap_or(d.omega),
        };
        dims.validate().map_err(param_err)?;
        (dims, scale)
    };
    let mu = p.mu.unwrap_or(DEFAULT_MU);
    let friction = Friction::from_keys(mu, p.mu_static, p.mu_kinetic, p.mu_forward, p.mu_backward)
        .map_err(|(k, m)| (format!("params.{k}"), m))?;
    let input = match &f.control {
        None => Input::Harmonic,
        Some(c) => tracking(c, p, &scale)?,
    };

    let i = &f.initial;
    let fin = |k: &str, v: Option<f64>| check(k, v.unwrap_or(0.0), true, "must be a finite number");
    // A tracking scene starts on its profile unless told otherwise.
    let theta_default = match &input {
        Input::Tracking(c) => Some(c.profile.eval(0.0).0),
        _ => None,
    };
    let initial = Initial {
        theta: fin("initial.theta_rad", i.theta_rad.or(theta_default))?,
        theta_d: fin("initial.theta_dot_rad_s", i.theta_dot_rad_s)? / scale.omega_n(),
        x: scale.length_dimless(fin("initial.x_m", i.x_m)?),
        x_d: fin("initial.x_dot_m_s", i.x_dot_m_s)? / (scale.l_m * scale.omega_n()),
    };

    let r = &f.run;
    let duration_tau = match (r.duration_periods, r.duration_s) {
        (Some(_), Some(_)) => {
            return Err((
                "run.duration_s".into(),
                "give run.duration_s or run.duration_periods, not both".into(),
            ));
        }
        (None, Some(t)) => scale.tau(check("run.duration_s", t, t > 0.0, "must be > 0")?),
        (periods, None) => {
            let n = periods.unwrap_or(DEFAULT_PERIODS);
            check("run.duration_periods", n, n > 0.0, "must be > 0")?;
            let period = input.period(&params).ok_or_else(|| {
                // Named by the frequency that made it so (where it was set:
                // a `--set params.omega=0` was blamed on the file's line of
                // run.duration_periods).
                let key = if f.params.Omega_rad_s.is_some() { "params.Omega_rad_s" } else { "params.omega" };
                (
                    key.to_string(),
                    "0 gives the input no period, and the run's length counts periods (run.duration_periods, 100 by default): give run.duration_s".to_string(),
                )
            })?;
            n * period
        }
    };
    let dt_out = r.output_interval_s.unwrap_or(DEFAULT_OUTPUT_INTERVAL_S);
    check("run.output_interval_s", dt_out, dt_out > 0.0, "must be > 0")?;

    let sweep = match &f.sweep {
        Some(w) if !(1..=MAX_SWEEP_STEPS).contains(&w.steps) => {
            let rule = format!("must be a whole number from 1 to {MAX_SWEEP_STEPS}");
            return Err(("sweep.steps".into(), format!("{} {rule}", w.steps)));
        }
        Some(w) if w.param.trim().is_empty() => {
            return Err((
                "sweep.param".into(),
                "must name a scene key, e.g. \"params.rho\"".into(),
            ));
        }
        Some(w) => {
            let parts: Vec<&str> = w.param.trim().split('.').collect();
            if parts.len() != 2 || parts.iter().any(|p| p.trim().is_empty()) {
                let m = format!(
                    "{:?}: give the swept key as SECTION.KEY, e.g. \"params.rho\"",
                    w.param
                );
                return Err(("sweep.param".into(), m));
            }
            check_swept_key(&w.param).map_err(|m| ("sweep.param".to_string(), m))?;
            check("sweep.from", w.from, true, "must be a finite number")?;
            check("sweep.to", w.to, true, "must be a finite number")?;
            if w.from == w.to && w.steps > 1 {
                return Err((
                    "sweep.to".into(),
                    format!(
                        "equals sweep.from, so its {} steps are the same point; give two different ends, or steps = 1",
                        w.steps
                    ),
                ));
            }
            Some(SweepDefaults { param: w.param.clone(), from: w.from, to: w.to, steps: w.steps })
        }
        None => None,
    };

    let ode = f.ode;
    ode.validate().map_err(|(k, m)| (format!("ode.{k}"), m))?;
    let engine = f.engine;
    engine.validate().map_err(|(k, m)| (format!("engine.{k}"), m))?;

    Ok(Model::compile(ModelParts {
        name: f.name.clone(),
        description: f.description.clone(),
        params,
        scale,
        normal_force: f.model.normal_force.unwrap_or_default(),
        friction,
        input,
        initial,
        duration_tau,
        output_interval_tau: scale.tau(dt_out),
        ode,
        engine,
        sweep,
    }))
}
