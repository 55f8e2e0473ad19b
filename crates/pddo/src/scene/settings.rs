//! Validation of the second half of a scene: initial state, effects, numerics and run settings.

use super::derive::{self, Facts, Record};
use super::error::SceneError;
use super::raw::*;
use super::types::*;
use super::value_checks::fluid_ref;
use super::value_checks::{num, pair, quoted, Ctx};

pub fn initial(
    ctx: &Ctx,
    raw: &RawInitial,
    effects: &RawEffects,
    domain: &Domain,
) -> Result<Initial, SceneError> {
    let velocity = ctx.finite2("initial.velocity", raw.velocity.unwrap_or([0.0, 0.0]))?;
    let temperature = match &raw.temperature {
        None if effects.heat.is_some() => {
            return Err(ctx.err("initial.temperature", "required when [effects.heat] is on"))
        }
        None => None,
        Some(RawInitialTemperature::Uniform(t)) => Some(InitialTemperature::Uniform(
            ctx.temperature("initial.temperature", *t)?,
        )),
        Some(RawInitialTemperature::Linear(lin)) => {
            let value = ctx.temperature("initial.temperature.value", lin.value)?;
            let at = ctx.finite2("initial.temperature.at", lin.at)?;
            let gradient = ctx.finite2("initial.temperature.gradient", lin.gradient)?;
            let profile = InitialTemperature::Linear { value, at, gradient };
            let [lx, ly] = domain.size;
            for corner in [[0.0, 0.0], [lx, 0.0], [0.0, ly], [lx, ly]] {
                let t = profile.at(corner);
                if t.is_nan() || t <= 0.0 {
                    return Err(ctx.err(
                        "initial.temperature",
                        format!(
                            "the linear profile falls to {} K at {} in the box; temperatures must be > 0 K",
                            num(t),
                            pair(corner)
                        ),
                    ));
                }
            }
            Some(profile)
        }
    };
    let perturbation = match &raw.perturbation {
        None => None,
        Some(p) if p.amplitude.is_finite() && p.amplitude > 0.0 && p.amplitude < 0.5 => Some(Perturbation {
            amplitude: p.amplitude,
            seed: p.seed,
        }),
        Some(p) => {
            return Err(ctx.err(
                "initial.perturbation.amplitude",
                format!(
                    "must lie in (0, 0.5) (a fraction of dx), got {}: a larger displacement can put \
                     a point across a wall or onto its neighbour",
                    num(p.amplitude)
                ),
            ))
        }
    };
    Ok(Initial {
        velocity,
        temperature,
        perturbation,
    })
}

pub fn effects(
    ctx: &Ctx,
    raw: &RawEffects,
    fluids: &[Fluid],
    domain: &Domain,
    facts: &Facts,
    record: &mut Record,
) -> Result<Effects, SceneError> {
    let surface_tension = match &raw.surface_tension {
        Some(st) => Some(surface_tension(ctx, st, fluids, facts, record)?),
        None => None,
    };
    if let Some(st) = &surface_tension {
        if st.temperature_coefficient.is_some() && raw.heat.is_none() {
            return Err(ctx.err(
                "effects.surface_tension.temperature_coefficient",
                "needs [effects.heat] (a temperature field)",
            ));
        }
    }
    let wetting = match &raw.wetting {
        Some(w) => {
            if surface_tension.is_none() {
                return Err(ctx.err("effects.wetting", "needs [effects.surface_tension]"));
            }
            Some(wetting(ctx, w, fluids, domain, record)?)
        }
        None => None,
    };
    Ok(Effects {
        heat: raw.heat.as_ref().map(|_| Heat {}),
        flow: raw.flow.as_ref().map(|_| Flow {}),
        surface_tension,
        wetting,
        sections: Default::default(),
    })
}

fn surface_tension(
    ctx: &Ctx,
    raw: &RawSurfaceTension,
    fluids: &[Fluid],
    facts: &Facts,
    record: &mut Record,
) -> Result<SurfaceTension, SceneError> {
    let key = "effects.surface_tension";
    let coefficient = ctx.positive(&format!("{key}.coefficient"), raw.coefficient)?;
    let temperature_coefficient = raw
        .temperature_coefficient
        .map(|c| ctx.finite(&format!("{key}.temperature_coefficient"), c))
        .transpose()?;
    let reference_temperature = raw
        .reference_temperature
        .map(|t| ctx.temperature(&format!("{key}.reference_temperature"), t))
        .transpose()?;
    match (temperature_coefficient, reference_temperature) {
        (Some(_), None) => {
            return Err(ctx.err(
                format!("{key}.reference_temperature"),
                "required with temperature_coefficient",
            ))
        }
        (None, Some(_)) => {
            return Err(ctx.err(
                format!("{key}.temperature_coefficient"),
                "required with reference_temperature",
            ))
        }
        _ => {}
    }
    if fluids.len() < 2 {
        return Err(ctx.err(
            key,
            format!("needs at least 2 fluids (an interface), got {}", fluids.len()),
        ));
    }
    let weighted = derive::weighted_colour(facts);
    let colours = [
        ("plain", ColourDifference::Plain),
        ("density-weighted", ColourDifference::DensityWeighted),
    ];
    let colour = ctx.choice(
        &format!("{key}.colour"),
        "colour",
        raw.colour.as_deref(),
        colours[usize::from(weighted.value)].1,
        &colours,
    )?;
    record.note(
        raw.colour.is_some(),
        &format!("{key}.colour"),
        colours[usize::from(weighted.value)].0,
        weighted.reason,
    );
    let normals = ctx.choice(
        &format!("{key}.normals"),
        "normals",
        raw.normals.as_deref(),
        NormalEstimate::Smoothed,
        &[
            ("smoothed", NormalEstimate::Smoothed),
            ("raw", NormalEstimate::Raw),
        ],
    )?;
    let curvature = ctx.choice(
        &format!("{key}.curvature"),
        "curvature correction",
        raw.curvature.as_deref(),
        CurvatureCorrection::ReliableFamily,
        &[
            ("reliable-family", CurvatureCorrection::ReliableFamily),
            ("kernel-fraction", CurvatureCorrection::KernelFraction),
        ],
    )?;
    let force_curvature = ctx.choice(
        &format!("{key}.force_curvature"),
        "force curvature",
        raw.force_curvature.as_deref(),
        match colour {
            ColourDifference::DensityWeighted => ForceCurvature::Interface,
            ColourDifference::Plain => ForceCurvature::Point,
        },
        &[
            ("interface", ForceCurvature::Interface),
            ("point", ForceCurvature::Point),
        ],
    )?;
    Ok(SurfaceTension {
        coefficient,
        colour,
        normals,
        curvature,
        force_curvature,
        temperature_coefficient,
        reference_temperature,
    })
}

fn wetting(
    ctx: &Ctx,
    raw: &RawWetting,
    fluids: &[Fluid],
    domain: &Domain,
    record: &mut Record,
) -> Result<Wetting, SceneError> {
    let contact_angle = ctx.within(
        "effects.wetting.contact_angle",
        raw.contact_angle,
        |a| a > 0.0 && a < 180.0,
        "(0, 180) degrees",
    )?;
    let fluid = fluid_ref(ctx, "effects.wetting.fluid", &raw.fluid, fluids)?;
    if domain.periodic == [true, true] {
        return Err(ctx.err(
            "effects.wetting",
            "needs a wall, but the domain is periodic in x and y (domain.periodic)",
        ));
    }
    let walls = match &raw.walls {
        None => WallSide::ALL
            .into_iter()
            .filter(|&s| domain.has_wall(s))
            .collect(),
        Some(names) if names.is_empty() => {
            return Err(ctx.err(
                "effects.wetting.walls",
                "must not be empty (leave it out for all four walls)",
            ))
        }
        Some(names) => {
            let mut walls = Vec::with_capacity(names.len());
            for (i, name) in names.iter().enumerate() {
                let key = format!("effects.wetting.walls[{i}]");
                let side = WallSide::ALL
                    .into_iter()
                    .find(|s| s.name() == name)
                    .ok_or_else(|| {
                        ctx.err(
                            key.as_str(),
                            format!(
                                "unknown wall {}; walls are: bottom, top, left, right",
                                quoted(name)
                            ),
                        )
                    })?;
                if walls.contains(&side) {
                    return Err(ctx.err(key, format!("duplicate wall {}", quoted(name))));
                }
                if !domain.has_wall(side) {
                    let direction = ["x", "y"][side.axis()];
                    return Err(ctx.err(
                        key,
                        format!(
                            "there is no {} wall: the domain is periodic in {direction} (domain.periodic)",
                            quoted(name)
                        ),
                    ));
                }
                walls.push(side);
            }
            walls
        }
    };
    let wall_colour = ctx.choice(
        "effects.wetting.wall_colour",
        "wall colour",
        raw.wall_colour.as_deref(),
        WallColour::None,
        &[
            ("none", WallColour::None),
            ("contact-angle", WallColour::ContactAngle),
        ],
    )?;
    let prescribed_normal = ctx.choice(
        "effects.wetting.prescribed_normal",
        "prescribed normal",
        raw.prescribed_normal.as_deref(),
        PrescribedNormal::OwnHeight,
        &[
            ("own-height", PrescribedNormal::OwnHeight),
            ("continued-cap", PrescribedNormal::ContinuedCap),
        ],
    )?;
    let slip_length = ctx.positive(
        "effects.wetting.slip_length",
        raw.slip_length.unwrap_or(domain.spacing),
    )?;
    let slip_band = ctx.non_negative(
        "effects.wetting.slip_band",
        raw.slip_band.unwrap_or(domain.horizon * domain.spacing),
    )?;
    record.number(
        raw.slip_length.is_some(),
        "effects.wetting.slip_length",
        slip_length,
        "one spacing, the numerical slip of a VOF cell",
    );
    record.number(
        raw.slip_band.is_some(),
        "effects.wetting.slip_band",
        slip_band,
        "the horizon: the families that reach the contact line",
    );
    Ok(Wetting {
        contact_angle,
        fluid,
        walls,
        wall_colour,
        prescribed_normal,
        slip_length,
        slip_band,
    })
}

pub fn numerics(
    ctx: &Ctx,
    raw: &RawNumerics,
    effects: &Effects,
    facts: &Facts,
    record: &mut Record,
) -> Result<Numerics, SceneError> {
    let flow = effects.flow.is_some();
    let time_step = raw
        .time_step
        .map(|dt| ctx.positive("numerics.time_step", dt))
        .transpose()?;
    if effects.flow.is_some() || effects.heat.is_some() {
        record.note(
            raw.time_step.is_some(),
            "numerics.time_step",
            "adaptive",
            "the smallest limit of the enabled effects, spec §5.12",
        );
    }
    let cfl = ctx.within(
        "numerics.cfl",
        raw.cfl.unwrap_or(0.25),
        |c| c > 0.0 && c <= 1.0,
        "(0, 1]",
    )?;
    let gradients = [
        ("difference", PressureGradient::Difference),
        ("adjoint", PressureGradient::Adjoint),
    ];
    let derived_gradient = derive::pressure_gradient(facts);
    let pressure_gradient = ctx.choice(
        "numerics.pressure_gradient",
        "pressure gradient",
        raw.pressure_gradient.as_deref(),
        derived_gradient.value,
        &gradients,
    )?;
    if pressure_gradient == PressureGradient::Adjoint && facts.fluids > 1 {
        return Err(ctx.err(
            "numerics.pressure_gradient",
            "\"adjoint\" needs one fluid: the interface jump has no adjoint form (use \"difference\")",
        ));
    }
    let derived_smoothing = derive::mls_velocity(pressure_gradient);
    let mls_velocity = raw.mls_velocity.unwrap_or(derived_smoothing.value);
    let mls_every = raw.mls_every.unwrap_or(20);
    let derived_shift = derive::shifting(facts, mls_velocity && mls_every > 0);
    let shifting = ctx.within(
        "numerics.shifting",
        raw.shifting.unwrap_or(derived_shift.value.0),
        |c| (0.0..=1.0).contains(&c),
        "[0, 1]",
    )?;
    let speeds = [
        ("global", ShiftingSpeed::Global),
        ("family", ShiftingSpeed::Family),
    ];
    let by_family = usize::from(derived_shift.value.1);
    let shifting_speed = ctx.choice(
        "numerics.shifting_speed",
        "shifting speed",
        raw.shifting_speed.as_deref(),
        speeds[by_family].1,
        &speeds,
    )?;
    let weighted = effects
        .surface_tension
        .as_ref()
        .is_some_and(|st| st.colour == ColourDifference::DensityWeighted);
    let derived_diffusion = derive::density_diffusion(facts, weighted);
    let density_diffusion = ctx.within(
        "numerics.density_diffusion",
        raw.density_diffusion.unwrap_or(derived_diffusion.value),
        |c| (0.0..=1.0).contains(&c),
        "[0, 1]",
    )?;
    let density_variation = ctx.within(
        "numerics.density_variation",
        raw.density_variation.unwrap_or(0.01),
        |eta| eta > 0.0 && eta <= 0.1,
        "(0, 0.1]",
    )?;
    if flow {
        record.number(raw.cfl.is_some(), "numerics.cfl", cfl, "spec Eq. 123");
        record.number(
            raw.shifting.is_some(),
            "numerics.shifting",
            shifting,
            derived_shift.reason.clone(),
        );
        record.note(
            raw.shifting_speed.is_some(),
            "numerics.shifting_speed",
            speeds[by_family].0,
            derived_shift.reason,
        );
        record.number(
            raw.density_diffusion.is_some(),
            "numerics.density_diffusion",
            density_diffusion,
            derived_diffusion.reason,
        );
        record.number(
            raw.density_variation.is_some(),
            "numerics.density_variation",
            density_variation,
            "spec Eq. 34",
        );
        record.note(
            raw.mls_every.is_some(),
            "numerics.mls_every",
            mls_every.to_string(),
            "spec §5.10",
        );
    }
    let extrapolations = [
        ("linear", WallExtrapolation::Linear),
        ("quadratic", WallExtrapolation::Quadratic),
        ("mirror", WallExtrapolation::Mirror),
    ];
    let wall_extrapolation = ctx.choice(
        "numerics.wall_extrapolation",
        "wall extrapolation",
        raw.wall_extrapolation.as_deref(),
        WallExtrapolation::Linear,
        &extrapolations,
    )?;
    let temperature_extrapolation = ctx.choice(
        "numerics.temperature_extrapolation",
        "wall extrapolation",
        raw.temperature_extrapolation.as_deref(),
        match (raw.wall_extrapolation.is_some(), effects.flow.is_some()) {
            (true, _) => wall_extrapolation,
            (false, true) => WallExtrapolation::Linear,
            (false, false) => WallExtrapolation::Quadratic,
        },
        &extrapolations,
    )?;
    let conductivities = [
        ("series", BondConductivity::Series),
        ("harmonic", BondConductivity::Harmonic),
    ];
    let bond_conductivity = ctx.choice(
        "numerics.bond_conductivity",
        "bond conductivity",
        raw.bond_conductivity.as_deref(),
        if effects.flow.is_some() {
            BondConductivity::Harmonic
        } else {
            BondConductivity::Series
        },
        &conductivities,
    )?;
    if bond_conductivity == BondConductivity::Series && effects.flow.is_some() {
        return Err(ctx.err(
            "numerics.bond_conductivity",
            "\"series\" is tabulated once for fixed points; with [effects.flow] use \"harmonic\"",
        ));
    }
    let schemes = [
        ("implicit", HeatScheme::Implicit),
        ("explicit", HeatScheme::Explicit),
    ];
    let heat_scheme = ctx.choice(
        "numerics.heat_scheme",
        "heat scheme",
        raw.heat_scheme.as_deref(),
        HeatScheme::Implicit,
        &schemes,
    )?;
    if raw.heat_scheme.is_some() && (effects.heat.is_none() || effects.flow.is_some()) {
        return Err(ctx.err(
            "numerics.heat_scheme",
            "chooses how heat advances on fixed points: it needs [effects.heat] without [effects.flow] \
             (with flow the coupled step is explicit)",
        ));
    }
    let pressure_sums = [
        ("own", PressureSum::Own),
        ("arithmetic", PressureSum::Arithmetic),
        ("harmonic", PressureSum::Harmonic),
    ];
    let pressure_sum = ctx.choice(
        "numerics.pressure_sum",
        "pressure sum",
        raw.pressure_sum.as_deref(),
        if weighted {
            PressureSum::Arithmetic
        } else {
            PressureSum::Own
        },
        &pressure_sums,
    )?;
    let weights = [
        ("gaussian", PddoWeight::Gaussian),
        ("tapered", PddoWeight::Tapered),
    ];
    let pddo_weight = ctx.choice(
        "numerics.pddo_weight",
        "PDDO weight",
        raw.pddo_weight.as_deref(),
        if effects.flow.is_some() {
            PddoWeight::Tapered
        } else {
            PddoWeight::Gaussian
        },
        &weights,
    )?;
    if flow {
        record.note(
            raw.wall_extrapolation.is_some(),
            "numerics.wall_extrapolation",
            name(&extrapolations, wall_extrapolation),
            "spec §5.8: least squares over the family at the mirror point",
        );
        record.note(
            raw.pressure_sum.is_some(),
            "numerics.pressure_sum",
            name(&pressure_sums, pressure_sum),
            if weighted {
                "the pair density of the density-weighted colour, spec §5.5.1"
            } else {
                "the own density balances the jump with the plain colour, spec §5.5.1"
            },
        );
    }
    if flow {
        record.note(
            raw.pressure_gradient.is_some(),
            "numerics.pressure_gradient",
            name(&gradients, pressure_gradient),
            derived_gradient.reason,
        );
        record.note(
            raw.mls_velocity.is_some(),
            "numerics.mls_velocity",
            mls_velocity.to_string(),
            derived_smoothing.reason,
        );
        record.note(
            raw.second_order_gradient.is_some(),
            "numerics.second_order_gradient",
            "false",
            "first derivatives from the N = 1 system, as the spec",
        );
    }
    if effects.heat.is_some() {
        record.note(
            raw.temperature_extrapolation.is_some() || raw.wall_extrapolation.is_some(),
            "numerics.temperature_extrapolation",
            name(&extrapolations, temperature_extrapolation),
            if flow {
                "with flow: the velocity walls' stencil"
            } else {
                "fixed points: second order at walls"
            },
        );
        record.note(
            raw.bond_conductivity.is_some(),
            "numerics.bond_conductivity",
            name(&conductivities, bond_conductivity),
            if flow {
                "with flow: Eq. 112 on moving points"
            } else {
                "fixed points: second order across materials"
            },
        );
        if !flow {
            record.note(
                raw.heat_scheme.is_some(),
                "numerics.heat_scheme",
                name(&schemes, heat_scheme),
                "fixed points: Crank-Nicolson at the accuracy step",
            );
        }
    }
    record.note(
        raw.pddo_weight.is_some() || (!flow && effects.heat.is_none()),
        "numerics.pddo_weight",
        name(&weights, pddo_weight),
        if flow {
            "with flow: tapered to zero at the horizon"
        } else {
            "fixed points: the Gaussian of the spec"
        },
    );
    Ok(Numerics {
        time_step,
        cfl,
        shifting,
        shifting_speed,
        density_diffusion,
        density_variation,
        mls_every,
        mls_velocity,
        wall_extrapolation,
        temperature_extrapolation,
        bond_conductivity,
        heat_scheme,
        second_order_gradient: raw.second_order_gradient.unwrap_or(false),
        pressure_sum,
        pressure_gradient,
        pddo_weight,
    })
}

/// `output_interval` defaults to `end_time`, or to 1.0 when `end_time` is 0 (initial state only).
pub fn run(ctx: &Ctx, raw: &RawRun) -> Result<Run, SceneError> {
    let end_time = ctx.non_negative("run.end_time", raw.end_time)?;
    let default_interval = if end_time > 0.0 { end_time } else { 1.0 };
    let output_interval = ctx.positive(
        "run.output_interval",
        raw.output_interval.unwrap_or(default_interval),
    )?;
    let outputs = match &raw.outputs {
        None => vec![OutputFormat::Vtk, OutputFormat::Hdf5],
        Some(names) => {
            let mut outputs = Vec::with_capacity(names.len());
            for (i, name) in names.iter().enumerate() {
                let key = format!("run.outputs[{i}]");
                let format = match name.as_str() {
                    "vtk" => OutputFormat::Vtk,
                    "hdf5" => OutputFormat::Hdf5,
                    _ => {
                        return Err(ctx.err(
                            key,
                            format!(
                                "unknown output format {}; expected \"vtk\" or \"hdf5\"",
                                quoted(name)
                            ),
                        ))
                    }
                };
                if outputs.contains(&format) {
                    return Err(ctx.err(key, format!("duplicate output format {}", quoted(name))));
                }
                outputs.push(format);
            }
            outputs
        }
    };
    let encodings = [("zlib", VtkEncoding::Zlib), ("base64", VtkEncoding::Base64)];
    let vtk_encoding = ctx.choice(
        "run.vtk_encoding",
        "VTK encoding",
        raw.vtk_encoding.as_deref(),
        VtkEncoding::Zlib,
        &encodings,
    )?;
    Ok(Run {
        end_time,
        output_interval,
        outputs,
        vtk_encoding,
    })
}

/// The scene spelling of a chosen option.
fn name<T: PartialEq>(options: &[(&'static str, T)], value: T) -> &'static str {
    options.iter().find(|(_, v)| *v == value).map_or("", |(n, _)| *n)
}
