//! Scene sections that effects declare themselves: an `[effects.NAME]` table read, checked and
//! written back by the effect that owns it (`physics/NAME/`), not by this layer.
//!
//! A [`SectionKind`] names the table and resolves it against the rest of the scene, already
//! validated (so it can require other effects or read the fluids and walls). The resolved value
//! is kept in `Effects::sections` behind [`SectionValue`], and its effect reads it back with
//! [`Sections::get`]. The catalogue of kinds is passed to the loader by the layer that owns the
//! effects, so this layer names none of them.

use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

use serde::de::DeserializeOwned;
use toml::{Table, Value};

use super::error::SceneError;
use super::types::Scene;

/// A resolved section: written back as a table (defaults filled in), read by its effect.
pub trait SectionValue: Debug + Send + Sync + Any {
    /// The table as the scene file writes it; loading it resolves an equal value.
    fn to_table(&self) -> Table;
    fn as_any(&self) -> &dyn Any;
}

/// A resolved section, shared by the clones of its scene.
pub type Section = Arc<dyn SectionValue>;

/// How an effect reads its `[effects.NAME]` table.
#[derive(Clone, Copy)]
pub struct SectionKind {
    pub name: &'static str,
    /// The table resolved against the rest of the scene.
    pub resolve: fn(&Table, &Scene) -> Result<Section, SceneError>,
}

/// The sections of the effects that declare their own, in the order of their catalogue.
#[derive(Debug, Clone, Default)]
pub struct Sections(Vec<(&'static str, Section)>);

impl Sections {
    pub fn push(&mut self, name: &'static str, value: Section) {
        self.0.push((name, value));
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

/// Deserialises a section's table into its raw mirror, with errors keyed `effects.NAME.KEY` in
/// the vocabulary of the scene format.
pub fn read<T: DeserializeOwned>(table: &Table, scene: &Scene, name: &str) -> Result<T, SceneError> {
    serde_path_to_error::deserialize(Value::Table(table.clone()))
        .map_err(|e| super::load::serde_error(&scene.source, &e, &format!("effects.{name}")))
}
