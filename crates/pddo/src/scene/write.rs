//! Writing a resolved scene back as TOML, every default spelled out, in the order of the format.

use toml::Value;

use super::types::*;

pub fn to_toml(scene: &Scene) -> String {
    let mut out = Out::default();
    out.kv("name", string(&scene.name));
    if let Some(description) = &scene.description {
        out.kv("description", string(description));
    }

    out.header("[domain]");
    out.kv("size", pair(scene.domain.size));
    out.kv("spacing", float(scene.domain.spacing));
    out.kv("horizon", float(scene.domain.horizon));
    out.kv("wall_layers", scene.domain.wall_layers.to_string());
    let periodic: Vec<String> = ["x", "y"]
        .into_iter()
        .zip(scene.domain.periodic)
        .filter(|&(_, on)| on)
        .map(|(name, _)| string(name))
        .collect();
    out.kv("periodic", format!("[{}]", periodic.join(", ")));

    for side in WallSide::ALL.into_iter().filter(|&s| scene.domain.has_wall(s)) {
        let wall = scene.walls.get(side);
        out.header(&format!("[walls.{}]", side.name()));
        out.kv(
            "velocity",
            match wall.velocity {
                WallVelocity::NoSlip => string("no-slip"),
                WallVelocity::FreeSlip => string("free-slip"),
                WallVelocity::Moving(v) => pair(v),
                WallVelocity::NavierSlip(l) => format!("{{ slip_length = {} }}", float(l)),
            },
        );
        out.kv(
            "temperature",
            match wall.temperature {
                WallTemperature::Insulated => string("insulated"),
                WallTemperature::Dirichlet(t) => float(t),
            },
        );
    }

    for fluid in &scene.fluids {
        out.header("[[fluids]]");
        out.kv("name", string(&fluid.name));
        out.kv("density", float(fluid.density));
        let optional = [
            ("viscosity", fluid.viscosity),
            ("sound_speed", fluid.sound_speed),
            ("conductivity", fluid.conductivity),
            ("heat_capacity", fluid.heat_capacity),
        ];
        for (key, value) in optional {
            if let Some(x) = value {
                out.kv(key, float(x));
            }
        }
    }

    for region in &scene.regions {
        out.header("[[regions]]");
        out.kv("fluid", fluid_name(scene, region.fluid));
        match region.shape {
            Shape::Rectangle { min, max } => {
                out.kv(
                    "rectangle",
                    format!("{{ min = {}, max = {} }}", pair(min), pair(max)),
                );
            }
            Shape::Circle { center, radius } => {
                out.kv(
                    "circle",
                    format!("{{ center = {}, radius = {} }}", pair(center), float(radius)),
                );
            }
        }
    }

    out.header("[initial]");
    out.kv("velocity", pair(scene.initial.velocity));
    match scene.initial.temperature {
        None => {}
        Some(InitialTemperature::Uniform(t)) => out.kv("temperature", float(t)),
        Some(InitialTemperature::Linear { value, at, gradient }) => out.kv(
            "temperature",
            format!(
                "{{ value = {}, at = {}, gradient = {} }}",
                float(value),
                pair(at),
                pair(gradient)
            ),
        ),
    }
    if let Some(p) = scene.initial.perturbation {
        out.kv(
            "perturbation",
            format!("{{ amplitude = {}, seed = {} }}", float(p.amplitude), p.seed),
        );
    }

    effects(&mut out, scene);

    let numerics = &scene.numerics;
    out.header("[numerics]");
    if let Some(dt) = numerics.time_step {
        out.kv("time_step", float(dt));
    }
    out.kv("cfl", float(numerics.cfl));
    out.kv("shifting", float(numerics.shifting));
    out.kv(
        "shifting_speed",
        string(match numerics.shifting_speed {
            ShiftingSpeed::Global => "global",
            ShiftingSpeed::Family => "family",
        }),
    );
    out.kv("density_diffusion", float(numerics.density_diffusion));
    out.kv("density_variation", float(numerics.density_variation));
    out.kv("mls_every", numerics.mls_every.to_string());
    out.kv("mls_velocity", numerics.mls_velocity.to_string());
    let extrapolation = |rule: WallExtrapolation| match rule {
        WallExtrapolation::Linear => "linear",
        WallExtrapolation::Quadratic => "quadratic",
        WallExtrapolation::Mirror => "mirror",
    };
    out.kv(
        "wall_extrapolation",
        string(extrapolation(numerics.wall_extrapolation)),
    );
    out.kv(
        "temperature_extrapolation",
        string(extrapolation(numerics.temperature_extrapolation)),
    );
    out.kv(
        "bond_conductivity",
        string(match numerics.bond_conductivity {
            BondConductivity::Harmonic => "harmonic",
            BondConductivity::Series => "series",
        }),
    );
    if numerics.heat_scheme == HeatScheme::Explicit {
        out.kv("heat_scheme", string("explicit"));
    }
    out.kv(
        "second_order_gradient",
        numerics.second_order_gradient.to_string(),
    );
    out.kv(
        "pressure_sum",
        string(match numerics.pressure_sum {
            PressureSum::Own => "own",
            PressureSum::Arithmetic => "arithmetic",
            PressureSum::Harmonic => "harmonic",
        }),
    );
    out.kv(
        "pressure_gradient",
        string(match numerics.pressure_gradient {
            PressureGradient::Difference => "difference",
            PressureGradient::Adjoint => "adjoint",
        }),
    );
    out.kv(
        "pddo_weight",
        string(match numerics.pddo_weight {
            PddoWeight::Gaussian => "gaussian",
            PddoWeight::Tapered => "tapered",
        }),
    );

    out.header("[run]");
    out.kv("end_time", float(scene.run.end_time));
    out.kv("output_interval", float(scene.run.output_interval));
    let outputs: Vec<String> = scene.run.outputs.iter().map(|f| string(f.name())).collect();
    out.kv("outputs", format!("[{}]", outputs.join(", ")));
    out.kv(
        "vtk_encoding",
        string(match scene.run.vtk_encoding {
            VtkEncoding::Zlib => "zlib",
            VtkEncoding::Base64 => "base64",
        }),
    );
    out.text
}

fn effects(out: &mut Out, scene: &Scene) {
    for (name, table) in scene.effects.sections.tables() {
        out.header(&format!("[effects.{name}]"));
        for (key, value) in table {
            out.kv(&key, value.to_string());
        }
    }
}

/// The TOML text being built.
#[derive(Default)]
struct Out {
    text: String,
}

impl Out {
    fn header(&mut self, header: &str) {
        self.text.push_str(&format!("\n{header}\n"));
    }

    fn kv(&mut self, key: &str, value: String) {
        self.text.push_str(&format!("{key} = {value}\n"));
    }
}

fn fluid_name(scene: &Scene, index: usize) -> String {
    string(scene.fluids.get(index).map_or("", |f| f.name.as_str()))
}

fn string(s: &str) -> String {
    Value::String(s.to_string()).to_string()
}

fn float(x: f64) -> String {
    Value::Float(x).to_string()
}

fn pair(p: [f64; 2]) -> String {
    format!("[{}, {}]", float(p[0]), float(p[1]))
}
