//! Restart (`crates/pddo/src/output/restart.rs`): a run continued from its last snapshot against the run that was
//! not interrupted, and the refusals, each with the message it must give.

use crate::common::{case, pddo_bin, repo};
use pddo::output::read::{find_hdf5, read_hdf5, StoredSnapshot};
use pddo::output::restart::RestartState;
use pddo::physics::heat::Heat;
use pddo::scene::Scene;
use pddo::solver::run::{run, Progress};
use pddo::solver::Simulation;
use std::path::Path;
use std::process::Command;
use std::sync::Arc;

/// Run `scene` into `out` from t = 0, or from the last snapshot of `from`.
fn run_into(scene: Scene, out: &Path, from: Option<&Path>) -> serde_json::Value {
    let mut sim = match from {
        None => Simulation::new(scene).unwrap(),
        Some(source) => {
            let state = RestartState::load(source, None, &scene).unwrap_or_else(|e| panic!("{e}"));
            Simulation::restart(scene, &state).unwrap()
        }
    };
    run(&mut sim, out, Progress::Quiet).unwrap().summary
}

fn last_snapshot(out: &Path) -> StoredSnapshot {
    let mut stored = read_hdf5(&find_hdf5(out).unwrap()).unwrap();
    stored.snapshots.pop().unwrap()
}

fn field<'a>(s: &'a StoredSnapshot, name: &str) -> &'a pddo::output::read::FieldValues {
    &s.fields.iter().find(|(n, _)| n == name).unwrap().1
}

fn wetting(end_time: f64) -> Scene {
    case(
        "wetting_150.toml",
        &[
            "domain.spacing=2e-3",
            &format!("run.end_time={end_time}"),
            "run.output_interval=0.01",
        ],
    )
}

/// The 150° drop of spec §6.3 at dx = 2e-3 (surface tension, wetting, shifting, MLS every 20
/// steps, adaptive dt), run to 0.04 s at once and in two legs of 0.02 s. The legs take the
/// same steps (the step count and the acceleration are restored, so the MLS smoothing and the
/// first half kick are the uninterrupted run's). What a restart cannot restore is the previous
/// evaluation's reliable-normal flags and cap curvature; measured: positions 1.1e-6 dx, fluid
/// velocities 1.1e-4 of the largest speed apart at 0.04 s, contact angle 6e-9 degrees.
#[test]
fn a_restarted_run_continues_the_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, first, second) = (
        tmp.path().join("whole"),
        tmp.path().join("first"),
        tmp.path().join("second"),
    );
    let all = run_into(wetting(0.04), &whole, None);
    let leg = run_into(wetting(0.02), &first, None);
    let rest = run_into(wetting(0.04), &second, Some(&first));

    assert_eq!(rest["restart"]["step"], leg["steps"]);
    assert_eq!(rest["restart"]["time"], 0.02);
    assert_eq!(rest["series"]["time"], serde_json::json!([0.02, 0.03, 0.04]));
    assert_eq!(
        leg["steps"].as_u64().unwrap() + rest["steps"].as_u64().unwrap(),
        all["steps"].as_u64().unwrap()
    );
    let angle = |s: &serde_json::Value| s["final"]["contact_angle_deg"]["liquid"].as_f64().unwrap();
    assert!(
        (angle(&all) - angle(&rest)).abs() < 1e-4,
        "{} vs {}",
        angle(&all),
        angle(&rest)
    );

    let (a, b) = (last_snapshot(&whole), last_snapshot(&second));
    assert_eq!(a.step, b.step);
    let fluid: Vec<usize> = (0..a.kind.len()).filter(|&i| a.kind[i] == 0).collect();
    let dx = 2e-3;
    let moved = fluid
        .iter()
        .map(|&i| (a.position[i][0] - b.position[i][0]).hypot(a.position[i][1] - b.position[i][1]))
        .fold(0.0, f64::max);
    assert!(moved < 1e-5 * dx, "positions {:.3e} dx apart", moved / dx);
    let (pddo::output::read::FieldValues::Vector(va), pddo::output::read::FieldValues::Vector(vb)) =
        (field(&a, "velocity"), field(&b, "velocity"))
    else {
        panic!("velocity is a vector field");
    };
    let speed = fluid
        .iter()
        .map(|&i| va[i][0].hypot(va[i][1]))
        .fold(0.0, f64::max);
    let apart = fluid
        .iter()
        .map(|&i| (va[i][0] - vb[i][0]).hypot(va[i][1] - vb[i][1]))
        .fold(0.0, f64::max);
    assert!(speed > 1e-3, "the drop moves: {speed} m/s");
    assert!(
        apart < 1e-3 * speed,
        "velocities {:.3e} of the largest speed apart",
        apart / speed
    );
}

/// Heat with the Marangoni force on fixed points (spec §6.4's layer): the state is the
/// temperature alone, and the restarted run is the uninterrupted one bit for bit, whether the
/// first leg ends at an output or one step before one (the continued run's first step then
/// ends at that output: it is the nominal step, as in the uninterrupted run).
#[test]
fn a_restarted_heat_run_is_bit_identical() {
    let scene = |end: f64| {
        case(
            "marangoni_layer.toml",
            &[&format!("run.end_time={end}"), "run.output_interval=0.002"],
        )
    };
    let dt = Simulation::new(scene(0.008)).unwrap().time_step();
    let steps_per_output = (0.002 / dt).round();
    assert!(steps_per_output >= 2.0, "{dt}");
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run_into(scene(0.008), &whole, None);
    let a = last_snapshot(&whole);
    for first_end in [0.004, 0.004 + (steps_per_output - 1.0) * dt] {
        let (first, second) = (
            tmp.path().join(format!("first-{first_end}")),
            tmp.path().join(format!("second-{first_end}")),
        );
        run_into(scene(first_end), &first, None);
        run_into(scene(0.008), &second, Some(&first));
        let b = last_snapshot(&second);
        assert_eq!(a.time, b.time, "first leg to {first_end}");
        assert_eq!(a.step, b.step, "first leg to {first_end}");
        assert!(a.fields == b.fields, "first leg to {first_end}");
    }
}

/// The `.partial` file a stopped run leaves is a source (`find_hdf5` takes it when the run has
/// no finished file); a directory without HDF5 is refused.
#[test]
fn a_stopped_runs_partial_file_is_a_source() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    run_into(wetting(0.01), &first, None);
    let stopped = tmp.path().join("stopped");
    std::fs::create_dir(&stopped).unwrap();
    std::fs::copy(
        first.join("wetting_150.h5"),
        stopped.join(".wetting_150.h5.partial"),
    )
    .unwrap();
    let state = RestartState::load(&stopped, None, &wetting(0.02)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(state.time, 0.01);
    assert_eq!(state.source, stopped.join(".wetting_150.h5.partial"));
    assert_eq!(
        find_hdf5(&stopped).unwrap(),
        stopped.join(".wetting_150.h5.partial")
    );
    std::fs::copy(first.join("wetting_150.h5"), stopped.join("wetting_150.h5")).unwrap();
    assert_eq!(
        find_hdf5(&stopped).unwrap(),
        stopped.join("wetting_150.h5"),
        "a finished file wins"
    );

    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = RestartState::load(&empty, None, &wetting(0.02))
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        format!(
            "restart from {}: no .h5 file (was the run made with run.outputs including \"hdf5\"?)",
            empty.display()
        )
    );
}

/// Refusals: another spacing, an end time not after the snapshot, a field the effects need.
#[test]
fn a_restart_refuses_a_run_of_another_scene() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    run_into(wetting(0.01), &first, None);
    let file = first.join("wetting_150.h5");
    let refuse = |scene: Scene| RestartState::load(&first, None, &scene).unwrap_err().to_string();

    let finer = case("wetting_150.toml", &["domain.spacing=1e-3", "run.end_time=0.02"]);
    assert_eq!(
        refuse(finer),
        format!(
            "restart from {}: it holds 1736 points, the scene 5936 (100 x 50 fluid lattice of \
             spacing 0.001 m and 936 fictitious points): the domain or the spacing differ",
            file.display()
        )
    );
    assert_eq!(
        refuse(wetting(0.01)),
        format!(
            "restart from {}: its snapshot is at t = 0.01 s, not before run.end_time = 0.01 s: \
             nothing to run (raise run.end_time, e.g. --set run.end_time=...)",
            file.display()
        )
    );
    let mut moved_drop = wetting(0.02);
    moved_drop.regions[0].shape = case(
        "wetting_150.toml",
        &["regions.0.rectangle={min=[0.041,0.0],max=[0.063,0.013]}"],
    )
    .regions[0]
        .shape;
    assert_eq!(
        refuse(moved_drop),
        format!(
            "restart from {}: fluid point 19 is `liquid` there and `gas` in the scene: the fluids \
             or regions differ",
            file.display()
        )
    );
    let mut with_heat = case("wetting_150.toml", &["domain.spacing=2e-3", "run.end_time=0.02"]);
    with_heat.effects.sections.push("heat", Arc::new(Heat));
    assert_eq!(
        refuse(with_heat),
        format!(
            "restart from {}: its snapshot has no `temperature` field, which the scene's \
             effects need",
            file.display()
        )
    );
}

/// The CLI: `--restart` continues a run into another directory, and refuses to write into the
/// source's own (the outputs would replace the file it reads), with exit code 2.
#[test]
fn the_cli_restarts_into_another_directory_only() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    let pddo = |args: &[&str]| {
        Command::new(pddo_bin())
            .args(args)
            .current_dir(repo())
            .output()
            .unwrap()
    };
    let common = [
        "run",
        "cases/wetting_150.toml",
        "--quiet",
        "--set",
        "domain.spacing=2e-3",
    ];
    let o = pddo(
        &[
            &common[..],
            &["--out", first.to_str().unwrap(), "--set", "run.end_time=0.01"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = std::fs::read(first.join("wetting_150.h5")).unwrap();

    let into_itself = [
        &common[..],
        &[
            "--out",
            first.to_str().unwrap(),
            "--restart",
            first.to_str().unwrap(),
        ],
        &["--set", "run.end_time=0.02"],
    ]
    .concat();
    let o = pddo(&into_itself);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("the run would replace it; choose another output directory"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(first.join("wetting_150.h5")).unwrap(), before);

    let second = tmp.path().join("second");
    let o = pddo(
        &[
            &common[..],
            &[
                "--out",
                second.to_str().unwrap(),
                "--restart",
                first.to_str().unwrap(),
            ],
            &["--set", "run.end_time=0.02"],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(second.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["restart"]["time"], 0.01);
    assert_eq!(summary["end_time"], 0.02);
}

/// `--restart-time`: a run continued from an earlier snapshot of a longer run is that run's state
/// there (time, step, positions), and a time with no snapshot is refused with the range held.
#[test]
fn a_restart_takes_the_snapshot_at_the_time_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let (long, short) = (tmp.path().join("long"), tmp.path().join("short"));
    run_into(wetting(0.02), &long, None);
    let leg = run_into(wetting(0.01), &short, None);
    let at = RestartState::load(&long, Some(0.01), &wetting(0.03)).unwrap_or_else(|e| panic!("{e}"));
    let last = RestartState::load(&short, None, &wetting(0.03)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(at.time, 0.01);
    assert_eq!(at.step, leg["steps"].as_u64().unwrap());
    assert_eq!(at.position, last.position);
    assert!(
        at.vector("velocity").is_some(),
        "a flow run restores its velocity"
    );
    assert_eq!(at.vector("velocity"), last.vector("velocity"));
    assert_eq!(at.vector("acceleration"), last.vector("acceleration"));

    let err = RestartState::load(&long, Some(0.015), &wetting(0.03))
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        format!(
            "restart from {}: no snapshot at t = 0.015 s (3 snapshots from t = 0 to 0.02 s)",
            long.join("wetting_150.h5").display()
        )
    );
}
