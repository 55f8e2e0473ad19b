//! `pddo crosscheck heat|fipy|skfem SCENE`: the heat-conduction cross-check against FiPy
//! (finite volumes) and scikit-fem (finite elements), and `pddo crosscheck openfoam SCENE`: the
//! two-fluid flow cross-check against OpenFOAM's interFoam (VOF; generated case, serial run,
//! interface metrics, field differences), both run by the Python package of `python/`
//! (`python -m pddo.checks`, which drives pddo through its bindings, the external solvers,
//! the phase-aware MLS comparison of `compare` and the plots; `pddo.checks.openfoam` for OpenFOAM).
//!
//! This module validates the scene first (the same errors and exit code 2 as `pddo run`), then
//! finds the interpreter and runs the module as a subprocess with the arguments of the chosen
//! solvers, passing its exit status through: 0 agreement within the tolerances, 1 worse, 2
//! invalid input (3 when OpenFOAM or pddo fails during the openfoam cross-check).
//!
//! `--threads N` reaches the subprocess as `RAYON_NUM_THREADS=N`, the pool size of the pddo
//! bindings the Python side runs (without it, rayon's default: all cores).
//!
//! Interpreter: `--python PATH`, else `$PDDO_PYTHON`, else the `.venv/bin/python` of the
//! repository the binary was built in (`scripts/setup.sh` makes it), else `.venv/bin/python` in
//! the working directory, else `python3` on the PATH.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Which external solvers run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Solvers {
    /// FiPy and scikit-fem.
    Heat,
    /// FiPy only (finite volumes).
    Fipy,
    /// scikit-fem only (finite elements).
    Skfem,
    /// OpenFOAM interFoam (two-fluid flow scenes).
    Openfoam,
}

impl Solvers {
    fn name(self) -> &'static str {
        match self {
            Solvers::Heat => "heat",
            Solvers::Fipy => "fipy",
            Solvers::Skfem => "skfem",
            Solvers::Openfoam => "openfoam",
        }
    }
}

/// What the Python side is asked to do.
#[derive(Debug, Clone)]
pub struct Request {
    pub solvers: Solvers,
    pub scene: PathBuf,
    pub out: Option<PathBuf>,
    pub tolerance: f64,
    pub metric: String,
    pub cells: Vec<usize>,
    pub set: Vec<String>,
    pub steps_per_output: usize,
    /// heat: cells of the scikit-fem reference where there is no analytic solution.
    pub reference_cells: Option<usize>,
    /// openfoam: largest relative difference of the equivalent radii.
    pub radius_tolerance: f64,
    /// openfoam: largest relative difference of the late pressure jumps.
    pub jump_tolerance: f64,
    /// openfoam, wetting scenes: largest difference of the contact angles (degrees).
    pub angle_tolerance: f64,
    /// openfoam, wetting scenes: largest relative difference of the cap heights.
    pub height_tolerance: f64,
    /// openfoam: passes of the smoothed CSF curvature (0: interFoam's own).
    pub curvature_smoothing: u32,
    /// openfoam: MPI processes of OpenFOAM (1: serial).
    pub processes: u32,
    pub quiet: bool,
    /// Worker threads of pddo's side (`pddo --threads`); None: the environment's or all cores.
    pub threads: Option<usize>,
}

/// Why the cross-check could not run (its own exit status is passed through otherwise).
#[derive(Debug, thiserror::Error)]
pub enum CrosscheckError {
    #[error("cannot start {python}: {source} (run scripts/setup.sh to create .venv with the pddo package, or pass --python)")]
    Spawn { python: PathBuf, source: std::io::Error },
    #[error("{python} -m pddo.checks was stopped by a signal")]
    Signal { python: PathBuf },
}

/// The interpreter that has the `pddo` package.
pub fn python(explicit: Option<&Path>) -> PathBuf {
    if let Some(p) = explicit {
        return p.to_path_buf();
    }
    if let Some(p) = std::env::var_os("PDDO_PYTHON").filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    let built_in = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let local = PathBuf::from(".venv/bin/python");
    [built_in, local]
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| PathBuf::from("python3"))
}

/// The arguments of `python -m pddo.checks` for a request.
pub fn arguments(request: &Request) -> Vec<String> {
    let mut args = vec![
        "-m".to_string(),
        "pddo.checks".to_string(),
        request.solvers.name().to_string(),
        request.scene.display().to_string(),
    ];
    if request.solvers == Solvers::Openfoam {
        args.push(format!("--radius-tolerance={:e}", request.radius_tolerance));
        args.push(format!("--jump-tolerance={:e}", request.jump_tolerance));
        args.push(format!("--angle-tolerance={:e}", request.angle_tolerance));
        args.push(format!("--height-tolerance={:e}", request.height_tolerance));
        args.push(format!("--curvature-smoothing={}", request.curvature_smoothing));
        args.push(format!("--processes={}", request.processes));
    } else {
        args.push(format!("--tolerance={:e}", request.tolerance));
        args.push(format!("--metric={}", request.metric));
        args.push(format!("--steps-per-output={}", request.steps_per_output));
        if let Some(cells) = request.reference_cells {
            args.push(format!("--reference-cells={cells}"));
        }
    }
    if let Some(out) = &request.out {
        args.push(format!("--out={}", out.display()));
    }
    if !request.cells.is_empty() {
        let cells: Vec<String> = request.cells.iter().map(usize::to_string).collect();
        args.push(format!("--cells={}", cells.join(",")));
    }
    for s in &request.set {
        args.push(format!("--set={s}"));
    }
    if request.quiet {
        args.push("--quiet".to_string());
    }
    args
}

/// The subprocess of a request: `python` with its arguments and, for `--threads`, the pool size.
pub fn command(request: &Request, python: &Path) -> Command {
    let mut command = Command::new(python);
    command.args(arguments(request));
    if let Some(n) = request.threads {
        command.env("RAYON_NUM_THREADS", n.to_string());
    }
    command
}

/// Run the Python cross-check; its exit status.
pub fn run(request: &Request, python: &Path) -> Result<i32, CrosscheckError> {
    let status = command(request, python)
        .status()
        .map_err(|source| CrosscheckError::Spawn {
            python: python.to_path_buf(),
            source,
        })?;
    status.code().ok_or_else(|| CrosscheckError::Signal {
        python: python.to_path_buf(),
    })
}
