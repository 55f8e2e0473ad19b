//! `--set KEY=VALUE` overrides, applied to the parsed TOML table before deserialisation.
//!
//! KEY is a dotted path (`domain.spacing`); an element of an array is addressed by index
//! (`fluids.1.density`) or, in an array of tables with a `name` key, by name
//! (`fluids.right.density`). Missing tables on the way are created (`effects.heat={}`).
//! VALUE is a TOML value (`4.5e-5`, `"free-slip"`, `["vtk"]`, `{}`).

use toml::{Table, Value};

/// Applies one `KEY=VALUE` override; on failure returns the error key (`--set KEY`) and message.
pub fn apply(root: &mut Table, arg: &str) -> Result<(), (String, String)> {
    let Some((key, value)) = arg.split_once('=') else {
        return Err((
            format!("--set {}", arg.trim()),
            "expected KEY=VALUE, e.g. --set domain.spacing=4.5e-5".to_string(),
        ));
    };
    let key = key.trim();
    let fail = |message: String| (format!("--set {key}"), message);
    let segments: Vec<&str> = key.split('.').map(str::trim).collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(fail(
            "the key has an empty part; write it as a dotted path like domain.spacing".to_string(),
        ));
    }
    let value = parse_value(value.trim()).ok_or_else(|| {
        fail(format!(
            "`{}` is not a valid TOML value (quote strings, e.g. --set 'walls.top.velocity=\"free-slip\"')",
            value.trim()
        ))
    })?;
    set(root, &segments, value).map_err(fail)
}

/// Parses a lone TOML value by reading it as the right-hand side of an assignment.
fn parse_value(text: &str) -> Option<Value> {
    let mut table: Table = format!("value = {text}").parse().ok()?;
    if table.len() != 1 {
        return None;
    }
    table.remove("value")
}

fn set(root: &mut Table, segments: &[&str], value: Value) -> Result<(), String> {
    let Some((first, rest)) = segments.split_first() else {
        return Err("the key is empty".to_string());
    };
    let Some((last, middle)) = rest.split_last() else {
        root.insert(first.to_string(), value);
        return Ok(());
    };
    let mut current = root
        .entry(first.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    for (n, segment) in middle.iter().enumerate() {
        let walked = segments[..=n].join(".");
        current = child(current, segment, &walked)?;
    }
    let walked = segments[..segments.len() - 1].join(".");
    match current {
        Value::Table(table) => {
            table.insert(last.to_string(), value);
        }
        Value::Array(array) => {
            let i = element(array, last, &walked)?;
            array[i] = value;
        }
        other => return Err(not_a_table(&walked, other)),
    }
    Ok(())
}

/// The entry `segment` of `current` (a table, created if absent, or an array element).
fn child<'a>(current: &'a mut Value, segment: &str, walked: &str) -> Result<&'a mut Value, String> {
    match current {
        Value::Table(table) => Ok(table
            .entry(segment.to_string())
            .or_insert_with(|| Value::Table(Table::new()))),
        Value::Array(array) => {
            let i = element(array, segment, walked)?;
            Ok(&mut array[i])
        }
        other => Err(not_a_table(walked, other)),
    }
}

/// Position in `array` of the element addressed by `segment`: an index or a `name`.
fn element(array: &[Value], segment: &str, walked: &str) -> Result<usize, String> {
    if let Ok(i) = segment.parse::<usize>() {
        return if i < array.len() {
            Ok(i)
        } else {
            Err(format!(
                "index {i} is out of range: `{walked}` has {} element(s)",
                array.len()
            ))
        };
    }
    let name_of = |v: &Value| {
        v.as_table()
            .and_then(|t| t.get("name"))
            .and_then(Value::as_str)
            .map(str::to_string)
    };
    if let Some(i) = array.iter().position(|v| name_of(v).as_deref() == Some(segment)) {
        return Ok(i);
    }
    let names: Vec<String> = array
        .iter()
        .filter_map(name_of)
        .map(|n| format!("{n:?}"))
        .collect();
    if names.is_empty() {
        Err(format!(
            "`{walked}` is an array: address its elements by index (0, 1, ...), got `{segment}`"
        ))
    } else {
        Err(format!(
            "no element of `{walked}` is named {segment:?}; names are: {}",
            names.join(", ")
        ))
    }
}

fn not_a_table(walked: &str, value: &Value) -> String {
    format!("`{walked}` is a {}, not a table", value.type_str())
}
