mod mls;
mod neighbours;
mod operators;
mod periodic;
mod points;
mod shifting;
mod walls;
mod weights;
