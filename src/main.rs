//! `pddo` command line: run a scene, check a scene, benchmark, cross-check heat conduction,
//! study accuracy against cost over a grid of parameters.
//!
//! Exit codes: 0 ok; 2 invalid input or a refused output directory (the message names the file,
//! the key and the problem); 3 numerical failure (NaN or blow-up; the outputs written before it
//! are kept); 130 interrupted (SIGINT or SIGTERM: a final snapshot, and the command that
//! continues the run); 1 an I/O error (a write error during a run: summary.json
//! `"status": "io_error"`, the HDF5 file left `.partial`) and other errors.

use clap::{Parser, Subcommand};
use pddo::output::dir::{DirError, Existing, OutputDir};
use pddo::output::restart::RestartState;
use pddo::solver::plan::Caps;
use pddo::solver::run::{Progress, RunError};
use pddo::solver::Simulation;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Counts the live heap bytes for the memory column of `pddo bench --scene`.
#[global_allocator]
static HEAP: pddo_cli::heap::CountingAllocator = pddo_cli::heap::CountingAllocator;

#[derive(Parser)]
#[command(name = "pddo", version, about = "PDDO multiphase flow solver")]
struct Cli {
    /// Worker threads, 1 to 4 x the cores (default: RAYON_NUM_THREADS, else all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write VTK, HDF5 and summary.json. The output directory is locked for
    /// the run (DIR/.pddo.lock): a second run on it is refused. SIGINT or SIGTERM ends the run
    /// after the current step with a final snapshot, summary.json "status": "interrupted", the
    /// command that continues it and exit code 130.
    Run {
        /// The scene file (TOML; keys in docs/scenes.md).
        scene: PathBuf,
        /// Output directory (default runs/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the results of an earlier run in the output directory (NAME.pvd, vtk/*.vtu,
        /// NAME.h5, .NAME.h5.partial, summary.json; other files are kept). Without it such a
        /// directory is refused. This holds for a restart too, which may never write into its
        /// source's directory.
        #[arg(long)]
        overwrite: bool,
        /// Override a scene key by its dotted path, value in TOML syntax (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Continue from the last snapshot of a run (its output directory or HDF5 file, also
        /// the `.partial` file of a stopped run) to the scene's end time, into another
        /// directory than the run's own.
        #[arg(long, value_name = "RUN")]
        restart: Option<PathBuf>,
        /// With --restart: the time of the snapshot to continue from (default the last).
        #[arg(long, value_name = "T", requires = "restart")]
        restart_time: Option<f64>,
        /// At the end (also of a failed run), draw series.png and snapshot.png into the output
        /// directory, as `pddo plot` does.
        #[arg(long)]
        plot: bool,
        /// Refuse the scene when its memory estimate exceeds BYTES (suffixes K, M, G, T:
        /// powers of 1024, e.g. 500M, 2G).
        #[arg(long, value_name = "BYTES", value_parser = bytes)]
        max_memory: Option<f64>,
        /// Run a fixed numerics.time_step above the smallest stability limit, and more than 1e9
        /// steps or 1e5 snapshots, which are refused without it.
        #[arg(long)]
        force: bool,
    },
    /// Draw a run's pictures: series.png (each summary.json series against time) and
    /// snapshot.png (the last snapshot by phase, velocity arrows), with python -m pddo.plot.
    Plot {
        /// The run's output directory.
        run: PathBuf,
        /// Python interpreter with the pddo package (default as crosscheck).
        #[arg(long)]
        python: Option<PathBuf>,
    },
    /// Print the enabled terms, allocated fields, time-step limits and point counts.
    Check {
        /// The scene file (TOML; keys in docs/scenes.md).
        scene: PathBuf,
        /// Override a scene key by its dotted path, value in TOML syntax (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Refuse the scene when its memory estimate exceeds BYTES (as for run).
        #[arg(long, value_name = "BYTES", value_parser = bytes)]
        max_memory: Option<f64>,
    },
    /// Cross-check a heat-only scene against FiPy and/or scikit-fem, or a two-fluid flow scene
    /// against OpenFOAM interFoam (runs python -m pddo.checks).
    Crosscheck {
        /// heat = FiPy and scikit-fem; openfoam = interFoam.
        #[arg(value_enum)]
        solvers: pddo_cli::commands::crosscheck::Solvers,
        /// The scene file (TOML; keys in docs/scenes.md).
        scene: PathBuf,
        /// Report directory (default runs/crosscheck-NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Largest accepted difference (K) between any two solvers, and from the analytic solution.
        #[arg(long, default_value_t = 1e-3)]
        tolerance: f64,
        /// Norm of the tolerance.
        #[arg(long, default_value = "linf", value_parser = ["linf", "l2", "l1"])]
        metric: String,
        /// Resolutions: cells across Lx (comma-separated); default the scene's spacing.
        #[arg(long, value_delimiter = ',')]
        cells: Vec<usize>,
        /// Override a scene key by its dotted path, value in TOML syntax (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Time steps of FiPy and scikit-fem per output interval.
        #[arg(long, default_value_t = 20)]
        steps_per_output: usize,
        /// heat: cells of the scikit-fem reference run where the scene has no analytic
        /// solution (default twice the finest of --cells).
        #[arg(long)]
        reference_cells: Option<usize>,
        /// openfoam: largest relative difference of the equivalent radii at the end time.
        #[arg(long, default_value_t = 0.005)]
        radius_tolerance: f64,
        /// openfoam: largest relative difference of the late pressure jumps.
        #[arg(long, default_value_t = 0.05)]
        jump_tolerance: f64,
        /// openfoam, wetting scenes: largest difference of the contact angles (degrees).
        #[arg(long, default_value_t = 3.0)]
        angle_tolerance: f64,
        /// openfoam, wetting scenes: largest relative difference of the cap heights.
        #[arg(long, default_value_t = 0.05)]
        height_tolerance: f64,
        /// openfoam: N > 0 runs interThermocapillaryFoam (isothermal) with the CSF curvature of
        /// alpha smoothed N times, instead of interFoam (no wetting walls).
        #[arg(long, default_value_t = 0)]
        curvature_smoothing: u32,
        /// openfoam: MPI processes of OpenFOAM (1: serial; more: decomposePar, mpirun -np N
        /// --allow-run-as-root --oversubscribe, reconstructPar).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
        processes: u32,
        /// Python interpreter with the pddo package (default: PDDO_PYTHON, else .venv/bin/python).
        #[arg(long)]
        python: Option<PathBuf>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
    },
    /// Run a scene over a grid of parameters: metric error, wall time and memory of each run,
    /// study.csv, study.json and plots (python -m pddo.study).
    Study {
        /// The scene file (TOML; keys in docs/scenes.md).
        scene: PathBuf,
        /// A parameter and its values, e.g. domain.spacing=0.02,0.01,0.005 (repeatable: grid).
        #[arg(long = "param", value_name = "KEY=V1,V2,...", required = true)]
        param: Vec<String>,
        /// contact_angle | marangoni_traction | migration_plateau | pressure_jump | radius
        /// (default: the scene's natural one).
        #[arg(long)]
        metric: Option<String>,
        /// The analytic target, or the finest run.
        #[arg(long, value_enum, default_value = "analytic")]
        reference: pddo_cli::commands::study::Reference,
        /// Override a scene key by its dotted path, value in TOML syntax (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Study directory (default studies/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Python interpreter with the pddo package, for the plots (default as crosscheck).
        #[arg(long)]
        python: Option<PathBuf>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Passed to every run: a fixed numerics.time_step above its stability limit runs, and
        /// the step and snapshot caps are lifted (see `pddo run --force`).
        #[arg(long)]
        force: bool,
    },
    /// Benchmark the heat step at several point counts, or a scene at several spacings, on 1 and 2 threads.
    Bench {
        /// Benchmark this scene (timed by part) instead of the heat step.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// Spacings of the scene benchmark (default: the scene's own).
        #[arg(long, value_delimiter = ',')]
        spacings: Vec<f64>,
        /// Steps per measurement of the scene benchmark.
        #[arg(long, default_value_t = 100)]
        steps: usize,
        /// Also run the scene with each of its effects switched off (the cost of each effect).
        #[arg(long)]
        ablate: bool,
        /// Fluid point counts.
        #[arg(long, value_delimiter = ',', default_values_t = [10_000usize, 100_000, 1_000_000])]
        points: Vec<usize>,
        /// Repetitions per measurement (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Thread counts to compare.
        #[arg(long, value_delimiter = ',', default_values_t = [1usize, 2])]
        threads: Vec<usize>,
        /// Compare the scene's throughput with this other pddo binary's, interleaved (`pddo run`
        /// of both, `--steps` steps each; point-steps/s from their summary.json).
        #[arg(long, value_name = "OLD_PDDO", requires = "scene", conflicts_with = "ablate")]
        baseline: Option<PathBuf>,
        /// Measure the machine's limits instead: the STREAM triad bandwidth and the FMA peak
        /// per thread count (the roofline of docs/performance.md).
        #[arg(long, conflicts_with = "scene")]
        machine: bool,
        /// With --scene: each counted pass of the step against the machine's limits (flops and
        /// bytes per point-step, the nearer limit and the fraction of it reached).
        #[arg(long, requires = "scene", conflicts_with_all = ["ablate", "baseline"])]
        roofline: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The main thread is one of the workers: with one thread no loop is handed to another
    // thread and waited for.
    let mut pool = rayon::ThreadPoolBuilder::new().use_current_thread();
    if let Some(n) = cli.threads {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        if n == 0 || n > 4 * cores {
            eprintln!(
                "error: --threads {n}: must be from 1 to 4 x the {cores} cores ({})",
                4 * cores
            );
            return ExitCode::from(2);
        }
        pool = pool.num_threads(n);
    }
    if let Err(e) = pool.build_global() {
        let what = cli
            .threads
            .map_or_else(|| "the thread pool".to_string(), |n| format!("--threads {n}"));
        eprintln!("error: {what}: {e}");
        return ExitCode::from(2);
    }
    match cli.command {
        Command::Run {
            scene,
            out,
            overwrite,
            set,
            quiet,
            restart,
            restart_time,
            plot,
            max_memory,
            force,
        } => run(RunArgs {
            scene,
            out,
            overwrite,
            set,
            quiet,
            restart: restart.map(|r| (r, restart_time)),
            plot,
            threads: cli.threads,
            max_memory,
            force,
        }),
        Command::Check {
            scene,
            set,
            max_memory,
        } => check(scene, &set, max_memory),
        Command::Plot { run, python } => match draw(&run, python.as_deref()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(code) => code,
        },
        Command::Crosscheck {
            solvers,
            scene,
            out,
            tolerance,
            metric,
            cells,
            set,
            steps_per_output,
            reference_cells,
            radius_tolerance,
            jump_tolerance,
            angle_tolerance,
            height_tolerance,
            curvature_smoothing,
            processes,
            python,
            quiet,
        } => crosscheck(
            pddo_cli::commands::crosscheck::Request {
                solvers,
                scene,
                out,
                tolerance,
                metric,
                cells,
                set,
                steps_per_output,
                reference_cells,
                radius_tolerance,
                jump_tolerance,
                angle_tolerance,
                height_tolerance,
                curvature_smoothing,
                processes,
                quiet,
                threads: cli.threads,
            },
            python,
        ),
        Command::Study {
            scene,
            param,
            metric,
            reference,
            set,
            out,
            python,
            quiet,
            force,
        } => study(
            StudyArgs {
                scene,
                metric,
                reference,
                set,
                out,
                python,
                quiet,
                force,
                threads: cli.threads,
            },
            &param,
        ),
        Command::Bench {
            scene,
            spacings,
            steps,
            ablate,
            points,
            repeats,
            threads,
            baseline,
            machine,
            roofline,
        } => match match (scene, baseline) {
            (Some(path), None) if roofline => {
                pddo_cli::commands::bench::roofline(&path, &spacings, steps, &threads, repeats)
            }
            _ if machine => pddo_cli::commands::machine::limits(&threads, repeats, 1.0)
                .map(|l| pddo_cli::commands::machine::table(&l, repeats))
                .map_err(|e| e.into()),
            (Some(path), Some(old)) => std::env::current_exe().map_err(|e| e.into()).and_then(|current| {
                pddo_cli::commands::baseline::compare(&pddo_cli::commands::baseline::Comparison {
                    scene: &path,
                    spacings: &spacings,
                    steps,
                    threads: &threads,
                    repeats,
                    baseline: &old,
                    current,
                })
            }),
            (Some(path), None) => {
                pddo_cli::commands::bench::scene(&path, &spacings, steps, &threads, ablate, repeats)
            }
            (None, _) => pddo_cli::commands::bench::heat(&points, repeats, &threads),
        } {
            Ok(table) => {
                println!("{table}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
    }
}

/// The options of `pddo run`.
struct RunArgs {
    /// The scene file (TOML; keys in docs/scenes.md).
    scene: PathBuf,
    out: Option<PathBuf>,
    overwrite: bool,
    set: Vec<String>,
    quiet: bool,
    restart: Option<(PathBuf, Option<f64>)>,
    threads: Option<usize>,
    plot: bool,
    max_memory: Option<f64>,
    force: bool,
}

impl RunArgs {
    fn caps(&self) -> Caps {
        Caps {
            max_memory: self.max_memory,
            bounded_steps: !self.force,
        }
    }

    /// The flags a continued run repeats besides --threads and --set.
    fn flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        if self.quiet {
            flags.push("--quiet".to_string());
        }
        if self.force {
            flags.push("--force".to_string());
        }
        if let Some(bytes) = self.max_memory {
            flags.extend(["--max-memory".to_string(), format!("{bytes:.0}")]);
        }
        flags
    }
}

/// A byte count with an optional suffix K, M, G or T (powers of 1024; a trailing B or iB is
/// allowed): `500M`, `2G`, `1.5GiB`, `4096`.
fn bytes(text: &str) -> Result<f64, String> {
    let lower = text.trim().to_ascii_lowercase();
    let digits = lower
        .strip_suffix("ib")
        .or_else(|| lower.strip_suffix('b'))
        .unwrap_or(&lower);
    let (number, scale) = match digits.char_indices().last() {
        Some((i, unit @ ('k' | 'm' | 'g' | 't'))) => {
            let power = "kmgt".find(unit).expect("a unit") as i32 + 1;
            (&digits[..i], 1024f64.powi(power))
        }
        _ => (digits, 1.0),
    };
    match number.parse::<f64>() {
        Ok(n) if n > 0.0 && (n * scale).is_finite() => Ok(n * scale),
        _ => Err(format!(
            "{text:?} is not a positive size in bytes (a number with an optional suffix K, M, G \
             or T, e.g. 500M, 2G)"
        )),
    }
}

/// `pddo plot`: the pictures of a run, or the exit code of why not (2 no run there, 1 Python).
fn draw(run: &Path, python: Option<&Path>) -> Result<(), ExitCode> {
    if !run.join("summary.json").is_file() {
        eprintln!(
            "error: {}: no summary.json: not the output directory of a pddo run",
            run.display()
        );
        return Err(ExitCode::from(2));
    }
    match pddo_cli::commands::plot::plot(&pddo_cli::commands::crosscheck::python(python), run) {
        Ok(paths) => {
            for p in paths {
                eprintln!("wrote {}", p.display());
            }
            Ok(())
        }
        Err(e) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(1))
        }
    }
}

fn run(args: RunArgs) -> ExitCode {
    let caps = args.caps();
    let scene = match pddo::load_scene_within(&args.scene, &args.set, &caps) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let name = scene.name.clone();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&name));
    let progress = if args.quiet {
        Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        Progress::Bar
    } else {
        Progress::Lines
    };
    let built = match &args.restart {
        None => Simulation::within(scene, None, &caps).map_err(|e| e.to_string()),
        Some((source, time)) => restart_simulation(source, *time, &out, scene, &caps),
    }
    .and_then(|sim| match args.force {
        true => Ok(sim),
        false => sim
            .require_stable_time_step()
            .map(|()| sim)
            .map_err(|e| e.to_string()),
    });
    let mut sim = match built {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let existing = if args.overwrite {
        Existing::Replace
    } else {
        Existing::Refuse
    };
    let dir = match OutputDir::claim(&out, &name, existing) {
        Ok(dir) => dir,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(if matches!(e, DirError::Io { .. }) { 1 } else { 2 });
        }
    };
    let stop = match pddo_cli::interrupt::stop_on_signals() {
        Ok(stop) => stop,
        Err(e) => {
            eprintln!("error: cannot handle SIGINT and SIGTERM: {e}");
            return ExitCode::from(1);
        }
    };
    if !sim.operators.degenerate.is_empty() {
        eprintln!(
            "warning: {} point families are degenerate (pseudo-inverse fallback)",
            sim.operators.degenerate.len()
        );
    }
    match pddo::solver::run::run_in(&mut sim, &dir, progress, &stop) {
        Ok(report) if report.interrupted => {
            eprintln!(
                "interrupted at t = {} s: the last snapshot and summary.json are in {}; to \
                 continue the run:\n  {}",
                sim.time,
                out.display(),
                pddo_cli::interrupt::continue_command(
                    args.threads,
                    &args.scene,
                    &args.set,
                    &args.flags(),
                    &out
                )
            );
            ExitCode::from(130)
        }
        Ok(report) => {
            if !args.quiet {
                let s = &report.summary;
                eprintln!(
                    "done: {} steps, {:.2} s wall, {:.3e} point-steps/s; results in {}",
                    s["steps"],
                    s["wall_seconds"].as_f64().unwrap_or(0.0),
                    s["point_steps_per_second"].as_f64().unwrap_or(0.0),
                    out.display()
                );
            }
            match args.plot.then(|| draw(&out, None)) {
                Some(Err(code)) => code,
                _ => ExitCode::SUCCESS,
            }
        }
        Err(RunError::Numerical(e)) => {
            eprintln!("error: {e}");
            eprintln!(
                "the snapshots written before the failure are kept in {}",
                out.display()
            );
            if args.plot {
                let _ = draw(&out, None);
            }
            ExitCode::from(3)
        }
        Err(e @ RunError::Output(_)) => {
            eprintln!("error: {e}");
            eprintln!(
                "the run stopped at this write error; the snapshots written whole are kept in {} \
                 (the HDF5 file as .{name}.h5.partial), summary.json says \"status\": \"io_error\"",
                out.display()
            );
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// The simulation at the last snapshot of `source` (or the one at `time`), refused when the
/// outputs would replace it.
fn restart_simulation(
    source: &Path,
    time: Option<f64>,
    out: &Path,
    scene: pddo::scene::Scene,
    caps: &Caps,
) -> Result<Simulation, String> {
    let state = RestartState::load(source, time, &scene).map_err(|e| e.to_string())?;
    let source_dir = state.source.parent().and_then(|d| d.canonicalize().ok());
    if source_dir.is_some() && source_dir == out.canonicalize().ok() {
        return Err(format!(
            "--out {}: the restart's source {} is in it and the run would replace it; choose \
             another output directory",
            out.display(),
            state.source.display()
        ));
    }
    Simulation::within(scene, Some(&state), caps).map_err(|e| e.to_string())
}

fn check(path: PathBuf, set: &[String], max_memory: Option<f64>) -> ExitCode {
    let caps = Caps {
        max_memory,
        ..Caps::default()
    };
    match pddo::load_scene_within(&path, set, &caps).and_then(|scene| Simulation::within(scene, None, &caps))
    {
        Ok(sim) => {
            print!("{}", pddo_cli::commands::check::report(&sim));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn crosscheck(request: pddo_cli::commands::crosscheck::Request, python: Option<PathBuf>) -> ExitCode {
    if let Err(e) = pddo::load_scene(&request.scene, &request.set) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    for (key, value) in [
        ("--tolerance", request.tolerance),
        ("--radius-tolerance", request.radius_tolerance),
        ("--jump-tolerance", request.jump_tolerance),
        ("--angle-tolerance", request.angle_tolerance),
        ("--height-tolerance", request.height_tolerance),
    ] {
        if !(value > 0.0 && value.is_finite()) {
            eprintln!("error: {key}: must be a positive number, got {value}");
            return ExitCode::from(2);
        }
    }
    if request.steps_per_output == 0 {
        eprintln!("error: --steps-per-output: must be at least 1");
        return ExitCode::from(2);
    }
    if request.reference_cells.is_some_and(|n| n < 4) {
        eprintln!("error: --reference-cells: must be at least 4");
        return ExitCode::from(2);
    }
    let python = pddo_cli::commands::crosscheck::python(python.as_deref());
    match pddo_cli::commands::crosscheck::run(&request, &python) {
        Ok(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// The options of `pddo study`.
struct StudyArgs {
    /// The scene file (TOML; keys in docs/scenes.md).
    scene: PathBuf,
    metric: Option<String>,
    reference: pddo_cli::commands::study::Reference,
    set: Vec<String>,
    out: Option<PathBuf>,
    python: Option<PathBuf>,
    quiet: bool,
    force: bool,
    threads: Option<usize>,
}

fn study(args: StudyArgs, param: &[String]) -> ExitCode {
    let params: Result<Vec<_>, _> = param
        .iter()
        .map(|p| pddo_cli::commands::study::parse_param(p))
        .collect();
    let params = match params {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let name = match pddo::load_scene(&args.scene, &args.set) {
        Ok(s) => s.name,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let request = pddo_cli::commands::study::Request {
        out: args.out.unwrap_or_else(|| PathBuf::from("studies").join(name)),
        scene: args.scene,
        params,
        metric: args.metric,
        reference: args.reference,
        set: args.set,
        quiet: args.quiet,
        force: args.force,
        threads: args.threads,
    };
    let exe = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot find the pddo executable: {e}");
            return ExitCode::from(1);
        }
    };
    let study = match pddo_cli::commands::study::run(&request, &exe) {
        Ok(s) => s,
        Err(
            e @ (pddo_cli::commands::study::StudyError::Scene(_)
            | pddo_cli::commands::study::StudyError::Refused(_)),
        ) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    if !request.quiet {
        eprint!("{}", pddo_cli::commands::study::csv(&study));
    }
    let python = pddo_cli::commands::crosscheck::python(args.python.as_deref());
    let json = request.out.join("study.json");
    match std::process::Command::new(&python)
        .args(["-m", "pddo.study"])
        .arg(&json)
        .status()
    {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(_) => {
            eprintln!(
                "error: {} -m pddo.study {} failed (study.csv and study.json are written)",
                python.display(),
                json.display()
            );
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: cannot start {}: {e} (study.csv and study.json are written; run scripts/setup.sh for the plots)", python.display());
            ExitCode::from(1)
        }
    }
}
