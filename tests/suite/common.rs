//! Helpers shared by the test modules: scenes from TOML text, the pddo binary.

use pddo::scene::Scene;
use std::path::{Path, PathBuf};

/// A validated scene from TOML text (panics with the error: tests only).
pub fn scene(text: &str) -> Scene {
    Scene::from_toml_str(text, Path::new("<test>"), &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// A shipped case with overrides.
pub fn case(name: &str, overrides: &[&str]) -> Scene {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    pddo::load_scene(&repo().join("cases").join(name), &overrides).unwrap_or_else(|e| panic!("{e}"))
}

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The pddo binary built for this test run.
pub fn pddo_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_pddo"))
}
