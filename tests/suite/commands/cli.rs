//! The `pddo` binary end to end: check, run, exit codes, outputs, summary.

use crate::common::{pddo_bin, repo};
use std::process::{Command, Output};

fn pddo(args: &[&str]) -> Output {
    Command::new(pddo_bin())
        .args(args)
        .current_dir(repo())
        .output()
        .expect("pddo runs")
}

/// `pddo run cases/marangoni_layer.toml --out OUT --quiet --set S...`
fn run_layer(out: &std::path::Path, sets: &[&str]) -> Output {
    let mut args = vec![
        "run",
        "cases/marangoni_layer.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    for s in sets {
        args.extend(["--set", s]);
    }
    pddo(&args)
}

fn read_summary(out: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn check_prints_terms_fields_limits_and_counts() {
    let o = pddo(&["check", "cases/marangoni_layer.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("effects: heat"), "{text}");
    assert!(text.contains("Eqs. 111-112"), "{text}");
    assert!(text.contains("temperature"), "{text}");
    assert!(text.contains("Crank-Nicolson"), "{text}");
    assert!(text.contains("4096 fluid (left 2048, right 2048)"), "{text}");
    // 0.01 s between outputs in steps of at most 0.2 dx L / (pi alpha) = 3.44e-4 s
    assert!(text.contains("3.3333e-4 s"), "Crank-Nicolson step: {text}");
    let o = pddo(&[
        "check",
        "cases/marangoni_layer.toml",
        "--set",
        "numerics.heat_scheme=\"explicit\"",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("forward Euler at 0.9 x 2 / rho(A)"), "{text}");
}

#[test]
fn scene_without_heat_has_no_temperature_and_no_thermal_limit() {
    let o = pddo(&["check", "cases/marangoni_layer.toml", "--set", "effects={}"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(!text.contains("temperature"), "{text}");
    assert!(!text.contains("Eq. 126"), "{text}");
    assert!(text.contains("effects: none"), "{text}");
}

#[test]
fn run_writes_series_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run_layer(&out, &["domain.spacing=3.6e-4", "run.end_time=0.02"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "marangoni_layer.pvd",
        "marangoni_layer.h5",
        "summary.json",
        "vtk/marangoni_layer_000002.vtu",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let summary = read_summary(&out);
    assert_eq!(summary["name"], "marangoni_layer");
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["points"]["fluid"], 256);
    assert_eq!(
        summary["effects"],
        serde_json::json!(["heat", "surface_tension", "marangoni"])
    );
    assert!(
        summary["series"]["marangoni_traction_magnitude"]
            .as_array()
            .unwrap()
            .len()
            == 3
    );
    assert!(summary["steps"].as_u64().unwrap() > 0);
    assert!(summary["point_steps_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(summary["series"]["time"].as_array().unwrap().len(), 3);
    let max_t = summary["final"]["max_temperature"].as_f64().unwrap();
    assert!(max_t > 289.424 && max_t < 290.576, "{max_t}");
    assert!(summary["final"]["energy_error"].as_f64().unwrap().is_finite());
    assert!((summary["end_time"].as_f64().unwrap() - 0.02).abs() < 1e-15);
}

#[test]
fn zero_duration_run_writes_the_initial_state() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("zero");
    let o = run_layer(&out, &["run.end_time=0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pvd = std::fs::read_to_string(out.join("marangoni_layer.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 1, "{pvd}");
}

#[test]
fn invalid_scene_exits_2_naming_file_and_key() {
    let o = pddo(&[
        "run",
        "cases/marangoni_layer.toml",
        "--set",
        "domain.spacing=-1.0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("cases/marangoni_layer.toml") && e.contains("domain.spacing"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn missing_file_exits_2() {
    let o = pddo(&["check", "cases/no_such_scene.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no_such_scene.toml"));
}

#[test]
fn blow_up_exits_3_and_keeps_the_good_snapshots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("blow");
    let o = pddo(&[
        "run",
        "cases/marangoni_layer.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--force",
        "--set",
        "domain.spacing=3.6e-4",
        "--set",
        "numerics.heat_scheme=\"explicit\"",
        "--set",
        "numerics.time_step=1.0e-2",
        "--set",
        "run.end_time=1.0",
        "--set",
        "run.output_interval=0.02",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("numerical failure at step") && e.contains("temperature"),
        "{e}"
    );
    assert!(e.contains("exceeds the smallest time-step limit"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    let pvd = std::fs::read_to_string(out.join("marangoni_layer.pvd")).unwrap();
    assert!(pvd.matches("<DataSet").count() >= 1);
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "failed");
    assert!(out.join("marangoni_layer.h5").exists());
}
