//! Heat conduction against the analytic series of spec §6.4 and a fine 1D finite-volume
//! reference for two materials.

use crate::common::case;
use pddo::solver::Simulation;

pub(crate) const T_BOTTOM: f64 = 289.424;
pub(crate) const T_TOP: f64 = 290.576;
pub(crate) const L: f64 = 5.76e-3;

/// Advance to `end` with the plan's dt, shortening the last step.
pub(crate) fn advance(sim: &mut Simulation, end: f64) {
    while sim.time < end * (1.0 - 1e-12) {
        let dt = sim.time_step().min(end - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Spec §6.4: T(y, t) for a uniform initial T_bottom, Dirichlet bottom/top.
pub(crate) fn series(y: f64, t: f64, alpha: f64) -> f64 {
    let dt = T_TOP - T_BOTTOM;
    let mut sum = T_BOTTOM + dt * y / L;
    for n in 1..400 {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        sum += 2.0 * dt * sign / (nf * std::f64::consts::PI)
            * (nf * std::f64::consts::PI * y / L).sin()
            * (-nf * nf * std::f64::consts::PI.powi(2) * alpha * t / (L * L)).exp();
    }
    sum
}

/// Max |T - analytic| / (T_top - T_bottom) over the fluid points at t = 0.1 s.
fn conduction_error(cells: usize, extrapolation: &str) -> f64 {
    let spacing = format!("domain.spacing={:e}", L / cells as f64);
    let rule = format!("numerics.wall_extrapolation=\"{extrapolation}\"");
    let mut sim =
        Simulation::new(case("marangoni_layer.toml", &[&spacing, &rule, "run.outputs=[]"])).unwrap();
    advance(&mut sim, 0.1);
    let alpha = 1.2e-6 / (250.0 * 0.5e-4);
    let t = sim.fields.temperature.as_ref().unwrap();
    (0..sim.points.n_fluid)
        .map(|i| (t[i] - series(sim.points.position[i].y, 0.1, alpha)).abs())
        .fold(0.0, f64::max)
        / (T_TOP - T_BOTTOM)
}

#[test]
fn series_solution_is_consistent() {
    let alpha = 9.6e-5;
    assert!((series(0.3 * L, 0.0, alpha) - T_BOTTOM).abs() < 2e-3);
    // first-mode factor at t = 0.1 s is 0.0575 (spec §6.4)
    let factor = (-std::f64::consts::PI.powi(2) * alpha * 0.1 / (L * L)).exp();
    assert!((factor - 0.0575).abs() < 5e-4, "{factor}");
}

#[test]
fn conduction_matches_analytic_series_and_converges() {
    let errors: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| conduction_error(n, "linear"))
        .collect();
    println!("conduction max error / dT at L/16, L/32, L/64 (linear walls): {errors:?}");
    assert!(errors[2] < 1e-3, "error at L/64 = {:e}", errors[2]);
    assert!(
        errors[1] < errors[0] && errors[2] < errors[1],
        "error must fall with dx: {errors:?}"
    );
}

#[test]
fn mirror_walls_are_less_accurate_than_linear() {
    let mirror = conduction_error(32, "mirror");
    let linear = conduction_error(32, "linear");
    println!("conduction max error / dT at L/32: mirror {mirror:e}, linear {linear:e}");
    assert!(linear < mirror);
}

#[test]
fn insulated_box_conserves_energy() {
    let mut sim = Simulation::new(case(
        "conduction_inclusion.toml",
        &[
            "walls.bottom.temperature=\"insulated\"",
            "walls.top.temperature=\"insulated\"",
            "run.outputs=[]",
        ],
    ))
    .unwrap();
    advance(&mut sim, 0.02);
    let d: std::collections::HashMap<_, _> = sim
        .diagnostics()
        .into_iter()
        .map(|(k, v)| (k, v.as_f64().unwrap()))
        .collect();
    println!("insulated inclusion: energy error {:e}", d["energy_error"]);
    // not exact: the fitted insulated-wall values are not exact mirror copies (measured 1.6e-8)
    assert!(d["energy_error"].abs() < 1e-7, "{}", d["energy_error"]);
    assert!(d["max_temperature"] < 290.0 + 200.0 * 2.88e-3 + 1e-9);
}

/// Crank–Nicolson finite volumes on `cells` cells of the layered two-material column, harmonic
/// face conductivities, Dirichlet walls at the faces; returns T at the cell centres at `end`.
fn layered_reference(cells: usize, end: f64) -> Vec<f64> {
    let h = L / cells as f64;
    let (k, c): (Vec<f64>, Vec<f64>) = (0..cells)
        .map(|i| {
            if (i as f64 + 0.5) * h < L / 2.0 {
                (1.2e-6, 250.0 * 0.5e-4)
            } else {
                (4.8e-6, 500.0 * 0.5e-4)
            }
        })
        .unzip();
    // conductance between neighbours and to the walls
    let mut g = vec![0.0; cells + 1];
    g[0] = k[0] / (h / 2.0);
    g[cells] = k[cells - 1] / (h / 2.0);
    for f in 1..cells {
        g[f] = 1.0 / (h / 2.0 / k[f - 1] + h / 2.0 / k[f]);
    }
    let steps = 20_000;
    let dt = end / steps as f64;
    let mut t = vec![T_BOTTOM; cells];
    let apply = |t: &[f64], i: usize| {
        let below = if i == 0 { T_BOTTOM } else { t[i - 1] };
        let above = if i + 1 == cells { T_TOP } else { t[i + 1] };
        (g[i] * (below - t[i]) + g[i + 1] * (above - t[i])) / (c[i] * h)
    };
    for _ in 0..steps {
        // (I - dt/2 A) t_new = t + dt/2 A t  (boundary values enter both halves)
        let rhs: Vec<f64> = (0..cells).map(|i| t[i] + 0.5 * dt * apply(&t, i)).collect();
        let mut diag = vec![0.0; cells];
        let mut lower = vec![0.0; cells];
        let mut upper = vec![0.0; cells];
        let mut b = rhs;
        for i in 0..cells {
            let s = 0.5 * dt / (c[i] * h);
            diag[i] = 1.0 + s * (g[i] + g[i + 1]);
            lower[i] = -s * g[i];
            upper[i] = -s * g[i + 1];
            if i == 0 {
                b[i] += s * g[0] * T_BOTTOM;
            }
            if i + 1 == cells {
                b[i] += s * g[cells] * T_TOP;
            }
        }
        for i in 1..cells {
            let m = lower[i] / diag[i - 1];
            diag[i] -= m * upper[i - 1];
            b[i] -= m * b[i - 1];
        }
        t[cells - 1] = b[cells - 1] / diag[cells - 1];
        for i in (0..cells - 1).rev() {
            t[i] = (b[i] - upper[i] * t[i + 1]) / diag[i];
        }
    }
    t
}

#[test]
fn two_materials_match_fine_reference() {
    let reference_cells = 64 * 16;
    let reference = layered_reference(reference_cells, 0.1);
    let h = L / reference_cells as f64;
    let at = |y: f64| {
        let s = y / h - 0.5;
        let i = (s.floor().max(0.0) as usize).min(reference_cells - 2);
        let f = s - i as f64;
        reference[i] * (1.0 - f) + reference[i + 1] * f
    };
    let errors: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| {
            let spacing = format!("domain.spacing={:e}", L / n as f64);
            let mut sim =
                Simulation::new(case("conduction_layered.toml", &[&spacing, "run.outputs=[]"])).unwrap();
            advance(&mut sim, 0.1);
            let t = sim.fields.temperature.as_ref().unwrap();
            (0..sim.points.n_fluid)
                .map(|i| (t[i] - at(sim.points.position[i].y)).abs())
                .fold(0.0, f64::max)
                / (T_TOP - T_BOTTOM)
        })
        .collect();
    println!("two materials max error / dT at L/16, L/32, L/64: {errors:?}");
    // first order at the material interface (harmonic-mean bonds): measured 1.2e-2, 5.9e-3, 3.0e-3
    assert!(errors[1] < errors[0] && errors[2] < errors[1], "{errors:?}");
    let order = (errors[0] / errors[2]).log2() / 2.0;
    assert!(order > 0.9, "observed order {order:.2}: {errors:?}");
    assert!(errors[2] < 5e-3, "{errors:?}");
}
