//! The error type of scene loading: which file, which key, and what is wrong with it.

use std::path::PathBuf;

/// A problem in a scene file or in a `--set` override, displayed as `FILE: KEY: MESSAGE`.
///
/// `key` is a dotted path into the scene (`domain.spacing`, `fluids[1].conductivity`,
/// `regions[0].circle.radius`), or one of the pseudo-keys `(file)` (the file cannot be read),
/// `(syntax)` (the text is not valid TOML) and `--set KEY` (a bad override).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {key}: {message}", file.display())]
pub struct SceneError {
    pub file: PathBuf,
    pub key: String,
    pub message: String,
}

impl SceneError {
    pub fn new(file: impl Into<PathBuf>, key: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError {
            file: file.into(),
            key: key.into(),
            message: message.into(),
        }
    }
}
