//! Driving a run: time loop, snapshots at the output times, progress, `summary.json`.
//!
//! Snapshots are written at t = 0, every `run.output_interval` and at `run.end_time`; the step is
//! shortened to land on them exactly. Diagnostics are recorded at every snapshot. On a numerical
//! failure the outputs written so far are closed properly (the last good snapshot is kept) and
//! the summary records the failure. A stop request (the `pddo` binary sets it on SIGINT and
//! SIGTERM) ends the run after the current step with a snapshot of that state and the summary
//! `"status": "interrupted"`, from which `--restart` continues. A write error (a full disk)
//! ends the run with the summary `"status": "io_error"`; the HDF5 file stays `.partial`.

use crate::output::dir::{DirError, Existing, OutputDir};
use crate::output::{write_atomic, OutputError, OutputSet, SeriesInfo, Snapshot};
use crate::solver::{NumericalFailure, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Map, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// An indicatif bar (terminals).
    Bar,
    /// A plain line per snapshot (logs, CI).
    Lines,
    /// Nothing.
    Quiet,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Dir(#[from] DirError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("{path}: {source}")]
    Summary { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Numerical(#[from] NumericalFailure),
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub summary: Value,
    pub files: Vec<PathBuf>,
    /// A stop request ended the run before the scene's end time.
    pub interrupted: bool,
}

/// Time series of the diagnostics, one entry per snapshot.
#[derive(Debug, Default)]
struct Series {
    time: Vec<f64>,
    columns: Vec<(String, Vec<Value>)>,
}

impl Series {
    fn record(&mut self, time: f64, values: &[(String, Value)]) {
        self.time.push(time);
        for (name, value) in values {
            match self.columns.iter_mut().find(|(n, _)| n == name) {
                Some((_, column)) => column.push(value.clone()),
                None => self.columns.push((name.clone(), vec![value.clone()])),
            }
        }
    }

    fn to_json(&self) -> Value {
        let mut map = Map::new();
        map.insert("time".into(), json!(self.time));
        for (name, values) in &self.columns {
            insert_dotted(&mut map, name, json!(values));
        }
        Value::Object(map)
    }
}

/// Insert `value` at the dotted path `name` ("fluids.drop.area") of a JSON object.
fn insert_dotted(map: &mut Map<String, Value>, name: &str, value: Value) {
    match name.split_once('.') {
        None => {
            map.insert(name.to_string(), value);
        }
        Some((head, rest)) => {
            let entry = map
                .entry(head.to_string())
                .or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(inner) = entry {
                insert_dotted(inner, rest, value);
            }
        }
    }
}

/// Run `sim` to the scene's end time, writing outputs and `summary.json` into `out_dir`, which
/// is claimed for the run (the results of an earlier run in it are replaced).
pub fn run(sim: &mut Simulation, out_dir: &Path, progress: Progress) -> Result<RunReport, RunError> {
    let dir = OutputDir::claim(out_dir, &sim.scene.name, Existing::Replace)?;
    run_in(sim, &dir, progress, &AtomicBool::new(false))
}

/// Run `sim` in the claimed `dir` to the scene's end time, or until `stop` is set: then the
/// current step is finished and its state written as the last snapshot. A write error ends the
/// run: the HDF5 file keeps its `.partial` name and the summary says `"status": "io_error"`
/// (written into the room [`Reserve`] kept for it).
pub fn run_in(
    sim: &mut Simulation,
    dir: &OutputDir,
    progress: Progress,
    stop: &AtomicBool,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let scene = sim.scene.clone();
    let out_dir = dir.path();
    let summary_path = out_dir.join("summary.json");
    let reserve = Reserve::create(out_dir).map_err(|(path, source)| RunError::Summary { path, source })?;
    let fluids: Vec<&str> = scene.fluids.iter().map(|f| f.name.as_str()).collect();
    let (time_at_start, steps_at_start) = (sim.time, sim.steps);
    let mut series = Series::default();
    let outcome = OutputSet::create(
        out_dir,
        &SeriesInfo {
            name: &scene.name,
            formats: &scene.run.outputs,
            scene_toml: &scene.to_toml(),
            fluids: &fluids,
            vtk_encoding: scene.run.vtk_encoding,
        },
    )
    .and_then(|mut outputs| {
        let ending = march(sim, &mut outputs, &mut series, progress, stop)?;
        Ok((ending, outputs.finish()?))
    });
    let wall_seconds = started.elapsed().as_secs_f64();
    let steps = sim.steps - steps_at_start;
    let restart = sim.restarted_from.as_ref().map(|source| {
        json!({ "source": source.display().to_string(), "time": time_at_start, "step": steps_at_start })
    });
    let (status, failure) = match &outcome {
        Ok((Ending::Done, _)) => ("ok", None),
        Ok((Ending::Interrupted, _)) => ("interrupted", None),
        Ok((Ending::Failed(e), _)) => ("failed", Some(e.to_string())),
        Err(e) => ("io_error", Some(e.to_string())),
    };
    let summary = summary_json(
        sim,
        &series,
        steps,
        wall_seconds,
        (status, failure),
        restart.clone(),
    );
    let text = serde_json::to_string_pretty(&summary).expect("summary is plain JSON");
    reserve.release();
    // the summary first: without it the HDF5 file keeps its `.partial` name
    write_atomic(&summary_path, text.as_bytes()).map_err(|source| RunError::Summary {
        path: summary_path.clone(),
        source,
    })?;
    let (ending, finished) = outcome?;
    let files = finished.publish().map_err(|e| {
        let failed = summary_json(
            sim,
            &series,
            steps,
            wall_seconds,
            ("io_error", Some(e.to_string())),
            restart,
        );
        let text = serde_json::to_string_pretty(&failed).expect("summary is plain JSON");
        let _ = write_atomic(&summary_path, text.as_bytes());
        RunError::from(e)
    })?;
    match (ending, files) {
        (Ending::Failed(e), _) => Err(RunError::Numerical(e)),
        (ending, files) => Ok(RunReport {
            summary,
            files: files.into_iter().chain([summary_path]).collect(),
            interrupted: matches!(ending, Ending::Interrupted),
        }),
    }
}

/// How the time loop ended.
enum Ending {
    /// At the scene's end time.
    Done,
    /// By the stop request, with a snapshot of the state it stopped at.
    Interrupted,
    /// A numerical failure (the snapshots before it are written).
    Failed(NumericalFailure),
}

/// The time loop from the first snapshot to the end time, the stop request or a failure.
fn march(
    sim: &mut Simulation,
    outputs: &mut OutputSet,
    series: &mut Series,
    progress: Progress,
    stop: &AtomicBool,
) -> Result<Ending, OutputError> {
    let end = sim.scene.run.end_time;
    let interval = sim.scene.run.output_interval;
    let snapshot = |sim: &mut Simulation, outputs: &mut OutputSet, series: &mut Series| {
        sim.refresh_outputs();
        series.record(sim.time, &sim.diagnostics());
        write_snapshot(sim, outputs)
    };
    snapshot(sim, outputs, series)?;
    let mut next_output = first_output_after(sim.time, interval);
    let mut reporter = Reporter::new(progress, sim.time, end, sim.steps);
    let mut ending = Ending::Done;
    while sim.time < end * (1.0 - 1e-12) {
        let target = (next_output as f64 * interval).min(end);
        let (dt, reached) = step_towards(sim.time_step(), target - sim.time);
        if let Err(e) = sim.step(dt) {
            ending = Ending::Failed(e);
            break;
        }
        if reached {
            sim.time = target;
            snapshot(sim, outputs, series).inspect_err(|_| reporter.finish())?;
            next_output += 1;
        }
        reporter.step(sim, reached);
        if stop.load(Ordering::Relaxed) && sim.time < end * (1.0 - 1e-12) {
            if !reached {
                snapshot(sim, outputs, series).inspect_err(|_| reporter.finish())?;
            }
            ending = Ending::Interrupted;
            break;
        }
    }
    reporter.finish();
    Ok(ending)
}

/// Room on the output's file system for the summary: a file of [`Reserve::BYTES`] made before
/// the first snapshot and removed just before `summary.json` is written, so that a run ended by
/// a full disk can still say so.
struct Reserve {
    path: PathBuf,
}

impl Reserve {
    const BYTES: usize = 256 * 1024;

    /// `DIR/.summary.json.reserve`, made exclusively (a stale one, of a killed run in this
    /// claimed directory, is removed first; a symbolic link there is removed, not followed).
    fn create(dir: &Path) -> Result<Reserve, (PathBuf, std::io::Error)> {
        let path = dir.join(".summary.json.reserve");
        let fail = |e| (path.clone(), e);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(fail(e)),
            _ => {}
        }
        let made = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .and_then(|mut file| file.write_all(&vec![0; Reserve::BYTES]));
        match made {
            Ok(()) => Ok(Reserve { path }),
            Err(e) => {
                let _ = std::fs::remove_file(&path);
                Err(fail(e))
            }
        }
    }

    /// Give the room back (a failure leaves it for the next claim of the directory to remove).
    fn release(self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Index k of the first output time k * interval after `time` (1 at t = 0; after a restart
/// from a snapshot at an output time, the next one).
/// The step to take with `nominal` the time step and `remaining` the time to the next output,
/// and whether it reaches that output. A remainder within 1e-9 of the nominal step is the
/// nominal step: the steps, and so the results, do not depend on rounding in the accumulated
/// time (a continued run takes the steps of the uninterrupted one), and no sliver of a step is
/// left before an output.
fn step_towards(nominal: f64, remaining: f64) -> (f64, bool) {
    if remaining <= nominal * (1.0 + 1e-9) {
        (
            if remaining < nominal * (1.0 - 1e-9) {
                remaining
            } else {
                nominal
            },
            true,
        )
    } else {
        (nominal, false)
    }
}

fn first_output_after(time: f64, interval: f64) -> u64 {
    (time / interval * (1.0 + 1e-12)).floor() as u64 + 1
}

/// Write the current state (the derived fields refreshed by the caller).
fn write_snapshot(sim: &Simulation, outputs: &mut OutputSet) -> Result<(), OutputError> {
    let fields = sim.fields.output();
    outputs.write(&Snapshot {
        time: sim.time,
        step: sim.steps,
        position: &sim.points.position,
        kind: &sim.points.kind,
        phase: &sim.points.phase,
        fields: &fields,
    })
}

fn summary_json(
    sim: &Simulation,
    series: &Series,
    steps: u64,
    wall_seconds: f64,
    (status, failure): (&str, Option<String>),
    restart: Option<Value>,
) -> Value {
    let mut final_values = Map::new();
    for (name, value) in sim.diagnostics() {
        insert_dotted(&mut final_values, &name, value);
    }
    let n_fluid = sim.points.n_fluid;
    json!({
        "name": sim.scene.name,
        "version": env!("CARGO_PKG_VERSION"),
        "status": status,
        "failure": failure,
        "restart": restart,
        "points": { "fluid": n_fluid, "wall": sim.points.n_wall() },
        "steps": steps,
        "time_step": sim.time_step(),
        "dt_limits": sim.dt_limits(),
        "end_time": sim.time,
        "wall_seconds": wall_seconds,
        "point_steps_per_second": if wall_seconds > 0.0 { n_fluid as f64 * steps as f64 / wall_seconds } else { 0.0 },
        "threads": rayon::current_num_threads(),
        "peak_memory_bytes": peak_memory_bytes(),
        "effects": sim.plan.effects,
        "fields": sim.fields.names(),
        "degenerate_families": sim.operators.degenerate.len(),
        "timings": sim.timings.parts().iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<Map<String, Value>>(),
        "series": series.to_json(),
        "final": final_values,
    })
}

/// Progress display: a bar redrawn at most every 0.2 s, or a plain line per snapshot and at
/// most every 10 s between snapshots.
struct Reporter {
    progress: Progress,
    bar: ProgressBar,
    /// Time and step count the run started from (not 0 after a restart).
    start: f64,
    end: f64,
    start_steps: u64,
    started: Instant,
    last: Instant,
}

impl Reporter {
    fn new(progress: Progress, start: f64, end: f64, start_steps: u64) -> Reporter {
        let bar = if progress == Progress::Bar && end > start {
            let bar = ProgressBar::new(1_000_000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% {msg} [{elapsed_precise} < {eta_precise}]",
                )
                .expect("valid template"),
            );
            bar
        } else {
            ProgressBar::hidden()
        };
        let now = Instant::now();
        Reporter {
            progress,
            bar,
            start,
            end,
            start_steps,
            started: now,
            last: now,
        }
    }

    /// Called after every step; `snapshot` tells whether one was just written.
    fn step(&mut self, sim: &Simulation, snapshot: bool) {
        let since = self.last.elapsed().as_secs_f64();
        let due = match self.progress {
            Progress::Bar => since > 0.2 || snapshot,
            Progress::Lines => snapshot || since > 10.0,
            Progress::Quiet => false,
        };
        if !due {
            return;
        }
        self.last = Instant::now();
        let elapsed = self.started.elapsed().as_secs_f64();
        let rate = (sim.steps - self.start_steps) as f64 / elapsed.max(1e-9);
        match self.progress {
            Progress::Bar => {
                self.bar
                    .set_position(((sim.time - self.start) / (self.end - self.start) * 1e6) as u64);
                self.bar
                    .set_message(format!("t = {:.4e} s, {:.0} steps/s", sim.time, rate));
            }
            Progress::Lines => {
                let eta = if sim.time > self.start {
                    elapsed * (self.end - sim.time) / (sim.time - self.start)
                } else {
                    0.0
                };
                eprintln!(
                    "t = {:.6e} s / {:.6e} s  step {}  {:.0} steps/s  ETA {:.1} s",
                    sim.time, self.end, sim.steps, rate, eta
                );
            }
            Progress::Quiet => {}
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// The peak resident set size of this process (Linux `VmHWM`), if the platform reports it.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
