//! Conversions between TOML values and Python objects (scene tables as dicts, `Scene.set`).

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml::Value;

/// A TOML value as a Python object: tables become dicts, arrays lists.
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => PyFloat::new(py, *f).into_any(),
        Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// How deep a value passed to `Scene.set` may nest (lists and dicts).
const MAX_DEPTH: usize = 32;

/// A Python value (bool, int, float, str, list/tuple, dict with str keys, numpy scalars and
/// arrays) as TOML; the error says what cannot be written.
pub fn from_python(value: &Bound<'_, PyAny>) -> Result<Value, String> {
    nested(value, 0)
}

fn nested(value: &Bound<'_, PyAny>, depth: usize) -> Result<Value, String> {
    if depth > MAX_DEPTH {
        return Err(format!("nests deeper than {MAX_DEPTH} levels"));
    }
    let type_name = || {
        value
            .get_type()
            .name()
            .map_or_else(|_| "value".to_string(), |n| n.to_string())
    };
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(value.is_truthy().map_err(|e| e.to_string())?));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(Value::Integer)
            .map_err(|_| format!("the integer {value} does not fit in 64 bits"));
    }
    if value.is_instance_of::<PyFloat>() {
        return value
            .extract::<f64>()
            .map(Value::Float)
            .map_err(|e| e.to_string());
    }
    if value.is_instance_of::<PyString>() {
        return value
            .extract::<String>()
            .map(Value::String)
            .map_err(|e| e.to_string());
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value.try_iter().map_err(|e| e.to_string())?;
        return items
            .map(|item| nested(&item.map_err(|e| e.to_string())?, depth + 1))
            .collect::<Result<Vec<_>, _>>()
            .map(Value::Array);
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let key = k.extract::<String>().map_err(|_| {
                format!(
                    "a dict key must be a str, got a {}",
                    k.get_type()
                        .name()
                        .map_or_else(|_| "value".to_string(), |n| n.to_string())
                )
            })?;
            table.insert(key, nested(&v, depth + 1)?);
        }
        return Ok(Value::Table(table));
    }
    // numpy scalars and arrays: their Python equivalents
    if value.hasattr("dtype").unwrap_or(false) {
        if let Ok(plain) = value.call_method0("tolist") {
            if !plain.get_type().is(value.get_type()) {
                return nested(&plain, depth + 1);
            }
        }
    }
    Err(format!(
        "cannot write a {} as a scene value (use a number, bool, str, list or dict)",
        type_name()
    ))
}
