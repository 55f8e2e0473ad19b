//! Ending a run early on a signal: the flag that SIGINT and SIGTERM set, which the step loop of
//! [`pddo::solver::run::run_in`] reads (the run ends after the current step with a final snapshot),
//! and the `pddo run` command that continues such a run by `--restart`.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A flag that SIGINT and SIGTERM set; a second signal while it is set ends the process at
/// once with exit code 130.
pub fn stop_on_signals() -> std::io::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&stop))?;
        signal_hook::flag::register(signal, Arc::clone(&stop))?;
    }
    Ok(stop)
}

/// The `pddo run` command that continues the interrupted run in `out` to the scene's end time,
/// into `OUT-continued` beside it (a restart never writes into its source's directory): this
/// program, `--threads`, the scene, its `--set` overrides and the run's other `flags` (`--quiet`,
/// `--force`, `--max-memory BYTES`) as given.
pub fn continue_command(
    threads: Option<usize>,
    scene: &Path,
    set: &[String],
    flags: &[String],
    out: &Path,
) -> String {
    let exe = std::env::args().next().unwrap_or_else(|| "pddo".to_string());
    let continued = match out.file_name() {
        Some(name) => {
            let mut name = name.to_owned();
            name.push("-continued");
            out.with_file_name(name)
        }
        None => out.join("continued"),
    };
    let mut words = vec![exe];
    if let Some(n) = threads {
        words.extend(["--threads".to_string(), n.to_string()]);
    }
    words.extend(["run".to_string(), scene.display().to_string()]);
    for s in set {
        words.extend(["--set".to_string(), s.clone()]);
    }
    words.extend(flags.iter().cloned());
    words.extend([
        "--out".to_string(),
        continued.display().to_string(),
        "--restart".to_string(),
        out.display().to_string(),
    ]);
    words.iter().map(|w| shell_word(w)).collect::<Vec<_>>().join(" ")
}

/// `word` as one word of a POSIX shell command: as is when it holds only safe characters,
/// else in single quotes.
fn shell_word(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}
