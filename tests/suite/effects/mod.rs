mod flow;
pub(crate) mod heat;
mod surface_tension;
mod wetting;
