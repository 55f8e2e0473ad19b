//! What the method can resolve, checked on the painted lattice before a run starts.
//!
//! With surface tension the curvature is a second derivative of the colour taken over a
//! horizon of about 3 dx on each side of the interface, so a body of one fluid (a connected
//! set of its lattice points) needs at least [`MIN_POINTS_ACROSS`] points across; below that
//! the two sides of the drop share one family and the curvature, the CSF force and the run
//! fail within a few hundred steps. A body's points across are the smaller of its longest run
//! of points along a row and along a column (a disc of diameter D: D; a half disc of radius R
//! on a wall: R; a film: its thickness). Connected means sharing a lattice edge, across the
//! period in a periodic direction.
//!
//! With wetting the same holds for the equilibrium a body on a wetting wall goes to: the cap of
//! its area A at the prescribed angle theta, of radius r = sqrt(A / (theta - sin theta cos
//! theta)) and height r (1 - cos theta), no higher than the puddle of gravity,
//! 2 l_c sin(theta / 2) with the capillary length l_c = sqrt(gamma / (Delta rho g)).

use crate::kernels::points::MaterialPoints;
use crate::physics::gravity::Gravity;
use crate::scene::{Scene, SceneError, Shape, WallSide};

/// The fewest points across a body of one fluid that surface tension resolves.
pub const MIN_POINTS_ACROSS: usize = 6;
/// The fewest points high a wetting body may settle at: the 30° cap of
/// `cases/triple_line_30.toml` (5.6 points) holds its figures, the 30° caps of 4.1 points of
/// the robustness matrix (scenes 13 and 19) exceed its 3 % density deviation.
pub const MIN_EQUILIBRIUM_POINTS: f64 = 5.0;

/// One connected body of one fluid on the painted lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub phase: u8,
    /// A lattice index (i, j) of one of its points.
    pub seed: [usize; 2],
    /// min(longest row run, longest column run).
    pub points_across: usize,
}

/// The bodies of the fluid lattice of `counts` points per direction, `phase` in row-major
/// order (y outer), as `MaterialPoints` stores its fluid points.
pub fn bodies(phase: &[u8], counts: [usize; 2], periodic: [bool; 2]) -> Vec<Body> {
    labelled(phase, counts, periodic).1
}

/// Each lattice point's body index, and the bodies.
fn labelled(phase: &[u8], counts: [usize; 2], periodic: [bool; 2]) -> (Vec<usize>, Vec<Body>) {
    let [nx, ny] = counts;
    let mut label = vec![usize::MAX; nx * ny];
    let mut bodies = Vec::new();
    let mut stack = Vec::new();
    let step = |k: usize, axis: usize, forward: bool| -> Option<usize> {
        let (i, j) = (k % nx, k / nx);
        let (c, n) = if axis == 0 { (i, nx) } else { (j, ny) };
        let c = match (forward, c) {
            (true, c) if c + 1 < n => c + 1,
            (true, _) if periodic[axis] => 0,
            (false, 0) if periodic[axis] => n - 1,
            (false, 0) | (true, _) => return None,
            (false, c) => c - 1,
        };
        Some(if axis == 0 { j * nx + c } else { c * nx + i })
    };
    for start in 0..nx * ny {
        if label[start] != usize::MAX {
            continue;
        }
        let id = bodies.len();
        label[start] = id;
        stack.push(start);
        while let Some(k) = stack.pop() {
            for (axis, forward) in [(0, true), (0, false), (1, true), (1, false)] {
                if let Some(m) = step(k, axis, forward) {
                    if label[m] == usize::MAX && phase[m] == phase[start] {
                        label[m] = id;
                        stack.push(m);
                    }
                }
            }
        }
        bodies.push(Body {
            phase: phase[start],
            seed: [start % nx, start / nx],
            points_across: 0,
        });
    }
    let longest_run = |lines: usize, length: usize, at: &dyn Fn(usize, usize) -> usize| {
        let mut longest = vec![0usize; bodies.len()];
        for line in 0..lines {
            let mut run = 0;
            for c in 0..length {
                let id = label[at(line, c)];
                let continues = c > 0 && label[at(line, c - 1)] == id;
                run = if continues { run + 1 } else { 1 };
                longest[id] = longest[id].max(run);
            }
        }
        longest
    };
    let rows = longest_run(ny, nx, &|j, i| j * nx + i);
    let columns = longest_run(nx, ny, &|i, j| j * nx + i);
    for (id, body) in bodies.iter_mut().enumerate() {
        body.points_across = rows[id].min(columns[id]);
    }
    (label, bodies)
}

/// Refuse a scene with surface tension that paints a body under [`MIN_POINTS_ACROSS`] points
/// across, naming the region that paints it and the spacing that would resolve it.
pub fn require_resolved_bodies(scene: &Scene, points: &MaterialPoints) -> Result<(), SceneError> {
    if crate::physics::surface_tension::SurfaceTension::of(&scene).is_none() {
        return Ok(());
    }
    let dx = scene.domain.spacing;
    let phase = &points.phase[..points.n_fluid];
    let thinnest = bodies(phase, scene.lattice_counts(), scene.domain.periodic)
        .into_iter()
        .min_by_key(|b| b.points_across);
    let Some(body) = thinnest.filter(|b| b.points_across < MIN_POINTS_ACROSS) else {
        return Ok(());
    };
    let [i, j] = body.seed;
    let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
    let painter = scene.regions.iter().rposition(|r| r.shape.contains(x));
    let what = match painter {
        Some(k) => format!(
            "regions[{k}] ({}, {})",
            scene.fluids[body.phase as usize].name,
            describe(&scene.regions[k].shape)
        ),
        None => format!("the background fluid {}", scene.fluids[body.phase as usize].name),
    };
    let across = body.points_across as f64 * dx;
    Err(SceneError::new(
        &scene.source,
        "domain.spacing",
        format!(
            "{what} paints a body {} points across at dx = {dx:e} m (near x = [{:.4e}, {:.4e}] m); \
             surface tension resolves a body from {MIN_POINTS_ACROSS} points across: set \
             domain.spacing <= {:.3e} m or enlarge the body",
            body.points_across,
            x[0],
            x[1],
            across / MIN_POINTS_ACROSS as f64
        ),
    ))
}

fn describe(shape: &Shape) -> String {
    match shape {
        Shape::Rectangle { min, max } => format!("rectangle {min:?} to {max:?}"),
        Shape::Circle { center, radius } => format!("circle at {center:?} of radius {radius}"),
    }
}

/// The equilibrium height (m) of a body of area `area` on a wall at contact angle `theta_deg`:
/// the circular cap, or the gravity puddle when that is lower (`capillary_length` None without
/// gravity).
pub fn equilibrium_height(area: f64, theta_deg: f64, capillary_length: Option<f64>) -> f64 {
    let theta = theta_deg.to_radians();
    let radius = (area / (theta - theta.sin() * theta.cos())).sqrt();
    let cap = radius * (1.0 - theta.cos());
    capillary_length.map_or(cap, |l| cap.min(2.0 * l * (0.5 * theta).sin()))
}

/// Refuse a wetting scene whose wetting fluid, on a wetting wall, would settle under
/// [`MIN_EQUILIBRIUM_POINTS`] points high.
pub fn require_resolved_equilibrium(scene: &Scene, points: &MaterialPoints) -> Result<(), SceneError> {
    let (Some(wetting), Some(st)) = (
        crate::physics::wetting::Wetting::of(&scene),
        crate::physics::surface_tension::SurfaceTension::of(&scene),
    ) else {
        return Ok(());
    };
    let dx = scene.domain.spacing;
    let [nx, ny] = scene.lattice_counts();
    let phase = &points.phase[..points.n_fluid];
    let liquid = wetting.fluid as u8;
    let gravity = Gravity::of(scene).map_or(0.0, |g| g.acceleration[0].hypot(g.acceleration[1]));
    let contrast = scene
        .fluids
        .iter()
        .map(|f| (f.density - scene.fluids[wetting.fluid].density).abs())
        .fold(0.0, f64::max);
    let capillary_length =
        (gravity > 0.0 && contrast > 0.0).then(|| (st.coefficient / (contrast * gravity)).sqrt());
    let on_wall = |i: usize, j: usize| {
        wetting.walls.iter().any(|side| match side {
            WallSide::Bottom => j == 0,
            WallSide::Top => j + 1 == ny,
            WallSide::Left => i == 0,
            WallSide::Right => i + 1 == nx,
        })
    };
    let (label, bodies) = labelled(phase, [nx, ny], scene.domain.periodic);
    for (id, body) in bodies.iter().enumerate().filter(|(_, b)| b.phase == liquid) {
        let cells: Vec<usize> = (0..nx * ny).filter(|&k| label[k] == id).collect();
        if !cells.iter().any(|&k| on_wall(k % nx, k / nx)) {
            continue;
        }
        let area = cells.len() as f64 * dx * dx;
        let height = equilibrium_height(area, wetting.contact_angle, capillary_length);
        if height < MIN_EQUILIBRIUM_POINTS * dx {
            let [i, j] = body.seed;
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let painter = scene.regions.iter().rposition(|r| r.shape.contains(x));
            let what =
                painter.map_or_else(|| "the background fluid".to_string(), |k| format!("regions[{k}]"));
            return Err(SceneError::new(
                &scene.source,
                "domain.spacing",
                format!(
                    "{what} ({}) settles at the contact angle {}° {} points high ({height:.3e} m{}); \
                     a wetting body resolves its equilibrium from {MIN_EQUILIBRIUM_POINTS} points \
                     high: set domain.spacing <= {:.3e} m",
                    scene.fluids[wetting.fluid].name,
                    wetting.contact_angle,
                    (height / dx * 10.0).round() / 10.0,
                    if capillary_length.is_some_and(|l| height
                        < equilibrium_height(area, wetting.contact_angle, None)
                        && l > 0.0)
                    {
                        ", flattened by gravity"
                    } else {
                        ""
                    },
                    height / MIN_EQUILIBRIUM_POINTS
                ),
            ));
        }
    }
    Ok(())
}
