//! `equilibrium(times, values)`: `pddo::analysis::equilibrium::equilibrium` (the damped-sinusoid fit of an
//! oscillating series, with its fallbacks) on numpy arrays, so that the cross-checks take the
//! equilibrium of interFoam's series and pddo's the same way as `pddo study`.

use numpy::PyReadonlyArray1;
use pddo::analysis::equilibrium::{equilibrium as rust_equilibrium, Method};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// {"value", "method" ("fit", "whole-periods" or "last-quarter"), "window" [from, to], and for
/// the fit "period", "decay", "amplitude", "rms"}; None when no sample after t_end / 4 is
/// finite. Raises ValueError when the arrays differ in length.
#[pyfunction]
pub fn equilibrium<'py>(
    py: Python<'py>,
    times: PyReadonlyArray1<'py, f64>,
    values: PyReadonlyArray1<'py, f64>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let (times, values) = (times.as_array().to_vec(), values.as_array().to_vec());
    if times.len() != values.len() {
        return Err(PyValueError::new_err(format!(
            "equilibrium: {} times but {} values",
            times.len(),
            values.len()
        )));
    }
    let Some(e) = rust_equilibrium(&times, &values) else {
        return Ok(None);
    };
    let end = times.last().copied().unwrap_or(0.0);
    let dict = PyDict::new(py);
    dict.set_item("value", e.value)?;
    let (method, window) = match e.method {
        Method::Fit {
            period,
            decay,
            amplitude,
            rms,
        } => {
            dict.set_item("period", period)?;
            dict.set_item("decay", decay)?;
            dict.set_item("amplitude", amplitude)?;
            dict.set_item("rms", rms)?;
            ("fit", [e.from, end])
        }
        Method::WholePeriods { from, to } => ("whole-periods", [from, to]),
        Method::LastQuarter => ("last-quarter", [0.75 * end, end]),
    };
    dict.set_item("method", method)?;
    dict.set_item("window", window.to_vec())?;
    Ok(Some(dict))
}
