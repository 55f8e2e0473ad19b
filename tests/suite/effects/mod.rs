mod flow;
mod heat;
mod surface_tension;
