//! Non-local CSF surface tension against the reference numbers of spec App. A.2 (flat
//! interface) and A.3 (circle), reproduced the way `derivations/interface_ref.py` computes them.

use crate::common::scene;
use pddo::kernels::neighbours::{CellList, NeighbourList};
use pddo::kernels::operators::{GradientOrder, OperatorRequest, Operators, Weight};
use pddo::kernels::points::MaterialPoints;
use pddo::physics::surface_tension::{capillary_limit, Colour, Interface, InterfaceInput, TERMS};
use pddo::physics::surface_tension::{CurvatureCorrection, ForceCurvature, NormalEstimate};
use pddo::solver::HORIZON_TOLERANCE;
use pddo::Vec2;
use std::f64::consts::PI;

const DX: f64 = 0.01;

/// Points, rho0 densities, fluid families and first-order gradient functions of a scene.
struct Setup {
    points: MaterialPoints,
    density: Vec<f64>,
    neighbours: NeighbourList,
    operators: Operators,
}

impl Setup {
    fn new(text: &str) -> Setup {
        let scene = scene(text);
        let points = MaterialPoints::from_scene(&scene);
        let n = points.n_fluid;
        let density = points.phase[..n]
            .iter()
            .map(|&p| scene.fluids[p as usize].density)
            .collect();
        let radius = points.horizon * (1.0 + HORIZON_TOLERANCE);
        let cells = CellList::build(&points.position, radius, points.periodicity);
        let mut neighbours = NeighbourList::default();
        cells.search_into(&points.position, 0..n, radius, |_| true, &mut neighbours);
        let mut operators = Operators::<2>::default();
        let request = OperatorRequest {
            gradient: Some(GradientOrder::First),
            laplacian: false,
            hessian: false,
            weight: Weight::Gaussian,
        };
        operators.rebuild(
            &points.position,
            &points.volume,
            &neighbours,
            0,
            points.horizon,
            &request,
            points.periodicity,
        );
        Setup {
            points,
            density,
            neighbours,
            operators,
        }
    }

    fn input(
        &self,
        colour: Colour,
        normals: NormalEstimate,
        correction: CurvatureCorrection,
        force_curvature: ForceCurvature,
    ) -> InterfaceInput<'_> {
        InterfaceInput {
            points: &self.points,
            density: &self.density,
            neighbours: &self.neighbours,
            operators: &self.operators,
            colour,
            normals,
            correction,
            force_curvature,
            wall_colour: None,
        }
    }

    /// detect, then the curvature from the computed normals.
    fn interface(&self, input: &InterfaceInput) -> Interface {
        let mut interface = Interface::default();
        interface.detect(input);
        let normals = interface.normal.clone();
        interface.curvature_from(input, &normals);
        interface
    }

    /// The defaults: smoothed normals, reliable-family curvature.
    fn defaults(&self) -> InterfaceInput<'_> {
        self.input(
            Colour::Plain,
            NormalEstimate::Smoothed,
            CurvatureCorrection::ReliableFamily,
            ForceCurvature::Interface,
        )
    }

    /// [`Self::interface`] with Eqs. 63, 77 and 79 as printed (the App. A reference numbers),
    /// and the force for gamma = 1.
    fn evaluate(&self, colour: Colour) -> (Interface, Vec<Vec2>) {
        let interface = self.interface(&self.input(
            colour,
            NormalEstimate::Raw,
            CurvatureCorrection::KernelFraction,
            ForceCurvature::Point,
        ));
        let normals = interface.normal.clone();
        let n = self.points.n_fluid;
        let mut force = vec![Vec2::zeros(); n];
        interface.add_normal_force(&vec![1.0; n], &normals, &mut force, &mut vec![Vec2::zeros(); n]);
        (interface, force)
    }
}

/// A 32 x 16 box, fluid "a" left of x = 0.16 and fluid "b" right of it.
fn flat(rho_a: f64, rho_b: f64) -> Setup {
    flat_in(rho_a, rho_b, "")
}

/// `flat` with extra `[domain]` lines.
fn flat_in(rho_a: f64, rho_b: f64, domain: &str) -> Setup {
    Setup::new(&format!(
        r#"
name = "flat"
[domain]
size = [0.32, 0.16]
spacing = {DX}
{domain}
[[fluids]]
name = "a"
density = {rho_a}
[[fluids]]
name = "b"
density = {rho_b}
[[regions]]
fluid = "b"
rectangle = {{ min = [0.16, 0.0], max = [0.32, 0.16] }}
[run]
end_time = 0.0
"#
    ))
}

/// Signed distance from the flat interface in units of dx.
fn offset(x: Vec2) -> f64 {
    (x.x - 0.16) / DX
}

/// Rows at least 3 dx from the bottom and top walls (complete families in y).
fn mid_row(x: Vec2) -> bool {
    x.y > 0.03 && x.y < 0.13
}

const FLAT: [f64; 3] = [0.362346, 0.130058, 0.007597];

#[test]
fn flat_interface_delta_profile_and_normals() {
    let s = flat(10.0, 1.0);
    let (interface, _) = s.evaluate(Colour::Plain);
    let mut sums = std::collections::BTreeMap::<u64, f64>::new();
    for (i, x) in s.points.position[..s.points.n_fluid].iter().enumerate() {
        let d = offset(*x);
        let delta = interface.delta[i] * DX;
        if d.abs() > 3.0 {
            assert_eq!(interface.delta[i], 0.0, "point {i} at {d} dx from the interface");
            continue;
        }
        if !mid_row(*x) {
            continue;
        }
        let layer = (d.abs() - 0.5).round() as usize;
        assert!((delta - FLAT[layer]).abs() < 1e-5, "{d} dx: {delta}");
        let towards_other = if s.points.phase[i] == 0 { 1.0 } else { -1.0 };
        assert!((interface.normal[i] - Vec2::new(towards_other, 0.0)).norm() < 1e-12);
        *sums.entry(x.y.to_bits()).or_default() += delta;
    }
    let row: Vec<f64> = (-3..3)
        .map(|k| {
            let i = (0..s.points.n_fluid)
                .find(|&i| {
                    let x = s.points.position[i];
                    mid_row(x) && (offset(x) - (k as f64 + 0.5)).abs() < 1e-9
                })
                .unwrap();
            interface.delta[i] * DX
        })
        .collect();
    println!("flat interface |grad c| dx at -2.5..2.5 dx (plain): {row:.6?}");
    assert_eq!(sums.len(), 10);
    for sum in sums.values() {
        assert!((sum - 1.0).abs() < 1e-9, "band sum {sum}");
    }
}

#[test]
fn flat_interface_density_weighted() {
    let s = flat(1000.0, 1.2);
    let (interface, _) = s.evaluate(Colour::DensityWeighted);
    let (dense, light) = ([0.7238, 0.2598, 0.0152], [0.00087, 0.00031, 0.00002]);
    let mut sums = std::collections::BTreeMap::<u64, f64>::new();
    let mut printed = [[0.0; 3]; 2];
    for (i, x) in s.points.position[..s.points.n_fluid].iter().enumerate() {
        let d = offset(*x);
        if !mid_row(*x) || d.abs() > 3.0 {
            continue;
        }
        let layer = (d.abs() - 0.5).round() as usize;
        let phase = s.points.phase[i] as usize;
        let (expected, digits) = if phase == 0 {
            (dense[layer], 1e-4)
        } else {
            (light[layer], 1e-5)
        };
        let delta = interface.delta[i] * DX;
        printed[phase][layer] = delta;
        assert!(
            (delta - expected).abs() <= 0.5 * digits,
            "phase {phase}, {d} dx: {delta}"
        );
        // N is decided on the plain gradient the normal comes from, as with the plain colour:
        // two layers on each side pass 0.01 / dx (0.362, 0.130), the third (0.0076) does not.
        // On the weighted delta no light layer would pass, and the curvature of the dense
        // side would be a one-sided divergence.
        assert_eq!(interface.reliable[i], layer < 2, "phase {phase}, {d} dx");
        // the direction still comes from the plain gradient
        let towards_other = if phase == 0 { 1.0 } else { -1.0 };
        assert!((interface.normal[i] - Vec2::new(towards_other, 0.0)).norm() < 1e-12);
        *sums.entry(x.y.to_bits()).or_default() += delta;
    }
    println!(
        "density-weighted 1000:1.2, |grad c| dx dense {:.6?}, light {:.6?}",
        printed[0], printed[1]
    );
    for sum in sums.values() {
        assert!((sum - 1.0).abs() < 1e-9, "band sum {sum}");
    }
}

#[test]
fn reliable_filter_drops_the_outer_layer() {
    let s = flat(10.0, 1.0);
    let (interface, force) = s.evaluate(Colour::Plain);
    for (i, x) in s.points.position[..s.points.n_fluid].iter().enumerate() {
        if !mid_row(*x) {
            continue;
        }
        let d = offset(*x).abs();
        assert_eq!(interface.reliable[i], d < 2.0, "{d} dx");
        if !interface.reliable[i] {
            assert_eq!(interface.curvature[i], 0.0);
            assert_eq!(force[i], Vec2::zeros());
        } else if x.y > 0.06 && x.y < 0.1 {
            // a flat interface has no curvature where the neighbours' normals are exact
            // (families 3 dx clear of the rows whose colour gradient a wall truncates)
            assert!(
                interface.curvature[i].abs() * DX < 1e-12,
                "{}",
                interface.curvature[i]
            );
        }
    }
}

#[test]
fn fictitious_members_never_contribute() {
    let s = flat(10.0, 1.0);
    let (reference, reference_force) = s.evaluate(Colour::DensityWeighted);
    // the wall points carry phase 0 ("a"); repaint them as "b": nothing may change
    let mut repainted = flat(10.0, 1.0);
    let n = repainted.points.n_fluid;
    repainted.points.phase[n..].fill(1);
    let (other, other_force) = repainted.evaluate(Colour::DensityWeighted);
    assert_eq!(reference.gradient, other.gradient);
    assert_eq!(reference.normal, other.normal);
    assert_eq!(reference.reliable, other.reliable);
    assert_eq!(reference.curvature, other.curvature);
    assert_eq!(reference_force, other_force);
}

#[test]
fn evaluation_reuses_its_buffers() {
    let s = flat(10.0, 1.0);
    let input = s.defaults();
    let mut interface = s.interface(&input);
    let normals = interface.normal.clone();
    let first = interface.clone();
    let pointers = (interface.gradient.as_ptr(), interface.curvature.as_ptr());
    interface.detect(&input);
    interface.curvature_from(&input, &normals);
    assert_eq!(
        pointers,
        (interface.gradient.as_ptr(), interface.curvature.as_ptr())
    );
    assert_eq!(first.delta, interface.delta);
    assert_eq!(first.curvature, interface.curvature);
}

/// A drop of fluid "b" (rho 1, or `rho_out`) of radius `cells` dx centred in a
/// (2 cells + 16)^2 box of fluid "a", as in interface_ref.py.
fn drop(cells: usize, rho_out: f64) -> (Setup, Vec2) {
    let n = 2 * cells + 16;
    let (size, centre, radius) = (n as f64 * DX, n as f64 * DX / 2.0, cells as f64 * DX);
    let s = Setup::new(&format!(
        r#"
name = "drop"
[domain]
size = [{size}, {size}]
spacing = {DX}
[[fluids]]
name = "a"
density = {rho_out}
[[fluids]]
name = "b"
density = 1.0
[[regions]]
fluid = "b"
circle = {{ center = [{centre}, {centre}], radius = {radius} }}
[run]
end_time = 0.0
"#
    ));
    (s, Vec2::new(centre, centre))
}

/// The App. A.3 statistics of interface_ref.py.
#[derive(Debug, PartialEq)]
struct Circle {
    /// mean n . e_r over reliable points inside / outside
    normal: [f64; 2],
    /// delta-weighted mean of kappa R_eff over reliable points inside / outside
    curvature: [f64; 2],
    /// -sum_reliable F_r V / (2 pi gamma) = dp R_eff / gamma
    laplace: f64,
    /// fraction of the points with a non-zero force that is directed towards the centre,
    /// inside / outside
    inward: [f64; 2],
}

fn circle(cells: usize, rho_out: f64) -> Circle {
    let (s, centre) = drop(cells, rho_out);
    let (interface, force) = s.evaluate(Colour::Plain);
    let p = &s.points;
    let n = p.n_fluid;
    let inside = p.phase[..n].iter().filter(|&&q| q == 1).count();
    let r_eff = (inside as f64 * DX * DX / PI).sqrt();
    let mut normal = [(0.0, 0.0); 2];
    let mut curvature = [(0.0, 0.0); 2];
    let mut radial = 0.0;
    let mut forced = [(0, 0); 2];
    for (i, force) in force.iter().enumerate() {
        let e_r = (p.position[i] - centre).normalize();
        let side = if p.phase[i] == 1 { 0 } else { 1 };
        if interface.delta[i] == 0.0 || !interface.reliable[i] {
            assert_eq!(*force, Vec2::zeros(), "point {i} outside the reliable band");
        }
        if *force != Vec2::zeros() {
            forced[side].0 += usize::from(force.dot(&e_r) < 0.0);
            forced[side].1 += 1;
        }
        if !interface.reliable[i] {
            continue;
        }
        normal[side].0 += interface.normal[i].dot(&e_r);
        normal[side].1 += 1.0;
        curvature[side].0 += interface.curvature[i] * r_eff * interface.delta[i];
        curvature[side].1 += interface.delta[i];
        radial += force.dot(&e_r) * p.volume[i];
    }
    Circle {
        normal: normal.map(|(sum, count)| sum / count),
        curvature: curvature.map(|(sum, weight)| sum / weight),
        laplace: -radial / (2.0 * PI),
        inward: forced.map(|(inward, all)| inward as f64 / all as f64),
    }
}

#[test]
fn circle_normals_curvature_and_laplace_jump() {
    // App. A.3: R/dx, <n.e_r> in/out, kappa R in/out, dp R / gamma
    let reference = [
        (8, [0.996, -0.998], [-1.156, 0.937], 1.029),
        (16, [0.995, -0.996], [-1.139, 0.932], 1.026),
    ];
    for (cells, normal, curvature, laplace) in reference {
        let c = circle(cells, 10.0);
        println!(
            "circle R/dx = {cells}: <n.e_r> in {:+.4} out {:+.4}; kappa R in {:+.4} out {:+.4}; \
             dp R / gamma {:.4}",
            c.normal[0], c.normal[1], c.curvature[0], c.curvature[1], c.laplace
        );
        for side in 0..2 {
            assert!((c.normal[side] - normal[side]).abs() <= 0.003, "{c:?}");
            assert!((c.curvature[side] - curvature[side]).abs() <= 0.02, "{c:?}");
        }
        assert!((c.laplace - laplace).abs() <= 0.005, "{c:?}");
        assert!(c.curvature[0] < 0.0 && c.curvature[1] > 0.0);
    }
}

/// The delta-weighted means of |kappa**| R_eff and of |kappa_Gamma| R_eff (the curvature the
/// force carries) over the reliable points of a R/dx = `cells` drop of density 1 in fluid "a"
/// of `rho_out`, the curvature taken from the exact radial normals (so that only the divergence
/// and the carrying are tested): what sets the static jump Delta p R / gamma.
fn exact_normal_band(
    cells: usize,
    rho_out: f64,
    colour: Colour,
    correction: CurvatureCorrection,
) -> (f64, f64) {
    let (s, centre) = drop(cells, rho_out);
    let input = s.input(colour, NormalEstimate::Raw, correction, ForceCurvature::Interface);
    let mut interface = Interface::default();
    interface.detect(&input);
    let p = &s.points;
    let normals: Vec<Vec2> = (0..p.n_fluid)
        .map(|i| {
            let towards_other = if p.phase[i] == 1 { 1.0 } else { -1.0 };
            (p.position[i] - centre).normalize() * towards_other
        })
        .collect();
    interface.curvature_from(&input, &normals);
    let inside = p.phase[..p.n_fluid].iter().filter(|&&q| q == 1).count();
    let r_eff = (inside as f64 * DX * DX / PI).sqrt();
    let (mut point, mut carried, mut weight) = (0.0, 0.0, 0.0);
    for i in (0..p.n_fluid).filter(|&i| interface.reliable[i]) {
        point += interface.curvature[i].abs() * r_eff * interface.delta[i];
        carried += interface.force_curvature[i].abs() * r_eff * interface.delta[i];
        weight += interface.delta[i];
    }
    (point / weight, carried / weight)
}

/// delta-weighted mean of kappa** R_eff of a plain-colour drop in a fluid 10x denser.
fn curvature_of_exact_normals(cells: usize, correction: CurvatureCorrection) -> f64 {
    exact_normal_band(cells, 10.0, Colour::Plain, correction).0
}

#[test]
fn reliable_family_divergence_removes_the_curvature_bias() {
    for cells in [8, 16, 32] {
        let family = curvature_of_exact_normals(cells, CurvatureCorrection::ReliableFamily);
        let fraction = curvature_of_exact_normals(cells, CurvatureCorrection::KernelFraction);
        println!(
            "exact normals, R/dx = {cells}: delta-weighted kappa R = {family:.4} (reliable family), \
             {fraction:.4} (kernel fraction C, Eq. 77)"
        );
        assert!(
            (family - 1.0).abs() < 0.02 * 8.0 / cells as f64,
            "R/dx = {cells}: {family}"
        );
        // the scalar correction leaves the bias this test exists for
        assert!(fraction - 1.0 > 0.02, "R/dx = {cells}: {fraction}");
    }
}

#[test]
fn interface_curvature_removes_the_offset_of_the_weighted_band() {
    for cells in [8, 16, 32] {
        let (point, carried) = exact_normal_band(
            cells,
            0.0012,
            Colour::DensityWeighted,
            CurvatureCorrection::ReliableFamily,
        );
        let (plain_point, plain_carried) =
            exact_normal_band(cells, 0.0012, Colour::Plain, CurvatureCorrection::ReliableFamily);
        println!(
            "R/dx = {cells}, 1000 : 1.2: delta-weighted kappa R, weighted colour {point:.4} at the \
             points, {carried:.4} at the interface; plain colour {plain_point:.4}, {plain_carried:.4}"
        );
        // the weighted band sits 0.79 dx inside: kappa** R is near R / (R - 0.79 dx)
        // (measured 1.096, 1.042, 1.020); carried to the interface within 1 % (0.993, 0.992,
        // 0.995)
        let offset = cells as f64 / (cells as f64 - 0.79) - 1.0;
        assert!((point - 1.0 - offset).abs() < 0.3 * offset, "{point}");
        assert!((carried - 1.0).abs() < 0.01, "{carried}");
        assert!(point - 1.0 > 2.0 * (carried - 1.0).abs(), "{point} vs {carried}");
        // the plain band is centred: carrying hardly changes it
        assert!(
            (plain_carried - plain_point).abs() < 0.003,
            "{plain_point} -> {plain_carried}"
        );
    }
}

/// RMS angle (degrees) between the normals and the exact radial ones over the reliable points
/// of a R/dx = `cells` lattice drop.
fn normal_error(cells: usize, normals: NormalEstimate) -> f64 {
    let (s, centre) = drop(cells, 10.0);
    let input = s.input(
        Colour::Plain,
        normals,
        CurvatureCorrection::ReliableFamily,
        ForceCurvature::Point,
    );
    let mut interface = Interface::default();
    interface.detect(&input);
    let p = &s.points;
    let (mut sum, mut count) = (0.0, 0.0);
    for i in (0..p.n_fluid).filter(|&i| interface.reliable[i]) {
        let towards_other = if p.phase[i] == 1 { 1.0 } else { -1.0 };
        let exact = (p.position[i] - centre).normalize() * towards_other;
        sum += interface.normal[i]
            .dot(&exact)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
            .powi(2);
        count += 1.0;
    }
    (sum / count).sqrt()
}

#[test]
fn smoothed_normals_halve_the_staircase_error() {
    for cells in [8, 16, 32] {
        let raw = normal_error(cells, NormalEstimate::Raw);
        let smoothed = normal_error(cells, NormalEstimate::Smoothed);
        println!(
            "lattice circle R/dx = {cells}: normal error {raw:.2} deg (Eq. 63), {smoothed:.2} deg (smoothed)"
        );
        assert!(smoothed < 0.6 * raw, "R/dx = {cells}: {raw} -> {smoothed}");
    }
}

#[test]
fn smoothed_normals_keep_a_flat_interface_exact() {
    // periodic in y: no wall truncates a family
    let s = flat_in(10.0, 1.0, r#"periodic = ["y"]"#);
    let interface = s.interface(&s.defaults());
    for (i, x) in s.points.position[..s.points.n_fluid].iter().enumerate() {
        if interface.delta[i] == 0.0 {
            assert!(offset(*x).abs() > 3.0, "{x}");
            continue;
        }
        let towards_other = if s.points.phase[i] == 0 { 1.0 } else { -1.0 };
        assert!((interface.normal[i] - Vec2::new(towards_other, 0.0)).norm() < 1e-12);
        if interface.reliable[i] {
            assert!(
                interface.curvature[i].abs() * DX < 1e-12,
                "{}",
                interface.curvature[i]
            );
        }
    }
}

#[test]
fn plain_colour_does_not_depend_on_the_density_ratio() {
    assert_eq!(circle(8, 10.0), circle(8, 1.0));
}

#[test]
fn drop_force_points_to_the_centre() {
    for cells in [8, 16] {
        let c = circle(cells, 10.0);
        println!(
            "R/dx = {cells}: fraction of forced points pushed towards the centre: inside {:.4}, outside {:.4}",
            c.inward[0], c.inward[1]
        );
        // the pointwise curvature carries lattice staircase noise (spec App. A.3: kappa R
        // between about -2.3 and +0.2 inside), so a few inside points are pushed outwards
        assert!(c.inward[0] > 0.8 && c.inward[1] > 0.8, "{c:?}");
    }
}

#[test]
fn capillary_limit_of_the_square_drop_case() {
    // spec §6.1: dx = 0.0125, rho 10 / 1, gamma = 1 -> 3.3e-4 s with rho_bar, 1.4e-4 with rho_min
    let limit = capillary_limit(0.0125, 5.5, 1.0);
    println!(
        "capillary dt limit (§6.1): {:e} s; with rho_min {:e} s",
        limit.value,
        capillary_limit(0.0125, 1.0, 1.0).value
    );
    assert_eq!(limit.effect, "surface_tension");
    assert!((limit.value - 3.3e-4).abs() < 0.05e-4, "{}", limit.value);
    assert!((capillary_limit(0.0125, 1.0, 1.0).value - 1.4e-4).abs() < 0.05e-4);
}

#[test]
fn terms_cite_the_equations() {
    let equations: Vec<&str> = TERMS.iter().map(|t| t.equation).collect();
    assert_eq!(equations, ["Eqs. 60-64", "Eqs. 72-78", "Eq. 79"]);
    assert!(TERMS.iter().all(|t| t.effect == "surface_tension"));
}
