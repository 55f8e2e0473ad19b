//! Python bindings of pddo (pyo3 + numpy), imported as `pddo._pddo` and re-exported by the
//! `pddo` package (python/pddo/__init__.py; stubs in python/pddo/_pddo.pyi).
//!
//! - `Scene`: load, `set` (the `--set` overrides of the CLI), `to_toml`, the scene tables as
//!   Python dicts; every validation error is raised as `SceneError` with the message of the CLI,
//!   `FILE: KEY: MESSAGE`.
//! - `run(scene, out=None, progress=True)`: `pddo::solver::run::run_in` with the GIL released, then the run's
//!   HDF5 file read back into a `Result` (`open(out_dir)` reads the same from disk); Ctrl-C stops
//!   it as the CLI's SIGINT does and raises KeyboardInterrupt.
//! - `equilibrium(times, values)`: the equilibrium of an oscillating series (`pddo::analysis::equilibrium`).
//! - `fit_circle(points)`: the least-squares circle of the contact-angle measurement
//!   (`pddo::analysis::contact_angle`).
//! - `compare`: the phase-aware linear MLS interpolator and the L1 / L2 / Linf norms of
//!   `pddo_compare`, on numpy arrays.

mod compare;
mod contact_angle;
mod convert;
mod equilibrium;
mod results;
mod scene;

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _pddo,
    SceneError,
    PyValueError,
    "A problem in a scene or an override: `FILE: KEY: MESSAGE` (attributes file, key, message)."
);
create_exception!(
    _pddo,
    NumericalFailure,
    PyRuntimeError,
    "A NaN or a blow-up during a run; the snapshots written before it are kept."
);

#[pymodule]
fn _pddo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("NumericalFailure", py.get_type::<NumericalFailure>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<results::Snapshot>()?;
    m.add_class::<results::Result>()?;
    m.add_class::<results::SnapshotIter>()?;
    m.add_function(wrap_pyfunction!(results::run, m)?)?;
    m.add_function(wrap_pyfunction!(results::open, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium::equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(contact_angle::fit_circle, m)?)?;
    let sub = PyModule::new(py, "compare")?;
    compare::register(&sub)?;
    m.add_submodule(&sub)?;
    Ok(())
}
