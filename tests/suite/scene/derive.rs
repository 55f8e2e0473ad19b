//! Numerics derived from the scene (`crates/pddo/src/scene/derive.rs`): each rule against the physics that
//! selects it, a written key winning, and `pddo check` printing each value with its reason.

use crate::common::{pddo_bin, scene};
use pddo::physics::surface_tension::ColourDifference;
use pddo::scene::{PressureGradient, PressureSum, Scene, ShiftingSpeed};
use std::process::Command;

/// A drop of `liquid` kg/m^3 in gas of 1.2 (flow and surface tension), a rectangle on the
/// bottom, with `extra` appended.
fn drop(liquid: f64, extra: &str) -> Scene {
    painted(
        liquid,
        "rectangle = { min = [0.004, 0.0], max = [0.016, 0.006] }",
        extra,
    )
}

/// The drop of [`drop`] painted as `region`.
fn painted(liquid: f64, region: &str, extra: &str) -> Scene {
    scene(&format!(
        r#"
name = "drop"
[domain]
size = [0.02, 0.01]
spacing = 1e-3
[[fluids]]
name = "gas"
density = 1.2
viscosity = 1e-3
[[fluids]]
name = "liquid"
density = {liquid}
viscosity = 1e-3
[[regions]]
fluid = "liquid"
{region}
[effects.flow]
[effects.surface_tension]
coefficient = 0.07
[run]
end_time = 0.0
{extra}
"#
    ))
}

const WETTING: &str = "[effects.wetting]\ncontact_angle = 60.0\nfluid = \"liquid\"";

fn derived<'a>(scene: &'a Scene, key: &str) -> Option<&'a pddo::scene::Derived> {
    scene.derived.iter().find(|d| d.key == key)
}

#[test]
fn the_colour_is_density_weighted_from_a_ratio_of_30() {
    for (liquid, weighted) in [(12.0, false), (35.0, false), (36.0, true), (1000.0, true)] {
        let s = drop(liquid, "");
        let expected = if weighted {
            (ColourDifference::DensityWeighted, PressureSum::Arithmetic)
        } else {
            (ColourDifference::Plain, PressureSum::Own)
        };
        let st = pddo::physics::surface_tension::SurfaceTension::of(&s).unwrap();
        assert_eq!(
            (st.colour, s.numerics.pressure_sum),
            expected,
            "ratio {}",
            liquid / 1.2
        );
        let d = derived(&s, "effects.surface_tension.colour").unwrap();
        assert!(d.reason.contains("density ratio"), "{}", d.reason);
    }
}

#[test]
fn density_diffusion_comes_with_the_weighted_colour_wetting_or_painted_corners() {
    let s = drop(1000.0, "");
    assert_eq!(s.numerics.density_diffusion, 0.1);
    assert_eq!(s.numerics.shifting, 0.01);
    assert_eq!(s.numerics.shifting_speed, ShiftingSpeed::Global);
    assert_eq!(drop(12.0, WETTING).numerics.density_diffusion, 0.1);
    // the plain colour: on with a rectangle's corners inside the box, off on a smooth shape or a
    // layer whose corners lie on the walls
    let corners = drop(12.0, "");
    assert_eq!(corners.numerics.density_diffusion, 0.1);
    let reason = &derived(&corners, "numerics.density_diffusion").unwrap().reason;
    assert!(reason.contains("painted rectangle"), "{reason}");
    let reshaped = |region: &str| painted(12.0, region, "").numerics.density_diffusion;
    assert_eq!(
        reshaped("circle = { center = [0.01, 0.005], radius = 0.003 }"),
        0.0
    );
    assert_eq!(
        reshaped("rectangle = { min = [0.0, 0.0], max = [0.02, 0.004] }"),
        0.0
    );
    let one = scene(
        r#"
name = "channel"
[domain]
size = [0.01, 0.01]
spacing = 1e-3
[[fluids]]
name = "water"
density = 1000.0
viscosity = 1e-3
[effects.flow]
[run]
end_time = 0.0
"#,
    );
    assert_eq!(one.numerics.density_diffusion, 0.0);
    assert_eq!(
        derived(&one, "numerics.density_diffusion").unwrap().reason,
        "one fluid"
    );
}

#[test]
fn wetting_shifts_by_the_family_speed() {
    let s = drop(1000.0, WETTING);
    assert_eq!(s.numerics.shifting, 0.1);
    assert_eq!(s.numerics.shifting_speed, ShiftingSpeed::Family);
    let d = derived(&s, "numerics.shifting").unwrap();
    assert_eq!(d.value, "0.1");
    assert!(d.reason.contains("contact line"), "{}", d.reason);
}

#[test]
fn a_contact_line_on_a_wall_takes_a_quarter_of_the_density_variation() {
    let s = drop(1000.0, WETTING);
    assert_eq!(s.numerics.density_variation, 0.0025);
    let d = derived(&s, "numerics.density_variation").unwrap();
    assert!(d.reason.contains("contact line"), "{}", d.reason);
    let dry = drop(1000.0, "");
    assert_eq!(dry.numerics.density_variation, 0.01);
    assert_eq!(
        derived(&dry, "numerics.density_variation").unwrap().reason,
        "spec Eq. 34"
    );
    let written = drop(
        1000.0,
        &format!("{WETTING}\n[numerics]\ndensity_variation = 0.01"),
    );
    assert_eq!(written.numerics.density_variation, 0.01);
    assert!(derived(&written, "numerics.density_variation").is_none());
}

#[test]
fn a_key_the_scene_writes_wins_and_is_not_listed() {
    let s = drop(
        1000.0,
        &format!("{WETTING}\n[numerics]\nshifting = 0.02\ndensity_diffusion = 0.0"),
    );
    assert_eq!(s.numerics.shifting, 0.02);
    assert_eq!(s.numerics.density_diffusion, 0.0);
    assert!(derived(&s, "numerics.shifting").is_none());
    assert!(derived(&s, "numerics.density_diffusion").is_none());
    assert_eq!(s.numerics.shifting_speed, ShiftingSpeed::Family);
    // the resolved scene writes every value (an adaptive step by leaving numerics.time_step
    // out): read back, nothing else is derived and nothing changes
    let again = Scene::from_toml_str(&s.to_toml(), std::path::Path::new("<again>"), &[]).unwrap();
    assert_eq!(again.numerics, s.numerics);
    let keys: Vec<&str> = again.derived.iter().map(|d| d.key.as_str()).collect();
    assert_eq!(keys, ["numerics.time_step"]);
}

#[test]
fn check_prints_each_derived_value_with_its_reason() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("drop.toml");
    let text = drop(1000.0, WETTING).to_toml();
    // the scene as a user writes it: physics only
    let physics: String = text.split("[numerics]").next().unwrap().to_string() + "[run]\nend_time = 0.0\n";
    let physics = physics.replace("colour = \"density-weighted\"\n", "");
    std::fs::write(&path, physics).unwrap();
    let o = Command::new(pddo_bin()).arg("check").arg(&path).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for line in [
        "numerics.shifting = 0.1 (wetting: a contact line on a wall)",
        "numerics.density_diffusion = 0.1 (wetting: damps the pressure noise at the contact line)",
        "effects.surface_tension.colour = density-weighted (density ratio 833.33 >= 30: Eq. 62)",
    ] {
        assert!(out.contains(line), "{line} not in:\n{out}");
    }
}

#[test]
fn one_fluid_takes_the_adjoint_pressure_form_without_velocity_smoothing() {
    let s = scene(
        "name = \"box\"\n[domain]\nsize = [0.01, 0.01]\nspacing = 1e-3\n[[fluids]]\nname = \"air\"\n\
         density = 1.0\nviscosity = 1.8e-5\n[effects.flow]\n[run]\nend_time = 0.0\n",
    );
    assert_eq!(s.numerics.pressure_gradient, PressureGradient::Adjoint);
    assert!(!s.numerics.mls_velocity);
    assert_eq!(
        (s.numerics.shifting, s.numerics.shifting_speed),
        (0.1, ShiftingSpeed::Family)
    );
    let reason = &derived(&s, "numerics.shifting").unwrap().reason;
    assert!(reason.contains("no velocity smoothing"), "{reason}");
    let two = drop(1000.0, "");
    assert_eq!(two.numerics.pressure_gradient, PressureGradient::Difference);
    assert!(two.numerics.mls_velocity);
    assert!(derived(&two, "numerics.pressure_gradient")
        .unwrap()
        .reason
        .contains("several fluids"));
}

#[test]
fn written_smoothing_keys_win_over_the_derived_ones() {
    let s = drop(12.0, "[numerics]\nmls_velocity = false");
    assert!(!s.numerics.mls_velocity);
    assert!(derived(&s, "numerics.mls_velocity").is_none());
    assert_eq!(
        (s.numerics.shifting, s.numerics.shifting_speed),
        (0.1, ShiftingSpeed::Family)
    );
    let again = scene(&s.to_toml());
    assert_eq!(again, s);
}
