//! `pddo study`: the parameter grid, the metric of each scene, the fitted order, and a real
//! study of the §6.4 layer's Marangoni traction over two spacings.

use crate::common::{case, pddo_bin, repo};
use approx::assert_relative_eq;
use pddo_cli::commands::study::{fitted_order, grid, parse_param, Metric};

#[test]
fn grid_is_the_cartesian_product_in_order() {
    let params = vec![
        parse_param("domain.spacing=0.02, 0.01").unwrap(),
        parse_param("domain.horizon=2,3,4").unwrap(),
    ];
    let runs = grid(&params);
    assert_eq!(runs.len(), 6);
    assert_eq!(runs[0], ["domain.spacing=0.02", "domain.horizon=2"]);
    assert_eq!(runs[5], ["domain.spacing=0.01", "domain.horizon=4"]);
    let (_, centres) = parse_param("regions.0.circle.center=[0.05, 0.0], [0.05, 0.025]").unwrap();
    assert_eq!(centres, ["[0.05, 0.0]", "[0.05, 0.025]"]);
    for bad in ["domain.spacing", "=1,2", "domain.spacing=", "domain.spacing=,"] {
        let e = parse_param(bad).expect_err(bad);
        assert!(e.contains("expected KEY=V1,V2"), "{e}");
    }
}

#[test]
fn fitted_order_recovers_a_power_law() {
    let h = [0.04, 0.02, 0.01];
    let e: Vec<f64> = h.iter().map(|h: &f64| 3.0 * h.powf(1.7)).collect();
    assert_relative_eq!(fitted_order(&h, &e).unwrap(), 1.7, max_relative = 1e-12);
    assert_eq!(fitted_order(&[0.01], &[1.0]), None);
    assert_eq!(
        fitted_order(&[0.01, 0.01], &[1.0, 2.0]),
        None,
        "one spacing has no slope"
    );
    assert_eq!(
        fitted_order(&h, &[0.0, 0.0, 0.0]),
        None,
        "exact runs have no order"
    );
}

#[test]
fn each_scene_gets_its_natural_metric() {
    let natural = |name: &str, sets: &[&str]| Metric::choose(&case(name, sets), None).map(Metric::name);
    assert_eq!(natural("static_drop.toml", &[]).unwrap(), "pressure_jump");
    assert_eq!(natural("wetting_90.toml", &[]).unwrap(), "contact_angle");
    assert_eq!(
        natural("marangoni_layer.toml", &[]).unwrap(),
        "marangoni_traction"
    );
    assert_eq!(
        natural("thermocapillary_migration.toml", &[]).unwrap(),
        "migration_plateau"
    );
    let e = natural("conduction_inclusion.toml", &[]).expect_err("heat alone");
    assert!(e.to_string().contains("pddo crosscheck heat"), "{e}");
    let drop = case("static_drop.toml", &[]);
    assert_eq!(Metric::choose(&drop, Some("radius")).unwrap(), Metric::Radius);
    let e = Metric::choose(&drop, Some("contact_angle")).expect_err("no wetting");
    assert!(
        e.to_string()
            .ends_with("(study) --metric: metric `contact_angle` does not apply to this scene"),
        "{e}"
    );
    let e = Metric::choose(&drop, Some("speed")).expect_err("unknown");
    assert!(
        e.to_string()
            .contains("unknown metric `speed`; expected one of: contact_angle, marangoni_traction"),
        "{e}"
    );
}

/// `pddo study ARGS --python /bin/false --out OUT` from the repository root (no plots: the
/// Python side is tests/python/test_study.py).
fn study(args: &[&str], out: &std::path::Path) -> std::process::Output {
    std::process::Command::new(pddo_bin())
        .current_dir(repo())
        .arg("study")
        .args(args)
        .args(["--python", "/bin/false", "--out"])
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn study_of_the_layer_traction_writes_csv_json_and_the_order() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let o = study(
        &[
            "cases/marangoni_layer.toml",
            "--param",
            "domain.spacing=1.8e-4,9e-5",
            "--set",
            "run.end_time=0.0",
            "--set",
            "initial.temperature={ value = 290.0, at = [0.0, 2.88e-3], gradient = [0.0, 200.0] }",
            "--threads",
            "1",
            "--quiet",
        ],
        &out,
    );
    // the plots need the Python package (tests/python/test_study.py); without it the exit code is 1
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(study["metric"], "marangoni_traction");
    let runs = study["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        assert_eq!(r["status"], "ok");
        assert_relative_eq!(r["reference"].as_f64().unwrap(), 0.4, max_relative = 1e-12);
        assert!(r["error"].as_f64().unwrap() < 1e-3, "{r}");
        assert!(r["peak_memory_bytes"].as_u64().unwrap() > 0);
        let summary = out.join(r["run"].as_str().unwrap()).join("summary.json");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(summary).unwrap()).unwrap();
        assert_eq!(summary["threads"], 1, "the study's --threads reaches each run");
    }
    assert_eq!(runs[0]["points"], 1024);
    assert_eq!(runs[1]["points"], 4096);
    // the traction error falls with dx (-0.06 % -> -0.03 %): a positive order
    assert!(study["order"].as_f64().unwrap() > 0.5, "{}", study["order"]);
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.starts_with(
        "run,set,spacing,horizon,points,steps,wall_seconds,peak_memory_bytes,status,value,reference,error\n"
    ));
    assert!(
        csv.contains("run_001,domain.spacing=9e-5,0.00009,3.0,4096,0,"),
        "{csv}"
    );
}

#[test]
fn a_run_without_the_metric_is_recorded_and_the_study_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    // the second centre lifts the cap off the wall: its run has no contact angle to measure
    let o = study(
        &[
            "cases/triple_line_90.toml",
            "--param",
            "regions.0.circle.center=[0.05, 0.0],[0.05, 0.025]",
            "--set",
            "domain.spacing=2e-3",
        ],
        &out,
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("study: run 2: no_metric: series `contact_angle_deg.liquid` has no finite value"),
        "{stderr}"
    );
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    let runs = study["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["status"], "ok");
    // the lattice half-disc of 10 points across measures 95.3°
    assert!(runs[0]["error"].as_f64().unwrap() < 10.0, "{}", runs[0]);
    assert_eq!(runs[1]["status"], "no_metric");
    assert!(
        runs[1]["value"].is_null() && runs[1]["error"].is_null(),
        "{}",
        runs[1]
    );
}

#[test]
fn a_parameter_value_with_quotes_and_commas_reads_back_from_the_csv() {
    let set = [
        r#"walls.top.velocity="free-slip""#,
        "regions.0.circle.center=[0.05, 0.0]",
    ];
    let study = serde_json::json!({ "runs": [{ "run": "run_000", "set": set, "status": "ok" }] });
    let text = pddo_cli::commands::study::csv(&study);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let row = reader.records().next().unwrap().unwrap();
    let column = |name: &str| &row[header.iter().position(|h| h == name).unwrap()];
    assert_eq!(column("set"), set.join(" "));
    assert_eq!(column("status"), "ok");
    assert_eq!(column("value"), "");
}

#[test]
fn a_run_refused_by_pddo_run_stops_the_study_with_exit_2_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    // square_droplet's fixed 8e-5 s is above the viscous limit 6.1e-6 s at dx = 3.125e-3
    let args = [
        "cases/square_droplet.toml",
        "--param",
        "domain.spacing=3.125e-3",
        "--set",
        "run.end_time=2e-4",
        "--quiet",
    ];
    let o = study(&args, &dir.path().join("refused"));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("numerics.time_step: 8e-5 s exceeds the smallest stability limit"),
        "{stderr}"
    );
    assert!(
        stderr
            .contains("run 1 of 1 (domain.spacing=3.125e-3): `pddo run` refused its scene before it started"),
        "{stderr}"
    );
    let forced = dir.path().join("forced");
    let o = study(&[&args[..], &["--force"]].concat(), &forced);
    // the plots need the Python package; without it the exit code is 1
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(forced.join("study.json")).unwrap()).unwrap();
    assert_eq!(study["runs"][0]["status"], "ok", "{study}");
    assert_eq!(study["runs"][0]["steps"], 3);
}
