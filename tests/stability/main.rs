//! Stability suite (issue 8): hard scenes run at the time step their limits give, each checked
//! by `harness::run_checked` (no NaN, every fluid point inside the box after every step,
//! kinetic energy under a physical bound, mass conserved, max |rho/rho0 - 1| < 3 %), and a
//! deliberately unstable time step that must stop the binary with exit code 3.
//!
//! The static drops are `cases/static_drop.toml` at R/dx = 8 (R = 0.25 m, 1024 points); their
//! kinetic energy can never exceed the surface energy of the painted interface, gamma times
//! the staircase perimeter 8 R, which is the bound used. The capillary time is
//! t_c = sqrt(rho_outer R^3 / gamma).

#[path = "../shared/diagnostics.rs"]
mod diagnostics;
mod harness;

use harness::{pddo_bin, run_checked, scene, Record};
use std::process::Command;

const RADIUS: f64 = 0.25;

/// A static drop with `sets` on top of R/dx = 8, run for `capillary_times` t_c.
fn static_drop(label: &str, sets: &[&str], gamma: f64, rho_outer: f64, capillary_times: f64) -> Record {
    let mut all = vec!["domain.spacing=3.125e-2"];
    all.extend_from_slice(sets);
    let t_c = (rho_outer * RADIUS.powi(3) / gamma).sqrt();
    let record = run_checked(
        label,
        scene("cases/static_drop.toml", &all),
        capillary_times * t_c,
        u64::MAX,
        t_c / 10.0,
        gamma * 8.0 * RADIUS,
    );
    let late = record.mean_energy_after(0.75 * capillary_times * t_c);
    println!("{label}: mean kinetic energy over the last quarter {late:.3e} J/m");
    assert!(
        late < record.peak_energy(),
        "{label}: the kinetic energy must fall from its peak: {:?}",
        record.energy
    );
    record
}

/// The light drop in the heavy fluid needs the same-phase density diffusion of
/// `physics/flow/mod.rs` (delta-SPH, at its usual delta = 0.1): without it the run fails at
/// t = 41 s (10.4 t_c) with a 50 % density deviation, heavy points entering the drop along the
/// lattice axes from t = 24 s after the largest speed has grown exponentially from t = 12 s.
/// With it (measured by this test: 12 t_c = 47.4 s, 109 917 steps, sampled every t_c / 10):
/// kinetic energy peak 1.92e-3 J/m, 1.78e-7 J/m over the last quarter, max |rho/rho0 - 1|
/// 1.46 %, no point outside, mass error 0. The run is 12 t_c long, to keep the CI's stability
/// binary short: the failure without the diffusion comes at 10.4 t_c, so 12 t_c still tell the
/// two apart.
#[test]
fn density_ratio_1000_with_surface_tension() {
    static_drop(
        "density ratio 1000 (outer 1000, drop 1.2), density-weighted colour, density diffusion 0.1",
        &[
            "fluids.outer.density=1000.0",
            "fluids.drop.density=1.2",
            "effects.surface_tension.colour=\"density-weighted\"",
            "numerics.density_diffusion=0.1",
        ],
        1.0,
        1000.0,
        12.0,
    );
}

#[test]
fn ten_times_the_surface_tension() {
    static_drop(
        "surface tension 10x",
        &["effects.surface_tension.coefficient=10.0"],
        10.0,
        10.0,
        20.0,
    );
}

#[test]
fn hundred_times_the_surface_tension() {
    static_drop(
        "surface tension 100x",
        &["effects.surface_tension.coefficient=100.0"],
        100.0,
        10.0,
        20.0,
    );
}

/// A closed air column at rest for 1 s: 156 periods of its lowest acoustic mode, 25 000 steps.
/// The bound is the elastic energy of the hydrostatic compression, rho0 g^2 H^3 L / (6 c^2);
/// the kinetic energy must also fall. A continuity rate taken at v^n (the spec's step 4, §5.13)
/// instead of v^(n+1/2) makes the acoustic modes grow by sqrt(1 + (omega dt)^2 / 2) per step:
/// the kinetic energy passes the bound at t = 0.8 s and reaches 1.7e-6 J/m at 1 s
/// (`docs/method/flow.md`, "Time integration").
#[test]
fn hydrostatic_column_stays_at_rest() {
    let (rho0, g, h) = (1.0, 9.81, 0.01_f64);
    let c = 10.0 * (g * h).sqrt();
    let bound = rho0 * g * g * h.powi(4) / (6.0 * c * c);
    let record = run_checked(
        "air column at rest, 1 s",
        scene("tests/stability/scenes/air_column.toml", &[]),
        1.0,
        u64::MAX,
        0.05,
        bound,
    );
    let late = record.mean_energy_after(0.75);
    println!(
        "air column: kinetic energy peak {:.3e}, last quarter {late:.3e} J/m",
        record.peak_energy()
    );
    assert!(late < 0.01 * record.peak_energy(), "{:?}", record.energy);
}

/// With the Eq. 34 sound speeds (eta = 1 %) this drop reaches max |rho/rho0 - 1| = 2.91 %, within
/// 0.1 % of the bound: Eq. 34 sizes the speeds by the Laplace pressure gamma / R, while the
/// painted staircase relaxes through corners of curvature ~1/dx.
/// At eta = 0.25 % (`numerics.density_variation`, every speed 2x, twice the steps; measured by
/// this test: 40 140 steps to 20 t_c) 0.32 %, kinetic energy peak 2.1e-4 J/m.
#[test]
fn low_viscosity() {
    // mu / 100: Ohnesorge number mu_outer / sqrt(rho_outer gamma R) = 0.0063
    static_drop(
        "viscosity / 100, eta = 0.25 %",
        &[
            "fluids.outer.viscosity=0.01",
            "fluids.drop.viscosity=0.002",
            "numerics.density_variation=0.0025",
        ],
        1.0,
        10.0,
        20.0,
    );
}

/// With the density diffusion at delta = 0.1 (measured: max |rho/rho0 - 1| 1.50, 1.28, 1.84,
/// 1.27, 1.25 % for seeds 1-5). Without it seed 1 reaches 3.06 % at t = 0.95 s (2.4 t_c).
#[test]
fn randomly_perturbed_lattices() {
    for seed in 1..=5 {
        let perturbation = format!("initial.perturbation={{ amplitude = 0.2, seed = {seed} }}");
        static_drop(
            &format!("lattice perturbed by 0.2 dx, seed {seed}"),
            &[&perturbation, "numerics.density_diffusion=0.1"],
            1.0,
            10.0,
            5.0,
        );
    }
}

/// With the Eq. 34 sound speeds (eta = 1 %) this drop reaches max |rho/rho0 - 1| = 6.2 % at
/// t = 18 s. At eta = 0.25 % (measured by this test: 1e5 steps to t = 13.9 s) 0.40 %.
#[test]
fn hundred_thousand_steps_of_a_static_drop() {
    // a small drop (R/dx = 4 in a 16 x 16 box: 256 points) so that 1e5 steps take a minute
    let record = run_checked(
        "static drop, 1e5 steps",
        scene(
            "cases/static_drop.toml",
            &[
                "domain.spacing=3.125e-2",
                "domain.size=[0.5, 0.5]",
                "regions.0.circle={ center = [0.25, 0.25], radius = 0.125 }",
                "numerics.density_variation=0.0025",
            ],
        ),
        f64::INFINITY,
        100_000,
        1.0,
        8.0 * 0.125,
    );
    assert_eq!(record.steps, 100_000);
    let end = record.energy.last().unwrap().0;
    let late = record.mean_energy_after(0.75 * end);
    assert!(late < record.peak_energy(), "{:?}", record.energy);
}

/// The scene's bottom wall is no-slip, the default, with the contact line's slip band. Measured:
/// max |rho/rho0 - 1| 1.05 % (1.04 % with `effects.wetting.slip_band = 0`, 1.05 % with a
/// Navier-slip bottom of L = dx).
#[test]
fn sessile_drop_with_wetting_and_marangoni() {
    // U_r = |dgamma/dT| G R / mu_outer = 0.024 m/s (see the scene); the bound lets every point
    // of the box move at 5 U_r
    let scene = scene("tests/stability/scenes/sessile_marangoni.toml", &[]);
    let mass = 500.0 * 5.76e-3 * 2.88e-3;
    let bound = 0.5 * mass * (5.0 * 0.024_f64).powi(2);
    let record = run_checked(
        "sessile drop, wetting 90 deg + Marangoni",
        scene,
        0.12,
        u64::MAX,
        0.004,
        bound,
    );
    assert!(record.peak_energy() > 0.0, "the Marangoni flow must start");
}

#[test]
fn unstable_time_step_stops_with_exit_code_3() {
    // 20 times the acoustic limit of the R/dx = 8 drop (3.9e-4 s); `pddo run` refuses such a
    // step without --force
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(pddo_bin())
        .args(["run", "cases/static_drop.toml", "--quiet", "--force", "--out"])
        .arg(dir.path().join("run"))
        .args([
            "--set",
            "domain.spacing=3.125e-2",
            "--set",
            "numerics.time_step=8e-3",
            "--set",
            "run.outputs=[]",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("numerical failure at step"), "{stderr}");
    assert!(
        stderr.contains("exceeds the smallest time-step limit"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}
