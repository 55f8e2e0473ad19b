//! Scene sections: each `[effects.NAME]` table is read, checked and written back by the effect
//! that owns it (`physics/NAME/section.rs`), not by this layer.
//!
//! A `SectionKind` (`load.rs`) names the table and resolves it against the scene's validated
//! core and the sections resolved before it (`resolving.rs`), so it can require other effects or
//! read the fluids and walls. The resolved value is kept in `Effects::sections` behind
//! [`SectionValue`]; it declares what the numerics defaults read ([`Facts`]), and its effect reads
//! it back with [`Sections::get`]. The catalogue of kinds, in the effects' fixed order, is passed
//! to the loader by the layer that owns the effects, so this layer names none of them.

use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

use toml::Table;

/// A resolved section: written back as a table (defaults filled in), read by its effect.
pub trait SectionValue: Debug + Send + Sync + Any {
    /// The table as the scene file writes it; loading it resolves an equal value.
    fn to_table(&self) -> Table;
    /// What the effect tells the numerics defaults; nothing unless it says.
    fn declare(&self, _facts: &mut Facts) {}
}

/// A resolved section, shared by the clones of its scene.
pub type Section = Arc<dyn SectionValue>;

/// The sections of the enabled effects, in the order of their catalogue.
#[derive(Debug, Clone, Default)]
pub struct Sections(Vec<(&'static str, Section)>);

impl Sections {
    pub fn push(&mut self, name: &'static str, value: Section) {
        self.0.push((name, value));
    }

    /// Switches the effect `name` off (a scene variant without it).
    pub fn remove(&mut self, name: &str) {
        self.0.retain(|(n, _)| *n != name);
    }

    /// Gives the section `name` another value (a scene variant), in its place.
    pub fn replace(&mut self, name: &str, value: Section) {
        if let Some(slot) = self.0.iter_mut().find(|(n, _)| *n == name) {
            slot.1 = value;
        }
    }

    /// The section `name` as the type its effect resolved it to.
    pub fn get<T: 'static>(&self, name: &str) -> Option<&T> {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| (v.as_ref() as &dyn Any).downcast_ref())
    }

    /// (name, table as written) of every section.
    pub fn tables(&self) -> impl Iterator<Item = (&'static str, Table)> + '_ {
        self.0.iter().map(|(n, v)| (*n, v.to_table()))
    }

    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.iter().map(|(n, _)| *n)
    }

    pub fn values(&self) -> impl Iterator<Item = &Section> + '_ {
        self.0.iter().map(|(_, v)| v)
    }
}

/// Two scenes' sections are equal when they write the same tables.
impl PartialEq for Sections {
    fn eq(&self, other: &Sections) -> bool {
        self.tables().eq(other.tables())
    }
}

/// The physics the rules read: the fluids', and what the enabled effects declare
/// (`SectionValue::declare`).
#[derive(Debug, Clone, Copy)]
pub struct Facts {
    /// Largest over smallest fluid density (1 with one fluid).
    pub density_ratio: f64,
    pub fluids: usize,
    /// The points move (a momentum equation is integrated).
    pub flow: bool,
    /// A temperature field is conducted.
    pub heat: bool,
    /// A contact angle is prescribed on a wall.
    pub wetting: bool,
    /// The interface colour is density-weighted (Eq. 62).
    pub weighted_colour: bool,
    /// The initial shape has corners inside the box (a painted rectangle), whose Laplace
    /// pressure is about gamma / dx.
    pub corners: bool,
}

impl Facts {
    /// The facts of `sections` over fluids of `density_ratio` (`derive::density_ratio`).
    pub fn new(density_ratio: f64, fluids: usize, corners: bool, sections: &Sections) -> Facts {
        let mut facts = Facts {
            density_ratio,
            fluids,
            corners,
            flow: false,
            heat: false,
            wetting: false,
            weighted_colour: false,
        };
        for section in sections.values() {
            section.declare(&mut facts);
        }
        facts
    }
}
