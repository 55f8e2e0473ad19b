//! `pddo study SCENE --param KEY=V1,V2,... [--metric NAME] [--reference analytic|finest]`: what
//! accuracy costs in time. Runs the scene over the grid of parameter values (the cartesian
//! product of every `--param`, one run after the other on the study's `--threads`, each as its
//! own `pddo run` process so that its peak memory is its own), and for each run records the
//! metric, its reference, the error, the wall time, the point count and the peak memory (the
//! run's `peak_memory_bytes`, Linux VmHWM). Writes `study.csv` and `study.json`, then the plots
//! by `python -m pddo.study` (matplotlib). Metrics (from each run's `summary.json`; a scene's
//! natural one is the first that applies, in this order):
//!
//! | metric | value | analytic reference | error |
//! |---|---|---|---|
//! | `contact_angle` (wetting) | `contact_angle_deg.NAME` at equilibrium: a damped-sinusoid fit after t_end / 4 (`analysis/equilibrium.rs`) | the prescribed angle | \|value − ref\| (degrees) |
//! | `marangoni_traction` (Marangoni without flow) | final `marangoni_traction_magnitude` | \|dgamma/dT\| \|G\| (G the imposed gradient) | relative |
//! | `migration_plateau` (one migrating drop) | mean `U_star` over 1 <= t* <= 2 (the last half when t* < 2) | none | relative |
//! | `pressure_jump` (a drop under surface tension) | `pressure_jump.NAME` at equilibrium the same way | gamma / R, R the final area-equivalent radius | relative |
//! | `radius` (a drop) | final `fluids.NAME.radius` | the initial radius (area conserved) | relative |
//!
//! NAME is the wetting fluid, or the second fluid. `--reference finest` takes the value of the
//! finest run (smallest `domain.spacing`) as the reference of every run; the migration plateau
//! has only this one. The order is the least-squares slope of log(error) against log(spacing)
//! over the runs with a positive error. Each run's `status` is `ok`, `failed` (stopped early; a
//! metric it has is kept) or `no_metric` (finished without a value of the metric; `note` says
//! why); only `ok` runs enter the reference, the order and the plots. Usage: `docs/cli.md`.

use pddo::physics::flow::Flow;
use pddo::physics::marangoni::Marangoni;
use pddo::physics::surface_tension::SurfaceTension;
use pddo::physics::wetting::Wetting;
use pddo::scene::{Scene, SceneError};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where the reference value of the metric comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Reference {
    /// The analytic target of the validation case.
    Analytic,
    /// The finest run of the study.
    Finest,
}

/// A metric of the table in the module header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    ContactAngle,
    MarangoniTraction,
    MigrationPlateau,
    PressureJump,
    Radius,
}

impl Metric {
    pub const ALL: [Metric; 5] = [
        Metric::ContactAngle,
        Metric::MarangoniTraction,
        Metric::MigrationPlateau,
        Metric::PressureJump,
        Metric::Radius,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Metric::ContactAngle => "contact_angle",
            Metric::MarangoniTraction => "marangoni_traction",
            Metric::MigrationPlateau => "migration_plateau",
            Metric::PressureJump => "pressure_jump",
            Metric::Radius => "radius",
        }
    }

    /// Whether the metric applies to the scene.
    fn applies(self, scene: &Scene) -> bool {
        let drop = scene.fluids.len() >= 2 && Flow::of(scene).is_some();
        match self {
            Metric::ContactAngle => Wetting::of(scene).is_some(),
            Metric::MarangoniTraction => Marangoni::of(scene).is_some() && Flow::of(scene).is_none(),
            Metric::MigrationPlateau => Marangoni::of(scene).is_some() && drop,
            Metric::PressureJump => SurfaceTension::of(scene).is_some() && drop,
            Metric::Radius => drop,
        }
    }

    /// The natural metric of a scene, or `--metric NAME` checked against it.
    pub fn choose(scene: &Scene, name: Option<&str>) -> Result<Metric, SceneError> {
        let key = "(study) --metric";
        match name {
            None => Metric::ALL.into_iter().find(|m| m.applies(scene)).ok_or_else(|| {
                SceneError::new(
                    &scene.source,
                    key,
                    "no study metric applies to this scene (a drop with flow, wetting or Marangoni \
                     is needed; for heat alone use `pddo crosscheck heat`)",
                )
            }),
            Some(n) => {
                let metric = Metric::ALL.into_iter().find(|m| m.name() == n).ok_or_else(|| {
                    let names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
                    SceneError::new(
                        &scene.source,
                        key,
                        format!("unknown metric `{n}`; expected one of: {}", names.join(", ")),
                    )
                })?;
                if metric.applies(scene) {
                    Ok(metric)
                } else {
                    Err(SceneError::new(
                        &scene.source,
                        key,
                        format!("metric `{n}` does not apply to this scene"),
                    ))
                }
            }
        }
    }

    /// (value, analytic reference) from a run's summary; None for a reference it lacks.
    pub fn evaluate(self, scene: &Scene, summary: &Value) -> Result<(f64, Option<f64>), String> {
        let series = &summary["series"];
        let final_ = &summary["final"];
        let name = match pddo::physics::wetting::Wetting::of(&scene) {
            Some(w) => scene.fluids[w.fluid].name.clone(),
            None => scene.fluids.get(1).map_or(String::new(), |f| f.name.clone()),
        };
        let late = |key: &str| late_mean(series, key);
        Ok(match self {
            Metric::ContactAngle => {
                let prescribed = pddo::physics::wetting::Wetting::of(&scene).map(|w| w.contact_angle);
                (late(&format!("contact_angle_deg.{name}"))?, prescribed)
            }
            Metric::MarangoniTraction => {
                let value = number(final_, "marangoni_traction_magnitude")?;
                let law =
                    pddo::physics::marangoni::SurfaceTensionLaw::of(scene).ok_or("no surface tension")?;
                let g = pddo::physics::marangoni::imposed_gradient(scene).norm();
                (value, Some(law.temperature_coefficient.abs() * g))
            }
            Metric::MigrationPlateau => (plateau(series)?, None),
            Metric::PressureJump => {
                let gamma = SurfaceTension::of(scene).map_or(0.0, |s| s.coefficient);
                let radius = number(final_, &format!("fluids.{name}.radius"))?;
                (late(&format!("pressure_jump.{name}"))?, Some(gamma / radius))
            }
            Metric::Radius => {
                let radii = values(series, &format!("fluids.{name}.radius"))?;
                (
                    number(final_, &format!("fluids.{name}.radius"))?,
                    radii.first().copied(),
                )
            }
        })
    }

    /// Absolute error for angles, relative otherwise.
    pub fn error(self, value: f64, reference: f64) -> f64 {
        match self {
            Metric::ContactAngle => (value - reference).abs(),
            _ => ((value - reference) / reference).abs(),
        }
    }
}

/// A dotted key of a JSON object.
fn lookup<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    key.split('.').try_fold(v, |v, part| v.get(part))
}

fn number(v: &Value, key: &str) -> Result<f64, String> {
    lookup(v, key)
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("summary.json has no number `{key}`"))
}

fn values(series: &Value, key: &str) -> Result<Vec<f64>, String> {
    lookup(series, key)
        .and_then(Value::as_array)
        .map(|a| a.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
        .ok_or_else(|| format!("summary.json has no series `{key}`"))
}

fn late_mean(series: &Value, key: &str) -> Result<f64, String> {
    let time = values(series, "time")?;
    let v = values(series, key)?;
    pddo::analysis::equilibrium::equilibrium(&time, &v)
        .map(|e| e.value)
        .ok_or_else(|| format!("series `{key}` has no finite value late in the run (none after t_end / 4)"))
}

/// Mean U* over 1 <= t* <= 2, or over the last half of the run when it ends before t* = 2.
fn plateau(series: &Value) -> Result<f64, String> {
    let t = values(series, "t_star")?;
    let u = values(series, "U_star")?;
    let end = t.last().copied().unwrap_or(0.0);
    let (from, to) = if end >= 2.0 { (1.0, 2.0) } else { (0.5 * end, end) };
    let kept: Vec<f64> = t
        .iter()
        .zip(&u)
        .filter(|(t, _)| **t >= from - 1e-9 && **t <= to + 1e-9)
        .map(|(_, u)| *u)
        .collect();
    if kept.is_empty() {
        return Err("series U_star is empty".into());
    }
    Ok(kept.iter().sum::<f64>() / kept.len() as f64)
}

/// Least-squares slope of log(error) against log(spacing) over the positive errors.
pub fn fitted_order(spacing: &[f64], error: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = spacing
        .iter()
        .zip(error)
        .filter(|(h, e)| **h > 0.0 && **e > 0.0 && e.is_finite())
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    let distinct = pts.iter().any(|p| (p.0 - pts[0].0).abs() > 1e-12);
    if pts.len() < 2 || !distinct {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

/// The cartesian product of the parameter values, as `--set` strings per run.
pub fn grid(params: &[(String, Vec<String>)]) -> Vec<Vec<String>> {
    params.iter().fold(vec![Vec::new()], |runs, (key, vals)| {
        runs.iter()
            .flat_map(|run| {
                vals.iter().map(move |v| {
                    let mut r = run.clone();
                    r.push(format!("{key}={v}"));
                    r
                })
            })
            .collect()
    })
}

/// Parse `KEY=V1,V2,...`; commas inside brackets or braces belong to a value (`KEY=[1, 2],[3, 4]`).
pub fn parse_param(arg: &str) -> Result<(String, Vec<String>), String> {
    let (key, vals) = arg
        .split_once('=')
        .ok_or_else(|| format!("--param {arg}: expected KEY=V1,V2,..."))?;
    let mut depth = 0i32;
    let vals: Vec<String> = vals
        .split(|c: char| {
            match c {
                '[' | '{' => depth += 1,
                ']' | '}' => depth -= 1,
                _ => {}
            }
            c == ',' && depth == 0
        })
        .map(|v| v.trim().to_string())
        .filter(|v| !v.is_empty())
        .collect();
    if key.trim().is_empty() || vals.is_empty() {
        return Err(format!("--param {arg}: expected KEY=V1,V2,..."));
    }
    Ok((key.trim().to_string(), vals))
}

/// What `pddo study` is asked to do.
#[derive(Debug, Clone)]
pub struct Request {
    pub scene: PathBuf,
    pub params: Vec<(String, Vec<String>)>,
    pub metric: Option<String>,
    pub reference: Reference,
    pub set: Vec<String>,
    pub out: PathBuf,
    pub quiet: bool,
    /// `pddo run --force` for every run.
    pub force: bool,
    /// Worker threads of every run (`pddo --threads`); None: the run's own default.
    pub threads: Option<usize>,
}

/// Why a study stopped.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("{0}")]
    Run(String),
    /// `pddo run` refused one of the study's scenes before it started (exit 2).
    #[error("{0}")]
    Refused(String),
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Run the study: every run, the table, `study.csv`, `study.json`; returns the JSON.
pub fn run(request: &Request, pddo: &Path) -> Result<Value, StudyError> {
    let runs = grid(&request.params);
    let mut scenes = Vec::new();
    for sets in &runs {
        let all: Vec<String> = request.set.iter().chain(sets).cloned().collect();
        scenes.push(pddo::load_scene(&request.scene, &all)?);
    }
    let metric = Metric::choose(&scenes[0], request.metric.as_deref())?;
    if request.reference == Reference::Analytic && metric == Metric::MigrationPlateau {
        return Err(StudyError::Scene(SceneError::new(
            &request.scene,
            "(study) --reference",
            "the migration plateau has no analytic reference; use --reference finest",
        )));
    }
    std::fs::create_dir_all(&request.out).map_err(io(&request.out))?;
    let mut rows = Vec::new();
    for (k, (sets, scene)) in runs.iter().zip(&scenes).enumerate() {
        let dir = request.out.join(format!("run_{k:03}"));
        if !request.quiet {
            eprintln!("study: run {}/{}: {}", k + 1, runs.len(), sets.join(" "));
        }
        let mut cmd = Command::new(pddo);
        cmd.arg("run")
            .arg(&request.scene)
            .arg("--out")
            .arg(&dir)
            .arg("--quiet");
        if let Some(n) = request.threads {
            cmd.arg("--threads").arg(n.to_string());
        }
        if request.force {
            cmd.arg("--force");
        }
        for s in request.set.iter().chain(sets) {
            cmd.arg("--set").arg(s);
        }
        cmd.arg("--set").arg("run.outputs=[]");
        let status = cmd
            .status()
            .map_err(|e| StudyError::Run(format!("cannot start {}: {e}", pddo.display())))?;
        let summary_path = dir.join("summary.json");
        if status.code() == Some(2) && !summary_path.exists() {
            return Err(StudyError::Refused(format!(
                "run {} of {} ({}): `pddo run` refused its scene before it started (its error is above)",
                k + 1,
                runs.len(),
                sets.join(" ")
            )));
        }
        let text = std::fs::read_to_string(&summary_path).map_err(io(&summary_path))?;
        let summary: Value = serde_json::from_str(&text)
            .map_err(|e| StudyError::Run(format!("{}: {e}", summary_path.display())))?;
        let (value, analytic, state, note) = match (status.success(), metric.evaluate(scene, &summary)) {
            (true, Ok((v, a))) => (v, a, "ok", None),
            (false, Ok((v, a))) => (v, a, "failed", None),
            (true, Err(e)) => (f64::NAN, None, "no_metric", Some(e)),
            (false, Err(e)) => (f64::NAN, None, "failed", Some(e)),
        };
        if let (Some(note), false) = (&note, request.quiet) {
            eprintln!("study: run {}: {state}: {note}", k + 1);
        }
        rows.push(json!({
            "run": dir.file_name().and_then(|n| n.to_str()),
            "set": sets,
            "spacing": scene.domain.spacing,
            "horizon": scene.domain.horizon,
            "points": summary["points"]["fluid"],
            "steps": summary["steps"],
            "wall_seconds": summary["wall_seconds"],
            "peak_memory_bytes": summary["peak_memory_bytes"],
            "status": state,
            "note": note,
            "value": value,
            "analytic": analytic,
        }));
    }
    let finest = rows
        .iter()
        .filter(|r| r["status"] == "ok")
        .min_by(|a, b| {
            let h = |r: &Value| r["spacing"].as_f64().unwrap_or(f64::INFINITY);
            h(a).total_cmp(&h(b))
        })
        .map(|r| r["value"].as_f64().unwrap_or(f64::NAN));
    for row in &mut rows {
        let reference = match request.reference {
            Reference::Analytic => row["analytic"].as_f64(),
            Reference::Finest => finest,
        };
        let value = row["value"].as_f64().unwrap_or(f64::NAN);
        row["reference"] = json!(reference);
        row["error"] = json!(reference.map(|r| metric.error(value, r)));
    }
    let (spacing, error): (Vec<f64>, Vec<f64>) = rows
        .iter()
        .filter(|r| r["status"] == "ok")
        .map(|r| {
            (
                r["spacing"].as_f64().unwrap_or(0.0),
                r["error"].as_f64().unwrap_or(f64::NAN),
            )
        })
        .unzip();
    let study = json!({
        "scene": request.scene,
        "metric": metric.name(),
        "reference": match request.reference { Reference::Analytic => "analytic", Reference::Finest => "finest" },
        "order": fitted_order(&spacing, &error),
        "runs": rows,
    });
    let json_path = request.out.join("study.json");
    let text = serde_json::to_string_pretty(&study).expect("plain JSON");
    pddo::output::write_atomic(&json_path, text.as_bytes()).map_err(io(&json_path))?;
    let csv_path = request.out.join("study.csv");
    pddo::output::write_atomic(&csv_path, csv(&study).as_bytes()).map_err(io(&csv_path))?;
    Ok(study)
}

/// The runs as CSV, one row per run (RFC 4180 quoting by the `csv` crate).
pub fn csv(study: &Value) -> String {
    const COLUMNS: [&str; 12] = [
        "run",
        "set",
        "spacing",
        "horizon",
        "points",
        "steps",
        "wall_seconds",
        "peak_memory_bytes",
        "status",
        "value",
        "reference",
        "error",
    ];
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COLUMNS).expect("writes to memory");
    let empty = Vec::new();
    for r in study["runs"].as_array().unwrap_or(&empty) {
        let row = COLUMNS.map(|k| match (k, &r[k]) {
            ("set", Value::Array(sets)) => sets
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join(" "),
            (_, Value::Null) => String::new(),
            (_, Value::String(s)) => s.clone(),
            (_, v) => v.to_string(),
        });
        w.write_record(&row).expect("writes to memory");
    }
    String::from_utf8(w.into_inner().expect("writes to memory")).expect("the fields are UTF-8")
}
