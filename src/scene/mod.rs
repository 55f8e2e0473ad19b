//! Scene files: TOML parsing, `--set` overrides and validation, apart from the physics.

pub mod types;

pub use types::*;
