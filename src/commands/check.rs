//! `pddo check`: the plan of a scene in words — terms, fields, the numerics derived from the
//! scene, dt limits, point counts.

use pddo::solver::Simulation;
use std::fmt::Write;

/// The text `pddo check` prints.
pub fn report(sim: &Simulation) -> String {
    let scene = &sim.scene;
    let plan = &sim.plan;
    let points = &sim.points;
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "scene: {} ({})", scene.name, scene.source.display());
    let effects = if plan.effects.is_empty() {
        "none".to_string()
    } else {
        plan.effects.join(", ")
    };
    let _ = writeln!(w, "effects: {effects}");
    let _ = writeln!(w, "terms:");
    if plan.terms.is_empty() {
        let _ = writeln!(w, "  (none: the points keep their initial state)");
    }
    for t in &plan.terms {
        let _ = writeln!(w, "  {:<15} {} [{}]", t.effect, t.name, t.equation);
    }
    let fields = sim.fields.names();
    let fields = if fields.is_empty() {
        "none".to_string()
    } else {
        fields.join(", ")
    };
    let _ = writeln!(w, "fields: position, kind, phase, mass, volume; {fields}");
    let per_phase: Vec<String> = points
        .phase_counts(scene.fluids.len())
        .iter()
        .zip(&scene.fluids)
        .map(|(n, f)| format!("{} {n}", f.name))
        .collect();
    let _ = writeln!(
        w,
        "points: {} fluid ({}), {} wall, {} total; lattice {} x {}, dx = {:e} m, horizon = {:e} m",
        points.n_fluid,
        per_phase.join(", "),
        points.n_wall(),
        points.len(),
        scene.lattice_counts()[0],
        scene.lattice_counts()[1],
        points.spacing,
        points.horizon
    );
    let rows = sim.neighbours.rows().max(1);
    let (min, max) = (0..sim.neighbours.rows())
        .map(|r| sim.neighbours.of(r).len())
        .fold((usize::MAX, 0), |(lo, hi), n| (lo.min(n), hi.max(n)));
    let _ = writeln!(
        w,
        "families: {:.1} members on average (min {}, max {}); degenerate: {}",
        sim.neighbours.bonds() as f64 / rows as f64,
        if min == usize::MAX { 0 } else { min },
        max,
        sim.operators.degenerate.len()
    );
    if !scene.derived.is_empty() {
        let _ = writeln!(w, "derived from the scene (a key the scene writes wins):");
        for d in &scene.derived {
            let _ = writeln!(w, "  {} = {} ({})", d.key, d.value, d.reason);
        }
    }
    let _ = writeln!(w, "time-step limits:");
    let limits = sim.dt_limits();
    if limits.is_empty() {
        let _ = writeln!(w, "  (none)");
    }
    let binding = limits.iter().min_by(|a, b| a.value.total_cmp(&b.value));
    let width = limits.iter().map(|l| l.name.chars().count()).max().unwrap_or(0);
    for l in &limits {
        let mark = if Some(l) == binding { "  (binding)" } else { "" };
        let _ = writeln!(w, "  {:<15} {:<width$} {:.4e} s{mark}", l.effect, l.name, l.value);
    }
    let kind = if plan.fixed_time_step {
        "fixed by numerics.time_step"
    } else {
        "adaptive"
    };
    let time_step = sim.time_step();
    let _ = writeln!(w, "time step: {time_step:.4e} s ({kind})");
    if let Some(l) = sim.stability_limit() {
        if plan.fixed_time_step && time_step > l.value {
            let _ = writeln!(
                w,
                "warning: the fixed time step exceeds the {} limit ({:.4e} s): expect a blow-up \
                 (pddo run refuses it without --force)",
                l.effect, l.value
            );
        }
    }
    let steps = (scene.run.end_time / time_step).ceil();
    let outputs: Vec<&str> = scene.run.outputs.iter().map(|f| f.name()).collect();
    let outputs = if outputs.is_empty() {
        "none".to_string()
    } else {
        outputs.join(", ")
    };
    let _ = writeln!(
        w,
        "run: end_time {} s, about {steps} steps, snapshots every {} s, outputs: {outputs}",
        scene.run.end_time, scene.run.output_interval
    );
    s
}
