//! `fit_circle(points)`: `pddo::analysis::contact_angle::fit_circle` (Kasa's algebraic least-squares
//! circle of the contact-angle measurement) on numpy arrays, so that the sessile-drop
//! cross-check fits interFoam's contour and pddo's interface points with the code behind
//! `summary.json`'s `contact_angle_deg`.

use crate::compare::points_of;
use numpy::{AllowTypeChange, PyArray1, PyArrayLike2};
use pddo::analysis::contact_angle::fit_circle as rust_fit_circle;
use pyo3::prelude::*;

/// (centre (2,), radius) of the circle fitted to (K, 2) points; None for fewer than 3 points,
/// collinear points or no real circle. Raises ValueError for another shape or a non-finite
/// coordinate.
#[pyfunction]
pub fn fit_circle<'py>(
    py: Python<'py>,
    points: PyArrayLike2<'py, f64, AllowTypeChange>,
) -> PyResult<Option<(Bound<'py, PyArray1<f64>>, f64)>> {
    let xs = points_of(&points, "points")?;
    Ok(rust_fit_circle(&xs)
        .map(|(centre, radius)| (PyArray1::from_vec(py, vec![centre.x, centre.y]), radius)))
}
