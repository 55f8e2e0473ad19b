mod buoyancy;
mod flow;
pub(crate) mod heat;
mod marangoni;
mod resolution;
mod surface_tension;
mod wetting;
