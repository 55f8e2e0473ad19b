//! One integration-test binary; its modules mirror the crates: `kernels`, `physics`, `solver`,
//! `analysis`, `scene` and `output` of the `pddo` library, `compare` of `pddo-compare`, and the
//! `commands` of the `pddo` binary.

mod analysis;
mod commands;
mod common;
mod compare;
#[path = "../shared/diagnostics.rs"]
mod diagnostics;
mod kernels;
mod output;
mod physics;
mod scene;
mod solver;
