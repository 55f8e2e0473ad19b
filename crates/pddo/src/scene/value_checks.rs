//! Small value checks shared by the validator, each producing a keyed `SceneError`.

use std::path::Path;

use super::error::SceneError;
use super::types::Fluid;

/// Formats a number for a message: TOML spelling of non-finite values, shortest round-trip
/// form otherwise (`9e-5`, `0.25`, `3.0`).
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// Formats a pair as `[a, b]`.
pub fn pair(p: [f64; 2]) -> String {
    format!("[{}, {}]", num(p[0]), num(p[1]))
}

/// The scene spelling of a chosen option (`""` if it is none of `options`).
pub fn spelling<T: PartialEq>(options: &[(&'static str, T)], value: T) -> &'static str {
    options.iter().find(|(_, v)| *v == value).map_or("", |(n, _)| *n)
}

/// Quotes a name for a message: `"left"`.
pub fn quoted(name: &str) -> String {
    format!("{name:?}")
}

/// The file errors are reported against.
pub struct Ctx<'a> {
    pub file: &'a Path,
}

impl Ctx<'_> {
    pub fn err(&self, key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, key, message)
    }

    pub fn finite(&self, key: &str, x: f64) -> Result<f64, SceneError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(key, format!("must be a finite number, got {}", num(x))))
        }
    }

    /// Both components finite; the key of a component is `key[i]`.
    pub fn finite2(&self, key: &str, p: [f64; 2]) -> Result<[f64; 2], SceneError> {
        for (i, &x) in p.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), x)?;
        }
        Ok(p)
    }

    pub fn positive(&self, key: &str, x: f64) -> Result<f64, SceneError> {
        self.finite(key, x)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(key, format!("must be > 0, got {}", num(x))))
        }
    }

    pub fn non_negative(&self, key: &str, x: f64) -> Result<f64, SceneError> {
        self.finite(key, x)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(key, format!("must be >= 0, got {}", num(x))))
        }
    }

    /// An absolute temperature: finite and > 0 K.
    pub fn temperature(&self, key: &str, t: f64) -> Result<f64, SceneError> {
        self.finite(key, t)?;
        if t > 0.0 {
            Ok(t)
        } else {
            Err(self.err(key, format!("must be > 0 K, got {}", num(t))))
        }
    }

    /// Finite and accepted by `inside`; `interval` spells the allowed range, e.g. `(0, 1]`.
    pub fn within(
        &self,
        key: &str,
        x: f64,
        inside: impl Fn(f64) -> bool,
        interval: &str,
    ) -> Result<f64, SceneError> {
        self.finite(key, x)?;
        if inside(x) {
            Ok(x)
        } else {
            Err(self.err(key, format!("must be in {interval}, got {}", num(x))))
        }
    }

    /// One of the named `options`, `default` when `value` is absent; anything else is
    /// `unknown WHAT "x"; expected "a", "b" or "c"`.
    pub fn choice<T: Copy>(
        &self,
        key: &str,
        what: &str,
        value: Option<&str>,
        default: T,
        options: &[(&str, T)],
    ) -> Result<T, SceneError> {
        let Some(value) = value else {
            return Ok(default);
        };
        if let Some(&(_, choice)) = options.iter().find(|(name, _)| *name == value) {
            return Ok(choice);
        }
        let names: Vec<String> = options.iter().map(|(name, _)| quoted(name)).collect();
        let (last, rest) = names.split_last().expect("at least one option");
        let expected = if rest.is_empty() {
            last.clone()
        } else {
            format!("{} or {last}", rest.join(", "))
        };
        Err(self.err(
            key,
            format!("unknown {what} {}; expected {expected}", quoted(value)),
        ))
    }
}

/// Index of the fluid called `name`, or an error listing the fluids.
pub fn fluid_ref(ctx: &Ctx, key: &str, name: &str, fluids: &[Fluid]) -> Result<usize, SceneError> {
    fluids.iter().position(|f| f.name == name).ok_or_else(|| {
        let names: Vec<&str> = fluids.iter().map(|f| f.name.as_str()).collect();
        ctx.err(
            key,
            format!("unknown fluid {}; fluids are: {}", quoted(name), names.join(", ")),
        )
    })
}
