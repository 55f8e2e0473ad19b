//! `pddo.Scene`: a validated scene (the CLI's validation: `pddo::load_scene`), its `--set`
//! overrides, its TOML and its tables as Python dicts.

use crate::convert::{from_python, to_python};
use crate::SceneError as PySceneError;
use pddo::scene::{Scene as RustScene, SceneError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// The Python exception of a `SceneError`, with attributes `file`, `key` and `message`.
pub fn scene_error(py: Python<'_>, e: &SceneError) -> PyErr {
    let err = PySceneError::new_err(e.to_string());
    let value = err.value(py);
    let attributes = [
        ("file", e.file.display().to_string()),
        ("key", e.key.clone()),
        ("message", e.message.clone()),
    ];
    for (name, text) in attributes {
        if let Err(problem) = value.setattr(name, text) {
            return problem;
        }
    }
    err
}

/// Python's FileNotFoundError (errno ENOENT) for `path`.
pub fn not_found(path: &Path) -> PyErr {
    /// ENOENT on Linux.
    const ENOENT: i32 = 2;
    pyo3::exceptions::PyFileNotFoundError::new_err((
        ENOENT,
        "No such file or directory",
        path.display().to_string(),
    ))
}

/// The check of `pddo run` after parsing: the plan.
fn validated(scene: RustScene) -> Result<RustScene, SceneError> {
    pddo::solver::plan::Plan::new(&scene)?;
    Ok(scene)
}

/// A validated pddo scene.
#[pyclass(module = "pddo", from_py_object)]
#[derive(Clone)]
pub struct Scene {
    pub inner: RustScene,
}

#[pymethods]
impl Scene {
    /// Read and validate a scene file, applying `overrides` ("KEY=VALUE" strings) in order.
    #[staticmethod]
    #[pyo3(signature = (path, overrides = None))]
    fn load(py: Python<'_>, path: PathBuf, overrides: Option<Vec<String>>) -> PyResult<Scene> {
        if !path.exists() {
            return Err(not_found(&path));
        }
        pddo::load_scene(&path, &overrides.unwrap_or_default())
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    /// Parse and validate scene text; `source` is the file name used in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, source: &str) -> PyResult<Scene> {
        RustScene::from_toml_str(text, Path::new(source), &[])
            .and_then(validated)
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    /// Set the key at a dotted path (as `--set KEY=VALUE`: `domain.spacing`, `fluids.1.density`,
    /// `fluids.right.density`, `walls.top.temperature`) and validate the scene again; on an error
    /// the scene is unchanged.
    fn set(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = from_python(value)
            .map_err(|message| scene_error(py, &SceneError::new(&self.inner.source, key, message)))?;
        let text = self.inner.to_toml();
        let arg = format!("{key}={value}");
        let scene = RustScene::from_toml_str(&text, &self.inner.source, &[arg])
            .and_then(validated)
            .map_err(|mut e| {
                // the override's own errors name the CLI flag; here no flag was used
                if let Some(k) = e.key.strip_prefix("--set ") {
                    e.key = k.to_string();
                }
                scene_error(py, &e)
            })?;
        self.inner = scene;
        Ok(())
    }

    /// The resolved scene as TOML, defaults filled in; `Scene.from_toml` of it gives the same scene.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The whole resolved scene as nested dicts and lists (the tables of `to_toml`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.table())
    }

    /// Output file stem.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The file the scene was read from.
    #[getter]
    fn source(&self) -> PathBuf {
        self.inner.source.clone()
    }

    /// `[domain]`: size, spacing, horizon, wall_layers, periodic.
    #[getter]
    fn domain<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "domain")
    }

    /// `[walls.*]`: {side: {velocity, temperature}}.
    #[getter]
    fn walls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "walls")
    }

    /// `[[fluids]]`: a list of dicts (name, density, and the optional properties that are set).
    #[getter]
    fn fluids<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "fluids")
    }

    /// `[[regions]]`: a list of {fluid, rectangle | circle}.
    #[getter]
    fn regions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "regions")
    }

    /// `[initial]`: velocity, temperature (a number or {value, at, gradient}).
    #[getter]
    fn initial<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "initial")
    }

    /// The enabled effects: {name: settings}; absent effects are off.
    #[getter]
    fn effects<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "effects")
    }

    /// `[numerics]` with its defaults.
    #[getter]
    fn numerics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "numerics")
    }

    /// `[run]`: end_time, output_interval, outputs.
    #[getter]
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "run")
    }

    /// Snapshot times of a run of this scene: 0, every output_interval, end_time.
    fn output_times(&self) -> Vec<f64> {
        output_times(self.inner.run.end_time, self.inner.run.output_interval)
    }

    fn __repr__(&self) -> String {
        let effects: Vec<String> = self
            .inner
            .effects
            .enabled()
            .iter()
            .map(|e| format!("'{e}'"))
            .collect();
        format!(
            "<pddo.Scene {} from '{}', effects [{}]>",
            self.inner.name,
            self.inner.source.display(),
            effects.join(", ")
        )
    }

    fn __eq__(&self, other: &Scene) -> bool {
        self.inner == other.inner
    }
}

impl Scene {
    fn table(&self) -> toml::Value {
        let table: toml::Table = self.inner.to_toml().parse().expect("to_toml writes valid TOML");
        toml::Value::Table(table)
    }

    fn part<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.table().get(key) {
            Some(value) => to_python(py, value),
            None => Ok(PyDict::new(py).into_any()),
        }
    }
}

/// The schedule of `pddo::solver::run::run`: 0, k * interval (k >= 1) below the end, and the end.
pub fn output_times(end: f64, interval: f64) -> Vec<f64> {
    let mut times = vec![0.0];
    let mut k = 1u64;
    while end > 0.0 && times.last().is_some_and(|&t| t < end * (1.0 - 1e-12)) {
        times.push((k as f64 * interval).min(end));
        k += 1;
    }
    times
}
