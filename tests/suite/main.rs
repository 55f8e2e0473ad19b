//! One integration-test binary; its modules mirror `src/`.

mod bench;
mod cli;
mod common;
mod compare;
mod contact_angle;
mod crosscheck;
#[path = "../shared/diagnostics.rs"]
mod diagnostics;
mod effects;
mod equilibrium;
mod footprint;
mod mls;
mod neighbours;
mod operators;
mod output;
mod periodic;
mod points;
mod resolution;
mod restart;
mod scene;
mod scene_derive;
mod shifting;
mod solver;
mod study;
mod wall_bc;
