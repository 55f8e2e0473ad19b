//! `pddo bench --scene S --baseline OLD`: the throughput of this binary against another pddo
//! binary on the same scene, interleaved so that a change of the machine's load shows in both.
//!
//! Every repeat runs, for each spacing and thread count, OLD and then this binary as
//! `BIN --threads T run S --quiet --out DIR --set domain.spacing=DX --set run.end_time=E
//! --set run.outputs=[]`, E the time of `steps` steps at this binary's initial time step (a
//! scene's fixed time step where it is stable at that spacing, else the adaptive one). Each
//! run's summary.json gives its fluid points, steps and the run loop's wall seconds, so its
//! point-steps/s leave out the start (loading, painting, the first PDDO build). A row gives the
//! medians of both and their ratio, and the steps each took: equal steps mean that both took
//! the same time-step sequence.

use super::bench::median;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One run of one binary: (point-steps per second, steps).
type Measured = (f64, u64);

/// The throughput of `binary` on `scene` with `sets` on `threads` threads, from its summary.
fn measure(binary: &Path, scene: &Path, sets: &[String], threads: usize) -> Result<Measured, String> {
    let out = tempfile::tempdir().map_err(|e| format!("a temporary directory: {e}"))?;
    let mut command = Command::new(binary);
    command
        .arg("--threads")
        .arg(threads.to_string())
        .arg("run")
        .arg(scene)
        .arg("--quiet")
        .arg("--out")
        .arg(out.path());
    for set in sets {
        command.arg("--set").arg(set);
    }
    let output = command
        .output()
        .map_err(|e| format!("{}: {e}", binary.display()))?;
    if !output.status.success() {
        return Err(format!(
            "{} run {} failed ({}): {}",
            binary.display(),
            scene.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let summary_path = out.path().join("summary.json");
    let text =
        std::fs::read_to_string(&summary_path).map_err(|e| format!("{}: {e}", summary_path.display()))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", summary_path.display()))?;
    let number = |pointer: &str| {
        summary
            .pointer(pointer)
            .and_then(serde_json::Value::as_f64)
            .ok_or_else(|| format!("{}: no number at {pointer}", summary_path.display()))
    };
    let (points, steps, seconds) = (
        number("/points/fluid")?,
        number("/steps")?,
        number("/wall_seconds")?,
    );
    if seconds <= 0.0 {
        return Err(format!("{}: wall_seconds {seconds}", summary_path.display()));
    }
    Ok((points * steps / seconds, steps as u64))
}

/// What the comparison runs: the scene, its spacings, the steps per run, the thread counts,
/// the repeats and the two binaries.
pub struct Comparison<'a> {
    pub scene: &'a Path,
    pub spacings: &'a [f64],
    pub steps: usize,
    pub threads: &'a [usize],
    pub repeats: usize,
    pub baseline: &'a Path,
    pub current: PathBuf,
}

/// Run the comparison and format its table.
pub fn compare(c: &Comparison) -> Result<String, Box<dyn std::error::Error>> {
    let own = [pddo::load_scene(c.scene, &[])?.domain.spacing];
    let spacings = if c.spacings.is_empty() {
        &own[..]
    } else {
        c.spacings
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} against {}: {} steps per run, median of {} interleaved repeats\n\
         {:>10} {:>7} {:>8} {:>15} {:>15} {:>7} {:>10} {:>10}",
        c.current.display(),
        c.baseline.display(),
        c.steps,
        c.repeats.max(1),
        "spacing",
        "threads",
        "points",
        "old pt-steps/s",
        "new pt-steps/s",
        "ratio",
        "old steps",
        "new steps"
    );
    for &spacing in spacings {
        let mut scene = pddo::load_scene(c.scene, &[format!("domain.spacing={spacing:e}")])?;
        scene.run.outputs.clear();
        // a fixed dt chosen for one spacing is unstable at finer ones: there both binaries
        // take the adaptive initial step, fixed
        let fixed = scene.numerics.time_step.take();
        let sim = pddo::solver::Simulation::new(scene)?;
        let dt = fixed.map_or(sim.time_step(), |dt| dt.min(sim.time_step()));
        let end = c.steps as f64 * dt;
        let mut sets = vec![
            format!("domain.spacing={spacing:e}"),
            format!("run.end_time={end:e}"),
            format!("run.output_interval={end:e}"),
            "run.outputs=[]".to_string(),
        ];
        if fixed.is_some() {
            sets.push(format!("numerics.time_step={dt:e}"));
        }
        let mut runs = vec![(Vec::new(), Vec::new()); c.threads.len()];
        for _ in 0..c.repeats.max(1) {
            for (k, &t) in c.threads.iter().enumerate() {
                runs[k].0.push(measure(c.baseline, c.scene, &sets, t)?);
                runs[k].1.push(measure(&c.current, c.scene, &sets, t)?);
            }
        }
        for (k, &t) in c.threads.iter().enumerate() {
            let (old, new) = &runs[k];
            let rate = |m: &[Measured]| median(m.iter().map(|r| r.0).collect());
            let steps = |m: &[Measured]| median(m.iter().map(|r| r.1 as f64).collect());
            let (old_rate, new_rate) = (rate(old), rate(new));
            let _ = writeln!(
                s,
                "{:>10.3e} {:>7} {:>8} {:>15.3e} {:>15.3e} {:>7.2} {:>10} {:>10}",
                spacing,
                t,
                sim.points.n_fluid,
                old_rate,
                new_rate,
                new_rate / old_rate,
                steps(old),
                steps(new)
            );
        }
    }
    Ok(s)
}
