//! The step pipeline of `Simulation`.

mod footprint;
mod restart;

use crate::common::case;
use pddo::physics::flow::{ACCELERATION, DENSITY, PRESSURE, VELOCITY};
use pddo::physics::heat::TEMPERATURE;
use pddo::physics::marangoni::MARANGONI_FORCE;
use pddo::physics::surface_tension::{SurfaceTension, CURVATURE, NORMAL, SURFACE_FORCE};
use pddo::physics::wetting::{RAW_NORMAL, WALL_NORMAL};
use pddo::scene::Scene;
use pddo::solver::Simulation;
use std::sync::Arc;

/// The Verlet skin of the neighbour search changes no result: the square droplet (moving
/// points, shifting, MLS smoothing, surface tension) run with and without it ends with the same
/// positions and fields, bit for bit, while the skin saves most cell-list searches.
#[test]
fn neighbour_skin_gives_identical_runs() {
    let run = |skin: f64| {
        let mut sim = Simulation::new(case(
            "square_droplet.toml",
            &["domain.spacing=0.025", "run.outputs=[]"],
        ))
        .unwrap();
        sim.neighbour_skin = skin;
        for _ in 0..60 {
            sim.step(sim.time_step()).unwrap();
        }
        sim
    };
    let plain = run(0.0);
    // the default skin, and a thin one that the points exceed several times in the run
    for skin in [pddo::solver::NEIGHBOUR_SKIN, 0.005] {
        let skinned = run(skin);
        println!("skin {skin}: {} searches in 60 steps", skinned.verlet.searches);
        assert!(skinned.verlet.searches < plain.verlet.searches / 4);
        same(&plain, &skinned);
    }
}

fn same(plain: &Simulation, skinned: &Simulation) {
    assert_eq!(plain.neighbours, skinned.neighbours);
    assert_eq!(plain.wall_neighbours, skinned.wall_neighbours);
    assert_eq!(plain.points.position, skinned.points.position);
    assert_eq!(plain.points.volume, skinned.points.volume);
    for key in [DENSITY, PRESSURE] {
        assert!(plain.fields.get(key).is_some(), "{} allocated", key.name);
        assert_eq!(plain.fields.get(key), skinned.fields.get(key), "{}", key.name);
    }
    assert!(plain.fields.get(VELOCITY).is_some());
    assert_eq!(plain.fields.get(VELOCITY), skinned.fields.get(VELOCITY));
    assert_eq!(plain.operators.gradient, skinned.operators.gradient);
    assert_eq!(plain.operators.laplacian, skinned.operators.laplacian);
}

/// A scene without an effect allocates none of its fields: the migration scene (heat, flow,
/// surface tension with gamma(T), Marangoni) with each effect switched off in turn (as
/// `pddo bench --ablate` does), and a sessile drop for the wetting fields.
#[test]
fn a_scene_allocates_only_the_fields_of_its_effects() {
    let allocated = |name: &str, spacing: &str, switch_off: fn(&mut Scene)| {
        let mut scene = case(name, &[spacing]);
        switch_off(&mut scene);
        let sim = Simulation::new(scene).unwrap();
        let f = &sim.fields;
        let named = [
            ("temperature", f.get(TEMPERATURE).is_some()),
            ("density", f.get(DENSITY).is_some()),
            ("pressure", f.get(PRESSURE).is_some()),
            ("velocity", f.get(VELOCITY).is_some()),
            ("acceleration", f.get(ACCELERATION).is_some()),
            ("normal", f.get(NORMAL).is_some()),
            ("curvature", f.get(CURVATURE).is_some()),
            ("surface_force", f.get(SURFACE_FORCE).is_some()),
            ("raw_normal", f.get(RAW_NORMAL).is_some()),
            ("wall_normal", f.get(WALL_NORMAL).is_some()),
            ("marangoni_force", f.get(MARANGONI_FORCE).is_some()),
        ];
        named
            .iter()
            .filter(|(_, on)| *on)
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
    };
    let migration = |switch_off: fn(&mut Scene)| {
        allocated(
            "thermocapillary_migration.toml",
            "domain.spacing=3.6e-4",
            switch_off,
        )
    };
    let flow: &[&str] = &["density", "pressure", "velocity", "acceleration"];
    let tension: &[&str] = &["normal", "curvature", "surface_force"];
    assert_eq!(
        migration(|_| {}),
        [&["temperature"], flow, tension, &["marangoni_force"]].concat()
    );
    assert_eq!(
        migration(|s| s.effects.sections.remove("marangoni")),
        [&["temperature"], flow, tension].concat()
    );
    assert_eq!(
        migration(|s| {
            s.effects.sections.remove("heat");
            s.effects.sections.remove("marangoni");
            let st = SurfaceTension {
                temperature_coefficient: None,
                reference_temperature: None,
                ..SurfaceTension::of(&*s).unwrap().clone()
            };
            s.effects.sections.replace("surface_tension", Arc::new(st));
        }),
        [flow, tension].concat()
    );
    assert_eq!(
        migration(|s| {
            s.effects.sections.remove("surface_tension");
            s.effects.sections.remove("marangoni");
        }),
        [&["temperature"], flow].concat()
    );
    assert_eq!(
        allocated("wetting_90.toml", "domain.spacing=2e-3", |_| {}),
        [flow, tension, &["raw_normal", "wall_normal"]].concat()
    );
    assert_eq!(
        allocated("wetting_90.toml", "domain.spacing=2e-3", |s| s
            .effects
            .sections
            .remove("wetting")),
        [flow, tension].concat()
    );
}
