//! Reading a scene: TOML syntax, `--set` overrides, deserialisation with key paths, and
//! validation, with the `[effects]` sections the effects of the catalogue read themselves
//! (`section`).

use std::path::Path;

use serde::de::DeserializeOwned;
use toml::{Table, Value};

use super::derive::Record;
use super::error::SceneError;
use super::raw::RawScene;
use super::resolving::Resolving;
use super::section::Section;
use super::types::Scene;
use super::{overrides, validate};

/// How an effect reads its `[effects.NAME]` table.
#[derive(Clone, Copy)]
pub struct SectionKind {
    pub name: &'static str,
    /// The table resolved against the scene's core and the sections before it; the values it
    /// derives for keys the table leaves out go in the record.
    pub resolve: fn(&Table, &Resolving, &mut Record) -> Result<Section, SceneError>,
}

/// Deserialises a section's table into its raw mirror, with errors keyed `effects.NAME.KEY` in
/// the vocabulary of the scene format.
pub fn read_section<T: DeserializeOwned>(
    table: &Table,
    scene: &Resolving,
    name: &str,
) -> Result<T, SceneError> {
    serde_path_to_error::deserialize(Value::Table(table.clone()))
        .map_err(|e| serde_error(scene.source, &e, &format!("effects.{name}")))
}

pub fn load_with(path: &Path, overrides: &[String], catalogue: &[SectionKind]) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::new(path, "(file)", format!("cannot read the scene file: {e}")))?;
    from_toml_str(&text, path, overrides, catalogue)
}

pub fn from_toml_str(
    text: &str,
    source: &Path,
    overrides: &[String],
    catalogue: &[SectionKind],
) -> Result<Scene, SceneError> {
    let mut table: Table = text
        .parse()
        .map_err(|e: toml::de::Error| syntax_error(source, text, &e))?;
    for arg in overrides {
        overrides::apply(&mut table, arg).map_err(|(key, message)| SceneError::new(source, key, message))?;
    }
    let sections = take_sections(&mut table, source, catalogue)?;
    let raw: RawScene = serde_path_to_error::deserialize(Value::Table(table))
        .map_err(|e| with_catalogue(serde_error(source, &e, ""), catalogue))?;
    validate::resolve(raw, source, sections)
}

/// Removes the tables of the catalogue's sections from `effects`, in catalogue order.
fn take_sections(
    table: &mut Table,
    source: &Path,
    catalogue: &[SectionKind],
) -> Result<Vec<(SectionKind, Table)>, SceneError> {
    let Some(Value::Table(effects)) = table.get_mut("effects") else {
        return Ok(Vec::new());
    };
    let mut sections = Vec::new();
    for kind in catalogue {
        match effects.remove(kind.name) {
            None => {}
            Some(Value::Table(t)) => sections.push((*kind, t)),
            Some(other) => {
                let key = format!("effects.{}", kind.name);
                return Err(match serde_path_to_error::deserialize::<_, Table>(other) {
                    Err(e) => serde_error(source, &e, &key),
                    Ok(_) => SceneError::new(source, key, "expected a table"),
                });
            }
        }
    }
    Ok(sections)
}

/// Adds the catalogue's sections to the effects an unknown `effects` key could have been.
fn with_catalogue(mut error: SceneError, catalogue: &[SectionKind]) -> SceneError {
    let is_effect = error
        .key
        .strip_prefix("effects.")
        .is_some_and(|k| !k.contains('.'));
    if is_effect && error.message.starts_with("unknown key;") {
        let names: Vec<&str> = catalogue.iter().map(|kind| kind.name).collect();
        error.message = format!("unknown key; expected one of: {}", names.join(", "));
    }
    error
}

fn syntax_error(source: &Path, text: &str, error: &toml::de::Error) -> SceneError {
    let message = error.message().trim();
    let message = match error.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message.to_string(),
    };
    SceneError::new(source, "(syntax)", message)
}

/// Rewrites a serde error into the scene conventions: the full key path (below `prefix`, the
/// table deserialised), and a message in the vocabulary of the scene format rather than of
/// Rust types.
pub fn serde_error(
    source: &Path,
    error: &serde_path_to_error::Error<toml::de::Error>,
    prefix: &str,
) -> SceneError {
    let path = match (error.path().to_string(), prefix) {
        (p, prefix) if p == "." => prefix.to_string(),
        (p, "") => p,
        (p, prefix) => format!("{prefix}.{p}"),
    };
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    let message = error.inner().message();
    let (key, message) = if let Some((field, tail)) = message
        .strip_prefix("unknown field `")
        .and_then(|r| r.split_once('`'))
    {
        let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        let message = if expected.is_empty() {
            "unknown key; this table takes no keys".to_string()
        } else {
            format!("unknown key; expected one of: {}", expected.join(", "))
        };
        // serde_path_to_error already ends the path with the unknown key.
        let key = if path == field || path.ends_with(&format!(".{field}")) {
            path.clone()
        } else {
            join(field)
        };
        (key, message)
    } else if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|r| r.strip_suffix('`'))
    {
        (join(field), "missing required key".to_string())
    } else {
        (path.clone(), describe(message))
    };
    SceneError::new(source, key, message)
}

/// Translates serde's type and value errors.
fn describe(message: &str) -> String {
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some((got, expected)) = message
            .strip_prefix(prefix)
            .and_then(|r| r.rsplit_once(", expected "))
        {
            return format!("expected {}, got {}", expected_name(expected), got_name(got));
        }
    }
    if let Some((n, _)) = message
        .strip_prefix("invalid length ")
        .and_then(|r| r.split_once(", expected "))
    {
        // Every fixed-length array of the format is a pair.
        return format!("expected an array of length 2, got {n} element(s)");
    }
    if let Some(name) = message.strip_prefix("data did not match any variant of untagged enum ") {
        let expected = match name.trim() {
            "RawWallVelocity" => "\"no-slip\", \"free-slip\", a velocity [u, v] or { slip_length = L }",
            "RawWallTemperature" => "a temperature in K or \"insulated\"",
            "RawInitialTemperature" => "a temperature in K or a table { value, at, gradient }",
            _ => return message.to_string(),
        };
        return format!("expected {expected}");
    }
    message.to_string()
}

fn expected_name(expected: &str) -> String {
    match expected {
        "f64" => "a number".to_string(),
        "usize" => "a non-negative integer".to_string(),
        "a sequence" => "an array".to_string(),
        e if e.starts_with("struct ") || e == "a map" => "a table".to_string(),
        e => e.to_string(),
    }
}

fn got_name(got: &str) -> String {
    match got {
        "sequence" => "an array".to_string(),
        "map" => "a table".to_string(),
        g => g.to_string(),
    }
}
