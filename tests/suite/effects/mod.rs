mod heat;
mod surface_tension;
