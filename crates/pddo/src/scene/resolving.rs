//! What an effect's section is resolved against ([`Resolving`]), and where an effect finds its
//! own and the other sections, in a scene or in one being resolved ([`HasSections`]).

use std::path::Path;

use super::section::Sections;
use super::types::{Domain, Fluid, Initial, Scene, Walls};

/// What a section is resolved against: the scene's validated core and the sections before it.
pub struct Resolving<'a> {
    /// The scene file, named in errors.
    pub source: &'a Path,
    pub domain: &'a Domain,
    pub walls: &'a Walls,
    pub fluids: &'a [Fluid],
    pub initial: &'a Initial,
    /// The sections resolved before this one (earlier in the catalogue).
    pub sections: &'a Sections,
}

/// A scene, or one being resolved: where an effect finds its own and the other sections.
pub trait HasSections {
    fn sections(&self) -> &Sections;
}

impl HasSections for Scene {
    fn sections(&self) -> &Sections {
        &self.effects.sections
    }
}

impl HasSections for Resolving<'_> {
    fn sections(&self) -> &Sections {
        self.sections
    }
}

impl<T: HasSections + ?Sized> HasSections for &T {
    fn sections(&self) -> &Sections {
        (**self).sections()
    }
}
