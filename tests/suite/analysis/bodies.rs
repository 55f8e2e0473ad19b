//! The bodies of a painted lattice (`crates/pddo/src/analysis/bodies.rs`) against their
//! shapes: points across, connection across a period, a shipped case's cap.

use crate::common::case;
use pddo::analysis::bodies::bodies;
use pddo::kernels::points::MaterialPoints;

fn lattice(rows: &[&str]) -> (Vec<u8>, [usize; 2]) {
    // rows top to bottom, as drawn; storage is y outer from the bottom
    let phase = rows
        .iter()
        .rev()
        .flat_map(|r| r.bytes().map(|b| b - b'0'))
        .collect();
    (phase, [rows[0].len(), rows.len()])
}

#[test]
fn a_body_is_as_many_points_across_as_its_narrower_longest_run() {
    let (phase, counts) = lattice(&[
        "0000000000",
        "0011100000",
        "0111110000",
        "0111110011",
        "0011100011",
    ]);
    let found = bodies(&phase, counts, [false, false]);
    let of = |p: u8| -> Vec<usize> {
        let mut v: Vec<usize> = found
            .iter()
            .filter(|b| b.phase == p)
            .map(|b| b.points_across)
            .collect();
        v.sort();
        v
    };
    // the disc is 5 wide and 4 high, the square 2 by 2; the gas around both is one body
    assert_eq!(of(1), vec![2, 4]);
    assert_eq!(of(0), vec![5]);
}

#[test]
fn a_body_across_a_period_is_one_body() {
    let (phase, counts) = lattice(&["110000011", "110000011"]);
    let closed = bodies(&phase, counts, [false, false]);
    assert_eq!(closed.iter().filter(|b| b.phase == 1).count(), 2);
    let periodic = bodies(&phase, counts, [true, false]);
    let liquid: Vec<_> = periodic.iter().filter(|b| b.phase == 1).collect();
    assert_eq!(liquid.len(), 1);
    // the rows wrap: 4 points in a row across the period, 2 in a column
    assert_eq!(liquid[0].points_across, 2);
}

#[test]
fn the_painted_cap_of_a_shipped_case_has_its_height_in_points() {
    // wetting_90 paints 22 x 13 mm at dx = 1 mm: 22 points along the wall, 13 high
    let scene = case("wetting_90.toml", &[]);
    let points = MaterialPoints::from_scene(&scene);
    let found = bodies(
        &points.phase[..points.n_fluid],
        scene.lattice_counts(),
        [false, false],
    );
    let liquid: Vec<_> = found.iter().filter(|b| b.phase == 1).collect();
    assert_eq!(liquid.len(), 1);
    assert_eq!(liquid[0].points_across, 13);
}
