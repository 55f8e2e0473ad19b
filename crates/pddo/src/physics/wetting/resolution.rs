//! What wetting can resolve, checked on the painted lattice before a run starts.
//!
//! A body on a wetting wall goes to the cap of its area A at the prescribed angle theta, of
//! radius r = sqrt(A / (theta - sin theta cos theta)) and height r (1 - cos theta), no higher
//! than the puddle of gravity, 2 l_c sin(theta / 2) with the capillary length
//! l_c = sqrt(gamma / (Delta rho g)). That cap needs [`MIN_EQUILIBRIUM_POINTS`] points high.

use crate::analysis::bodies::{labelled, painted_at};
use crate::kernels::points::MaterialPoints;
use crate::physics::gravity::Gravity;
use crate::scene::{Scene, SceneError, WallSide};

/// The fewest points high a wetting body may settle at: the 30° cap of
/// `cases/triple_line_30.toml` (5.6 points) holds its figures, the 30° caps of 4.1 points of
/// the robustness matrix (scenes 13 and 19) exceed its 3 % density deviation.
pub const MIN_EQUILIBRIUM_POINTS: f64 = 5.0;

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
        super::Wetting::of(scene),
        crate::physics::surface_tension::SurfaceTension::of(scene),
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
            let (_, painter) = painted_at(scene, body.seed);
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
