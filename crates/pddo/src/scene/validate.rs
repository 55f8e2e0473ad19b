//! Validation of a raw scene and its resolution into the `Scene` the physics reads.
//!
//! Sections are checked in file order (name, domain, walls, fluids, regions, initial, effects,
//! numerics, run), so the first error reported is the first problem in the file; the effects'
//! sections are resolved by their owners (`section`), in the catalogue's order.

use std::path::Path;

use toml::Table;

use super::derive::density_ratio;
use super::derive::Record;
use super::error::SceneError;
use super::load::SectionKind;
use super::raw::*;
use super::resolving::Resolving;
use super::section::{Facts, Sections};
use super::settings::{initial, numerics, run};
use super::types::*;
use super::value_checks::{fluid_ref, num, pair, quoted, Ctx};

/// Relative tolerance for `size / spacing` to count as a whole number.
const WHOLE_TOLERANCE: f64 = 1e-6;

/// Longest scene name in bytes: the stem of every output file.
const MAX_NAME_BYTES: usize = 200;

/// Most lattice spacings per direction: beyond this a scene is surely a typo.
const MAX_SPACINGS: f64 = 1e7;

/// Resolves the scene, its `[effects]` sections by the kinds they were taken out with, in order.
pub fn resolve(raw: RawScene, file: &Path, sections: Vec<(SectionKind, Table)>) -> Result<Scene, SceneError> {
    let ctx = Ctx { file };
    let name = scene_name(&ctx, raw.name)?;
    let domain = domain(&ctx, &raw.domain)?;
    let walls = walls(&ctx, &raw.walls, &domain)?;
    let fluids = fluids(&ctx, &raw.fluids)?;
    let regions = regions(&ctx, &raw.regions, &fluids, &domain)?;
    let initial = initial(&ctx, &raw.initial, &domain)?;
    // The catalogue's sections were taken out: an `[effects]` key left was refused as unknown.
    let RawEffects {} = raw.effects;
    let mut record = Record::default();
    let mut resolved = Sections::default();
    for (kind, table) in sections {
        let input = Resolving {
            source: file,
            domain: &domain,
            walls: &walls,
            fluids: &fluids,
            initial: &initial,
            sections: &resolved,
        };
        let value = (kind.resolve)(&table, &input, &mut record)?;
        resolved.push(kind.name, value);
    }
    let corners = regions.iter().any(|r| has_inner_corner(r, &domain));
    let facts = Facts::new(density_ratio(&fluids), fluids.len(), corners, &resolved);
    let numerics = numerics(&ctx, &raw.numerics, &facts, &mut record)?;
    let run = run(&ctx, &raw.run)?;
    let effects = Effects { sections: resolved };
    Ok(Scene {
        source: file.to_path_buf(),
        name,
        description: raw.description,
        domain,
        walls,
        fluids,
        regions,
        initial,
        effects,
        numerics,
        derived: record.0,
        run,
    })
}

fn scene_name(ctx: &Ctx, name: String) -> Result<String, SceneError> {
    if name.trim().is_empty() {
        return Err(ctx.err("name", "must not be empty (it is the stem of the output files)"));
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(ctx.err(
            "name",
            format!(
                "is {} bytes long, more than {MAX_NAME_BYTES}: the output files NAME.h5, \
                 .NAME.h5.partial and their temporary names must fit the 255-byte file names of \
                 the file system",
                name.len()
            ),
        ));
    }
    if let Some(c) = name.chars().find(|c| c.is_control()) {
        return Err(ctx.err(
            "name",
            format!(
                "holds the control character {:?}; a file stem takes printable characters only",
                c
            ),
        ));
    }
    if name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(ctx.err(
            "name",
            format!(
                "must be a plain file stem without path separators, got {}",
                quoted(&name)
            ),
        ));
    }
    Ok(name)
}

fn domain(ctx: &Ctx, raw: &RawDomain) -> Result<Domain, SceneError> {
    let size = [
        ctx.positive("domain.size[0]", raw.size[0])?,
        ctx.positive("domain.size[1]", raw.size[1])?,
    ];
    let spacing = ctx.positive("domain.spacing", raw.spacing)?;
    for (axis, &length) in size.iter().enumerate() {
        let key = format!("domain.size[{axis}]");
        let n = length / spacing;
        if n > MAX_SPACINGS {
            return Err(ctx.err(
                key,
                format!(
                    "must span at most {MAX_SPACINGS:e} lattice spacings, got {} / {} = {n:e}",
                    num(length),
                    num(spacing)
                ),
            ));
        }
        if (n - n.round()).abs() > WHOLE_TOLERANCE * n {
            return Err(ctx.err(
                key,
                format!(
                    "must be a whole multiple of domain.spacing = {}, got {} = {n:.6} spacings",
                    num(spacing),
                    num(length)
                ),
            ));
        }
        if n.round() < 2.0 {
            return Err(ctx.err(
                key,
                format!(
                    "must span at least 2 lattice spacings, got {} spacing(s)",
                    n.round()
                ),
            ));
        }
    }
    let horizon = raw.horizon.unwrap_or(3.0);
    ctx.finite("domain.horizon", horizon)?;
    if horizon < 1.0 {
        return Err(ctx.err(
            "domain.horizon",
            format!("must be >= 1 (it is delta/dx), got {}", num(horizon)),
        ));
    }
    let periodic = periodic(ctx, raw, size, spacing, horizon)?;
    let wall_layers = raw.wall_layers.unwrap_or(3);
    let needed = (horizon * (1.0 + 1e-9)).floor();
    // Without any wall (periodic in x and y) there are no layers to check.
    if periodic != [true, true] && (wall_layers as f64) < needed {
        let given = if raw.wall_layers.is_some() {
            "got"
        } else {
            "got the default"
        };
        return Err(ctx.err(
            "domain.wall_layers",
            format!(
                "must be at least {needed} for domain.horizon = {}, otherwise the families of points \
                 near the walls would be truncated; {given} {wall_layers}",
                num(horizon)
            ),
        ));
    }
    Ok(Domain {
        size,
        spacing,
        horizon,
        wall_layers,
        periodic,
    })
}

/// The periodic directions. A period must exceed twice the wall family radius delta + dx
/// (`kernels::walls::wall_family_radius`), so that no point meets two images of another.
fn periodic(
    ctx: &Ctx,
    raw: &RawDomain,
    size: [f64; 2],
    spacing: f64,
    horizon: f64,
) -> Result<[bool; 2], SceneError> {
    let mut periodic = [false; 2];
    for (i, name) in raw.periodic.iter().flatten().enumerate() {
        let key = format!("domain.periodic[{i}]");
        let axis = match name.as_str() {
            "x" => 0,
            "y" => 1,
            _ => {
                return Err(ctx.err(
                    key,
                    format!("unknown direction {}; expected \"x\" or \"y\"", quoted(name)),
                ))
            }
        };
        if periodic[axis] {
            return Err(ctx.err(key, format!("duplicate direction {}", quoted(name))));
        }
        let spacings = (size[axis] / spacing).round();
        let needed = 2.0 * (horizon + 1.0);
        if spacings <= needed * (1.0 + 1e-9) {
            return Err(ctx.err(
                key,
                format!(
                    "the box must span more than 2 (domain.horizon + 1) = {} lattice spacings in a \
                     periodic direction, so that no point meets two images of another; domain.size[{axis}] \
                     spans {spacings}",
                    num(needed)
                ),
            ));
        }
        periodic[axis] = true;
    }
    Ok(periodic)
}

fn walls(ctx: &Ctx, raw: &RawWalls, domain: &Domain) -> Result<Walls, SceneError> {
    let given = [
        (WallSide::Bottom, &raw.bottom),
        (WallSide::Top, &raw.top),
        (WallSide::Left, &raw.left),
        (WallSide::Right, &raw.right),
    ];
    for (side, wall) in given {
        if wall.is_some() && !domain.has_wall(side) {
            let direction = ["x", "y"][side.axis()];
            return Err(ctx.err(
                format!("walls.{}", side.name()),
                format!(
                    "must not be given: the domain is periodic in {direction} (domain.periodic), \
                     so there is no {} wall",
                    side.name()
                ),
            ));
        }
    }
    let default = RawWall::default();
    Ok(Walls {
        bottom: wall(ctx, "bottom", raw.bottom.as_ref().unwrap_or(&default))?,
        top: wall(ctx, "top", raw.top.as_ref().unwrap_or(&default))?,
        left: wall(ctx, "left", raw.left.as_ref().unwrap_or(&default))?,
        right: wall(ctx, "right", raw.right.as_ref().unwrap_or(&default))?,
    })
}

fn wall(ctx: &Ctx, side: &str, raw: &RawWall) -> Result<Wall, SceneError> {
    let key = format!("walls.{side}.velocity");
    let velocity = match &raw.velocity {
        None => WallVelocity::NoSlip,
        Some(RawWallVelocity::Named(s)) if s == "no-slip" => WallVelocity::NoSlip,
        Some(RawWallVelocity::Named(s)) if s == "free-slip" => WallVelocity::FreeSlip,
        Some(RawWallVelocity::Named(s)) => {
            return Err(ctx.err(
                key,
                format!(
                    "unknown wall velocity {}; expected \"no-slip\", \"free-slip\", [u, v] or {{ slip_length = L }}",
                    quoted(s)
                ),
            ))
        }
        Some(RawWallVelocity::Moving(v)) => WallVelocity::Moving(ctx.finite2(&key, *v)?),
        Some(RawWallVelocity::Slip(s)) => {
            WallVelocity::NavierSlip(ctx.positive(&format!("{key}.slip_length"), s.slip_length)?)
        }
    };
    let key = format!("walls.{side}.temperature");
    let temperature = match &raw.temperature {
        None => WallTemperature::Insulated,
        Some(RawWallTemperature::Named(s)) if s == "insulated" => WallTemperature::Insulated,
        Some(RawWallTemperature::Named(s)) => {
            return Err(ctx.err(
                key,
                format!(
                    "unknown wall temperature {}; expected a number (K) or \"insulated\"",
                    quoted(s)
                ),
            ))
        }
        Some(RawWallTemperature::Dirichlet(t)) => WallTemperature::Dirichlet(ctx.temperature(&key, *t)?),
    };
    Ok(Wall {
        velocity,
        temperature,
    })
}

fn fluids(ctx: &Ctx, raw: &[RawFluid]) -> Result<Vec<Fluid>, SceneError> {
    if raw.is_empty() {
        return Err(ctx.err(
            "fluids",
            "at least one fluid is required (the first fills the box)",
        ));
    }
    let mut fluids: Vec<Fluid> = Vec::with_capacity(raw.len());
    for (i, f) in raw.iter().enumerate() {
        let key = |field: &str| format!("fluids[{i}].{field}");
        if f.name.trim().is_empty() {
            return Err(ctx.err(key("name"), "must not be empty"));
        }
        if let Some(j) = fluids.iter().position(|g| g.name == f.name) {
            return Err(ctx.err(
                key("name"),
                format!(
                    "duplicate fluid name {} (already used by fluids[{j}])",
                    quoted(&f.name)
                ),
            ));
        }
        let density = ctx.positive(&key("density"), f.density)?;
        let viscosity = f
            .viscosity
            .map(|mu| ctx.non_negative(&key("viscosity"), mu))
            .transpose()?;
        let optional_positive =
            |field: &str, x: Option<f64>| x.map(|x| ctx.positive(&key(field), x)).transpose();
        let sound_speed = optional_positive("sound_speed", f.sound_speed)?;
        let conductivity = optional_positive("conductivity", f.conductivity)?;
        let heat_capacity = optional_positive("heat_capacity", f.heat_capacity)?;
        fluids.push(Fluid {
            name: f.name.clone(),
            density,
            viscosity,
            sound_speed,
            conductivity,
            heat_capacity,
        });
    }
    Ok(fluids)
}

fn regions(
    ctx: &Ctx,
    raw: &[RawRegion],
    fluids: &[Fluid],
    domain: &Domain,
) -> Result<Vec<Region>, SceneError> {
    let mut regions = Vec::with_capacity(raw.len());
    for (i, r) in raw.iter().enumerate() {
        let fluid = fluid_ref(ctx, &format!("regions[{i}].fluid"), &r.fluid, fluids)?;
        let (key, shape) = match (&r.rectangle, &r.circle) {
            (Some(rect), None) => {
                let key = format!("regions[{i}].rectangle");
                let min = ctx.finite2(&format!("{key}.min"), rect.min)?;
                let max = ctx.finite2(&format!("{key}.max"), rect.max)?;
                if !(min[0] < max[0] && min[1] < max[1]) {
                    return Err(ctx.err(
                        format!("{key}.max"),
                        format!(
                            "must exceed min in both directions, got min = {}, max = {}",
                            pair(min),
                            pair(max)
                        ),
                    ));
                }
                (key, Shape::Rectangle { min, max })
            }
            (None, Some(circle)) => {
                let key = format!("regions[{i}].circle");
                let center = ctx.finite2(&format!("{key}.center"), circle.center)?;
                let radius = ctx.positive(&format!("{key}.radius"), circle.radius)?;
                (key, Shape::Circle { center, radius })
            }
            (rect, _) => {
                let got = if rect.is_some() { "both" } else { "neither" };
                return Err(ctx.err(
                    format!("regions[{i}]"),
                    format!("needs exactly one of `rectangle` or `circle`, got {got}"),
                ));
            }
        };
        if !paints_a_point(&shape, domain) {
            let [lx, ly] = domain.size;
            let (lo, hi) = bounding_box(&shape);
            let reason = if hi[0] < 0.0 || hi[1] < 0.0 || lo[0] > lx || lo[1] > ly {
                format!("it lies outside the box [0, {}] x [0, {}]", num(lx), num(ly))
            } else {
                "it contains no lattice point (cell centres ((i+0.5)dx, (j+0.5)dx))".to_string()
            };
            return Err(ctx.err(key, format!("paints no point: {reason}")));
        }
        regions.push(Region { fluid, shape });
    }
    Ok(regions)
}

/// Whether a region paints another fluid than the first as a rectangle with a corner strictly
/// inside the box (an interface corner, not one on a wall or a period's edge).
fn has_inner_corner(region: &Region, domain: &Domain) -> bool {
    let Shape::Rectangle { min, max } = region.shape else {
        return false;
    };
    let [lx, ly] = domain.size;
    let inside = |x: f64, y: f64| x > 0.0 && x < lx && y > 0.0 && y < ly;
    region.fluid != 0
        && [
            [min[0], min[1]],
            [max[0], min[1]],
            [min[0], max[1]],
            [max[0], max[1]],
        ]
        .iter()
        .any(|c| inside(c[0], c[1]))
}

fn bounding_box(shape: &Shape) -> ([f64; 2], [f64; 2]) {
    match *shape {
        Shape::Rectangle { min, max } => (min, max),
        Shape::Circle { center, radius } => (
            [center[0] - radius, center[1] - radius],
            [center[0] + radius, center[1] + radius],
        ),
    }
}

/// Whether some lattice point ((i+0.5)dx, (j+0.5)dx), i < nx, j < ny, lies inside `shape`.
fn paints_a_point(shape: &Shape, domain: &Domain) -> bool {
    let dx = domain.spacing;
    let [nx, ny] = lattice_counts(domain);
    let centre = |i: usize| (i as f64 + 0.5) * dx;
    // The lattice indices next to coordinate `x`, clamped into 0..n (n >= 2).
    let around = |x: f64, n: usize| {
        let k = (x / dx - 0.5).round().clamp(0.0, (n - 1) as f64) as usize;
        k.saturating_sub(1)..(k + 2).min(n)
    };
    match *shape {
        Shape::Rectangle { min, max } => {
            // The first centre at or above `lo` is among those next to `lo`.
            let axis_hit =
                |lo: f64, hi: f64, n: usize| around(lo, n).any(|i| lo <= centre(i) && centre(i) <= hi);
            axis_hit(min[0], max[0], nx) && axis_hit(min[1], max[1], ny)
        }
        Shape::Circle { center, radius } => {
            // In each column, the centre nearest to the circle's centre is among those next to it.
            let columns = around(center[0] - radius, nx).start..around(center[0] + radius, nx).end;
            columns
                .into_iter()
                .any(|i| around(center[1], ny).any(|j| shape.contains([centre(i), centre(j)])))
        }
    }
}

/// Fluid points per direction: round(L / dx).
pub fn lattice_counts(domain: &Domain) -> [usize; 2] {
    [
        (domain.size[0] / domain.spacing).round() as usize,
        (domain.size[1] / domain.spacing).round() as usize,
    ]
}
