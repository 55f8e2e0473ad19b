//! The scene benchmark: the effect ablations run, each with the full scene's sound speeds.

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
