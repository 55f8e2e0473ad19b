//! Scene sections that effects declare themselves: an `[effects.NAME]` table read, checked and
//! written back by the effect that owns it (`physics/NAME/`), not by this layer.
//!
//! A `SectionKind` (`load.rs`) names the table and resolves it against the rest of the scene,
//! already validated (so it can require other effects or read the fluids and walls). The
//! resolved value is kept in `Effects::sections` behind [`SectionValue`], and its effect reads it
//! back with [`Sections::get`]. The catalogue of kinds is passed to the loader by the layer that
//! owns the effects, so this layer names none of them.

use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

use toml::Table;

/// A resolved section: written back as a table (defaults filled in), read by its effect.
pub trait SectionValue: Debug + Send + Sync + Any {
    /// The table as the scene file writes it; loading it resolves an equal value.
    fn to_table(&self) -> Table;
    fn as_any(&self) -> &dyn Any;
}

/// A resolved section, shared by the clones of its scene.
pub type Section = Arc<dyn SectionValue>;

/// The sections of the effects that declare their own, in the order of their catalogue.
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

    /// The section `name` as the type its effect resolved it to.
    pub fn get<T: 'static>(&self, name: &str) -> Option<&T> {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| v.as_any().downcast_ref())
    }

    /// (name, table as written) of every section.
    pub fn tables(&self) -> impl Iterator<Item = (&'static str, Table)> + '_ {
        self.0.iter().map(|(n, v)| (*n, v.to_table()))
    }

    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.iter().map(|(n, _)| *n)
    }
}

/// Two scenes' sections are equal when they write the same tables.
impl PartialEq for Sections {
    fn eq(&self, other: &Sections) -> bool {
        self.tables().eq(other.tables())
    }
}
