//! The robustness matrix: seeded scenes written from physical data only run on the defaults
//! (`generator.rs`). Each must end with no failure, no fluid point outside the box at any step
//! and max |rho/rho0 - 1| <= 3 %; where its equilibrium is defined, within 3° of the
//! prescribed angle (5° at R/dx 8) and within 3 % of the cap height and the Laplace jump of
//! the equilibrium cap (or disc) of its painted area.
//!
//! `ci_subset_*` runs the cheapest scenes (in CI), `whole_matrix` all of them (ignored:
//! `scripts/robustness.sh` runs it and writes `docs/robustness.md` from its JSON lines).

#[path = "../shared/diagnostics.rs"]
mod diagnostics;
mod generator;

use diagnostics::{diagnostics, number};
use generator::{cap, matrix, Spec, GAMMA};
use pddo::analysis::equilibrium::equilibrium;
use pddo::scene::Scene;
use pddo::solver::Simulation;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

const SEED: u64 = 33;
const WALLED: usize = 40;
const FREE: usize = 8;
/// A draw whose defaults need more steps than this to its end time is drawn again.
const MAX_STEPS: f64 = 4e5;
/// Nor more point-steps than this (about 6 min on one core).
const MAX_WORK: f64 = 3e8;
const CI_SCENES: usize = 12;
/// Scenes whose equilibrium is checked, at least.
const EQUILIBRIA: usize = 8;

fn scene_of(spec: &Spec) -> Scene {
    Scene::from_toml_str(
        &spec.toml(),
        Path::new(&format!("robustness_{:02}", spec.index)),
        &[],
    )
    .unwrap_or_else(|e| panic!("{e}\n{}", spec.toml()))
}

/// (steps, point-steps) at the initial time step; None for a scene pddo refuses to run.
fn cost(spec: &Spec) -> Option<(f64, f64)> {
    let sim = Simulation::new(scene_of(spec)).ok()?;
    let steps = (spec.end_time() / sim.time_step()).ceil();
    Some((steps, steps * sim.points.n_fluid as f64))
}

fn the_matrix() -> Vec<Spec> {
    matrix(SEED, WALLED, FREE, EQUILIBRIA, |s| {
        cost(s).is_some_and(|(steps, work)| steps <= MAX_STEPS && work <= MAX_WORK)
    })
}

/// What one scene did.
#[derive(Debug, serde::Serialize)]
struct Outcome {
    index: usize,
    spec: String,
    steps: u64,
    seconds: f64,
    failure: Option<String>,
    density_deviation: f64,
    angle_error_deg: Option<f64>,
    height_error: Option<f64>,
    jump_error: Option<f64>,
    passed: bool,
}

fn equilibrium_of(samples: &[(f64, f64)]) -> Option<f64> {
    let (t, v): (Vec<f64>, Vec<f64>) = samples.iter().copied().unzip();
    equilibrium(&t, &v).map(|e| e.value)
}

fn run(spec: &Spec) -> Outcome {
    let started = Instant::now();
    let mut sim = Simulation::new(scene_of(spec)).unwrap_or_else(|e| panic!("{e}"));
    let end = spec.end_time();
    let sample = end / 40.0;
    let [lx, ly] = sim.points.size;
    let (mut angle, mut height, mut jump) = (Vec::new(), Vec::new(), Vec::new());
    let painted: f64 = (0..sim.points.n_fluid)
        .filter(|&i| sim.points.phase[i] == 1)
        .map(|i| sim.points.volume[i])
        .sum();
    let mut failure = None;
    let mut next = 0.0;
    let mut deviation = 0.0;
    while sim.time < end * (1.0 - 1e-12) {
        let dt = sim.time_step().min(end - sim.time);
        if let Err(e) = sim.step(dt) {
            failure = Some(e.to_string());
            break;
        }
        let p = &sim.points;
        if let Some(i) = (0..p.n_fluid).find(|&i| {
            let x = p.position[i];
            !(x.x > 0.0 && x.x < lx && x.y > 0.0 && x.y < ly)
        }) {
            failure = Some(format!("t = {:.4e} s: fluid point {i} left the box", sim.time));
            break;
        }
        if sim.time >= next || sim.time >= end * (1.0 - 1e-12) {
            next += sample;
            sim.refresh_outputs();
            let d = diagnostics(&sim);
            deviation = number(&d, "max_density_deviation");
            let value = |key: &str| d.get(key).and_then(serde_json::Value::as_f64);
            if let Some(a) = value("contact_angle_deg.liquid") {
                angle.push((sim.time, a));
            }
            if let Some(h) = value("cap_height.liquid") {
                height.push((sim.time, h));
            }
            if let Some(j) = value("pressure_jump.liquid") {
                jump.push((sim.time, j));
            }
        }
    }
    let mut outcome = Outcome {
        index: spec.index,
        spec: format!("{spec:?}"),
        steps: sim.steps,
        seconds: started.elapsed().as_secs_f64(),
        failure,
        density_deviation: deviation,
        angle_error_deg: None,
        height_error: None,
        jump_error: None,
        passed: false,
    };
    if outcome.failure.is_none() && spec.equilibrium() {
        let theta = spec.angle.to_radians();
        let (radius, cap_height) = if spec.free() {
            ((painted / std::f64::consts::PI).sqrt(), f64::NAN)
        } else {
            let (r, h, _) = cap(painted, theta);
            (r, h)
        };
        if !spec.free() {
            outcome.angle_error_deg = equilibrium_of(&angle).map(|a| a - spec.angle);
            outcome.height_error = equilibrium_of(&height).map(|h| h / cap_height - 1.0);
        }
        outcome.jump_error = equilibrium_of(&jump).map(|j| j / (GAMMA / radius) - 1.0);
    }
    let angle_tolerance = if spec.r_over_dx >= 12.0 { 3.0 } else { 5.0 };
    let within = |e: Option<f64>, tol: f64| e.is_none_or(|e| e.abs() <= tol);
    outcome.passed = outcome.failure.is_none()
        && outcome.density_deviation <= 0.03
        && within(outcome.angle_error_deg, angle_tolerance)
        && within(outcome.height_error, 0.03)
        && within(outcome.jump_error, 0.03);
    outcome
}

fn report(outcomes: &[Outcome]) -> String {
    outcomes
        .iter()
        .map(|o| format!("{}\n", serde_json::to_string(o).expect("plain JSON")))
        .collect()
}

#[test]
fn the_matrix_spans_every_level_and_is_reproducible() {
    let specs = the_matrix();
    assert!(specs.len() > WALLED + FREE, "the heavy drop follows the draws");
    let heavy = &specs[WALLED + FREE];
    assert!(heavy.free() && heavy.density_ratio > 800.0 && heavy.r_over_dx == 16.0 && heavy.equilibrium());
    assert_eq!(specs, the_matrix());
    let walled: Vec<&Spec> = specs.iter().filter(|s| !s.free()).collect();
    for angle in generator::ANGLES {
        assert!(walled.iter().any(|s| s.angle == angle), "angle {angle}");
    }
    for shape in generator::WALLED {
        assert!(walled.iter().any(|s| s.shape == shape), "{shape:?}");
    }
    for wall in generator::WALLS {
        assert!(walled.iter().any(|s| s.wall == wall), "{wall:?}");
    }
    for ratio in generator::DENSITY_RATIOS {
        assert!(specs.iter().any(|s| s.density_ratio == ratio), "ratio {ratio}");
        assert!(
            specs.iter().any(|s| s.free() && s.density_ratio == ratio),
            "free drop at ratio {ratio}"
        );
    }
    for (levels, field) in [
        (&generator::VISCOSITY_RATIOS[..], 0),
        (&generator::OHNESORGE[..], 1),
        (&generator::ASPECTS[..], 2),
        (&generator::R_OVER_DX[..], 3),
        (&generator::BONDS[..], 4),
    ] {
        for &level in levels {
            let of = |s: &Spec| [s.viscosity_ratio, s.ohnesorge, s.aspect, s.r_over_dx, s.bond][field];
            assert!(
                specs.iter().any(|s| of(s) == level),
                "factor {field} level {level}"
            );
        }
    }
    assert!(specs.iter().filter(|s| s.equilibrium()).count() >= EQUILIBRIA);
    let added = &specs[WALLED + FREE + 1..];
    assert!(added.iter().all(|s| s.equilibrium() && !s.free()), "{added:?}");
}

/// For a flat cap (a = sqrt(3 A / (2 theta)), da/dtheta = -a / (2 theta)) the relaxation time is
/// 1.5 (mu_l + mu_g) ln(a / dx) a / (gamma theta^3); it falls as the angle grows.
#[test]
fn the_contact_line_time_has_its_flat_cap_limit() {
    let mut spec = the_matrix()
        .into_iter()
        .find(|s| !s.free())
        .expect("a walled scene");
    spec.angle = 3.0;
    let theta = spec.angle.to_radians();
    let a = (1.5 * spec.area() / theta).sqrt();
    let mu = spec.viscosity() * (1.0 + 1.0 / spec.viscosity_ratio);
    let flat = 1.5 * mu * (a / spec.spacing()).ln() * a / (GAMMA * theta.powi(3));
    let tau = spec.contact_line_time().expect("a contact line");
    assert!((tau / flat - 1.0).abs() < 2e-3, "{tau} against {flat}");
    let wider = Spec {
        angle: 30.0,
        ..spec.clone()
    };
    let obtuse = Spec {
        angle: 150.0,
        ..spec.clone()
    };
    assert!(
        tau > wider.contact_line_time().unwrap() && wider.contact_line_time() > obtuse.contact_line_time()
    );
    assert_eq!(generator::heavy_drop(0).contact_line_time(), None);
}

/// The cheapest scenes of the matrix (about 4 min on 2 cores).
#[test]
fn ci_subset_runs_on_the_defaults() {
    let mut specs: Vec<(f64, Spec)> = the_matrix()
        .into_iter()
        .map(|s| (cost(&s).expect("a matrix scene runs").1, s))
        .collect();
    specs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let outcomes: Vec<Outcome> = specs.iter().take(CI_SCENES).map(|(_, s)| run(s)).collect();
    print!("{}", report(&outcomes));
    let failed: Vec<&Outcome> = outcomes.iter().filter(|o| !o.passed).collect();
    assert!(failed.is_empty(), "{failed:#?}");
}

/// The whole matrix, one JSON line per scene into `$PDDO_ROBUSTNESS_OUT` (default
/// `target/robustness.jsonl`), each scene file beside it (`robustness_NN.toml`, for `pddo run`);
/// `$PDDO_ROBUSTNESS_SCENES` (e.g. `3,12`) runs only those. `scripts/robustness.sh` runs it.
#[test]
#[ignore = "long (the whole matrix, hours at one thread); scripts/robustness.sh runs it"]
fn whole_matrix() {
    let out = std::env::var("PDDO_ROBUSTNESS_OUT").unwrap_or_else(|_| "target/robustness.jsonl".into());
    let only: Option<Vec<usize>> = std::env::var("PDDO_ROBUSTNESS_SCENES").ok().map(|list| {
        list.split(',')
            .map(|k| {
                k.trim()
                    .parse()
                    .unwrap_or_else(|e| panic!("PDDO_ROBUSTNESS_SCENES: {k:?}: {e}"))
            })
            .collect()
    });
    let dir = Path::new(&out).parent().unwrap_or(Path::new("."));
    let mut file = std::fs::File::create(&out).unwrap_or_else(|e| panic!("{out}: {e}"));
    let mut failed = Vec::new();
    let chosen = the_matrix()
        .into_iter()
        .filter(|s| only.as_ref().is_none_or(|o| o.contains(&s.index)));
    for spec in chosen {
        let scene_file = dir.join(format!("robustness_{:02}.toml", spec.index));
        std::fs::write(&scene_file, spec.toml()).unwrap_or_else(|e| panic!("{}: {e}", scene_file.display()));
        let outcome = run(&spec);
        write!(file, "{}", report(std::slice::from_ref(&outcome))).unwrap();
        file.flush().unwrap();
        if !outcome.passed {
            failed.push(outcome.index);
        }
    }
    assert!(failed.is_empty(), "failed: {failed:?} (details in {out})");
}
