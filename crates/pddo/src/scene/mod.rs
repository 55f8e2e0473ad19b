//! Scene files: TOML parsing, `--set` overrides and validation, apart from the physics.
//!
//! A scene is read as TOML, the `--set KEY=VALUE` overrides are applied to the parsed table,
//! the table is deserialised into the raw mirror of the format (`raw`), and `validate`
//! checks every value and resolves names and defaults into the types of `types`; the sections
//! effects declare themselves are resolved by their owners (`section`). Every problem is a
//! `SceneError` naming the file, the key and what is wrong. `Scene::load` with the catalogue
//! of the enabled effects is in `physics::registry`.

pub mod derive;
pub mod error;
mod load;
mod overrides;
mod raw;
pub mod resolving;
pub mod section;
mod settings;
pub mod types;
mod validate;
pub mod value_checks;
mod write;

use std::path::Path;

pub use derive::Record;
pub use error::SceneError;
pub use load::{read_section, SectionKind};
pub use resolving::{HasSections, Resolving};
pub use section::{Facts, Section, SectionValue, Sections};
pub use types::*;

impl Scene {
    /// Reads a scene file, applies the `KEY=VALUE` overrides in order, and validates it, with
    /// the sections of `catalogue` resolved by their effects.
    pub fn load_with_catalogue(
        path: &Path,
        overrides: &[String],
        catalogue: &[SectionKind],
    ) -> Result<Scene, SceneError> {
        load::load_with(path, overrides, catalogue)
    }

    /// Parses scene text; `source` is the file named in errors and stored in `Scene::source`.
    pub fn parse_with_catalogue(
        text: &str,
        source: &Path,
        overrides: &[String],
        catalogue: &[SectionKind],
    ) -> Result<Scene, SceneError> {
        load::from_toml_str(text, source, overrides, catalogue)
    }

    /// The resolved scene as TOML, defaults filled in; loading it gives an equal `Scene`.
    pub fn to_toml(&self) -> String {
        write::to_toml(self)
    }

    /// Index of the fluid called `name`.
    pub fn fluid_index(&self, name: &str) -> Option<usize> {
        self.fluids.iter().position(|f| f.name == name)
    }

    /// Fluid points per direction: round(L / dx).
    pub fn lattice_counts(&self) -> [usize; 2] {
        validate::lattice_counts(&self.domain)
    }
}
