//! `pddo.run`, `pddo.open` and the `Result` / `Snapshot` classes: a run's snapshots as numpy
//! arrays, read from its HDF5 file (`pddo::output::read`), and its `summary.json` as a dict.

use crate::scene::{not_found, scene_error, Scene};
use crate::NumericalFailure;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pddo::output::dir::{Existing, OutputDir};
use pddo::output::read::{find_hdf5, read_hdf5, FieldValues, StoredRun, StoredSnapshot};
use pddo::scene::{OutputFormat, Scene as RustScene};
use pddo::solver::run::{Progress, RunError};
use pddo::solver::Simulation;
use pyo3::exceptions::{PyIndexError, PyKeyError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

fn pairs<'py>(py: Python<'py>, values: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let flat = values.iter().flatten().copied().collect();
    let array = Array2::from_shape_vec((values.len(), 2), flat).expect("two columns");
    PyArray2::from_owned_array(py, array)
}

fn field_array<'py>(py: Python<'py>, values: &FieldValues) -> Bound<'py, PyAny> {
    match values {
        FieldValues::Scalar(v) => PyArray1::from_slice(py, v).into_any(),
        FieldValues::Vector(v) => pairs(py, v).into_any(),
    }
}

/// The state of all points at one output time.
#[pyclass(module = "pddo", frozen)]
pub struct Snapshot {
    pub data: Arc<StoredSnapshot>,
    /// The scene's lattice spacing (m): the kernel length of `compare.interpolate`.
    #[pyo3(get)]
    pub spacing: f64,
}

#[pymethods]
impl Snapshot {
    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.data.time
    }

    /// Steps taken to reach `time` (None in files written before pddo stored it).
    #[getter]
    fn step(&self) -> Option<u64> {
        self.data.step
    }

    /// Point positions, (N, 2) float64 (m).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        pairs(py, &self.data.position)
    }

    /// 0 fluid point, 1 fictitious wall point, (N,) uint8.
    #[getter]
    fn kind<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        PyArray1::from_slice(py, &self.data.kind)
    }

    /// Index into the scene's fluids, (N,) uint8.
    #[getter]
    fn phase<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        PyArray1::from_slice(py, &self.data.phase)
    }

    /// {name: array}: (N,) for scalar fields, (N, 2) for vector fields.
    #[getter]
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, values) in &self.data.fields {
            dict.set_item(name, field_array(py, values))?;
        }
        Ok(dict)
    }

    /// Names of the fields.
    #[getter]
    fn field_names(&self) -> Vec<String> {
        self.data.fields.iter().map(|(n, _)| n.clone()).collect()
    }

    /// `snapshot["temperature"]`: one field (or "position", "kind", "phase").
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match name {
            "position" => Ok(self.position(py).into_any()),
            "kind" => Ok(self.kind(py).into_any()),
            "phase" => Ok(self.phase(py).into_any()),
            _ => self
                .data
                .fields
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| field_array(py, v))
                .ok_or_else(|| {
                    PyKeyError::new_err(format!(
                        "no field {name:?} in this snapshot (fields: {})",
                        self.field_names().join(", ")
                    ))
                }),
        }
    }

    fn __len__(&self) -> usize {
        self.data.position.len()
    }

    fn __repr__(&self) -> String {
        let fields: Vec<String> = self.field_names().iter().map(|f| format!("'{f}'")).collect();
        format!(
            "<pddo.Snapshot t={} s, {} points, fields [{}]>",
            self.data.time,
            self.data.position.len(),
            fields.join(", ")
        )
    }
}

/// A finished run: its scene, `summary` (summary.json), snapshot `times` and `snapshot(i)`.
#[pyclass(module = "pddo", frozen)]
pub struct Result {
    scene: RustScene,
    snapshots: Vec<Arc<StoredSnapshot>>,
    summary: String,
    /// The output directory, or None for a run into a temporary directory.
    #[pyo3(get)]
    out: Option<PathBuf>,
}

#[pymethods]
impl Result {
    /// The resolved scene of the run.
    #[getter]
    fn scene(&self) -> Scene {
        Scene {
            inner: self.scene.clone(),
        }
    }

    /// summary.json as a dict (empty if the directory has none).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.summary.as_str(),))
    }

    /// Snapshot times (s), (S,) float64.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let times: Vec<f64> = self.snapshots.iter().map(|s| s.time).collect();
        PyArray1::from_vec(py, times)
    }

    /// Snapshot `i` (negative counts from the end).
    fn snapshot(&self, i: isize) -> PyResult<Snapshot> {
        let n = self.snapshots.len() as isize;
        let index = if i < 0 { i + n } else { i };
        if !(0..n).contains(&index) {
            return Err(PyIndexError::new_err(format!(
                "snapshot {i} out of range ({n} snapshots)"
            )));
        }
        Ok(Snapshot {
            data: Arc::clone(&self.snapshots[index as usize]),
            spacing: self.scene.domain.spacing,
        })
    }

    fn __len__(&self) -> usize {
        self.snapshots.len()
    }

    /// `result[i]` (negative from the end) or `result[a:b:c]` (a list).
    fn __getitem__<'py>(&self, py: Python<'py>, index: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(slice) = index.cast::<pyo3::types::PySlice>() {
            let range = slice.indices(self.snapshots.len() as isize)?;
            let picked = (0..range.slicelength)
                .map(|k| self.snapshot(range.start + k as isize * range.step))
                .collect::<PyResult<Vec<Snapshot>>>()?;
            return Ok(pyo3::types::PyList::new(py, picked)?.into_any());
        }
        let i: isize = index.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "Result indices must be integers or slices, not {}",
                index
                    .get_type()
                    .name()
                    .map_or_else(|_| "?".to_string(), |n| n.to_string())
            ))
        })?;
        Ok(Bound::new(py, self.snapshot(i)?)?.into_any())
    }

    fn __iter__(slf: PyRef<'_, Self>) -> SnapshotIter {
        SnapshotIter {
            snapshots: slf.snapshots.clone(),
            spacing: slf.scene.domain.spacing,
            next: 0,
        }
    }

    fn __reversed__(slf: PyRef<'_, Self>) -> SnapshotIter {
        SnapshotIter {
            snapshots: slf.snapshots.iter().rev().cloned().collect(),
            spacing: slf.scene.domain.spacing,
            next: 0,
        }
    }

    fn __repr__(&self) -> String {
        let out = self.out.as_ref().map_or_else(
            || "a temporary directory".to_string(),
            |p| format!("'{}'", p.display()),
        );
        format!(
            "<pddo.Result {}: {} snapshots from {out}>",
            self.scene.name,
            self.snapshots.len()
        )
    }
}

/// Iterator over a `Result`'s snapshots.
#[pyclass(module = "pddo")]
pub struct SnapshotIter {
    snapshots: Vec<Arc<StoredSnapshot>>,
    spacing: f64,
    next: usize,
}

#[pymethods]
impl SnapshotIter {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&mut self) -> Option<Snapshot> {
        let data = Arc::clone(self.snapshots.get(self.next)?);
        self.next += 1;
        Some(Snapshot {
            data,
            spacing: self.spacing,
        })
    }
}

fn os_error(e: impl std::fmt::Display) -> PyErr {
    PyOSError::new_err(e.to_string())
}

fn result_from(py: Python<'_>, stored: StoredRun, summary: String, out: Option<PathBuf>) -> PyResult<Result> {
    let scene =
        RustScene::from_toml_str(&stored.scene, &stored.path, &[]).map_err(|e| scene_error(py, &e))?;
    Ok(Result {
        scene,
        snapshots: stored.snapshots.into_iter().map(Arc::new).collect(),
        summary,
        out,
    })
}

fn read_summary(dir: &Path) -> PyResult<String> {
    let path = dir.join("summary.json");
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok(text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok("{}".to_string()),
        Err(e) => Err(os_error(format!("{}: {e}", path.display()))),
    }
}

/// Read a finished run: its output directory (its NAME.h5 and summary.json) or its `.h5` file
/// (and the summary.json beside it).
#[pyfunction]
pub fn open(py: Python<'_>, run: PathBuf) -> PyResult<Result> {
    if !run.exists() {
        return Err(not_found(&run));
    }
    let (path, dir) = if run.is_dir() {
        (find_hdf5(&run).map_err(os_error)?, run.clone())
    } else {
        let dir = run.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        (run.clone(), dir)
    };
    let stored = py.detach(|| read_hdf5(&path)).map_err(os_error)?;
    let summary = read_summary(&dir)?;
    result_from(py, stored, summary, Some(dir))
}

/// Run `work` on a new thread that is one of the workers of its own rayon pool (as the `pddo`
/// binary's main thread is), so that with one thread no parallel loop is handed to another
/// thread and waited for (1.66x at one thread for the binary). The caller's (Python's) thread
/// waits for it, released every [`SIGNAL_POLL`] to run Python's signal handlers: when one
/// raises (Ctrl-C: KeyboardInterrupt), `stop` is set, the run ends after its current step with
/// a final snapshot, and that exception is returned beside the run's outcome. A pool of
/// RAYON_NUM_THREADS threads (default: all cores) ends with the worker.
fn with_worker_thread<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> std::result::Result<T, PyErrState> + Send,
) -> (std::result::Result<T, PyErrState>, Option<PyErr>) {
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let pool = rayon::ThreadPoolBuilder::new()
                .use_current_thread()
                .build()
                .map_err(|e| PyErrState::Io(format!("the thread pool: {e}")))?;
            pool.install(work)
        });
        let mut interrupt = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(SIGNAL_POLL));
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    interrupt = Some(e);
                }
            }
        }
        let outcome = worker
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (outcome, interrupt)
    })
}

/// How often a waiting `run` lets Python handle signals.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Run `scene` to its end time. With `out`, write the scene's outputs there (HDF5 is always
/// written, since the result is read from it); without, run in a temporary directory with HDF5
/// only, removed once read. `progress` shows a bar on a terminal, plain lines otherwise. Ctrl-C
/// (any signal whose Python handler raises) ends the run after its current step with a final
/// snapshot and summary.json `"status": "interrupted"`, as the CLI's SIGINT does, and raises.
#[pyfunction]
#[pyo3(signature = (scene, out = None, progress = true))]
pub fn run(py: Python<'_>, scene: &Scene, out: Option<PathBuf>, progress: bool) -> PyResult<Result> {
    let mut rust_scene = scene.inner.clone();
    let temporary = match out {
        Some(_) => None,
        None => Some(tempfile::tempdir().map_err(os_error)?),
    };
    let dir = match (&out, &temporary) {
        (Some(dir), _) => dir.clone(),
        (None, Some(t)) => t.path().to_path_buf(),
        (None, None) => unreachable!("a temporary directory is made without out"),
    };
    if temporary.is_some() {
        rust_scene.run.outputs = vec![OutputFormat::Hdf5];
    } else if !rust_scene.run.outputs.contains(&OutputFormat::Hdf5) {
        rust_scene.run.outputs.push(OutputFormat::Hdf5);
    }
    let progress = match (progress, std::io::stderr().is_terminal()) {
        (false, _) => Progress::Quiet,
        (true, true) => Progress::Bar,
        (true, false) => Progress::Lines,
    };
    let stop = AtomicBool::new(false);
    let work = || -> std::result::Result<(String, StoredRun), PyErrState> {
        let mut sim = Simulation::new(rust_scene).map_err(PyErrState::Scene)?;
        let claimed = OutputDir::claim(&dir, &sim.scene.name, Existing::Replace)
            .map_err(|e| PyErrState::Run(RunError::Dir(e)))?;
        let report =
            pddo::solver::run::run_in(&mut sim, &claimed, progress, &stop).map_err(PyErrState::Run)?;
        let stored = find_hdf5(&dir)
            .and_then(|path| read_hdf5(&path))
            .map_err(|e| PyErrState::Io(e.to_string()))?;
        Ok((report.summary.to_string(), stored))
    };
    let (outcome, interrupt) = with_worker_thread(py, &stop, work);
    if let Some(interrupt) = interrupt {
        return Err(interrupt);
    }
    let (summary, stored) = outcome.map_err(|e| match e {
        PyErrState::Scene(e) => scene_error(py, &e),
        PyErrState::Run(RunError::Numerical(e)) => NumericalFailure::new_err(e.to_string()),
        PyErrState::Run(e) => os_error(e),
        PyErrState::Io(e) => os_error(e),
    })?;
    result_from(py, stored, summary, out)
}

/// Errors made without the GIL, turned into Python exceptions after it is taken back.
enum PyErrState {
    Scene(pddo::scene::SceneError),
    Run(RunError),
    Io(String),
}
