//! `pddo crosscheck`: the subprocess it starts, seen through a stand-in interpreter that
//! records its arguments and its `RAYON_NUM_THREADS` (the pool size of the pddo bindings the
//! real Python side runs), and the `--processes` of OpenFOAM.

use crate::common::{pddo_bin, repo};
use std::os::unix::fs::PermissionsExt;
use std::process::Command;

/// Run `pddo [GLOBAL...] crosscheck openfoam cases/wetting_90.toml --cells 50 [EXTRA...]` with a
/// stand-in `--python` that writes `threads=$RAYON_NUM_THREADS` and its arguments to a file; that
/// file's text.
fn recorded(global: &[&str], extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let record = dir.path().join("record");
    let python = dir.path().join("python");
    std::fs::write(
        &python,
        format!(
            "#!/bin/sh\necho \"threads=${{RAYON_NUM_THREADS:-unset}}\" > '{}'\necho \"$@\" >> '{}'\n",
            record.display(),
            record.display()
        ),
    )
    .unwrap();
    std::fs::set_permissions(&python, std::fs::Permissions::from_mode(0o755)).unwrap();
    let output = Command::new(pddo_bin())
        .args(global)
        .args(["crosscheck", "openfoam", "cases/wetting_90.toml", "--cells", "50"])
        .args(extra)
        .arg("--python")
        .arg(&python)
        .env_remove("RAYON_NUM_THREADS")
        .current_dir(repo())
        .output()
        .expect("pddo runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read_to_string(&record).unwrap()
}

#[test]
fn threads_reach_the_python_side_as_the_rayon_pool_size() {
    let text = recorded(&["--threads", "1"], &[]);
    assert!(text.starts_with("threads=1\n"), "{text}");
    assert!(
        text.contains("-m pddo.checks openfoam cases/wetting_90.toml"),
        "{text}"
    );
    assert!(text.contains("--cells=50"), "{text}");
}

#[test]
fn without_threads_the_python_side_keeps_its_own_default() {
    let text = recorded(&[], &[]);
    assert!(text.starts_with("threads=unset\n"), "{text}");
}

#[test]
fn openfoam_runs_serially_unless_processes_are_asked_for() {
    assert!(recorded(&[], &[]).contains("--processes=1"));
    assert!(recorded(&[], &["--processes", "2"]).contains("--processes=2"));
}

#[test]
fn zero_processes_are_refused() {
    let output = Command::new(pddo_bin())
        .args([
            "crosscheck",
            "openfoam",
            "cases/wetting_90.toml",
            "--processes",
            "0",
        ])
        .current_dir(repo())
        .output()
        .expect("pddo runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("--processes"), "{stderr}");
}
