//! `--set section.key=value`: edits of the scene document before validation.

use crate::error::SceneError;

#[derive(Debug, Clone, PartialEq)]
/// One `--set section.key=value` override of a scene document.
pub struct Override {
    /// The argument as given, for messages.
    pub arg: String,
    /// The key path: `[section, key]`, or `[key]` at the top level.
    pub path: Vec<String>,
    /// The value, parsed as TOML (a bare word is taken as a string).
    pub value: toml::Value,
}

/// The scene's keys outside any table (`SceneFile`'s `name`, `description`).
const TOP_LEVEL_KEYS: [&str; 2] = ["name", "description"];

/// Keys of which a scene holds one: setting one removes the other.
const EXCLUSIVE: [(&str, &str); 1] = [("run.duration_s", "run.duration_periods")];

impl Override {
    /// Parse `section.key=value`; errors name the argument.
    pub fn parse(arg: &str) -> Result<Override, SceneError> {
        let err = |m: &str| SceneError::Override { arg: arg.to_string(), message: m.to_string() };
        // A newline would smuggle a second key into the TOML value below,
        // where it was silently dropped.
        if arg.chars().any(char::is_control) {
            // The message stays on one line: the argument shown escaped.
            let arg = arg.escape_debug().to_string();
            let message = "must be one line, without a newline or other control character \
                           (give each key its own --set)"
                .to_string();
            return Err(SceneError::Override { arg, message });
        }
        let (key, raw) = arg.split_once('=').ok_or_else(|| err("expected section.key=value"))?;
        let path: Vec<String> = key.trim().split('.').map(|s| s.trim().to_string()).collect();
        if path.iter().any(String::is_empty) || path.len() > 2 {
            return Err(err("expected section.key=value (e.g. params.rho=1.5)"));
        }
        // One part names a top-level key; any other is a whole table, which
        // `--set params={rho=1}` replaced, dropping the scene's other keys
        // silently.
        if let [key] = path.as_slice()
            && !TOP_LEVEL_KEYS.contains(&key.as_str())
        {
            return Err(err(&format!(
                "`{key}` is not a key but a table of the scene, or no key at all: a --set sets \
                 one key, as section.key=value (e.g. params.rho=1.5; top-level keys: {})",
                TOP_LEVEL_KEYS.join(", ")
            )));
        }
        // A TOML value if it parses as one (1.5, true, "x"); a number too
        // large for TOML as the number it is (then refused by the bounds on
        // every number, or as not whole, not called a string); else a bare
        // string (paper).
        let raw = raw.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .or_else(|| too_large_number(raw).map(toml::Value::Float))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        // A number so small it reads as 0 (1e-400) is not the 0 it becomes:
        // refused as any number under the bounds' smallest size is.
        if value.as_float() == Some(0.0) && underflows(raw) {
            return Err(err(&format!(
                "{raw} is too small to compute with (it reads as 0): a number must be, unless \
                 0, at least {:e} in size",
                crate::model::MIN_MAGNITUDE
            )));
        }
        if value.is_table() {
            return Err(err(&format!(
                "`{}` = a table: no key of a scene takes one; give each key its own --set \
                 (e.g. --set params.rho=1.5)",
                path.join(".")
            )));
        }
        Ok(Override { arg: arg.to_string(), path, value })
    }

    /// The first of `sets` (`--set` arguments) that sets `key` (a dotted
    /// key, compared as [`Override::parse`] reads both: parts trimmed), for
    /// a study that sets `key` itself at every point and would lose it.
    pub fn first_setting<'a>(sets: &'a [String], key: &str) -> Option<&'a str> {
        let key = Override::parse(&format!("{key}=0")).ok()?.dotted();
        sets.iter()
            .find(|s| Override::parse(s).is_ok_and(|o| o.dotted() == key))
            .map(String::as_str)
    }

    /// The key path joined with dots, e.g. `params.rho`.
    pub fn dotted(&self) -> String {
        self.path.join(".")
    }

    /// Set the value in the scene document, removing a key it is exclusive with.
    pub fn apply(&self, doc: &mut toml::Table) {
        let dotted = self.dotted();
        for (a, b) in EXCLUSIVE {
            for (this, other) in [(a, b), (b, a)] {
                if dotted == this {
                    let (sec, key) = other.split_once('.').unwrap_or(("", other));
                    if let Some(toml::Value::Table(t)) = doc.get_mut(sec) {
                        t.remove(key);
                    }
                }
            }
        }
        match self.path.as_slice() {
            [key] => {
                doc.insert(key.clone(), self.value.clone());
            }
            [sec, key] => {
                let entry = doc
                    .entry(sec.clone())
                    .or_insert_with(|| toml::Value::Table(Default::default()));
                if !entry.is_table() {
                    *entry = toml::Value::Table(Default::default());
                }
                if let toml::Value::Table(t) = entry {
                    t.insert(key.clone(), self.value.clone());
                }
            }
            _ => unreachable!("checked in parse"),
        }
    }
}

/// `raw` as a number if it is one in TOML's syntax (a sign, digits without
/// a leading zero, `_` between them, a fraction, an exponent) that TOML
/// refuses for its size: a whole number beyond its 64-bit integers, or a
/// float beyond f64's range (1e400, read as infinite). Only these: `007`
/// stays the string it was, a valid scene name.
fn too_large_number(raw: &str) -> Option<f64> {
    let body = raw.strip_prefix(['+', '-']).unwrap_or(raw);
    let (mantissa, exponent) = match body.split_once(['e', 'E']) {
        Some((m, e)) => (m, Some(e.strip_prefix(['+', '-']).unwrap_or(e))),
        None => (body, None),
    };
    let (whole, fraction) = match mantissa.split_once('.') {
        Some((w, f)) => (w, Some(f)),
        None => (mantissa, None),
    };
    let digits = |d: &str| {
        d.starts_with(|c: char| c.is_ascii_digit())
            && d.ends_with(|c: char| c.is_ascii_digit())
            && d.chars().all(|c| c.is_ascii_digit() || c == '_')
            && !d.contains("__")
    };
    let syntax = digits(whole)
        && (whole == "0" || !whole.starts_with('0'))
        && fraction.is_none_or(digits)
        && exponent.is_none_or(digits);
    let v: f64 = raw.replace('_', "").parse().ok().filter(|_| syntax)?;
    let integer = fraction.is_none() && exponent.is_none();
    (v.is_infinite() || (integer && v.abs() > i64::MAX as f64)).then_some(v)
}

/// Whether the number `raw` (TOML float syntax) has a nonzero digit before
/// its exponent, so that reading it as 0 lost it.
pub(super) fn underflows(raw: &str) -> bool {
    let mantissa = raw.split(['e', 'E']).next().unwrap_or(raw);
    mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b))
}
