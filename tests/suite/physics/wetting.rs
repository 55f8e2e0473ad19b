//! Wetting: the triple-line normal correction of spec §6.2 (Eqs. 65–71) against the exact
//! normals of the circular caps the scenes paint.

use crate::common::{case, repo, scene};
use pddo::physics::flow::{AccelerationInput, WallJump};
use pddo::physics::surface_tension::NORMAL;
use pddo::physics::surface_tension::{Colour, Interface, InterfaceInput, WallColours};
use pddo::physics::surface_tension::{CurvatureCorrection, ForceCurvature, NormalEstimate};
use pddo::physics::wetting::TripleLine;
use pddo::physics::wetting::{RAW_NORMAL, WALL_NORMAL};
use pddo::solver::Simulation;
use pddo::Vec2;

/// Angle between two unit vectors, degrees.
fn angle(a: Vec2, b: Vec2) -> f64 {
    a.dot(&b).clamp(-1.0, 1.0).acos().to_degrees()
}

/// Largest deviation from the exact cap normal of the raw (Eq. 63) and the corrected (Eq. 70)
/// normals over the first fluid layer of the interface band within 2 dx of a contact point,
/// for a cap of radius `radius` centred at (0.05, `centre_y`) on the bottom wall.
fn triple_line_deviation(name: &str, centre_y: f64, radius: f64) -> (f64, f64, usize) {
    let mut sim = Simulation::new(case(name, &[])).unwrap();
    sim.refresh_outputs();
    let p = &sim.points;
    let dx = p.spacing;
    let raw = sim.fields.get(RAW_NORMAL).unwrap();
    let corrected = sim.fields.get(NORMAL).unwrap();
    let wall = sim.fields.get(WALL_NORMAL).unwrap();
    let centre = Vec2::new(0.05, centre_y);
    let half_base = (radius * radius - centre_y * centre_y).sqrt();
    let (mut before, mut after, mut count) = (0.0f64, 0.0f64, 0);
    for i in 0..p.n_fluid {
        let x = p.position[i];
        let first_layer = (x.y - 0.5 * dx).abs() < 1e-9 * dx;
        let at_contact = ((x.x - centre.x).abs() - half_base).abs() <= 2.0 * dx;
        if !first_layer || !at_contact || raw[i] == Vec2::zeros() {
            continue;
        }
        assert!(
            (wall[i] - Vec2::new(0.0, 1.0)).norm() < 1e-9,
            "wall normal {}",
            wall[i]
        );
        let radial = (x - centre).normalize();
        let exact = if p.phase[i] == 1 { radial } else { -radial };
        before = before.max(angle(raw[i], exact));
        after = after.max(angle(corrected[i], exact));
        count += 1;
    }
    println!(
        "{name}: {count} first-layer points within 2 dx of the contact points: max deviation from \
         the exact cap normal {before:.1} deg before, {after:.1} deg after the correction"
    );
    (before, after, count)
}

#[test]
fn triple_line_normals_follow_the_prescribed_angle() {
    // 90°: r = 12.5 mm centred on the wall; 30°: the equal-area cap of cases/triple_line_30.toml
    for (name, centre_y, radius) in [
        ("triple_line_90.toml", 0.0, 0.0125),
        ("triple_line_30.toml", -0.0450785, 0.0520522),
    ] {
        let (before, after, count) = triple_line_deviation(name, centre_y, radius);
        assert!(count >= 6, "{name}: {count} points");
        assert!(after < 5.0, "{name}: {after} deg after");
        assert!(
            before > 10.0 && after < 0.5 * before,
            "{name}: {before} -> {after}"
        );
    }
}

/// Signed angle from the exact cap normal to the corrected one at the first layer's crossing
/// of the cap (interpolated between the two first-layer band points around it), positive when
/// the corrected normal is turned towards the wall's normal, after `steps` steps of 1e-9 s
/// (with none the correction has no curvature of a previous evaluation to read), with the
/// scene `overrides`: the larger of the two contact points in magnitude.
fn deviation_at_the_first_layer_crossing(
    name: &str,
    centre_y: f64,
    radius: f64,
    steps: usize,
    overrides: &[&str],
) -> f64 {
    let mut sim = Simulation::new(case(name, overrides)).unwrap();
    for _ in 0..steps {
        sim.step(1e-9).unwrap();
    }
    sim.refresh_outputs();
    let p = &sim.points;
    let dx = p.spacing;
    let corrected = sim.fields.get(NORMAL).unwrap();
    let centre = Vec2::new(0.05, centre_y);
    let y = 0.5 * dx;
    let half_chord = (radius * radius - (y - centre_y).powi(2)).sqrt();
    let mut worst = 0.0f64;
    for side in [-1.0, 1.0] {
        let crossing = centre.x + side * half_chord;
        let signed = |i: usize| {
            let x = p.position[i];
            let radial = (x - centre).normalize();
            let exact = if p.phase[i] == 1 { radial } else { -radial };
            // a positive rotation on the right side turns the normal up, towards +y
            side * exact.perp(&corrected[i]).asin().to_degrees()
        };
        let near = |below: bool| {
            (0..p.n_fluid)
                .filter(|&i| (p.position[i].y - y).abs() < 1e-9 * dx)
                .filter(|&i| (p.position[i].x < crossing) == below)
                .min_by(|&a, &b| {
                    let d = |i: usize| (p.position[i].x - crossing).abs();
                    d(a).total_cmp(&d(b))
                })
                .unwrap()
        };
        let (a, b) = (near(true), near(false));
        let (xa, xb) = (p.position[a].x, p.position[b].x);
        let at = signed(a) + (signed(b) - signed(a)) * (crossing - xa) / (xb - xa);
        println!("{name}, {steps} steps, side {side}: {at:.2} deg at x = {crossing:.5} m");
        worst = if at.abs() > worst.abs() { at } else { worst };
    }
    worst
}

/// The two §6.2 caps: scene, centre height and radius.
const SECTION_6_2_CAPS: [(&str, f64, f64); 2] = [
    ("triple_line_90.toml", 0.0, 0.0125),
    ("triple_line_30.toml", -0.0450785, 0.0520522),
];

/// The angle holds at the wall plane, half a spacing below the first layer: with the curvature
/// of a previous evaluation and a band centred on the interface (the plain colour), the
/// corrected normal at the first layer's crossing of the cap is the cap's own normal there,
/// within 0.5°; without, it is the prescribed angle's, off by the height correction
/// asin(h / R) (2.9° for the 90° cap at R / dx = 10, 1.5° for the 30° one).
#[test]
fn the_prescribed_angle_holds_at_the_wall_plane() {
    let plain = ["effects.surface_tension.colour=\"plain\""];
    for (name, centre_y, radius) in SECTION_6_2_CAPS {
        let at_layer = deviation_at_the_first_layer_crossing(name, centre_y, radius, 0, &plain);
        let at_wall = deviation_at_the_first_layer_crossing(name, centre_y, radius, 1, &plain);
        assert!(at_layer < -1.0, "{name}: {at_layer} deg without the correction");
        assert!(at_wall.abs() < 0.5, "{name}: {at_wall} deg with it");
    }
}

/// With the density-weighted colour of the scenes (1000 : 1.2) the band's jump lies on the
/// liquid's side, d = 0.79 dx inside the interface on the lattice (its delta-weighted layers
/// 0.724, 0.260, 0.015 at 0.5, 1.5, 2.5 dx), and the first layer's corrected normal at the
/// cap's crossing is the normal of the concentric circle of radius R - d at that height:
/// turned towards the wall's normal from the cap's own by
/// theta(h) - theta_jump(h), cos theta(h) = (h - c_y) / R, cos theta_jump(h) = (h - c_y) / (R - d),
/// within 0.5° (0.0° at 90°, 2.1° at 30°).
#[test]
fn the_weighted_band_takes_the_angle_on_its_jump() {
    for (name, centre_y, radius) in SECTION_6_2_CAPS {
        let scene = case(name, &[]);
        let dx = scene.domain.spacing;
        let (h, d) = (0.5 * dx, 0.79 * dx);
        let turn = ((h - centre_y) / radius).acos().to_degrees()
            - ((h - centre_y) / (radius - d)).acos().to_degrees();
        let at_wall = deviation_at_the_first_layer_crossing(name, centre_y, radius, 1, &[]);
        println!("{name}: {at_wall:.2} deg, the jump's circle {turn:.2} deg");
        assert!(
            (at_wall - turn).abs() < 0.5,
            "{name}: {at_wall} deg against {turn}"
        );
    }
}

#[test]
fn wetting_outputs_the_three_normals() {
    let sim = Simulation::new(case("triple_line_90.toml", &[])).unwrap();
    let names = sim.fields.names();
    for field in ["normal", "raw_normal", "wall_normal"] {
        assert!(names.contains(&field), "{names:?}");
    }
    let plain = Simulation::new(case("static_drop.toml", &["domain.spacing=0.0625"])).unwrap();
    let names = plain.fields.names();
    assert!(
        !names.contains(&"raw_normal") && !names.contains(&"wall_normal"),
        "{names:?}"
    );
}

/// Spec §6.3 at dx = 2e-3 (cases/wetting_90.toml, 1 s, about 100 000 steps): every step succeeds
/// and every fluid point stays inside the box. With the spec's no-slip bottom and shifting 0.01
/// the run stopped at t = 0.065 s (50 % density deviation where bottom-layer gas is drawn in under
/// the liquid); the scene's free-slip bottom, shifting 0.1 with the family speed and eta = 0.25 %
/// run the whole second (`pddo study` of this scene: 99 735 steps, no point outside at any
/// output, equilibrium angle 98.8°).
#[test]
#[ignore = "long (about 100 000 steps, 5-8 min); scripts/validate.sh runs it"]
fn wetting_90_coarse_keeps_every_fluid_point_in_the_box() {
    let mut sim = Simulation::new(case(
        "wetting_90.toml",
        &["domain.spacing=2e-3", "run.outputs=[]"],
    ))
    .unwrap();
    let [lx, ly] = sim.points.size;
    while sim.time < 1.0 * (1.0 - 1e-12) {
        let dt = sim.time_step().min(1.0 - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
        let p = &sim.points;
        if let Some(i) = (0..p.n_fluid).find(|&i| {
            let x = p.position[i];
            !(x.x > 0.0 && x.x < lx && x.y > 0.0 && x.y < ly)
        }) {
            panic!(
                "t = {:.4e} s: fluid point {i} at {} left the box",
                sim.time, p.position[i]
            );
        }
    }
}

/// The wall normals of points moved off the lattice (+-0.3 dx): every fluid point that gets one
/// near the flat bottom wall of §6.3 (away from the side walls) must see the bottom wall's +y.
#[test]
fn wall_normals_of_moved_points_point_away_from_the_wall() {
    let mut sim = Simulation::new(case(
        "wetting_90.toml",
        &["domain.spacing=2e-3", "run.outputs=[]"],
    ))
    .unwrap();
    let n = sim.points.n_fluid;
    let dx = sim.points.spacing;
    for (i, x) in sim.points.position[..n].iter_mut().enumerate() {
        let t = i as f64;
        *x += Vec2::new((1.7 * t).sin(), (2.3 * t).cos()) * 0.3 * dx;
    }
    // a step of 1e-12 s from rest moves nothing further and detects the walls afresh
    sim.step(1e-12).unwrap();
    sim.refresh_outputs();
    let p = &sim.points;
    let wall = sim.fields.get(WALL_NORMAL).unwrap();
    let (mut worst, mut count) = (0.0f64, 0);
    for (&x, &normal) in p.position[..n].iter().zip(&wall[..n]) {
        if normal == Vec2::zeros() || x.x < 4.0 * dx || x.x > p.size[0] - 4.0 * dx {
            continue;
        }
        worst = worst.max(angle(normal, Vec2::new(0.0, 1.0)));
        count += 1;
    }
    assert!(count >= 60, "{count} points with a wall normal");
    assert!(
        worst < 10.0,
        "a wall normal {worst:.1} deg off +y ({count} points)"
    );
}

/// A cap of contact angle `theta` (degrees) and radius `radius` on the bottom wall of the §6.2
/// box (dx = 1.25e-3), with its exact normals (from each point's phase towards the other), its
/// interface detected with fictitious points coloured from those normals (`wall_colour =
/// "contact-angle"`) or without.
struct Cap {
    sim: Simulation,
    centre: Vec2,
    radius: f64,
    exact: Vec<Vec2>,
    colour: Vec<u8>,
}

/// The 150° cap of the coloured-wall tests.
const OBTUSE: (f64, f64) = (150.0, 0.0125);

impl Cap {
    fn new((theta, radius): (f64, f64)) -> Cap {
        let centre = Vec2::new(0.05, -radius * theta.to_radians().cos());
        let text = std::fs::read_to_string(repo().join("cases/triple_line_90.toml"))
            .unwrap()
            .replace(
                "center = [0.05, -7.65404e-19], radius = 0.0125",
                &format!("center = [0.05, {}], radius = {radius}", centre.y),
            )
            .replace(
                "contact_angle = 90.0",
                &format!("contact_angle = {theta}\nwall_colour = \"contact-angle\""),
            );
        let sim = Simulation::new(scene(&text)).unwrap();
        let p = &sim.points;
        let exact = (0..p.n_fluid)
            .map(|i| {
                let radial = (p.position[i] - centre).normalize();
                if p.phase[i] == 1 {
                    radial
                } else {
                    -radial
                }
            })
            .collect();
        let mut cap = Cap {
            sim,
            centre,
            radius,
            exact,
            colour: Vec::new(),
        };
        let band = cap.interface(None);
        let wetting = pddo::physics::wetting::Wetting::of(&cap.sim.scene).unwrap();
        let mut triple_line = TripleLine::new(wetting);
        let s = &cap.sim;
        triple_line.detect_walls(&s.points, &s.neighbours, &s.operators);
        let mut colour = Vec::new();
        triple_line.colour_walls(
            &s.points,
            &s.neighbours,
            &cap.exact,
            |i| band.reliable[i],
            &mut colour,
        );
        cap.colour = colour;
        cap
    }

    fn densities(&self) -> Vec<f64> {
        self.sim.scene.fluids.iter().map(|f| f.density).collect()
    }

    /// The interface of the painted cap, with the fictitious points' colours or without.
    fn interface(&self, colour: Option<&[u8]>) -> Interface {
        let p = &self.sim.points;
        let rest = self.densities();
        let density: Vec<f64> = p.phase[..p.n_fluid].iter().map(|&k| rest[k as usize]).collect();
        let mut interface = Interface::default();
        interface.detect(&InterfaceInput {
            points: p,
            density: &density,
            neighbours: &self.sim.neighbours,
            operators: &self.sim.operators,
            colour: Colour::DensityWeighted,
            normals: NormalEstimate::Raw,
            correction: CurvatureCorrection::ReliableFamily,
            force_curvature: ForceCurvature::Point,
            wall_colour: colour.map(|colour| WallColours {
                colour,
                rest_density: &rest,
            }),
        });
        interface
    }

    /// Fluid points with a reliable normal (Eq. 73) in the first `layers` layers within `reach`
    /// spacings of a contact point.
    fn feet(&self, interface: &Interface, layers: f64, reach: f64) -> Vec<usize> {
        let p = &self.sim.points;
        let half_base = (self.radius * self.radius - self.centre.y * self.centre.y).sqrt();
        (0..p.n_fluid)
            .filter(|&i| {
                let x = p.position[i];
                x.y < layers * p.spacing
                    && ((x.x - self.centre.x).abs() - half_base).abs() <= reach * p.spacing
                    && interface.reliable[i]
            })
            .collect()
    }
}

/// With `wall_colour = "contact-angle"` the fictitious points under the foot of a cap take the
/// phase of the cap continued into the wall, so the colour gradient of the first three layers
/// is two-sided: their reliable raw normals (Eq. 63) come within 10° of the exact cap normal,
/// where without a wall colour they are off by more than 40°. Measured: 150° (R 12.5 mm) 61.1°
/// one-sided, 6.0° coloured; 30° (R 52 mm, the liquid wedge) 60.7° and 4.7°.
#[test]
fn coloured_walls_turn_the_foot_normals_to_the_cap() {
    for shape in [OBTUSE, (30.0, 0.052)] {
        let cap = Cap::new(shape);
        let liquid_under = cap.colour.iter().filter(|&&c| c == 1).count();
        let gas_under = cap.colour.iter().filter(|&&c| c == 0).count();
        assert!(
            liquid_under >= 2 && gas_under >= 2,
            "{liquid_under} liquid, {gas_under} gas"
        );
        let deviation = |interface: &Interface| {
            let feet = cap.feet(interface, 3.0, 3.0);
            assert!(feet.len() >= 12, "{} points", feet.len());
            feet.iter()
                .map(|&i| angle(interface.normal[i], cap.exact[i]))
                .fold(0.0f64, f64::max)
        };
        let one_sided = deviation(&cap.interface(None));
        let two_sided = deviation(&cap.interface(Some(&cap.colour)));
        println!(
            "{} deg cap: foot raw normals off the cap's by {one_sided:.1} deg one-sided, \
             {two_sided:.1} deg with coloured walls",
            shape.0
        );
        assert!(one_sided > 40.0, "{one_sided}");
        assert!(two_sided < 10.0, "{two_sided}");
    }
}

/// A Laplace jump meeting the wall at 150° with coloured fictitious points: beside the wall the
/// force gamma kappa grad c then holds the coloured members' part, and the pressure sum balances
/// it only if the wall bonds to a fictitious point of the other colour carry the jump
/// (`physics/flow/mod.rs`, `WallJump`): to round-off with it, by more than a tenth of the force
/// without.
#[test]
fn coloured_walls_carry_the_laplace_jump() {
    let cap = Cap::new(OBTUSE);
    let p = &cap.sim.points;
    let n = p.n_fluid;
    let interface = {
        let mut interface = cap.interface(Some(&cap.colour));
        let own_sign = |i: usize| if p.phase[i] == 1 { 1.0 } else { -1.0 };
        interface.force_curvature = (0..n)
            .map(|i| {
                if interface.delta[i] > 0.0 {
                    -own_sign(i) / cap.radius
                } else {
                    0.0
                }
            })
            .collect();
        interface.curvature = interface.force_curvature.clone();
        interface
    };
    let gamma = 0.07;
    let mut force = vec![Vec2::zeros(); n];
    interface.add_normal_force(
        &vec![gamma; n],
        &cap.exact,
        &mut force,
        &mut vec![Vec2::zeros(); n],
    );
    let jump: Vec<f64> = interface.force_curvature.iter().map(|k| gamma * k).collect();
    let pressure: Vec<f64> = (0..p.len())
        .map(|i| {
            if i < n && p.phase[i] == 1 {
                10.0 + gamma / cap.radius
            } else {
                10.0
            }
        })
        .collect();
    let rest = cap.densities();
    let density: Vec<f64> = p.phase[..n].iter().map(|&k| rest[k as usize]).collect();
    let walls = pddo::kernels::walls::FlowWalls::new(
        p,
        &cap.sim.scene.walls,
        &cap.sim.wall_neighbours,
        cap.sim.scene.numerics.wall_extrapolation,
        2,
        None,
    );
    let flow = pddo::physics::registry::flow_model(&cap.sim.scene)
        .unwrap()
        .unwrap();
    let residual = |wall_jump: Option<WallJump>| {
        let velocity = vec![Vec2::zeros(); p.len()];
        let mut acceleration = vec![Vec2::zeros(); n];
        flow.acceleration(
            &AccelerationInput {
                points: p,
                neighbours: &cap.sim.neighbours,
                operators: &cap.sim.operators,
                velocity: &velocity,
                pressure: &pressure,
                wall_sides: walls.sides(),
                density: &density,
                body: Vec2::zeros(),
                body_acceleration: None,
                interface_force: None,
                wall_jump,
            },
            &mut acceleration,
        );
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for i in (0..n).filter(|&i| interface.beside_wall[i] && force[i] != Vec2::zeros()) {
            let surface = force[i] / density[i];
            scale = scale.max(surface.norm());
            worst = worst.max((acceleration[i] + surface).norm());
        }
        (worst, scale)
    };
    let (carried, scale) = residual(Some(WallJump {
        colour: &cap.colour,
        jump: &jump,
    }));
    let (dropped, _) = residual(None);
    println!(
        "150 deg jump at coloured walls: max |a_pressure + F / rho| beside the wall {carried:.3e} \
         with the wall bonds' jump, {dropped:.3e} without, against max |F / rho| = {scale:.3e} m/s^2"
    );
    assert!(scale > 0.0);
    assert!(carried < 1e-9 * scale, "{carried:e} against {scale:e}");
    assert!(dropped > 0.1 * scale, "{dropped:e} against {scale:e}");
}

/// The largest deviation in degrees of the corrected normals (Eq. 70) from the exact cap normal
/// over the band points of the first two layers within 4 dx of a contact point, for a cap of
/// contact angle `theta` and radius `radius` on the bottom wall of the §6.2 box (dx =
/// 1.25e-3), after one step of 1e-9 s (so that the correction has a curvature to read), with
/// `prescribed_normal` set to `mode`.
fn band_deviation_beside_the_wall((theta, radius): (f64, f64), mode: &str) -> f64 {
    let centre = Vec2::new(0.05, -radius * theta.to_radians().cos());
    let text = std::fs::read_to_string(repo().join("cases/triple_line_90.toml"))
        .unwrap()
        .replace(
            "center = [0.05, -7.65404e-19], radius = 0.0125",
            &format!("center = [0.05, {}], radius = {radius}", centre.y),
        )
        .replace(
            "contact_angle = 90.0",
            &format!("contact_angle = {theta}\nprescribed_normal = \"{mode}\""),
        );
    let mut sim = Simulation::new(scene(&text)).unwrap();
    sim.step(1e-9).unwrap();
    sim.refresh_outputs();
    let p = &sim.points;
    let dx = p.spacing;
    let raw = sim.fields.get(RAW_NORMAL).unwrap();
    let corrected = sim.fields.get(NORMAL).unwrap();
    let half_base = (radius * radius - centre.y * centre.y).sqrt();
    (0..p.n_fluid)
        .filter(|&i| {
            let x = p.position[i];
            let near = ((x.x - centre.x).abs() - half_base).abs() <= 4.0 * dx;
            x.y < 2.0 * dx && near && raw[i] != Vec2::zeros()
        })
        .map(|i| {
            let radial = (p.position[i] - centre).normalize();
            let exact = if p.phase[i] == 1 { radial } else { -radial };
            angle(corrected[i], exact)
        })
        .fold(0.0, f64::max)
}

/// With `prescribed_normal = "continued-cap"` every band point beside the wall near a contact
/// line takes the normal of the cap continued from the first layer's crossing through the
/// point (`physics/wetting.rs`), so the corrected normals of the first two layers follow the
/// cap within 3.5°; with the default (the angle at each point's own height, blended into the
/// second layer) the liquid under a 150° overhang and the gas over a 30° wedge take the
/// contact line's normal a spacing or more from the interface beside them, more than 10° off.
/// Measured: continued 3.15° (150°), 0.64° (30°), 2.30° (90°); own height 23.1°, 11.4°, 3.4°.
#[test]
fn the_cap_continued_from_the_crossing_holds_beside_the_wall() {
    for shape in [OBTUSE, (30.0, 0.052), (90.0, 0.0125)] {
        let continued = band_deviation_beside_the_wall(shape, "continued-cap");
        let own = band_deviation_beside_the_wall(shape, "own-height");
        println!(
            "{} deg cap: corrected normals of the first two layers off by {continued:.2} deg \
             continued, {own:.2} deg at their own height",
            shape.0
        );
        assert!(continued < 3.5, "{} deg: {continued} deg", shape.0);
        if shape.0 != 90.0 {
            assert!(own > 10.0, "{} deg: {own} deg at the own height", shape.0);
        }
    }
}
