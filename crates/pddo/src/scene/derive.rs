//! The numerics a scene leaves out, derived from its physics; a key written in the scene wins.
//!
//! Each rule reads the scene's facts (fluids, effects, wetting) and returns its value with the
//! reason `pddo check` prints beside it:
//! - colour (`effects.surface_tension.colour`): density-weighted (Eq. 62, Adami et al. 2010)
//!   from a density ratio of 30, the geometric middle of the spec's "ratio >~ 10-100" (§4.4);
//!   the plain colour (Eq. 61) below, which balances the Laplace jump exactly (spec §5.5.1);
//! - density diffusion: delta = 0.1 (Antuono et al. 2010's value) with wetting, the
//!   density-weighted colour or a painted rectangle, against the point-to-point pressure noise at
//!   the contact line, in the dense side's band and from the corners' Laplace pressure (~ gamma /
//!   dx); 0 with the plain colour on smooth shapes (it balances the jump without) or one fluid;
//! - shifting: C = 0.1 scaled by each family's speed with wetting (the contact line on a wall
//!   needs the normal part of the shift to keep the phases apart at the foot, and the still
//!   bulk must not be shifted by the contact line's speed) and without MLS velocity smoothing
//!   (which otherwise also evens the lattice); the spec's 0.01, global, otherwise;
//! - pressure gradient: the adjoint of the continuity's divergence with one fluid (the walls then
//!   do no work on the acoustic modes); the spec's difference form with several (its interface
//!   balance has no adjoint counterpart yet);
//! - MLS velocity smoothing: only with the difference form, whose wall modes it damps; it acts as
//!   a viscosity h^2 / (4 N dt) that the adjoint form does not need;
//! - density variation: eta = 0.0025 with wetting (the foot's pressure noise, a few gamma / dx,
//!   would compress the liquid there by several per cent), the spec's 0.01 of Eq. 34 otherwise;
//! - the rest keep the spec's values (cfl 0.25 of Eq. 123, MLS every 20 steps of §5.10) or
//!   follow from the choices above (the pressure sum from the colour). Why each:
//!   `docs/method/defaults.md`.

use super::section::Facts;
use super::types::{Derived, Fluid, PressureGradient};
use super::value_checks::num;

/// Largest over smallest fluid density (1 without fluids).
pub fn density_ratio(fluids: &[Fluid]) -> f64 {
    let (low, high) = fluids.iter().fold((f64::INFINITY, 0.0_f64), |(l, h), f| {
        (l.min(f.density), h.max(f.density))
    });
    if fluids.is_empty() {
        1.0
    } else {
        high / low
    }
}

/// The density ratio from which the density-weighted colour is the default.
pub const WEIGHTED_COLOUR_RATIO: f64 = 30.0;

/// A derived value and its reason.
pub struct Rule<T> {
    pub value: T,
    pub reason: String,
}

pub fn rule<T>(value: T, reason: impl Into<String>) -> Rule<T> {
    Rule {
        value,
        reason: reason.into(),
    }
}

/// Whether the colour difference is density-weighted, at the fluids' density ratio.
pub fn weighted_colour(density_ratio: f64) -> Rule<bool> {
    let ratio = num_short(density_ratio);
    if density_ratio >= WEIGHTED_COLOUR_RATIO {
        rule(
            true,
            format!("density ratio {ratio} >= {WEIGHTED_COLOUR_RATIO}: Eq. 62"),
        )
    } else {
        rule(
            false,
            format!("density ratio {ratio} < {WEIGHTED_COLOUR_RATIO}: Eq. 61 balances the jump exactly"),
        )
    }
}

/// delta of the same-phase density diffusion.
pub fn density_diffusion(facts: &Facts) -> Rule<f64> {
    if !(facts.flow && facts.fluids > 1) {
        rule(0.0, "one fluid")
    } else if facts.wetting {
        rule(0.1, "wetting: damps the pressure noise at the contact line")
    } else if facts.weighted_colour {
        rule(
            0.1,
            "the density-weighted colour: damps the pressure noise of the dense side's band",
        )
    } else if facts.corners {
        rule(
            0.1,
            "a painted rectangle: damps the pressure noise of its corners' Laplace pressure (~ gamma / dx)",
        )
    } else {
        rule(0.0, "the plain colour balances the jump without it")
    }
}

/// eta of Eq. 34, the density variation the sound speeds are chosen for.
pub fn density_variation(facts: &Facts) -> Rule<f64> {
    if facts.flow && facts.wetting {
        rule(
            0.0025,
            "wetting: the contact line's pressure noise on the wall, both sound speeds 2x those of spec Eq. 34",
        )
    } else {
        rule(0.01, "spec Eq. 34")
    }
}

/// C of Eq. 129 and whether alpha takes each family's speed, with `smoothed_velocity` whether
/// the MLS smoothing acts on the velocity.
pub fn shifting(facts: &Facts, smoothed_velocity: bool) -> Rule<(f64, bool)> {
    if facts.wetting {
        rule((0.1, true), "wetting: a contact line on a wall")
    } else if !smoothed_velocity {
        rule(
            (0.1, true),
            "no velocity smoothing: the shift alone keeps points from pairing up where the flow turns",
        )
    } else {
        rule((0.01, false), "spec Eq. 129")
    }
}

/// The pressure gradient of the momentum equation.
pub fn pressure_gradient(facts: &Facts) -> Rule<PressureGradient> {
    if facts.fluids > 1 {
        rule(
            PressureGradient::Difference,
            "several fluids: the force-balanced form of spec §5.5 carries the interface jump",
        )
    } else {
        rule(
            PressureGradient::Adjoint,
            "one fluid: the adjoint of the continuity, so the walls do no work on sound waves",
        )
    }
}

/// Whether the MLS smoothing also smooths the velocity, for the resolved pressure gradient.
pub fn mls_velocity(gradient: PressureGradient) -> Rule<bool> {
    match gradient {
        PressureGradient::Difference => rule(true, "spec §5.10: damps the difference form's wall modes"),
        PressureGradient::Adjoint => rule(
            false,
            "the adjoint form needs no damping; smoothing adds a viscosity h^2 / (4 N dt)",
        ),
    }
}

/// Records what a scene left out.
#[derive(Default)]
pub struct Record(pub Vec<Derived>);

impl Record {
    /// Note `key` = `value` (for `reason`) when the scene did not write it.
    pub fn note(&mut self, written: bool, key: &str, value: impl Into<String>, reason: impl Into<String>) {
        if !written {
            self.0.push(Derived {
                key: key.to_string(),
                value: value.into(),
                reason: reason.into(),
            });
        }
    }

    pub fn number(&mut self, written: bool, key: &str, value: f64, reason: impl Into<String>) {
        self.note(written, key, num(value), reason);
    }
}

/// A ratio in three significant digits.
fn num_short(x: f64) -> String {
    format!("{}", (x * 100.0).round() / 100.0)
}
