//! The scene benchmark: the effect ablations run (each with the full scene's sound speeds), at the
//! scene's own spacing when none is given.

use std::path::Path;

#[test]
fn every_ablation_of_a_wetting_scene_runs_with_the_full_scenes_sound_speeds() {
    // wetting_90's sound speeds are estimated from its surface tension (Eq. 34), so the
    // variant without surface tension could not estimate its own
    let table =
        pddo_cli::commands::bench::scene(Path::new("cases/wetting_90.toml"), &[2e-3], 2, &[1], true, 1)
            .expect("every variant runs");
    for variant in ["all ", "no wetting", "no surface tension"] {
        assert!(
            table.lines().any(|l| l.starts_with(variant)),
            "no `{variant}` row in\n{table}"
        );
    }
}

#[test]
fn every_ablation_of_a_buoyant_cavity_runs_at_the_scenes_own_spacing() {
    // no spacing given: the scene's own; switching heat off switches its buoyancy off too
    let table =
        pddo_cli::commands::bench::scene(Path::new("cases/natural_convection.toml"), &[], 2, &[1], true, 1)
            .expect("every variant runs");
    for variant in ["all ", "no buoyancy", "no heat"] {
        let row = table
            .lines()
            .find(|l| l.starts_with(variant))
            .unwrap_or_else(|| panic!("no `{variant}` row in\n{table}"));
        assert!(row.contains("5.000e-4"), "not at the scene's spacing: {row}");
    }
}

/// `--baseline` runs both binaries on the scene, interleaved: against itself, both take the
/// same steps and the table names both; a baseline that is not there is an error naming it.
#[test]
fn a_baseline_comparison_runs_both_binaries_on_the_same_steps() {
    let bench = |baseline: &Path| {
        std::process::Command::new(crate::common::pddo_bin())
            .args(["bench", "--scene", "cases/square_droplet.toml", "--baseline"])
            .arg(baseline)
            .args([
                "--spacings",
                "2.5e-2",
                "--steps",
                "12",
                "--repeats",
                "1",
                "--threads",
                "1",
            ])
            .output()
            .unwrap()
    };
    let itself = bench(&crate::common::pddo_bin());
    let table = String::from_utf8_lossy(&itself.stdout);
    assert!(
        itself.status.success(),
        "{}",
        String::from_utf8_lossy(&itself.stderr)
    );
    let row: Vec<&str> = table
        .lines()
        .find(|l| l.trim_start().starts_with("2.500e-2"))
        .unwrap_or_else(|| panic!("no row at 2.5e-2 in\n{table}"))
        .split_whitespace()
        .collect();
    let (old_rate, new_rate): (f64, f64) = (row[3].parse().unwrap(), row[4].parse().unwrap());
    assert!(old_rate > 0.0 && new_rate > 0.0, "{table}");
    assert_eq!(row[6], row[7], "the same binary took other steps: {table}");
    assert!(row[6].parse::<f64>().unwrap() >= 12.0, "{table}");
    let missing = bench(Path::new("/nonexistent/pddo"));
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert_eq!(missing.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("/nonexistent/pddo"), "{stderr}");
}
