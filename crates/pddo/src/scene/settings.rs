//! Validation of the initial state, the numerics and the run settings of a scene.

use super::derive::{self, Record};
use super::error::SceneError;
use super::raw::*;
use super::section::Facts;
use super::types::*;
use super::value_checks::{num, pair, quoted, spelling, Ctx};

pub fn initial(ctx: &Ctx, raw: &RawInitial, domain: &Domain) -> Result<Initial, SceneError> {
    let velocity = ctx.finite2("initial.velocity", raw.velocity.unwrap_or([0.0, 0.0]))?;
    let temperature = match &raw.temperature {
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

pub fn numerics(
    ctx: &Ctx,
    raw: &RawNumerics,
    facts: &Facts,
    record: &mut Record,
) -> Result<Numerics, SceneError> {
    let flow = facts.flow;
    let heat = facts.heat;
    let time_step = raw
        .time_step
        .map(|dt| ctx.positive("numerics.time_step", dt))
        .transpose()?;
    if flow || heat {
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
    let weighted = facts.weighted_colour;
    let derived_diffusion = derive::density_diffusion(facts);
    let density_diffusion = ctx.within(
        "numerics.density_diffusion",
        raw.density_diffusion.unwrap_or(derived_diffusion.value),
        |c| (0.0..=1.0).contains(&c),
        "[0, 1]",
    )?;
    let derived_variation = derive::density_variation(facts);
    let density_variation = ctx.within(
        "numerics.density_variation",
        raw.density_variation.unwrap_or(derived_variation.value),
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
            derived_variation.reason,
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
        match (raw.wall_extrapolation.is_some(), flow) {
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
        if flow {
            BondConductivity::Harmonic
        } else {
            BondConductivity::Series
        },
        &conductivities,
    )?;
    if bond_conductivity == BondConductivity::Series && flow {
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
    if raw.heat_scheme.is_some() && (!heat || flow) {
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
        if flow {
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
            spelling(&extrapolations, wall_extrapolation),
            "spec §5.8: least squares over the family at the mirror point",
        );
        record.note(
            raw.pressure_sum.is_some(),
            "numerics.pressure_sum",
            spelling(&pressure_sums, pressure_sum),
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
            spelling(&gradients, pressure_gradient),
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
    if heat {
        record.note(
            raw.temperature_extrapolation.is_some() || raw.wall_extrapolation.is_some(),
            "numerics.temperature_extrapolation",
            spelling(&extrapolations, temperature_extrapolation),
            if flow {
                "with flow: the velocity walls' stencil"
            } else {
                "fixed points: second order at walls"
            },
        );
        record.note(
            raw.bond_conductivity.is_some(),
            "numerics.bond_conductivity",
            spelling(&conductivities, bond_conductivity),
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
                spelling(&schemes, heat_scheme),
                "fixed points: Crank-Nicolson at the accuracy step",
            );
        }
    }
    record.note(
        raw.pddo_weight.is_some() || (!flow && !heat),
        "numerics.pddo_weight",
        spelling(&weights, pddo_weight),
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
