//! The bond conductivity at a material interface against the two-layer composite slab series
//! (`cases/conduction_layered.toml`: k 4x and rho cp 2x apart, interface at L / 2).

use super::series::TwoLayers;
use super::{advance, line_spread, L, T_BOTTOM, T_TOP};
use crate::common::case;
use pddo::physics::heat::TEMPERATURE;
use pddo::solver::Simulation;

/// The layers side by side instead: Dirichlet left and right walls, insulated bottom and top.
const ROTATED: &[&str] = &[
    "walls.bottom.temperature=\"insulated\"",
    "walls.top.temperature=\"insulated\"",
    "walls.left.temperature=289.424",
    "walls.right.temperature=290.576",
    "regions.0.rectangle={min=[2.88e-3,0.0],max=[5.76e-3,5.76e-3]}",
];

/// Max |T - series| / (T_top - T_bottom) over the fluid points at `end` for `cells` across L,
/// the layers stacked along y or (`rotated`) along x; and the largest spread of T along the
/// interface direction over one lattice line, also over dT.
fn layered_error(cells: usize, rule: &str, end: f64, slab: &TwoLayers, rotated: bool) -> (f64, f64) {
    let spacing = format!("domain.spacing={:e}", L / cells as f64);
    let rule = format!("numerics.bond_conductivity=\"{rule}\"");
    let end_time = format!("run.end_time={end:e}");
    let interval = format!("run.output_interval={:e}", end / 10.0);
    let mut overrides = vec![spacing.as_str(), &rule, &end_time, &interval, "run.outputs=[]"];
    if rotated {
        overrides.extend_from_slice(ROTATED);
    }
    let mut sim = Simulation::new(case("conduction_layered.toml", &overrides)).unwrap();
    advance(&mut sim, end);
    let t = sim.fields.get(TEMPERATURE).unwrap();
    let across = |i: usize| {
        let x = sim.points.position[i];
        if rotated {
            x.x
        } else {
            x.y
        }
    };
    let error = (0..sim.points.n_fluid)
        .map(|i| (t[i] - slab.at(across(i), end)).abs())
        .fold(0.0, f64::max);
    let spread = line_spread(&sim, |x| if rotated { x.x } else { x.y });
    (error / (T_TOP - T_BOTTOM), spread / (T_TOP - T_BOTTOM))
}

fn slab(end: f64) -> TwoLayers {
    TwoLayers::new(
        L / 2.0,
        L,
        [1.2e-6, 4.8e-6],
        [250.0 * 0.5e-4, 500.0 * 0.5e-4],
        T_BOTTOM,
        T_TOP,
        T_BOTTOM,
        end,
    )
}

#[test]
fn the_two_layer_series_is_consistent() {
    let slab = slab(0.01);
    // the walls, the start away from the walls, and continuity at the interface
    assert!((slab.at(0.0, 0.01) - T_BOTTOM).abs() < 1e-9);
    assert!((slab.at(L, 0.01) - T_TOP).abs() < 1e-9);
    let eps = 1e-9;
    assert!((slab.at(L / 2.0 - eps, 0.05) - slab.at(L / 2.0 + eps, 0.05)).abs() < 1e-6);
    let late = slab.at(0.75 * L, 10.0);
    let steady = T_TOP - (T_TOP - T_BOTTOM) / (0.5 / 1.2e-6 + 0.5 / 4.8e-6) * 0.25 * L / 4.8e-6 / L;
    assert!((late - steady).abs() < 1e-9, "{late} against {steady}");
}

#[test]
fn the_series_bond_conductivity_converges_faster_than_the_harmonic_mean() {
    for (end, rotated) in [(0.02, false), (0.1, false), (0.1, true)] {
        let slab = slab(end);
        let mut report = Vec::new();
        for rule in ["harmonic", "series"] {
            let (errors, spreads): (Vec<f64>, Vec<f64>) = [16, 32, 64]
                .iter()
                .map(|&n| layered_error(n, rule, end, &slab, rotated))
                .unzip();
            let order = (errors[0] / errors[2]).log2() / 2.0;
            println!(
                "two layers (rotated: {rotated}) at t = {end} s, {rule}: max error / dT at L/16, L/32, \
                 L/64 {errors:?}, order {order:.2}; largest spread along the interface / dT {:.1e}",
                spreads.iter().fold(0.0_f64, |a, &b| a.max(b))
            );
            // the interface meets the insulated walls: the field stays layered
            assert!(spreads.iter().all(|&s| s <= 1e-6), "{rule}: spreads {spreads:?}");
            report.push((errors, order));
        }
        let (harmonic, series) = (&report[0], &report[1]);
        assert!(
            harmonic.1 < series.1,
            "harmonic order {:.2}, series {:.2}",
            harmonic.1,
            series.1
        );
        assert!(series.1 >= 1.5, "series order {:.2}: {:?}", series.1, series.0);
        assert!(
            series.0[2] < harmonic.0[2] / 4.0,
            "{:?} against {:?}",
            series.0,
            harmonic.0
        );
    }
}
