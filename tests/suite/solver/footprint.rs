//! The memory estimate (`crates/pddo/src/solver/footprint.rs`) against the points a scene builds and the memory
//! its run measures, and the refusal of a scene too large for the machine before it allocates.

use crate::common::{case, pddo_bin, repo};
use pddo::kernels::points::MaterialPoints;
use pddo::solver::footprint::{estimate, require_memory};
use std::os::unix::process::CommandExt;
use std::process::Command;

#[test]
fn the_estimate_counts_the_points_a_scene_builds() {
    for (name, sets) in [
        ("static_drop.toml", &[][..]),
        ("wetting_90.toml", &[][..]),
        ("conduction_layered.toml", &["domain.wall_layers=5"][..]),
    ] {
        let scene = case(name, sets);
        let points = MaterialPoints::from_scene(&scene);
        assert_eq!(estimate(&scene).0, points.len() as f64, "{name}");
    }
    let periodic = pddo::scene::Scene::load(&repo().join("tests/scenes/good/periodic_channel.toml")).unwrap();
    assert_eq!(
        estimate(&periodic).0,
        MaterialPoints::from_scene(&periodic).len() as f64
    );
}

/// peak_memory_bytes of `pddo run` to t = 0 of a case.
fn peak(name: &str, sets: &[&str]) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let mut command = Command::new(pddo_bin());
    command
        .args(["--threads", "1", "run"])
        .arg(repo().join("cases").join(name))
        .args(["--quiet", "--set", "run.end_time=0.0", "--out"])
        .arg(dir.path().join("run"));
    for s in sets {
        command.args(["--set", s]);
    }
    let o = command.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("run/summary.json")).unwrap()).unwrap();
    summary["peak_memory_bytes"].as_f64().unwrap()
}

#[test]
fn the_estimate_bounds_the_memory_a_run_measures() {
    // the program's own: a scene of 12 x 2 points
    let own = peak("conduction_bar.toml", &["domain.spacing=1e-3"]);
    for (name, sets) in [
        ("static_drop.toml", &[][..]),
        ("wetting_90.toml", &[][..]),
        ("thermocapillary_migration.toml", &[][..]),
        ("square_droplet.toml", &[][..]),
    ] {
        let measured = peak(name, sets) - own;
        let estimated = estimate(&case(name, sets)).1;
        assert!(
            estimated >= measured,
            "{name}: estimate {estimated:.3e} < measured {measured:.3e} B"
        );
    }
}

#[test]
fn a_scene_beyond_the_memory_limit_is_refused_naming_the_key() {
    let scene = case("static_drop.toml", &[]);
    let bytes = estimate(&scene).1;
    require_memory(&scene, Some(2.0 * bytes)).expect("within the limit");
    let e = require_memory(&scene, Some(0.5 * bytes)).unwrap_err();
    assert_eq!(e.key, "domain.spacing");
    assert!(e.message.contains("4.900e3 points"), "{}", e.message);
    let mut layers = scene.clone();
    layers.domain.wall_layers = 100_000;
    assert_eq!(
        require_memory(&layers, Some(1e9)).unwrap_err().key,
        "domain.wall_layers"
    );
}

#[test]
fn a_billion_point_scene_exits_2_before_it_allocates() {
    // the data segment capped at 100 MB: any allocation of the points would fail the run
    let capped = |sets: &[&str]| {
        let mut command = Command::new(pddo_bin());
        command.arg("check").arg(repo().join("cases/static_drop.toml"));
        for s in sets {
            command.args(["--set", s]);
        }
        unsafe {
            command.pre_exec(|| {
                let limit = libc::rlimit {
                    rlim_cur: 100 << 20,
                    rlim_max: 100 << 20,
                };
                if libc::setrlimit(libc::RLIMIT_DATA, &limit) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let started = std::time::Instant::now();
        let o = command.output().unwrap();
        (o, started.elapsed())
    };
    let (small, _) = capped(&[]);
    assert!(
        small.status.success(),
        "{}",
        String::from_utf8_lossy(&small.stderr)
    );
    let (huge, took) = capped(&["domain.spacing=3.2e-5"]);
    let stderr = String::from_utf8_lossy(&huge.stderr);
    assert_eq!(huge.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("domain.spacing: 9.769e8 points"), "{stderr}");
    // refused from the keys alone: no pass over the lattice (a bound, not a benchmark)
    assert!(took.as_secs_f64() < 5.0, "{took:?}");
}
