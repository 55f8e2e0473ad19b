//! The step pipeline of `Simulation`.

use crate::common::case;
use pddo::solver::Simulation;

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
    assert_eq!(plain.fields.density, skinned.fields.density);
    assert_eq!(plain.fields.pressure, skinned.fields.pressure);
    assert_eq!(plain.fields.velocity, skinned.fields.velocity);
    assert_eq!(plain.operators.gradient, skinned.operators.gradient);
    assert_eq!(plain.operators.laplacian, skinned.operators.laplacian);
}
