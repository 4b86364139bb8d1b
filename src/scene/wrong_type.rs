//! A value of the wrong type in a scene, said as a user reads it: the key
//! it is under and what that key takes. serde says `invalid type: string
//! "x", expected f64` at a byte offset; this says `` `params.mu`: must be a
//! number, not string "x" ``.

use serde::Deserialize;
use toml::de::{DeTable, DeValue};

use super::schema::SceneFile;

/// The value under a key, as far as a message about it needs.
#[derive(Debug, PartialEq)]
pub enum Found {
    /// A single value or an array of values.
    Value,
    /// An array of tables (`[[sweep]]`, `params = [{…}]`): no key of a
    /// scene takes one, each is a table.
    TableArray,
    /// A date-time (`1979-05-27`), which serde reads as a table.
    Datetime,
}

/// The dotted key (`params.mu`) whose value covers byte `offset` of `text`.
pub fn key_at(text: &str, offset: usize) -> Option<(String, Found)> {
    let doc = DeTable::parse(text).ok()?;
    find(doc.get_ref(), offset, true)
}

/// The dotted key (`params.foo`) whose name covers byte `offset` of `text`
/// (serde's span of an unknown field is its name's).
pub fn key_named_at(text: &str, offset: usize) -> Option<String> {
    fn named(table: &DeTable, offset: usize) -> Option<String> {
        table.iter().find_map(|(k, v)| {
            let key = k.get_ref().as_ref();
            if k.span().contains(&offset) {
                return Some(key.to_string());
            }
            match v.get_ref() {
                DeValue::Table(t) => named(t, offset).map(|rest| format!("{key}.{rest}")),
                _ => None,
            }
        })
    }
    named(DeTable::parse(text).ok()?.get_ref(), offset)
}

/// The key under `table` whose value covers `offset`: leaves by their
/// spans, tables searched whole (a `[table]`'s own span is its header's),
/// an array by its own span or its elements'.
fn find(table: &DeTable, offset: usize, top: bool) -> Option<(String, Found)> {
    table.iter().find_map(|(k, v)| {
        let key = k.get_ref().as_ref();
        match v.get_ref() {
            // Inside a section, a table is where a value belongs (`rho = {a =
            // 1}`, `rho.x = 1`): serde's offset is the table's own, not one of
            // its keys'. (A section's own span is its header's.)
            DeValue::Table(t) => {
                find(t, offset, false).map(|(rest, f)| (format!("{key}.{rest}"), f)).or_else(|| {
                    (!top && v.span().contains(&offset)).then(|| (key.to_string(), Found::Value))
                })
            }
            DeValue::Array(a) => {
                let inside = v.span().contains(&offset)
                    || a.iter().any(|e| {
                        e.span().contains(&offset)
                            || as_table(e).is_some_and(|t| find(t, offset, false).is_some())
                    });
                let found = if a.iter().any(|e| as_table(e).is_some()) {
                    Found::TableArray
                } else {
                    Found::Value
                };
                inside.then(|| (key.to_string(), found))
            }
            DeValue::Datetime(_) => {
                v.span().contains(&offset).then(|| (key.to_string(), Found::Datetime))
            }
            _ => v.span().contains(&offset).then(|| (key.to_string(), Found::Value)),
        }
    })
}

/// `e` if it is a table.
fn as_table<'a, 'i>(e: &'a toml::Spanned<DeValue<'i>>) -> Option<&'a DeTable<'i>> {
    match e.get_ref() {
        DeValue::Table(t) => Some(t),
        _ => None,
    }
}

/// The message for a key given an array of tables.
pub fn table_array(key: &str) -> String {
    format!("must be one table ([{key}]), not an array of tables")
}

/// The names the enum at `key` takes, as serde lists them (`` `rigid` or
/// `paper` ``), learnt by putting a name it cannot know there; `None` if
/// `key` is not an enum.
fn names_of(text: &str, key: &str) -> Option<String> {
    let mut doc: toml::Table = toml::from_str(text).ok()?;
    let parts: Vec<&str> = key.split('.').collect();
    let (last, tables) = parts.split_last()?;
    let mut table = &mut doc;
    for t in tables {
        let entry = table.entry(t.to_string()).or_insert(toml::Table::new().into());
        table = entry.as_table_mut()?;
    }
    table.insert(last.to_string(), toml::Value::String("\u{1}".into()));
    let err = SceneFile::deserialize(toml::Value::Table(doc)).err()?;
    let names = err.message().strip_prefix("unknown variant `\u{1}`, expected ")?;
    Some(names.trim().to_string())
}

/// What the value of `key` must be, for serde's `message` about it (the
/// message itself when it is not about a type). `text` is the scene's.
pub fn explain(message: &str, text: &str, key: &str) -> String {
    // An enum given a number, a boolean or an array ("wanted string or
    // table" from a file, "invalid type: unit variant" from `--set`).
    if message == "wanted string or table" || message.contains("variant, expected") {
        return names_of(text, key).map_or(message.to_string(), |n| format!("must be {n}"));
    }
    if let Some((got, names)) =
        message.strip_prefix("unknown variant ").and_then(|m| m.split_once(", expected "))
    {
        return format!("must be {names}, not {got}");
    }
    let Some((got, want)) = ["invalid type: ", "invalid value: "]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|m| m.split_once(", expected "))
    else {
        return message.to_string();
    };
    // A negative count: said as such ("a whole number, not integer `-1`"
    // did not say what was wrong with it).
    let unsigned = matches!(want, "usize" | "u64" | "u32" | "u16" | "u8");
    // serde's and Rust's words for TOML's (a key's own range, where it has
    // one, is checked after this and said then).
    let want = match want {
        "f64" | "f32" => "a number",
        "usize" | "u64" | "u32" | "u16" | "u8" | "i64" | "i32" | "isize" => "a whole number",
        "a boolean" => "true or false",
        "a string" => "a string (in quotes)",
        "a sequence" => "an array",
        w if w.starts_with("struct ") || w == "a map" => "a table",
        other => other,
    };
    // serde says `as i128` of an integer beyond TOML's 64 bits.
    let (got, beyond_64_bits) = got.split_once(" as ").map_or((got, false), |(g, _)| (g, true));
    let got = match got {
        "sequence" => "an array",
        "map" => "a table",
        g => g,
    };
    let whole = want == "a whole number";
    // The key's own range, where it has one (`steps = 2^64` was told "at
    // most 9223372036854775807" of a key that takes 1 to 1000000).
    let range = whole_range(key);
    let want = match (want, beyond_64_bits) {
        // Every such number is beyond the bounds every number is checked
        // against.
        ("a number", true) => format!("a number within ±{:e}", super::load::MAX_MAGNITUDE),
        _ if whole && let Some(r) = &range => format!("a whole number {r}"),
        (_, true) if whole => format!("a whole number TOML can hold (at most {})", i64::MAX),
        _ if unsigned && got.starts_with("integer `-") => "a whole number (not negative)".into(),
        _ => want.to_string(),
    };
    format!("must be {want}, not {got}")
}

/// The range of a whole-number key of a scene, as its own check says it.
fn whole_range(key: &str) -> Option<String> {
    let most = crate::rigid::settings::MAX_ITERATIONS;
    match key {
        "sweep.steps" => Some(format!("from 1 to {}", super::load::MAX_SWEEP_STEPS)),
        "engine.substeps" | "engine.solver_iterations" => Some(format!("from 1 to {most}")),
        "engine.stabilization_iterations" => Some(format!("from 0 to {most}")),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::{explain, key_at};

    const TEXT: &str = "name = \"t\"\n[params]\nmu = \"x\"\n[model]\nnormal_force = 1\n";

    #[test]
    fn the_key_at_a_value_is_found_in_its_table() {
        let at = |needle: &str| key_at(TEXT, TEXT.find(needle).unwrap()).map(|(k, _)| k);
        assert_eq!(at("\"x\"").as_deref(), Some("params.mu"));
        assert_eq!(at("1\n").as_deref(), Some("model.normal_force"));
        assert_eq!(at("\"t\"").as_deref(), Some("name"));
        assert_eq!(at("[params]"), None);
        // A table or a date-time where a value belongs.
        for (text, needle, found) in [
            ("[params]\nrho = {a = 1}\n", "{a", super::Found::Value),
            ("[params]\nrho.x = 1\n", "rho", super::Found::Value),
            ("[params]\nrho = 1979-05-27\n", "1979", super::Found::Datetime),
        ] {
            let got = key_at(text, text.find(needle).unwrap());
            assert_eq!(got, Some(("params.rho".to_string(), found)), "{text}");
        }
        let text = "[[sweep]]\nparam = \"params.rho\"\n";
        let found = key_at(text, text.find("\"params").unwrap());
        assert_eq!(found, Some(("sweep".to_string(), super::Found::TableArray)));
    }

    #[test]
    fn a_wrong_type_says_what_the_key_takes() {
        let m = |msg: &str, key: &str| explain(msg, TEXT, key);
        assert_eq!(
            m("invalid type: string \"x\", expected f64", "params.mu"),
            "must be a number, not string \"x\""
        );
        assert_eq!(m("wanted string or table", "model.normal_force"), "must be `rigid` or `paper`");
        assert_eq!(
            m("invalid type: unit variant, expected string only", "model.normal_force"),
            "must be `rigid` or `paper`"
        );
        assert_eq!(
            m("unknown variant `x`, expected `rigid` or `paper`", "model.normal_force"),
            "must be `rigid` or `paper`, not `x`"
        );
        assert_eq!(
            m("invalid value: integer `-1`, expected usize", "x"),
            "must be a whole number (not negative), not integer `-1`"
        );
        // A key with a range of its own says it.
        assert_eq!(
            m("invalid value: integer `-1`, expected usize", "engine.substeps"),
            "must be a whole number from 1 to 1000, not integer `-1`"
        );
        assert_eq!(
            m("invalid value: integer `18446744073709551616` as i128, expected usize", "x"),
            "must be a whole number TOML can hold (at most 9223372036854775807), not integer `18446744073709551616`"
        );
        assert_eq!(
            m("invalid value: integer `99999999999999999999999` as i128, expected f64", "x"),
            "must be a number within ±1e12, not integer `99999999999999999999999`"
        );
        assert_eq!(
            m("invalid type: integer `3`, expected struct ParamsTable", "params"),
            "must be a table, not integer `3`"
        );
        assert_eq!(
            m("invalid type: string \"x\", expected a sequence", "control.t_s"),
            "must be an array, not string \"x\""
        );
        assert_eq!(m("duplicate key", "params.mu"), "duplicate key");
    }
}
