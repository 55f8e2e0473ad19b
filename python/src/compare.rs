//! `pddo.compare`: the phase-aware MLS interpolator and the difference norms of
//! `pddo_compare` on numpy arrays.

use crate::results::Snapshot;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pddo::output::read::FieldValues;
use pddo::Vec2;
use pddo_compare::{norms as rust_norms, Interpolator as RustInterpolator, Stencil as RustStencil};
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn points_of(array: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Vec2>> {
    let view = array.as_array();
    if view.ncols() != 2 {
        return Err(PyValueError::new_err(format!(
            "{what} must have shape (N, 2), got {:?}",
            view.shape()
        )));
    }
    if view.iter().any(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what} holds a non-finite coordinate"
        )));
    }
    Ok(view.rows().into_iter().map(|r| Vec2::new(r[0], r[1])).collect())
}

fn phases_of(array: Option<PyReadonlyArray1<'_, u8>>, n: usize, what: &str) -> PyResult<Option<Vec<u8>>> {
    match array {
        None => Ok(None),
        Some(a) => {
            let v = a.as_array().to_vec();
            if v.len() != n {
                return Err(PyValueError::new_err(format!(
                    "{what} has {} entries for {n} points",
                    v.len()
                )));
            }
            Ok(Some(v))
        }
    }
}

/// Interpolation weights of a set of query points; `apply` them to any field of the particles.
#[pyclass(module = "pddo.compare", frozen)]
pub struct Stencil {
    inner: RustStencil,
    particles: usize,
}

#[pymethods]
impl Stencil {
    /// Interpolated values at the query points of `values` (one per particle), (M,).
    fn apply<'py>(
        &self,
        py: Python<'py>,
        values: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let values = values.as_array().to_vec();
        if values.len() != self.particles {
            return Err(PyValueError::new_err(format!(
                "{} values for {} particles",
                values.len(),
                self.particles
            )));
        }
        Ok(PyArray1::from_vec(py, self.inner.apply(&values)))
    }

    /// Query points that had no well-conditioned linear fit and took their nearest particle.
    #[getter]
    fn fallbacks(&self) -> usize {
        self.inner.fallbacks
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }
}

/// Linear MLS interpolation from scattered particles, binned once (see `pddo_compare`).
#[pyclass(module = "pddo.compare", frozen)]
pub struct Interpolator {
    inner: RustInterpolator,
    particles: usize,
}

#[pymethods]
impl Interpolator {
    /// `positions` (N, 2); `phases` (N,) uint8 makes it phase-aware; `spacing` the kernel
    /// length h (default sqrt(bounding-box area / N)).
    #[new]
    #[pyo3(signature = (positions, phases = None, spacing = None))]
    fn new(
        positions: PyReadonlyArray2<'_, f64>,
        phases: Option<PyReadonlyArray1<'_, u8>>,
        spacing: Option<f64>,
    ) -> PyResult<Interpolator> {
        let points = points_of(&positions, "positions")?;
        if points.is_empty() {
            return Err(PyValueError::new_err("no particles to interpolate from"));
        }
        if spacing.is_some_and(|h| !(h > 0.0 && h.is_finite())) {
            return Err(PyValueError::new_err("spacing must be a positive number"));
        }
        let phases = phases_of(phases, points.len(), "phases")?;
        Ok(Interpolator {
            inner: RustInterpolator::new(&points, phases.as_deref(), spacing),
            particles: points.len(),
        })
    }

    /// Weights at `points` (M, 2); `phases` (M,) gives their phases, default that of the
    /// nearest particle.
    #[pyo3(signature = (points, phases = None))]
    fn weights(
        &self,
        py: Python<'_>,
        points: PyReadonlyArray2<'_, f64>,
        phases: Option<PyReadonlyArray1<'_, u8>>,
    ) -> PyResult<Stencil> {
        let points = points_of(&points, "points")?;
        let phases = phases_of(phases, points.len(), "phases")?;
        let inner = py.detach(|| self.inner.stencil(&points, phases.as_deref()));
        Ok(Stencil {
            inner,
            particles: self.particles,
        })
    }

    /// The kernel length h (m).
    #[getter]
    fn spacing(&self) -> f64 {
        self.inner.spacing()
    }
}

/// Interpolate the fluid points of `snapshot` (kind 0, phase-aware, h = the scene spacing) at
/// `points` (M, 2): one field by name, or a dict of every field when `field` is None
/// (scalars (M,), vectors (M, 2)). `phases` (M,) gives the phase of each query point (default:
/// that of its nearest fluid point).
#[pyfunction]
#[pyo3(signature = (snapshot, points, field = None, phases = None))]
fn interpolate<'py>(
    py: Python<'py>,
    snapshot: &Snapshot,
    points: PyReadonlyArray2<'py, f64>,
    field: Option<&str>,
    phases: Option<PyReadonlyArray1<'py, u8>>,
) -> PyResult<Bound<'py, PyAny>> {
    let data = &snapshot.data;
    let fluid: Vec<usize> = (0..data.kind.len()).filter(|&i| data.kind[i] == 0).collect();
    if fluid.is_empty() {
        return Err(PyValueError::new_err("the snapshot has no fluid points"));
    }
    let queries = points_of(&points, "points")?;
    let query_phases = phases_of(phases, queries.len(), "phases")?;
    let positions: Vec<Vec2> = fluid.iter().map(|&i| Vec2::from(data.position[i])).collect();
    let particle_phases: Vec<u8> = fluid.iter().map(|&i| data.phase[i]).collect();
    let selected: Vec<&(String, FieldValues)> = match field {
        None => data.fields.iter().collect(),
        Some(name) => vec![data
            .fields
            .iter()
            .find(|(n, _)| n == name)
            .ok_or_else(|| PyKeyError::new_err(format!("no field {name:?} in the snapshot")))?],
    };
    let stencil = py.detach(|| {
        RustInterpolator::new(&positions, Some(&particle_phases), Some(snapshot.spacing))
            .stencil(&queries, query_phases.as_deref())
    });
    let gather = |values: &dyn Fn(usize) -> f64| -> Vec<f64> {
        stencil.apply(&fluid.iter().map(|&i| values(i)).collect::<Vec<_>>())
    };
    let dict = PyDict::new(py);
    for (name, values) in &selected {
        let array = match values {
            FieldValues::Scalar(v) => PyArray1::from_vec(py, gather(&|i| v[i])).into_any(),
            FieldValues::Vector(v) => {
                let x = gather(&|i| v[i][0]);
                let y = gather(&|i| v[i][1]);
                let flat = x.iter().zip(&y).flat_map(|(a, b)| [*a, *b]).collect();
                let array = Array2::from_shape_vec((x.len(), 2), flat).expect("two columns");
                PyArray2::from_owned_array(py, array).into_any()
            }
        };
        dict.set_item(name, array)?;
    }
    match field {
        Some(name) => Ok(dict.get_item(name)?.expect("just inserted")),
        None => Ok(dict.into_any()),
    }
}

/// {"l1", "l2", "linf"} of a - b (1-D arrays), weighted by `weights` (cell areas) if given:
/// L1 = sum w |d| / sum w, L2 = sqrt(sum w d^2 / sum w), Linf = max |d|.
#[pyfunction]
#[pyo3(signature = (a, b, weights = None))]
fn norms<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = a.as_array().to_vec();
    let b = b.as_array().to_vec();
    let w = weights.map(|w| w.as_array().to_vec());
    let n = rust_norms(&a, &b, w.as_deref()).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let dict = PyDict::new(py);
    dict.set_item("l1", n.l1)?;
    dict.set_item("l2", n.l2)?;
    dict.set_item("linf", n.linf)?;
    Ok(dict)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Interpolator>()?;
    m.add_class::<Stencil>()?;
    m.add_function(wrap_pyfunction!(interpolate, m)?)?;
    m.add_function(wrap_pyfunction!(norms, m)?)?;
    Ok(())
}
