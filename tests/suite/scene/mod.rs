//! Scene files: the good and bad scene collections, defaults, `to_toml` round trips, `--set`
//! overrides and the refusal of effects the solver cannot simulate yet.

mod derive;

use std::fs;
use std::path::{Path, PathBuf};

use pddo::physics::gravity::Gravity;
use pddo::physics::surface_tension::SurfaceTension;
use pddo::physics::wetting::Wetting;
use pddo::scene::*;

fn scenes_dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(kind)
}

/// The `.toml` files of `dir`, sorted.
fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The `.toml` files of `tests/scenes/KIND`, sorted.
fn scene_files(kind: &str) -> Vec<PathBuf> {
    toml_files(&scenes_dir(kind))
}

/// Asserts that there are at least `at_least` of `files` (`what` names them) and that every one
/// loads.
fn assert_all_load(files: &[PathBuf], at_least: usize, what: &str) {
    assert!(
        files.len() >= at_least,
        "expected at least {at_least} {what}, found {}",
        files.len()
    );
    let failures: Vec<String> = files
        .iter()
        .filter_map(|p| Scene::load(p).err().map(|e| e.to_string()))
        .collect();
    assert!(failures.is_empty(), "{what} failed:\n{}", failures.join("\n"));
}

fn good(name: &str) -> Scene {
    let path = scenes_dir("good").join(format!("{name}.toml"));
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn good_path(name: &str) -> PathBuf {
    scenes_dir("good").join(format!("{name}.toml"))
}

fn overrides(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

fn load_with(name: &str, args: &[&str]) -> Result<Scene, SceneError> {
    Scene::load_with(&good_path(name), &overrides(args))
}

fn key_message(e: &SceneError) -> String {
    format!("{}: {}", e.key, e.message)
}

/// Every scene under `cases/` (the README's validation table and `cases/README.md` run them).
#[test]
fn every_shipped_case_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
    assert_all_load(&toml_files(&dir), 16, "cases");
}

#[test]
fn every_good_scene_loads() {
    assert_all_load(&scene_files("good"), 6, "good scenes");
}

#[test]
fn every_bad_scene_gives_its_expected_error() {
    let files = scene_files("bad");
    assert!(
        files.len() >= 20,
        "expected at least 20 bad scenes, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    for path in &files {
        let text = fs::read_to_string(path).expect("readable scene");
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# error: "))
            .unwrap_or_else(|| panic!("{}: first line must be `# error: KEY: MESSAGE`", path.display()));
        match pddo::load_scene(path, &[]) {
            Ok(_) => failures.push(format!("{}: loaded, expected `{expected}`", path.display())),
            Err(e) => {
                assert_eq!(e.file, *path);
                assert_eq!(e.to_string(), format!("{}: {}", path.display(), key_message(&e)));
                if key_message(&e) != expected {
                    failures.push(format!(
                        "{}:\n  expected `{expected}`\n  got      `{}`",
                        path.display(),
                        key_message(&e)
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn defaults_are_filled_in() {
    let s = good("minimal");
    assert_eq!(s.domain.size, [1.0, 1.0]);
    assert_eq!(s.domain.horizon, 3.0);
    assert_eq!(s.domain.wall_layers, 3);
    assert_eq!(s.description, None);
    for side in WallSide::ALL {
        assert_eq!(
            *s.walls.get(side),
            Wall {
                velocity: WallVelocity::NoSlip,
                temperature: WallTemperature::Insulated
            }
        );
    }
    assert_eq!(s.fluids[0].density, 1.0);
    assert_eq!(s.fluids[0].viscosity, None);
    assert!(s.regions.is_empty());
    assert_eq!(
        s.initial,
        Initial {
            velocity: [0.0, 0.0],
            temperature: None,
            perturbation: None
        }
    );
    assert_eq!(s.effects, Effects::default());
    assert_eq!(
        s.numerics,
        Numerics {
            time_step: None,
            cfl: 0.25,
            shifting: 0.1,
            shifting_speed: ShiftingSpeed::Family,
            density_diffusion: 0.0,
            density_variation: 0.01,
            mls_every: 20,
            mls_velocity: false,
            wall_extrapolation: WallExtrapolation::Linear,
            temperature_extrapolation: WallExtrapolation::Quadratic,
            bond_conductivity: BondConductivity::Series,
            heat_scheme: HeatScheme::Implicit,
            second_order_gradient: false,
            pressure_sum: PressureSum::Own,
            pressure_gradient: PressureGradient::Adjoint,
            pddo_weight: PddoWeight::Gaussian,
        }
    );
    // end_time = 0: the output interval defaults to 1.0.
    assert_eq!(
        s.run,
        Run {
            end_time: 0.0,
            output_interval: 1.0,
            outputs: vec![OutputFormat::Vtk, OutputFormat::Hdf5],
            vtk_encoding: VtkEncoding::Zlib,
        }
    );
    assert_eq!(s.lattice_counts(), [2, 2]);
}

#[test]
fn conduction_scene_values() {
    let s = good("conduction");
    assert_eq!(s.name, "conduction");
    assert_eq!(s.walls.bottom.temperature, WallTemperature::Dirichlet(300.0));
    assert_eq!(s.walls.top.temperature, WallTemperature::Dirichlet(280.0));
    assert_eq!(s.walls.left.temperature, WallTemperature::Insulated);
    assert_eq!(s.lattice_counts(), [20, 40]);
    assert_eq!(s.effects.enabled(), vec!["heat"]);
    assert_eq!(s.initial.temperature, Some(InitialTemperature::Uniform(290.0)));
    assert_eq!(s.run.output_interval, 0.5, "defaults to end_time");
    assert_eq!(s.fluids[0].conductivity, Some(0.15));
    assert!(pddo::load_scene(&good_path("conduction"), &[]).is_ok());
}

#[test]
fn two_materials_scene_values() {
    let s = good("two_materials");
    assert_eq!(s.fluid_index("copper"), Some(1));
    assert_eq!(s.fluid_index("lead"), None);
    assert_eq!(
        s.regions,
        vec![Region {
            fluid: 1,
            shape: Shape::Circle {
                center: [1.0e-3, 1.0e-3],
                radius: 4.0e-4
            }
        }]
    );
    assert_eq!(s.domain.wall_layers, 4);
    assert_eq!(s.numerics.time_step, Some(1.0e-6));
    assert_eq!(s.numerics.mls_every, 0);
    assert_eq!(s.run.outputs, vec![OutputFormat::Hdf5]);
    assert_eq!(s.run.output_interval, 1.0e-4);
}

#[test]
fn linear_temperature_and_other_scene_values() {
    let s = good("linear_temperature");
    let t = s.initial.temperature.expect("temperature given");
    assert_eq!(
        t,
        InitialTemperature::Linear {
            value: 300.0,
            at: [0.5, 0.25],
            gradient: [-10.0, 0.0]
        }
    );
    assert!((t.at([0.0, 0.0]) - 305.0).abs() < 1e-12);
    assert_eq!(s.numerics.wall_extrapolation, WallExtrapolation::Mirror);
    assert!(s.numerics.second_order_gradient);
    assert_eq!(s.lattice_counts(), [20, 10]);

    let s = good("lid_driven");
    assert_eq!(s.walls.top.velocity, WallVelocity::Moving([1.0e-3, 0.0]));
    assert_eq!(s.walls.bottom.velocity, WallVelocity::NoSlip);

    let s = good("free_slip_no_output");
    assert_eq!(s.walls.left.velocity, WallVelocity::FreeSlip);
    assert!(s.run.outputs.is_empty());
    assert_eq!(
        Gravity::of(&s),
        Some(&Gravity {
            acceleration: [0.0, -9.81]
        })
    );
}

#[test]
fn all_effects_scene_values() {
    let s = good("marangoni_all");
    assert_eq!(
        s.effects.enabled(),
        vec![
            "heat",
            "flow",
            "surface_tension",
            "wetting",
            "marangoni",
            "gravity"
        ]
    );
    let st = SurfaceTension::of(&s).expect("surface tension on");
    assert_eq!(st.temperature_coefficient, Some(-0.002));
    assert_eq!(st.reference_temperature, Some(290.0));
    let wetting = Wetting::of(&s).expect("wetting on");
    assert_eq!(wetting.fluid, 0);
    assert_eq!(wetting.walls, vec![WallSide::Bottom, WallSide::Left]);
    assert_eq!(s.lattice_counts(), [64, 64]);
    // The cap's centre lies below the bottom wall: partly outside the box is fine.
    assert_eq!(
        s.regions[1].shape,
        Shape::Circle {
            center: [1.44e-3, -5.0e-4],
            radius: 1.0e-3
        }
    );
}

#[test]
fn to_toml_round_trips_every_good_scene() {
    for path in scene_files("good") {
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = scene.to_toml();
        let again = Scene::from_toml_str(&text, &scene.source, &[])
            .unwrap_or_else(|e| panic!("{}: re-loading to_toml failed: {e}\n{text}", path.display()));
        assert_eq!(again, scene, "{}:\n{text}", path.display());
    }
}

#[test]
fn to_toml_spells_out_defaults() {
    let text = good("minimal").to_toml();
    for line in [
        "horizon = 3.0",
        "wall_layers = 3",
        "cfl = 0.25",
        "velocity = \"no-slip\"",
        "outputs = [\"vtk\", \"hdf5\"]",
    ] {
        assert!(text.contains(line), "missing `{line}` in\n{text}");
    }
}

#[test]
fn set_overrides_numbers_strings_and_arrays() {
    let s = load_with(
        "conduction",
        &[
            "domain.spacing=2.5e-5",
            "walls.top.velocity=\"free-slip\"",
            "run.outputs=[\"vtk\"]",
            "name = renamed",
        ],
    );
    // An unquoted string is not a TOML value.
    assert_eq!(
        key_message(&s.expect_err("unquoted string")),
        "--set name: `renamed` is not a valid TOML value (quote strings, e.g. --set 'walls.top.velocity=\"free-slip\"')"
    );
    let s = load_with(
        "conduction",
        &[
            "domain.spacing=2.5e-5",
            "walls.top.velocity=\"free-slip\"",
            "run.outputs=[\"vtk\"]",
            "name = \"renamed\"",
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.domain.spacing, 2.5e-5);
    assert_eq!(s.lattice_counts(), [40, 80]);
    assert_eq!(s.walls.top.velocity, WallVelocity::FreeSlip);
    assert_eq!(s.run.outputs, vec![OutputFormat::Vtk]);
    assert_eq!(s.name, "renamed");
}

#[test]
fn set_overrides_array_elements_by_index_and_by_name() {
    let s = load_with(
        "two_materials",
        &["fluids.1.density=500", "fluids.water.conductivity=0.5"],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.fluids[1].density, 500.0);
    assert_eq!(s.fluids[0].conductivity, Some(0.5));
    let s = load_with("two_materials", &["regions.0.circle.radius=2.0e-4"]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.regions[0].shape,
        Shape::Circle {
            center: [1.0e-3, 1.0e-3],
            radius: 2.0e-4
        }
    );
}

#[test]
fn set_creates_tables_and_applies_in_order() {
    let s = load_with(
        "lid_driven",
        &[
            "effects.gravity.acceleration=[0.0, -1.0]",
            "numerics.time_step=1e-3",
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        Gravity::of(&s),
        Some(&Gravity {
            acceleration: [0.0, -1.0]
        })
    );
    assert_eq!(s.numerics.time_step, Some(1e-3));
    let s = load_with(
        "lid_driven",
        &[
            "effects.heat={}",
            "fluids.0.conductivity=0.6",
            "fluids.water.heat_capacity=4e3",
            "initial.temperature=300",
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.effects.enabled(), vec!["heat", "flow"]);
    let s = load_with("minimal", &["run.end_time=1.0", "run.end_time=2.0"]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.run.end_time, 2.0);
    assert_eq!(s.run.output_interval, 2.0);
}

#[test]
fn set_errors() {
    let cases: &[(&str, &str)] = &[
        ("domain.spacing", "--set domain.spacing: expected KEY=VALUE, e.g. --set domain.spacing=4.5e-5"),
        ("fluids.5.density=1", "--set fluids.5.density: index 5 is out of range: `fluids` has 2 element(s)"),
        ("fluids.2=1", "--set fluids.2: index 2 is out of range: `fluids` has 2 element(s)"),
        (
            "fluids.lead.density=1",
            "--set fluids.lead.density: no element of `fluids` is named \"lead\"; names are: \"water\", \"copper\"",
        ),
        ("domain.spacing.x=1", "--set domain.spacing.x: `domain.spacing` is a float, not a table"),
        ("name.x.y=1", "--set name.x.y: `name` is a string, not a table"),
        ("domain..spacing=1", "--set domain..spacing: the key has an empty part; write it as a dotted path like domain.spacing"),
        ("=1", "--set : the key has an empty part; write it as a dotted path like domain.spacing"),
        ("domain.spacing=[1,", "--set domain.spacing: `[1,` is not a valid TOML value (quote strings, e.g. --set 'walls.top.velocity=\"free-slip\"')"),
        // After the overrides, the scene is validated as usual.
        (
            "domain.spacing=1e-300",
            "domain.size[0]: must span at most 1e7 lattice spacings, got 0.002 / 1e-300 = 2e297",
        ),
        ("domain.spacing=-1e-4", "domain.spacing: must be > 0, got -0.0001"),
        ("domain.spacin=1e-4", "domain.spacin: unknown key; expected one of: size, spacing, horizon, wall_layers, periodic"),
        ("effects.heat.rate=1", "effects.heat.rate: unknown key; this table takes no keys"),
    ];
    for (arg, expected) in cases {
        let e = load_with("two_materials", &[arg]).expect_err(arg);
        assert_eq!(e.file, good_path("two_materials"));
        assert_eq!(key_message(&e), *expected, "--set {arg}");
    }
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let path = scenes_dir("good").join("no_such_scene.toml");
    let e = Scene::load(&path).expect_err("file does not exist");
    assert_eq!(e.file, path);
    assert_eq!(e.key, "(file)");
    assert!(
        e.message.starts_with("cannot read the scene file: "),
        "{}",
        e.message
    );
    assert!(e
        .to_string()
        .starts_with(&format!("{}: (file): ", path.display())));
    assert!(pddo::load_scene(&path, &[]).is_err());
}

#[test]
fn errors_display_file_key_and_message() {
    let e = SceneError::new("a/b.toml", "domain.spacing", "must be > 0, got -1.0");
    assert_eq!(e.to_string(), "a/b.toml: domain.spacing: must be > 0, got -1.0");
}

/// A scene built from text, with `body` appended after a one-fluid base.
fn from_text(body: &str) -> Result<Scene, SceneError> {
    let text = format!(
        "name = \"t\"\n[domain]\nsize = [1.0, 1.0]\nspacing = 0.1\n[[fluids]]\nname = \"a\"\ndensity = 1.0\n\
         conductivity = 1.0\nheat_capacity = 1.0\n[run]\nend_time = 1.0\n{body}"
    );
    Scene::from_toml_str(&text, Path::new("inline.toml"), &[])
}

#[test]
fn checks_from_inline_text() {
    let cases: &[(&str, &str)] = &[
        (
            "[effects.heat]\n[initial]\ntemperature = { value = 1.0, at = [0.0, 0.0], gradient = [-10.0, 0.0] }",
            "initial.temperature: the linear profile falls to -9.0 K at [1.0, 0.0] in the box; temperatures must be > 0 K",
        ),
        ("[initial]\ntemperature = { value = 300.0, at = [0.0, 0.0] }", "initial.temperature: expected a temperature in K or a table { value, at, gradient }"),
        ("[walls.top]\ntemperature = \"cold\"", "walls.top.temperature: unknown wall temperature \"cold\"; expected a number (K) or \"insulated\""),
        ("[walls.top]\nvelocity = 3", "walls.top.velocity: expected \"no-slip\", \"free-slip\", a velocity [u, v] or { slip_length = L }"),
        ("[walls.top]\nvelocity = { slip_length = -1e-3 }", "walls.top.velocity.slip_length: must be > 0, got -0.001"),
        ("[walls.top]\nvelocity = { slip = 1e-3 }", "walls.top.velocity: expected \"no-slip\", \"free-slip\", a velocity [u, v] or { slip_length = L }"),
        ("[walls.top]\nvelocity = \"partial\"", "walls.top.velocity: unknown wall velocity \"partial\"; expected \"no-slip\", \"free-slip\", [u, v] or { slip_length = L }"),
        ("[walls.front]", "walls.front: unknown key; expected one of: bottom, top, left, right"),
        ("[numerics]\nwall_extrapolation = \"cubic\"", "numerics.wall_extrapolation: unknown wall extrapolation \"cubic\"; expected \"linear\", \"quadratic\" or \"mirror\""),
        ("[numerics]\nshifting = -0.5", "numerics.shifting: must be in [0, 1], got -0.5"),
        ("[numerics]\nshifting_speed = \"local\"", "numerics.shifting_speed: unknown shifting speed \"local\"; expected \"global\" or \"family\""),
        ("[numerics]\nmls_every = 2.5", "numerics.mls_every: expected a non-negative integer, got floating point `2.5`"),
        ("[numerics]\nsecond_order_gradient = 1", "numerics.second_order_gradient: expected a boolean, got integer `1`"),
        ("[run]", "(syntax): line 12, column 2: duplicate key"),
        ("[[regions]]\nfluid = \"a\"\ncircle = { center = [0.5, 0.5], radius = 0.0 }", "regions[0].circle.radius: must be > 0, got 0.0"),
        ("[[regions]]\nfluid = \"a\"\nrectangle = { min = [0.5, 0.5], max = [0.5, 0.9] }", "regions[0].rectangle.max: must exceed min in both directions, got min = [0.5, 0.5], max = [0.5, 0.9]"),
        ("[[regions]]\nfluid = \"a\"", "regions[0]: needs exactly one of `rectangle` or `circle`, got neither"),
        ("[[regions]]\nfluid = \"a\"\ncircle = { center = [0.5, 0.5], radius = 0.1, colour = 1 }", "regions[0].circle.colour: unknown key; expected one of: center, radius"),
        ("[effects.flow]", "fluids[0].viscosity: required when [effects.flow] is on (fluid \"a\")"),
        ("[effects.gravity]", "effects.gravity.acceleration: missing required key"),
        ("[effects]\nheat = true", "effects.heat: expected a table, got boolean `true`"),
        ("[effects.wetting]\ncontact_angle = 30.0\nfluid = \"a\"\nwalls = []", "effects.wetting: needs [effects.surface_tension]"),
        ("[effects.marangoni]", "effects.marangoni: needs [effects.surface_tension]"),
    ];
    for (body, expected) in cases {
        let e = from_text(body).expect_err(body);
        assert_eq!(e.file, Path::new("inline.toml"));
        assert_eq!(key_message(&e), *expected, "{body}");
    }
    assert!(from_text("").is_ok());
}
