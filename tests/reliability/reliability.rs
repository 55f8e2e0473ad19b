//! `pddo run` loses and overwrites nothing: the output directory is locked for the length of a
//! run, another run's results are refused without `--overwrite`, temporary files never follow a
//! planted symbolic link, and SIGINT / SIGTERM end a run with a final snapshot that a restart
//! continues.

use crate::common::{pddo_bin, repo};
use pddo::output::dir::{Existing, OutputDir};
use pddo::output::read::read_hdf5;
use pddo::solver::run::{run_in, Progress, RunError};
use pddo::solver::Simulation;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

const NAME: &str = "marangoni_layer";
const COARSE: &str = "domain.spacing=3.6e-4";

/// `pddo run cases/marangoni_layer.toml --out OUT --quiet ARGS...`, not waited for.
fn command(out: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(pddo_bin());
    command
        .args(["run", "cases/marangoni_layer.toml", "--quiet", "--out"])
        .arg(out)
        .args(args)
        .current_dir(repo());
    command
}

/// The run to its end, or killed after 120 s (a run that should have been refused at once).
fn run(out: &Path, args: &[&str]) -> Output {
    let child = command(out, args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("pddo starts");
    finish(child, Duration::from_secs(120))
}

/// Wait for `child` for at most `limit`, then kill it; its output.
fn finish(mut child: Child, limit: Duration) -> Output {
    let started = Instant::now();
    while child.try_wait().expect("wait").is_none() && started.elapsed() < limit {
        std::thread::sleep(Duration::from_millis(20));
    }
    if child.try_wait().expect("wait").is_none() {
        child.kill().expect("kill");
    }
    child.wait_with_output().expect("output")
}

/// A run of many output intervals in the background, to be killed.
fn start_long_run(out: &Path) -> Child {
    command(out, &["--set", COARSE, "--set", "run.end_time=1000"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("pddo starts")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -{name}");
}

/// SIGSTOP, then wait until the kernel reports every thread of the process stopped (`kill`
/// returns when the signal is sent, and a loaded machine may let the run write on a while).
fn stop(child: &Child) {
    signal(child, "STOP");
    let tasks = PathBuf::from(format!("/proc/{}/task", child.id()));
    let stopped = |task: fs::DirEntry| {
        fs::read_to_string(task.path().join("stat"))
            .is_ok_and(|s| s.rsplit_once(") ").is_some_and(|(_, rest)| rest.starts_with('T')))
    };
    let started = Instant::now();
    while !fs::read_dir(&tasks).is_ok_and(|mut all| all.all(|t| t.is_ok_and(stopped))) {
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "the run did not stop"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn kill(child: Child) {
    signal(&child, "KILL");
    let _ = finish(child, Duration::from_secs(10));
}

/// Snapshots listed in the run's `.pvd` so far.
fn pvd_entries(out: &Path) -> usize {
    fs::read_to_string(out.join(format!("{NAME}.pvd"))).map_or(0, |t| t.matches("<DataSet").count())
}

/// Wait until the run's `.pvd` lists `n` snapshots (at most 120 s).
fn wait_for_snapshots(out: &Path, n: usize) {
    let started = Instant::now();
    while pvd_entries(out) < n {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no snapshot {n} in {}",
            out.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Every file under `dir` (relative path) with its bytes, sorted.
fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let bytes = fs::read(&path).unwrap();
                files.push((path.strip_prefix(dir).unwrap().to_path_buf(), bytes));
            }
        }
    }
    files.sort();
    files
}

fn read_summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// A second run on a directory that a run holds exits 2 at once, naming the lock file and the
/// holder's pid, and changes none of the first run's files; the first run's HDF5 file stays
/// readable.
#[test]
fn a_second_run_on_a_locked_directory_is_refused_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let first = start_long_run(&out);
    // Three in the .pvd: the HDF5 side of the third may still be going when the run stops.
    wait_for_snapshots(&out, 3);
    stop(&first);
    let before = contents(&out);

    let second = run(&out, &["--set", COARSE, "--set", "run.end_time=0.02"]);
    let message = stderr(&second);
    let after = contents(&out);
    kill(first);

    assert_eq!(second.status.code(), Some(2), "{message}");
    assert!(
        message.contains(&out.join(".pddo.lock").display().to_string()),
        "{message}"
    );
    assert!(message.contains("pid"), "{message}");
    assert!(after == before, "the second run changed the first run's files");
    let stored = read_hdf5(&out.join(format!(".{NAME}.h5.partial"))).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        stored.snapshots.len() >= 2,
        "{} snapshots",
        stored.snapshots.len()
    );
}

/// The holder's pid is the one in the message.
#[test]
fn the_lock_message_names_the_holders_pid() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let first = start_long_run(&out);
    wait_for_snapshots(&out, 1);
    let second = run(&out, &["--set", COARSE, "--overwrite"]);
    let pid = first.id();
    kill(first);
    let message = stderr(&second);
    assert_eq!(second.status.code(), Some(2), "{message}");
    assert!(message.contains(&format!("(pid {pid})")), "{message}");
}

/// Another run's results are refused without `--overwrite` (exit 2 naming the directory, the
/// files and the flag); with it they alone are removed before the run.
#[test]
fn another_runs_results_are_replaced_only_with_overwrite() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = run(&out, &["--set", COARSE, "--set", "run.end_time=0.04"]);
    assert!(o.status.success(), "{}", stderr(&o));
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let before = contents(&out);

    let o = run(&out, &["--set", COARSE, "--set", "run.end_time=0.02"]);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    for part in [
        out.display().to_string(),
        format!("{NAME}.h5"),
        format!("{NAME}.pvd"),
        "summary.json".to_string(),
        "vtk/".to_string(),
        "--overwrite".to_string(),
    ] {
        assert!(message.contains(&part), "{part} not in: {message}");
    }
    assert!(contents(&out) == before, "a refused run changed the directory");

    let o = run(
        &out,
        &["--set", COARSE, "--set", "run.end_time=0.02", "--overwrite"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    let vtus = fs::read_dir(out.join("vtk")).unwrap().count();
    assert_eq!(
        vtus, 3,
        "the old run's five .vtu files are gone, the new run's three written"
    );
    assert_eq!(read_summary(&out)["end_time"], 0.02);
}

/// A restart writes into a new directory, or into another run's with `--overwrite`; the
/// source's own directory stays refused (its outputs would replace the file it reads).
#[test]
fn a_restart_into_another_runs_directory_needs_overwrite() {
    let tmp = tempfile::tempdir().unwrap();
    let (first, other) = (tmp.path().join("first"), tmp.path().join("other"));
    for dir in [&first, &other] {
        let o = run(dir, &["--set", COARSE, "--set", "run.end_time=0.02"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let source = first.to_str().unwrap();
    let restart = ["--set", COARSE, "--set", "run.end_time=0.04", "--restart", source];
    let o = run(&other, &restart);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));

    let o = run(&other, &[&restart[..], &["--overwrite"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_summary(&other)["restart"]["time"], 0.02);

    let o = run(&first, &[&restart[..], &["--overwrite"]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("the run would replace it"), "{}", stderr(&o));
    assert!(read_hdf5(&first.join(format!("{NAME}.h5"))).is_ok());
}

/// A source directory with both a finished file and a `.partial` one is refused, naming each.
#[test]
fn a_restart_refuses_a_source_with_a_finished_and_a_partial_file() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    let o = run(&first, &["--set", COARSE, "--set", "run.end_time=0.02"]);
    assert!(o.status.success(), "{}", stderr(&o));
    fs::copy(
        first.join(format!("{NAME}.h5")),
        first.join(format!(".{NAME}.h5.partial")),
    )
    .unwrap();
    let o = run(
        &tmp.path().join("second"),
        &[
            "--set",
            COARSE,
            "--set",
            "run.end_time=0.04",
            "--restart",
            first.to_str().unwrap(),
        ],
    );
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(message.contains(&format!("{NAME}.h5 (finished)")), "{message}");
    assert!(
        message.contains(&format!(".{NAME}.h5.partial (stopped or still going)")),
        "{message}"
    );
}

/// Symbolic links planted at the names of the temporary files point outside the directory:
/// the run writes through none of them.
#[test]
fn planted_symlinks_at_temporary_names_are_not_written_through() {
    let tmp = tempfile::tempdir().unwrap();
    let victim = tmp.path().join("victim.txt");
    fs::write(&victim, "untouched").unwrap();
    let out = tmp.path().join("out");
    fs::create_dir_all(out.join("vtk")).unwrap();
    for link in [
        format!(".{NAME}.pvd.tmp"),
        ".summary.json.tmp".to_string(),
        format!("vtk/.{NAME}_000000.vtu.tmp"),
        format!("vtk/.{NAME}_000001.vtu.tmp"),
    ] {
        std::os::unix::fs::symlink(&victim, out.join(link)).unwrap();
    }
    let o = run(&out, &["--set", COARSE, "--set", "run.end_time=0.01"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read_to_string(&victim).unwrap(), "untouched");
    assert_eq!(pvd_entries(&out), 2);

    let out = tmp.path().join("partial");
    fs::create_dir(&out).unwrap();
    let partial = out.join(format!(".{NAME}.h5.partial"));
    std::os::unix::fs::symlink(&victim, &partial).unwrap();
    let o = run(&out, &["--set", COARSE, "--set", "run.end_time=0.01"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(".{NAME}.h5.partial")),
        "{}",
        stderr(&o)
    );
    assert_eq!(fs::read_to_string(&victim).unwrap(), "untouched");
    let o = run(
        &out,
        &["--set", COARSE, "--set", "run.end_time=0.01", "--overwrite"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read_to_string(&victim).unwrap(), "untouched");
    assert!(read_hdf5(&out.join(format!("{NAME}.h5"))).is_ok());
}

/// SIGTERM: the run ends after the current step with a final snapshot and summary
/// (`"status": "interrupted"`), exit 130 and the command that continues it; that command
/// (with the options given: `--threads`, `--set`, `--quiet`) reaches the uninterrupted run's
/// final values bit for bit (heat on fixed points).
#[test]
fn sigterm_ends_a_run_that_its_printed_command_continues() {
    let tmp = tempfile::tempdir().unwrap();
    // One thread: the sums of the diagnostics in one order in both runs.
    let sets = [
        "--set",
        "domain.spacing=1.8e-4",
        "--set",
        "run.end_time=3",
        "--threads",
        "1",
    ];
    let whole = tmp.path().join("whole");
    let o = run(&whole, &sets);
    assert!(o.status.success(), "{}", stderr(&o));

    let out = tmp.path().join("stopped");
    let child = command(&out, &sets)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_snapshots(&out, 2);
    signal(&child, "TERM");
    let o = finish(child, Duration::from_secs(60));
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{message}");
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "interrupted");
    let stopped_at = summary["end_time"].as_f64().unwrap();
    assert!(stopped_at > 0.0 && stopped_at < 3.0, "{stopped_at}");
    let stored = read_hdf5(&out.join(format!("{NAME}.h5"))).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stored.snapshots.last().unwrap().time, stopped_at);

    let line = message
        .lines()
        .find(|l| l.contains("--restart"))
        .unwrap_or_else(|| panic!("no restart command in: {message}"));
    assert!(line.contains(" --threads 1 run "), "{line}");
    let words: Vec<&str> = line[line.find(&pddo_bin().display().to_string()).expect("the binary")..]
        .split_whitespace()
        .collect();
    let o = Command::new(words[0])
        .args(&words[1..])
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let continued = words[words.iter().position(|w| *w == "--out").unwrap() + 1];
    let rest = read_summary(Path::new(continued));
    assert_eq!(rest["restart"]["time"], stopped_at);
    let mut finals = [rest["final"].clone(), read_summary(&whole)["final"].clone()];
    for last in &mut finals {
        // The energy balance is counted from the start of each process's run.
        last.as_object_mut().unwrap().remove("energy_error");
    }
    assert_eq!(finals[0], finals[1]);
    let last = |dir: &Path| {
        let stored = read_hdf5(&dir.join(format!("{NAME}.h5"))).unwrap_or_else(|e| panic!("{e}"));
        stored.snapshots.last().unwrap().clone()
    };
    let (a, b) = (last(Path::new(continued)), last(&whole));
    assert_eq!((a.time, a.step), (b.time, b.step));
    assert!(
        a.fields == b.fields,
        "the continued run ends where the uninterrupted one does"
    );
}

/// A tmpfs of `size` mounted at `dir` for the length of a test (unmounted when dropped).
struct Tmpfs(PathBuf);

impl Tmpfs {
    /// None, with the reason printed, where mounting is not permitted (not root).
    fn mount(dir: &Path, size: &str) -> Option<Tmpfs> {
        fs::create_dir_all(dir).unwrap();
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir)
            .output()
            .expect("mount starts");
        if o.status.success() {
            Some(Tmpfs(dir.to_path_buf()))
        } else {
            eprintln!("skipped: mount -t tmpfs is not permitted here: {}", stderr(&o));
            None
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// A run that fills its disk exits 1 naming the write error; the HDF5 file stays `.partial`
/// (no `NAME.h5` or sidecar that would look finished), holding only snapshots written whole,
/// which a restart continues; summary.json says `"status": "io_error"` with the message, and no
/// temporary file is left. At 1 MB the HDF5 write fails first, at 1.3 MB the VTK one.
#[test]
fn a_full_disk_ends_the_run_with_exit_1_and_a_partial_file() {
    for (size, failing) in [
        ("1m", format!(".{NAME}.h5.partial")),
        ("1300k", "vtk/".to_string()),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let Some(_disk) = Tmpfs::mount(&tmp.path().join("disk"), size) else {
            return;
        };
        let out = tmp.path().join("disk/out");
        let o = run(&out, &["--set", COARSE, "--set", "run.end_time=1000"]);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{size}: {message}");
        assert!(
            message.contains(&out.join(&failing).display().to_string()),
            "{size}: {message}"
        );
        assert!(message.contains("io_error"), "{message}");
        let partial = out.join(format!(".{NAME}.h5.partial"));
        assert!(partial.is_file(), "{message}");
        for finished in [format!("{NAME}.h5"), format!("{NAME}.xdmf")] {
            assert!(!out.join(&finished).exists(), "{finished} after: {message}");
        }
        let summary = read_summary(&out);
        assert_eq!(summary["status"], "io_error");
        let failure = summary["failure"].as_str().expect("the message");
        assert!(message.contains(failure), "{failure} not in: {message}");
        let listed = pvd_entries(&out);
        assert!((1..1000).contains(&listed), "{listed} snapshots listed");
        for file in contents(&out) {
            let name = file.0.display().to_string();
            assert!(
                !name.ends_with(".tmp") && !name.ends_with(".reserve"),
                "{name} left"
            );
        }
        let stored = read_hdf5(&partial).unwrap_or_else(|e| panic!("{size}: {e}"));
        let fields = stored.snapshots[0].fields.len();
        assert!(stored.snapshots.iter().all(|s| s.fields.len() == fields));
        assert!(stored.snapshots.len() <= listed, "{size}");
        let last = stored.snapshots.last().unwrap().time;

        let continued = tmp.path().join("continued");
        let end = format!("run.end_time={}", last + 0.02);
        let source = partial.to_str().unwrap();
        let o = run(&continued, &["--set", COARSE, "--set", &end, "--restart", source]);
        assert!(o.status.success(), "{size}: {}", stderr(&o));
        assert_eq!(read_summary(&continued)["restart"]["time"], last);
    }
}

/// A summary that cannot be written (here `summary.json` is a non-empty directory) ends the run
/// with that error, and the HDF5 file keeps its `.partial` name without a sidecar: no finished
/// file stands without the summary of its run.
#[test]
fn a_run_whose_summary_fails_leaves_no_finished_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let overrides: Vec<String> = [COARSE, "run.end_time=0.002", "run.output_interval=0.001"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let scene = pddo::load_scene(&repo().join("cases/marangoni_layer.toml"), &overrides).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    let dir = OutputDir::claim(&out, NAME, Existing::Refuse).unwrap();
    fs::create_dir_all(out.join("summary.json/inside")).unwrap();
    let result = run_in(&mut sim, &dir, Progress::Quiet, &AtomicBool::new(false));
    match result {
        Err(RunError::Summary { path, .. }) => assert_eq!(path, out.join("summary.json")),
        other => panic!("expected the summary's error, got {other:?}"),
    }
    assert!(out.join(format!(".{NAME}.h5.partial")).is_file());
    for finished in [format!("{NAME}.h5"), format!("{NAME}.xdmf")] {
        assert!(!out.join(&finished).exists(), "{finished} exists");
    }
}

/// A snapshot group without its `time` attribute (half-written when a write failed) is
/// skipped: the file reads back with the whole snapshots, and a restart continues from the
/// last of them.
#[test]
fn a_half_written_snapshot_is_skipped_by_readers_and_restarts() {
    let tmp = tempfile::tempdir().unwrap();
    let first = tmp.path().join("first");
    let o = run(&first, &["--set", COARSE, "--set", "run.end_time=0.03"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stopped = tmp.path().join("stopped");
    fs::create_dir(&stopped).unwrap();
    let partial = stopped.join(format!(".{NAME}.h5.partial"));
    fs::copy(first.join(format!("{NAME}.h5")), &partial).unwrap();
    {
        let file = hdf5::File::open_rw(&partial).unwrap();
        let half = file.create_group("snapshots/000004").unwrap();
        let position = file.dataset("snapshots/000003/position").unwrap();
        half.new_dataset_builder()
            .with_data(&position.read_2d::<f64>().unwrap())
            .create("position")
            .unwrap();
    }
    let stored = read_hdf5(&partial).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stored.snapshots.len(), 4);
    assert_eq!(stored.snapshots.last().unwrap().time, 0.03);

    let continued = tmp.path().join("continued");
    let source = stopped.to_str().unwrap();
    let o = run(
        &continued,
        &["--set", COARSE, "--set", "run.end_time=0.04", "--restart", source],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(read_summary(&continued)["restart"]["time"], 0.03);
}

/// `pddo check` with the same arguments, its output.
fn check(args: &[&str]) -> Output {
    Command::new(pddo_bin())
        .args(["check", "cases/marangoni_layer.toml"])
        .args(args)
        .current_dir(repo())
        .output()
        .expect("pddo starts")
}

/// `--max-memory` refuses a scene whose estimate exceeds it (exit 2, `FILE: KEY:` naming the
/// estimate and the flag's limit) in `check` and `run`, before the output directory is made; a
/// limit above the estimate runs; a malformed size is refused naming the flag.
#[test]
fn max_memory_refuses_a_scene_whose_estimate_exceeds_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let sets = ["--set", COARSE, "--set", "run.end_time=0.02"];
    let o = check(&[&sets[..], &["--max-memory", "1M"]].concat());
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    for part in [
        "cases/marangoni_layer.toml: domain.spacing:",
        "points",
        "need about",
        "--max-memory 1.0 MB",
    ] {
        assert!(message.contains(part), "{part} not in: {message}");
    }
    assert!(check(&[&sets[..], &["--max-memory", "2G"]].concat())
        .status
        .success());

    let o = run(&out, &[&sets[..], &["--max-memory", "1048576"]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--max-memory 1.0 MB"), "{}", stderr(&o));
    assert!(!out.exists(), "a refused run made its output directory");
    let o = run(&out, &[&sets[..], &["--max-memory", "1.5GiB"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));

    for bad in ["12X", "0", "-5M", "G", ""] {
        let o = check(&[&format!("--max-memory={bad}")]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--max-memory"), "{bad}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    }
}

/// A fixed `numerics.time_step` above the smallest stability limit is refused without `--force`
/// (exit 2 naming the key, its value and the limit `pddo check` warns of), before the output
/// directory is made; one below it runs; with `--force` the refused step is run.
#[test]
fn an_unstable_fixed_time_step_is_refused_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let explicit = "numerics.heat_scheme=\"explicit\"";
    let sets = |dt: &str| {
        [
            "--set",
            COARSE,
            "--set",
            explicit,
            "--set",
            "run.end_time=0.02",
            "--set",
        ]
        .into_iter()
        .map(String::from)
        .chain([format!("numerics.time_step={dt}")])
        .collect::<Vec<String>>()
    };
    fn words(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }
    let unstable = sets("1e-2");
    let report = String::from_utf8_lossy(&check(&words(&unstable)).stdout).into_owned();
    let warning = report
        .lines()
        .find(|l| l.starts_with("warning: the fixed time step exceeds"))
        .unwrap_or_else(|| panic!("no warning in: {report}"));
    let limit = &warning[warning.find('(').unwrap() + 1..warning.find(" s)").unwrap()];

    let out = tmp.path().join("out");
    let o = run(&out, &words(&unstable));
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    for part in ["numerics.time_step:", "1e-2 s", limit, "--force"] {
        assert!(message.contains(part), "{part} not in: {message}");
    }
    assert!(!out.exists(), "a refused run made its output directory");

    let stable = sets(&format!("{:e}", 0.5 * limit.parse::<f64>().unwrap()));
    let o = run(&out, &words(&stable));
    assert!(o.status.success(), "{}", stderr(&o));

    let forced = tmp.path().join("forced");
    let o = run(&forced, &[&words(&unstable)[..], &["--force"]].concat());
    assert!(matches!(o.status.code(), Some(0 | 3)), "{}", stderr(&o));
    assert!(read_summary(&forced)["steps"].as_u64().unwrap() >= 2);
}

/// More than 1e9 steps is refused naming the key; `--force` lifts the cap (the run starts and
/// writes its first snapshots).
#[test]
fn force_lifts_the_step_cap() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let sets = [
        "--set",
        COARSE,
        "--set",
        "numerics.time_step=1e-10",
        "--set",
        "run.end_time=1",
    ];
    let o = run(&out, &sets);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(message.contains("numerics.time_step:"), "{message}");
    assert!(message.contains("--force"), "{message}");

    let child = command(&out, &[&sets[..], &["--force"]].concat())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_snapshots(&out, 1);
    kill(child);
}

/// A symbolic link planted as `vtk/` is not followed: the run is refused naming it (exit 2),
/// and with `--overwrite` the link is replaced by a directory; its target stays empty.
#[test]
fn a_symlink_planted_as_the_vtk_directory_is_not_followed() {
    let tmp = tempfile::tempdir().unwrap();
    let victim = tmp.path().join("victim");
    fs::create_dir(&victim).unwrap();
    let out = tmp.path().join("out");
    fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("vtk")).unwrap();
    let sets = ["--set", COARSE, "--set", "run.end_time=0.01"];
    let o = run(&out, &sets);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(
        message.contains("(vtk)") && message.contains("--overwrite"),
        "{message}"
    );
    assert_eq!(fs::read_dir(&victim).unwrap().count(), 0);

    let o = run(&out, &[&sets[..], &["--overwrite"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read_dir(&victim).unwrap().count(), 0);
    assert!(fs::symlink_metadata(out.join("vtk")).unwrap().is_dir());
    assert_eq!(fs::read_dir(out.join("vtk")).unwrap().count(), 2);
}
