//! Seeded scenes written from physical data only (no `[numerics]`), as a user writes them.
//!
//! Each factor's levels are dealt to the scenes from a seeded shuffle, so every level appears
//! and the matrix is the same on every machine; a draw whose time step at the defaults would
//! need more than `MAX_STEPS` steps to its end time is drawn again, from a stream of its own.
//! Walled draws with an equilibrium to check follow the heavy drop until enough scenes have one.
//! Physical scale: gamma = 0.05 N/m, liquid 1000 kg/m^3, R = 4 mm (the radius of the disc of
//! the drop's area, or of its half-disc on a wall); mu_l = Oh sqrt(rho_l gamma R),
//! t_c = sqrt(rho_l R^3 / gamma), the viscous time t_v = rho_l R^2 / mu_l = t_c / Oh. A run
//! lasts 5 min(t_c, t_v). The equilibrium is checked for Oh >= 0.1, free of gravity and off the
//! side walls; those runs last at least 5 damping times of the drop's first capillary mode,
//! R^2 / (4 nu) = t_v / 4 (2D, mode 2), and 3 relaxation times of the contact line
//! (Cox 1986, Voinov 1976; `Spec::contact_line_time`), so that the drop has settled.

use std::f64::consts::PI;

pub const GAMMA: f64 = 0.05;
/// The smallest Ohnesorge number whose run ends at an equilibrium to check.
pub const SETTLING_OHNESORGE: f64 = 0.1;
pub const LIQUID: f64 = 1000.0;
pub const RADIUS: f64 = 4e-3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Rectangle,
    Semicircle,
    OffCentre,
    SideWall,
    /// A free square drop in the middle of the box, no wall within reach.
    FreeSquare,
    /// A free circular drop.
    FreeCircle,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallKind {
    NoSlip,
    FreeSlip,
    Navier,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub index: usize,
    pub shape: Shape,
    pub angle: f64,
    pub density_ratio: f64,
    /// mu_liquid / mu_gas.
    pub viscosity_ratio: f64,
    pub ohnesorge: f64,
    pub aspect: f64,
    pub r_over_dx: f64,
    pub wall: WallKind,
    pub bond: f64,
}

/// The 2D cap on a wall with area `area` and angle `theta` (rad): (radius, height, base).
pub fn cap(area: f64, theta: f64) -> (f64, f64, f64) {
    let r = (area / (theta - theta.sin() * theta.cos())).sqrt();
    (r, r * (1.0 - theta.cos()), 2.0 * r * theta.sin())
}

impl Spec {
    pub fn free(&self) -> bool {
        matches!(self.shape, Shape::FreeSquare | Shape::FreeCircle)
    }

    pub fn viscosity(&self) -> f64 {
        self.ohnesorge * (LIQUID * GAMMA * RADIUS).sqrt()
    }

    pub fn capillary_time(&self) -> f64 {
        (LIQUID * RADIUS.powi(3) / GAMMA).sqrt()
    }

    /// Whether the run ends at an equilibrium to check (angle, cap height, Laplace jump).
    pub fn equilibrium(&self) -> bool {
        self.ohnesorge >= SETTLING_OHNESORGE
            && (self.bond == 0.0 || self.free())
            && self.shape != Shape::SideWall
    }

    /// The contact line's relaxation time to the cap of the painted area: Cox–Voinov,
    /// theta^3 - theta_e^3 = 9 (mu_l + mu_g) U / gamma ln(a / dx), linearised about theta_e
    /// with U = da/dt for the half-base a(theta) of the cap of fixed area:
    /// tau = 3 (mu_l + mu_g) ln(a / dx) |da/dtheta| / (gamma theta_e^2). None for a free drop.
    pub fn contact_line_time(&self) -> Option<f64> {
        if self.free() {
            return None;
        }
        let theta = self.angle.to_radians();
        let half_base = |t: f64| 0.5 * cap(self.area(), t).2;
        let step = 1e-6;
        let slope = (half_base(theta + step) - half_base(theta - step)) / (2.0 * step);
        let mu = self.viscosity() * (1.0 + 1.0 / self.viscosity_ratio);
        let log = (half_base(theta) / self.spacing()).ln();
        Some(3.0 * mu * log * slope.abs() / (GAMMA * theta * theta))
    }

    pub fn end_time(&self) -> f64 {
        let viscous = LIQUID * RADIUS * RADIUS / self.viscosity();
        let minimum = 5.0 * self.capillary_time().min(viscous);
        if self.equilibrium() {
            let contact_line = self.contact_line_time().map_or(0.0, |tau| 3.0 * tau);
            minimum.max(1.25 * viscous).max(contact_line)
        } else {
            minimum
        }
    }

    pub fn spacing(&self) -> f64 {
        RADIUS / self.r_over_dx
    }

    /// The liquid's painted area: a disc of radius R when free, else a half-disc.
    pub fn area(&self) -> f64 {
        if self.free() {
            PI * RADIUS * RADIUS
        } else {
            0.5 * PI * RADIUS * RADIUS
        }
    }

    /// Box (width, height), whole spacings.
    fn box_size(&self) -> (f64, f64) {
        let dx = self.spacing();
        let whole = |x: f64| (x / dx).ceil() * dx;
        if self.free() {
            let side = whole(4.0 * RADIUS);
            return (whole(side * self.aspect.max(1.0)), side);
        }
        let (_, height, base) = cap(self.area(), self.angle.to_radians());
        let footprint = base.max(2.0 * RADIUS);
        let needed_width = match self.shape {
            Shape::SideWall => footprint + 2.0 * RADIUS,
            Shape::OffCentre => 2.0 * footprint + 2.0 * RADIUS,
            _ => footprint + 4.0 * RADIUS,
        };
        let h = (height + 2.0 * RADIUS).max(needed_width / self.aspect);
        (whole(h * self.aspect), whole(h))
    }

    /// The scene file.
    pub fn toml(&self) -> String {
        let dx = self.spacing();
        let (w, h) = self.box_size();
        let snap = |x: f64| (x / dx).round() * dx;
        let gas = LIQUID / self.density_ratio;
        let mu = self.viscosity();
        // a square of the drop's area
        let half = 0.5 * self.area().sqrt();
        let region = match self.shape {
            Shape::FreeCircle => format!(
                "circle = {{ center = [{}, {}], radius = {RADIUS:e} }}",
                0.5 * w,
                0.5 * h
            ),
            Shape::FreeSquare => format!(
                "rectangle = {{ min = [{}, {}], max = [{}, {}] }}",
                snap(0.5 * w - half),
                snap(0.5 * h - half),
                snap(0.5 * w + half),
                snap(0.5 * h + half)
            ),
            Shape::Semicircle => format!("circle = {{ center = [{}, 0.0], radius = {RADIUS:e} }}", 0.5 * w),
            Shape::Rectangle | Shape::OffCentre | Shape::SideWall => {
                // a rectangle twice as wide as high, of the half-disc's area
                let (a, b) = ((0.5 * self.area()).sqrt(), 0.5 * (0.5 * self.area()).sqrt());
                let x0 = match self.shape {
                    Shape::Rectangle => 0.5 * w - a,
                    Shape::OffCentre => 0.3 * w - a,
                    _ => 0.0,
                };
                format!(
                    "rectangle = {{ min = [{}, 0.0], max = [{}, {}] }}",
                    snap(x0),
                    snap(x0 + 2.0 * a),
                    snap(2.0 * b)
                )
            }
        };
        let mut text = format!(
            "name = \"robustness_{:02}\"\n\
             description = \"{self:?}\"\n\
             [domain]\nsize = [{w:e}, {h:e}]\nspacing = {dx:e}\n\
             [[fluids]]\nname = \"gas\"\ndensity = {gas:e}\nviscosity = {:e}\n\
             [[fluids]]\nname = \"liquid\"\ndensity = {LIQUID:e}\nviscosity = {mu:e}\n\
             [[regions]]\nfluid = \"liquid\"\n{region}\n\
             [effects.flow]\n[effects.surface_tension]\ncoefficient = {GAMMA:e}\n",
            self.index,
            mu / self.viscosity_ratio
        );
        if !self.free() {
            let walls = if self.shape == Shape::SideWall {
                "[\"bottom\", \"left\"]"
            } else {
                "[\"bottom\"]"
            };
            text += &format!(
                "[effects.wetting]\ncontact_angle = {:?}\nfluid = \"liquid\"\nwalls = {walls}\n",
                self.angle
            );
            let velocity = match self.wall {
                WallKind::NoSlip => None,
                WallKind::FreeSlip => Some("\"free-slip\"".to_string()),
                WallKind::Navier => Some(format!("{{ slip_length = {:e} }}", 0.1 * RADIUS)),
            };
            if let Some(v) = velocity {
                text += &format!("[walls.bottom]\nvelocity = {v}\n");
            }
        }
        if self.bond > 0.0 && !self.free() {
            // Bo = (rho_l - rho_g) g R^2 / gamma; at equal densities there is no buoyancy and
            // the hydrostatic Bond number rho_l g R^2 / gamma sets g
            let buoyancy = LIQUID - gas;
            let density = if buoyancy > 0.0 { buoyancy } else { LIQUID };
            let g = self.bond * GAMMA / (density * RADIUS * RADIUS);
            text += &format!("[effects.gravity]\nacceleration = [0.0, {:e}]\n", -g);
        }
        text += &format!(
            "[run]\nend_time = {:e}\noutput_interval = {:e}\noutputs = []\n",
            self.end_time(),
            self.end_time() / 40.0
        );
        text
    }
}

/// The free heavy drop that every matrix ends with: water-like in air-like gas (1000 : 1.2),
/// R/dx = 16, Oh = 0.3, a circle that must hold gamma / R.
pub fn heavy_drop(index: usize) -> Spec {
    Spec {
        index,
        shape: Shape::FreeCircle,
        angle: 90.0,
        density_ratio: LIQUID / 1.2,
        viscosity_ratio: 100.0,
        ohnesorge: 0.3,
        aspect: 1.0,
        r_over_dx: 16.0,
        wall: WallKind::NoSlip,
        bond: 0.0,
    }
}

/// splitmix64: a seeded stream of u64.
pub struct Seeded(u64);

impl Seeded {
    pub fn new(seed: u64) -> Seeded {
        Seeded(seed)
    }

    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// `levels` repeated to `n` entries in a shuffled order.
    pub fn deal<T: Copy>(&mut self, levels: &[T], n: usize) -> Vec<T> {
        let mut out: Vec<T> = (0..n).map(|k| levels[k % levels.len()]).collect();
        for i in (1..n).rev() {
            let j = self.below(i + 1);
            out.swap(i, j);
        }
        out
    }
}

pub const ANGLES: [f64; 8] = [30.0, 45.0, 60.0, 75.0, 90.0, 120.0, 150.0, 165.0];
pub const DENSITY_RATIOS: [f64; 4] = [1.0, 10.0, 100.0, 1000.0];
pub const VISCOSITY_RATIOS: [f64; 3] = [0.01, 1.0, 100.0];
pub const OHNESORGE: [f64; 5] = [1e-3, 1e-2, 0.1, 0.3, 1.0];
pub const ASPECTS: [f64; 3] = [1.0, 2.0, 4.0];
pub const R_OVER_DX: [f64; 4] = [8.0, 12.0, 16.0, 20.0];
pub const BONDS: [f64; 3] = [0.0, 0.3, 1.0];
pub const WALLED: [Shape; 4] = [
    Shape::Rectangle,
    Shape::Semicircle,
    Shape::OffCentre,
    Shape::SideWall,
];
pub const WALLS: [WallKind; 3] = [WallKind::NoSlip, WallKind::FreeSlip, WallKind::Navier];

/// `walled` scenes on walls and `free` free drops, then [`heavy_drop`], then as many walled
/// scenes with an equilibrium to check (off the side walls, no gravity, Oh of the settling
/// levels) as it takes for `equilibria` of the matrix to have one; `accept` keeps a draw (else
/// it is drawn again from the same stream).
pub fn matrix(
    seed: u64,
    walled: usize,
    free: usize,
    equilibria: usize,
    accept: impl Fn(&Spec) -> bool,
) -> Vec<Spec> {
    let mut rng = Seeded::new(seed);
    let n = walled + free;
    let shapes: Vec<Shape> = rng
        .deal(&WALLED, walled)
        .into_iter()
        .chain(rng.deal(&[Shape::FreeSquare, Shape::FreeCircle], free))
        .collect();
    let columns = (
        rng.deal(&ANGLES, n),
        rng.deal(&DENSITY_RATIOS, n),
        rng.deal(&VISCOSITY_RATIOS, n),
        rng.deal(&OHNESORGE, n),
        rng.deal(&ASPECTS, n),
        rng.deal(&R_OVER_DX, n),
        rng.deal(&WALLS, n),
        rng.deal(&BONDS, n),
    );
    let mut specs = Vec::with_capacity(n);
    for (index, &shape) in shapes.iter().enumerate() {
        let mut spec = Spec {
            index,
            shape,
            angle: columns.0[index],
            density_ratio: columns.1[index],
            viscosity_ratio: columns.2[index],
            ohnesorge: columns.3[index],
            aspect: columns.4[index],
            r_over_dx: columns.5[index],
            wall: columns.6[index],
            bond: columns.7[index],
        };
        // a draw that is refused keeps its shape and takes other levels until one is kept, from
        // a stream of its own, so that no other scene's draw depends on it
        let mut redraw = stream_of(seed, index);
        for _ in 0..1000 {
            if accept(&spec) {
                break;
            }
            spec.density_ratio = DENSITY_RATIOS[redraw.below(4)];
            spec.viscosity_ratio = VISCOSITY_RATIOS[redraw.below(3)];
            spec.ohnesorge = OHNESORGE[redraw.below(OHNESORGE.len())];
            spec.r_over_dx = R_OVER_DX[redraw.below(4)];
            spec.aspect = ASPECTS[redraw.below(3)];
        }
        assert!(accept(&spec), "no acceptable draw for scene {index}: {spec:?}");
        specs.push(spec);
    }
    specs.push(heavy_drop(n));
    let settling: Vec<f64> = OHNESORGE
        .into_iter()
        .filter(|&oh| oh >= SETTLING_OHNESORGE)
        .collect();
    while specs.iter().filter(|s| s.equilibrium()).count() < equilibria {
        let index = specs.len();
        let mut draw = stream_of(seed, index);
        let spec = (0..1000)
            .map(|_| Spec {
                index,
                shape: [Shape::Rectangle, Shape::Semicircle, Shape::OffCentre][draw.below(3)],
                angle: ANGLES[draw.below(ANGLES.len())],
                density_ratio: DENSITY_RATIOS[draw.below(4)],
                viscosity_ratio: VISCOSITY_RATIOS[draw.below(3)],
                ohnesorge: settling[draw.below(settling.len())],
                aspect: ASPECTS[draw.below(3)],
                r_over_dx: R_OVER_DX[draw.below(4)],
                wall: WALLS[draw.below(3)],
                bond: 0.0,
            })
            .find(|spec| accept(spec))
            .unwrap_or_else(|| panic!("no acceptable equilibrium draw for scene {index}"));
        specs.push(spec);
    }
    specs
}

/// The stream of scene `index`'s own draws, so that no other scene's draw depends on them.
fn stream_of(seed: u64, index: usize) -> Seeded {
    Seeded::new(seed ^ (index as u64 + 1).wrapping_mul(0xD1B5_4A32_D192_ED03))
}
