//! `pddo plot RUN` and `pddo run --plot`: the pictures of a run, `RUN/series.png` (every
//! diagnostic series of `summary.json` against time, one panel each) and `RUN/snapshot.png`
//! (the last snapshot coloured by phase, the velocity as arrows), drawn by
//! `python -m pddo.plot` (matplotlib; `python/pddo/plot.py`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Draw the pictures of the run in `run` (a directory with its `summary.json`) with `python`;
/// returns their paths.
pub fn plot(python: &Path, run: &Path) -> Result<Vec<PathBuf>, String> {
    let output = Command::new(python)
        .args(["-m", "pddo.plot"])
        .arg(run)
        .output()
        .map_err(|e| {
            format!(
                "cannot start {}: {e} (run scripts/setup.sh for the plots)",
                python.display()
            )
        })?;
    if !output.status.success() {
        return Err(format!(
            "{} -m pddo.plot {} failed: {}",
            python.display(),
            run.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(vec![run.join("series.png"), run.join("snapshot.png")])
}
