//! Flow diagnostics for `summary.json` (series and final).
//!
//! * `kinetic_energy` = sum 1/2 m |v|^2 (J per m of depth), `max_speed`,
//!   `max_density_deviation` = max |rho/rho0 - 1|, `mass_error` = |sum m - M0| / M0 (the points
//!   carry constant masses, so this checks that none is lost), `volume_error` = sum V / (Lx Ly) - 1
//!   (the weak compressibility), `points_outside` (fluid points beyond a wall surface).
//! * For every fluid but the first, under `fluids.NAME`: `area` = sum V, `radius` = sqrt(area/pi),
//!   `centroid` and `velocity` (mass-weighted), `pressure` = mean over its bulk points (no member of
//!   another phase or a wall within the horizon), `roundness` = RMS / mean of the distances from
//!   the centroid of its interface points (those with a member of another phase closer than
//!   1.5 dx); and `pressure_jump.NAME` = its bulk pressure minus that of the first fluid.
//! * For a migrating drop (see `physics/marangoni/mod.rs`): `U_star` = its velocity along the imposed
//!   gradient over U_r, and `t_star` = t / t_r.
//! * With wetting, for the wetting fluid: `contact_angle_deg.NAME`, `cap_height.NAME`,
//!   `base_width.NAME` from a circle fitted to its interface (see `analysis/contact_angle.rs`).

use crate::analysis::contact_angle;
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::physics::flow::{DENSITY, PRESSURE, VELOCITY};
use crate::physics::marangoni::MigrationScale;
use crate::physics::wetting::TRANSITION_SPACINGS;
use crate::physics::Fields;
use crate::scene::Scene;
use crate::Vec2;
use rayon::prelude::*;
use serde_json::{json, Value};

/// Sums over the points of one phase.
#[derive(Debug, Clone, Copy, Default)]
struct PhaseSums {
    mass: f64,
    volume: f64,
    first_moment: Vec2,
    momentum: Vec2,
    bulk_pressure: f64,
    bulk_points: usize,
}

pub fn flow(
    scene: &Scene,
    points: &MaterialPoints,
    neighbours: &NeighbourList,
    fields: &Fields,
    initial_mass: f64,
    migration: Option<(&MigrationScale, f64)>,
) -> Vec<(String, Value)> {
    let n = points.n_fluid;
    let (Some(velocity), Some(density), Some(pressure)) =
        (fields.get(VELOCITY), fields.get(DENSITY), fields.get(PRESSURE))
    else {
        return Vec::new();
    };
    let phase = &points.phase;
    let rest = |i: usize| scene.fluids[phase[i] as usize].density;
    let kinetic: f64 = (0..n)
        .into_par_iter()
        .map(|i| 0.5 * points.mass[i] * velocity[i].norm_squared())
        .sum();
    let max_speed = velocity[..n]
        .par_iter()
        .map(|v| v.norm())
        .reduce(|| 0.0, f64::max);
    let deviation = (0..n)
        .into_par_iter()
        .map(|i| (density[i] / rest(i) - 1.0).abs())
        .reduce(|| 0.0, f64::max);
    let mass: f64 = points.mass[..n].iter().sum();
    let volume: f64 = points.volume[..n].iter().sum();
    let [lx, ly] = points.size;
    let outside = points.position[..n]
        .iter()
        .filter(|x| x.x < 0.0 || x.x > lx || x.y < 0.0 || x.y > ly)
        .count();
    let mut out = vec![
        ("kinetic_energy".to_string(), json!(kinetic)),
        ("max_speed".to_string(), json!(max_speed)),
        ("max_density_deviation".to_string(), json!(deviation)),
        (
            "mass_error".to_string(),
            json!((mass - initial_mass).abs() / initial_mass),
        ),
        ("volume_error".to_string(), json!(volume / (lx * ly) - 1.0)),
        ("points_outside".to_string(), json!(outside)),
    ];
    if scene.fluids.len() < 2 {
        return out;
    }
    let mut sums = vec![PhaseSums::default(); scene.fluids.len()];
    for i in 0..n {
        let s = &mut sums[phase[i] as usize];
        let m = points.mass[i];
        s.mass += m;
        s.volume += points.volume[i];
        s.first_moment += m * points.position[i];
        s.momentum += m * velocity[i];
        if neighbours
            .of(i)
            .iter()
            .all(|&j| (j as usize) < n && phase[j as usize] == phase[i])
        {
            s.bulk_pressure += pressure[i];
            s.bulk_points += 1;
        }
    }
    let bulk = |s: &PhaseSums| {
        if s.bulk_points > 0 {
            s.bulk_pressure / s.bulk_points as f64
        } else {
            f64::NAN
        }
    };
    let outer = bulk(&sums[0]);
    for (k, fluid) in scene.fluids.iter().enumerate().skip(1) {
        let s = &sums[k];
        if s.mass == 0.0 {
            continue;
        }
        let centroid = s.first_moment / s.mass;
        let key = |what: &str| format!("fluids.{}.{what}", fluid.name);
        out.push((key("area"), json!(s.volume)));
        out.push((key("radius"), json!((s.volume / std::f64::consts::PI).sqrt())));
        out.push((key("centroid"), json!([centroid.x, centroid.y])));
        let u = s.momentum / s.mass;
        out.push((key("velocity"), json!([u.x, u.y])));
        if let Some((scale, time)) = migration.filter(|(s, _)| s.drop as usize == k) {
            let (u_star, t_star) = scale.scaled(u, time);
            out.push(("U_star".into(), json!(u_star)));
            out.push(("t_star".into(), json!(t_star)));
        }
        out.push((key("pressure"), json!(bulk(s))));
        out.push((
            key("roundness"),
            json!(roundness(points, neighbours, k as u8, centroid)),
        ));
        out.push((format!("pressure_jump.{}", fluid.name), json!(bulk(s) - outer)));
    }
    if let Some(wetting) = crate::physics::wetting::Wetting::of(&scene) {
        let clearance = TRANSITION_SPACINGS * points.spacing;
        let contact =
            contact_angle::measure(points, neighbours, wetting.fluid as u8, &wetting.walls, clearance);
        let name = &scene.fluids[wetting.fluid].name;
        let value = |f: fn(&contact_angle::Contact) -> f64| json!(contact.as_ref().map_or(f64::NAN, f));
        out.push((format!("contact_angle_deg.{name}"), value(|c| c.angle_deg)));
        out.push((format!("cap_height.{name}"), value(|c| c.cap_height)));
        out.push((format!("base_width.{name}"), value(|c| c.base_width)));
    }
    out
}

/// RMS / mean of the centroid distances of the phase's outermost points.
fn roundness(points: &MaterialPoints, neighbours: &NeighbourList, phase: u8, centroid: Vec2) -> f64 {
    let n = points.n_fluid;
    let reach = 1.5 * points.spacing;
    let radii: Vec<f64> = (0..n)
        .filter(|&i| points.phase[i] == phase)
        .filter(|&i| {
            neighbours.of(i).iter().any(|&j| {
                let j = j as usize;
                j < n
                    && points.phase[j] != phase
                    && points
                        .periodicity
                        .bond(points.position[i], points.position[j])
                        .norm()
                        < reach
            })
        })
        .map(|i| (points.position[i] - centroid).norm())
        .collect();
    if radii.is_empty() {
        return f64::NAN;
    }
    let mean = radii.iter().sum::<f64>() / radii.len() as f64;
    let rms = (radii.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / radii.len() as f64).sqrt();
    rms / mean
}
