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
