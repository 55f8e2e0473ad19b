//! `pddo bench`: point-steps per second of the heat step, split into neighbour search, PDDO
//! build and the conduction term, at several point counts and thread counts; with `--scene`,
//! of any scene at several spacings, split by part (search, build, heat, surface tension,
//! Marangoni, the rest), and with `--ablate` the same with each effect switched off.
//!
//! The scene is the §6.4 conduction square (Dirichlet top and bottom, insulated sides) resized
//! to the requested number of fluid points. Every figure is the median of `repeats` runs; the
//! heat step is timed over 20 steps per repeat. A scene row is the run of median total time
//! of `repeats`, the thread counts alternating within each repeat.

use pddo::kernels::operators::OperatorRequest;
use pddo::physics::buoyancy::{self, Buoyancy};
use pddo::physics::effect::{Stage, CORE};
use pddo::physics::marangoni::{self, Marangoni};
use pddo::physics::surface_tension::{self, SurfaceTension};
use pddo::physics::{flow, heat, wetting};
use pddo::scene::{Scene, SceneError};
use pddo::solver::Simulation;
use std::fmt::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

const STEPS_PER_REPEAT: usize = 20;

/// One measured row.
#[derive(Debug, Clone)]
struct Row {
    points: usize,
    threads: usize,
    search: f64,
    build: f64,
    step: f64,
}

fn heat_scene(points: usize) -> Result<Scene, SceneError> {
    let n = (points as f64).sqrt().round().max(4.0) as usize;
    let dx = 5.76e-3 / 64.0;
    let size = n as f64 * dx;
    let text = format!(
        r#"
name = "bench_heat"
[domain]
size = [{size:e}, {size:e}]
spacing = {dx:e}
[walls.bottom]
temperature = 289.424
[walls.top]
temperature = 290.576
[[fluids]]
name = "fluid"
density = 250.0
conductivity = 1.2e-6
heat_capacity = 0.5e-4
[initial]
temperature = 289.424
[effects.heat]
[run]
end_time = 0.0
outputs = []
"#
    );
    Scene::from_toml_str(&text, Path::new("<bench>"), &[])
}

/// The median of `v` (the upper one of an even count).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

fn measure(points: usize, repeats: usize) -> Result<(usize, f64, f64, f64), SceneError> {
    let mut sim = Simulation::new(heat_scene(points)?)?;
    // time the full cell-list search, not the filtering of the Verlet candidates
    sim.neighbour_skin = 0.0;
    let dt = sim.plan.time_step;
    let (mut search, mut build, mut step) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        sim.search_neighbours();
        search.push(secs(t.elapsed()));
        let t = Instant::now();
        sim.build_operators();
        build.push(secs(t.elapsed()));
        let t = Instant::now();
        for _ in 0..STEPS_PER_REPEAT {
            sim.step(dt).expect("the bench scene is stable at its dt limit");
        }
        step.push(secs(t.elapsed()) / STEPS_PER_REPEAT as f64);
    }
    Ok((sim.points.n_fluid, median(search), median(build), median(step)))
}

/// Run the benchmark and format the table.
pub fn heat(
    points: &[usize],
    repeats: usize,
    threads: &[usize],
) -> Result<String, Box<dyn std::error::Error>> {
    let mut rows = Vec::new();
    for &n in points {
        for &t in threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
            let (fluid, search, build, step) = pool.install(|| measure(n, repeats))?;
            rows.push(Row {
                points: fluid,
                threads: t,
                search,
                build,
                step,
            });
        }
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "heat step, median of {repeats} (step: {STEPS_PER_REPEAT} steps per repeat)\n\
         {:>9} {:>7} {:>11} {:>11} {:>11} {:>14} {:>16} {:>8} {:>13}",
        "points",
        "threads",
        "search ms",
        "build ms",
        "step ms",
        "pt-steps/s",
        "pt-steps/s+rebld",
        "speedup",
        "speedup+rebld"
    );
    for r in &rows {
        let base = rows
            .iter()
            .find(|b| b.points == r.points && b.threads == threads[0]);
        let speedup = base.map_or(1.0, |b| b.step / r.step);
        let full = |row: &Row| row.step + row.search + row.build;
        let speedup_full = base.map_or(1.0, |b| full(b) / full(r));
        let _ = writeln!(
            s,
            "{:>9} {:>7} {:>11.3} {:>11.3} {:>11.3} {:>14.3e} {:>16.3e} {:>8.2} {:>13.2}",
            r.points,
            r.threads,
            r.search * 1e3,
            r.build * 1e3,
            r.step * 1e3,
            r.points as f64 / r.step,
            r.points as f64 / full(r),
            speedup,
            speedup_full
        );
    }
    Ok(s)
}

/// One measured row of a scene benchmark: per-step milliseconds of each part.
#[derive(Debug, Clone)]
struct SceneRow {
    variant: &'static str,
    spacing: f64,
    points: usize,
    threads: usize,
    total: f64,
    search: f64,
    build: f64,
    heat: f64,
    tension: f64,
    marangoni: f64,
    /// Heap bytes the simulation holds after the warm-up, per fluid point (None without the
    /// counting allocator).
    bytes_per_point: Option<f64>,
    /// Seconds per step of every timing slot ("stage.owner").
    slots: Vec<(String, f64)>,
    /// Fluid and fictitious bonds per fluid point.
    bonds_per_point: (f64, f64),
    /// The PDDO functions the plan builds.
    request: OperatorRequest,
}

/// A variant of the scene with some effects switched off (the cost of an effect is the time
/// the full scene takes over the time without it).
type Variant = (&'static str, fn(&mut Scene));

/// The full scene, then each interface, heat and buoyancy effect it enables switched off in
/// turn (with what depends on it: Marangoni, gamma(T) and buoyancy need heat, Marangoni and
/// wetting need surface tension).
fn ablations(scene: &Scene) -> Vec<Variant> {
    let on = |name: &str| scene.effects.enabled().contains(&name);
    let mut variants: Vec<Variant> = vec![("all", |_| {})];
    if Marangoni::of(scene).is_some() {
        variants.push(("no marangoni", |s| s.effects.sections.remove(marangoni::EFFECT)));
    }
    if Buoyancy::of(scene).is_some() {
        variants.push(("no buoyancy", |s| s.effects.sections.remove(buoyancy::EFFECT)));
    }
    if on(heat::EFFECT) && on(flow::EFFECT) {
        variants.push(("no heat", |s| {
            s.effects.sections.remove(heat::EFFECT);
            s.effects.sections.remove(marangoni::EFFECT);
            s.effects.sections.remove(buoyancy::EFFECT);
            if let Some(st) = SurfaceTension::of(&*s).cloned() {
                let constant = SurfaceTension {
                    temperature_coefficient: None,
                    reference_temperature: None,
                    ..st
                };
                s.effects
                    .sections
                    .replace(surface_tension::EFFECT, Arc::new(constant));
            }
        }));
    }
    if on(wetting::EFFECT) {
        variants.push(("no wetting", |s| s.effects.sections.remove(wetting::EFFECT)));
    }
    if on(surface_tension::EFFECT) && on(flow::EFFECT) {
        variants.push(("no surface tension", |s| {
            s.effects.sections.remove(surface_tension::EFFECT);
            s.effects.sections.remove(marangoni::EFFECT);
            s.effects.sections.remove(wetting::EFFECT);
        }));
    }
    variants
}

/// The scene at each of `spacings` (none: its own) without outputs and with the adaptive time
/// step (a fixed dt chosen for one spacing is unstable at finer ones).
fn scene_at_spacings(path: &Path, spacings: &[f64]) -> Result<Vec<Scene>, SceneError> {
    let own = [pddo::load_scene(path, &[])?.domain.spacing];
    let spacings = if spacings.is_empty() { &own[..] } else { spacings };
    spacings
        .iter()
        .map(|spacing| {
            let sets = [
                format!("domain.spacing={spacing:e}"),
                "run.outputs=[]".to_string(),
            ];
            let mut scene = pddo::load_scene(path, &sets)?;
            scene.numerics.time_step = None;
            Ok(scene)
        })
        .collect()
}

/// `pddo bench --scene FILE`: `steps` steps of the scene at each spacing and thread count
/// (after 5 warm-up steps) with the adaptive time step, timed by part: neighbour search, PDDO
/// build (with the wall stencils), heat, surface tension, Marangoni, and the rest (flow terms,
/// boundary values, shifting, smoothing, updates). With `ablate` every spacing and thread count
/// is also run with each effect switched off (see [`ablations`]).
pub fn scene(
    path: &Path,
    spacings: &[f64],
    steps: usize,
    threads: &[usize],
    ablate: bool,
    repeats: usize,
) -> Result<String, Box<dyn std::error::Error>> {
    let mut rows = Vec::new();
    for mut base in scene_at_spacings(path, spacings)? {
        if ablate {
            // every variant keeps the full scene's sound speeds: the same acoustic dt limit, and
            // the one without surface tension runs although they were estimated from it
            if let Some(model) = pddo::physics::registry::flow_model(&base)? {
                for (fluid, &c) in base.fluids.iter_mut().zip(&model.sound_speed) {
                    fluid.sound_speed = Some(c);
                }
            }
        }
        let variants = if ablate {
            ablations(&base)
        } else {
            vec![("all", (|_| {}) as fn(&mut Scene))]
        };
        for (variant, switch_off) in variants {
            let mut scene = base.clone();
            switch_off(&mut scene);
            // the thread counts alternate within each repeat, so that a change of the
            // machine's load shows in all of them alike
            let mut runs: Vec<Vec<SceneRow>> = vec![Vec::new(); threads.len()];
            for _ in 0..repeats.max(1) {
                for (k, &t) in threads.iter().enumerate() {
                    runs[k].push(measure_scene(variant, scene.clone(), steps, t)?);
                }
            }
            for mut group in runs {
                group.sort_by(|a, b| a.total.total_cmp(&b.total));
                rows.push(group.swap_remove(group.len() / 2));
            }
        }
    }
    Ok(scene_table(path, steps, threads, repeats, &rows))
}

/// `pddo bench --scene FILE --roofline`: the scene's step at each spacing and thread count (the
/// run of median total of `repeats`, `steps` steps after 5 warm-up steps) against the machine's
/// limits at that thread count, pass by pass (`roofline.rs`).
pub fn roofline(
    path: &Path,
    spacings: &[f64],
    steps: usize,
    threads: &[usize],
    repeats: usize,
) -> Result<String, Box<dyn std::error::Error>> {
    let limits = super::machine::limits(threads, repeats, 1.0)?;
    let mut s = format!(
        "{} ({steps} steps after 5 warm-up steps; the run of median total of {repeats}; machine limits best of {repeats})\n",
        path.display()
    );
    for scene in scene_at_spacings(path, spacings)? {
        let spacing = scene.domain.spacing;
        for (&t, limit) in threads.iter().zip(&limits) {
            let mut runs = (0..repeats.max(1))
                .map(|_| measure_scene("all", scene.clone(), steps, t))
                .collect::<Result<Vec<_>, _>>()?;
            runs.sort_by(|a, b| a.total.total_cmp(&b.total));
            let row = runs.swap_remove(runs.len() / 2);
            let (fluid, wall) = row.bonds_per_point;
            let measured: Vec<super::roofline::Measured> = super::roofline::passes(&scene, &row.request)
                .into_iter()
                .map(|(slot, cost)| super::roofline::Measured {
                    slot,
                    seconds: row.slots.iter().find(|(s, _)| s == slot).map_or(0.0, |p| p.1),
                    work: cost.per_point(fluid, wall),
                })
                .collect();
            let _ = writeln!(
                s,
                "\ndx = {spacing:e}: {} fluid points, {fluid:.1} fluid and {wall:.1} fictitious bonds per fluid point, {:.3} ms per step",
                row.points, row.total
            );
            s.push_str(&super::roofline::table(
                row.points,
                row.total * 1e-3,
                &measured,
                limit,
            ));
        }
    }
    Ok(s)
}

/// Time `steps` steps of `scene` (the `variant` of the scene benchmark) on `threads` threads
/// after 5 warm-up steps.
fn measure_scene(
    variant: &'static str,
    scene: Scene,
    steps: usize,
    threads: usize,
) -> Result<SceneRow, Box<dyn std::error::Error>> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let row = pool.install(|| -> Result<SceneRow, Box<dyn std::error::Error + Send + Sync>> {
        let before = crate::heap::live_bytes();
        let mut sim = Simulation::new(scene)?;
        for _ in 0..5 {
            sim.step(sim.time_step())?;
        }
        let held = crate::heap::live_bytes()
            .zip(before)
            .map(|(after, before)| after.saturating_sub(before) as f64 / sim.points.n_fluid as f64);
        sim.timings = Default::default();
        let start = Instant::now();
        for _ in 0..steps.max(1) {
            sim.step(sim.time_step())?;
        }
        let per = |d: Duration| secs(d) * 1e3 / steps.max(1) as f64;
        // an effect's time but its wall stencils, which `build` counts
        let own = |effect: &str| sim.timings.of_owner(effect) - sim.timings.of(Stage::Operators, effect);
        Ok(SceneRow {
            variant,
            spacing: sim.points.spacing,
            points: sim.points.n_fluid,
            threads,
            total: secs(start.elapsed()) * 1e3 / steps.max(1) as f64,
            search: per(sim.timings.of(Stage::NeighbourSearch, CORE)),
            build: per(sim.timings.of_stage(Stage::Operators)),
            heat: per(own("heat")),
            tension: per(own("surface_tension")),
            marangoni: per(own("marangoni")),
            bytes_per_point: held,
            slots: sim
                .timings
                .parts()
                .into_iter()
                .map(|(slot, seconds)| (slot, seconds / steps.max(1) as f64))
                .collect(),
            bonds_per_point: (
                sim.neighbours.bonds() as f64 / sim.points.n_fluid as f64,
                sim.wall_neighbours.bonds() as f64 / sim.points.n_fluid as f64,
            ),
            request: sim.plan.operators,
        })
    });
    row.map_err(|e| e.to_string().into())
}

fn scene_table(path: &Path, steps: usize, threads: &[usize], repeats: usize, rows: &[SceneRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} ({steps} steps after 5 warm-up steps; ms per step; the run of median total of {repeats})\n{:<18} {:>10} {:>7} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>11} {:>7} {:>7} {:>8}",
        path.display(),
        "variant",
        "spacing",
        "points",
        "threads",
        "total",
        "search",
        "build",
        "heat",
        "tension",
        "marang.",
        "rest",
        "pt-steps/s",
        "speedup",
        "vs all",
        "B/point"
    );
    for r in rows {
        let same = |b: &&SceneRow| b.spacing == r.spacing && b.variant == r.variant;
        let base = rows.iter().find(|b| same(b) && b.threads == threads[0]);
        let all = rows
            .iter()
            .find(|b| b.spacing == r.spacing && b.threads == r.threads && b.variant == "all");
        let _ = writeln!(
            s,
            "{:<18} {:>10.3e} {:>7} {:>7} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>11.3e} {:>7.2} {:>7.3} {:>8}",
            r.variant,
            r.spacing,
            r.points,
            r.threads,
            r.total,
            r.search,
            r.build,
            r.heat,
            r.tension,
            r.marangoni,
            r.total - r.search - r.build - r.heat - r.tension - r.marangoni,
            r.points as f64 / (r.total * 1e-3),
            base.map_or(1.0, |b| b.total / r.total),
            all.map_or(1.0, |a| r.total / a.total),
            r.bytes_per_point.map_or("n/a".to_string(), |b| format!("{b:.0}"))
        );
    }
    s
}
