//! The scene parser and the `--set` overrides never panic: shipped scenes with random edits
//! (bytes cut, TOML tokens and extreme values put in, lines doubled) and random overrides (real
//! and made-up keys, values of every TOML type and malformed ones) are read and planned as
//! `pddo run` does; each either loads or is refused with an error. 2000 cases each run with
//! the suite; `cargo test --release --test reliability -- --ignored fuzz` runs 1e5 each.

use crate::common::repo;
use pddo::scene::Scene;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::path::Path;

/// Cases of the short versions.
const SHORT: u32 = 2_000;
/// Cases of the ignored long versions.
const LONG: u32 = 100_000;

/// Pieces of TOML put into the text, and values of the overrides.
const TOKENS: &[&str] = &[
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    ",",
    ".",
    "\"",
    "'",
    "#",
    "\n",
    " ",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "-0.0",
    "true",
    "\"\"",
    "[]",
    "{}",
    "[[fluids]]",
    "[[regions]]",
    "[effects.flow]",
    "[effects.heat]",
    "[walls.top]",
    "name = \"x\"",
    "fluid = \"gas\"",
    "spacing = 0",
    "size = [1e9, 1e9]",
    "horizon = 1e6",
    "wall_layers = 1000000",
    "end_time = 1e300",
    "18446744073709551616",
    "\u{0}",
    "\u{feff}",
    "é",
];

/// Dotted keys of the overrides, real ones first.
const KEYS: &[&str] = &[
    "domain.spacing",
    "domain.size",
    "domain.horizon",
    "domain.wall_layers",
    "domain.periodic",
    "fluids.0.density",
    "fluids.1.viscosity",
    "fluids.gas.name",
    "fluids.9.density",
    "regions.0.rectangle",
    "regions.0.circle.radius",
    "effects.flow",
    "effects.heat",
    "effects.surface_tension.coefficient",
    "effects.wetting.contact_angle",
    "effects.gravity",
    "effects.marangoni",
    "walls.top.velocity",
    "walls.bottom.temperature",
    "run.end_time",
    "run.output_interval",
    "run.outputs",
    "numerics.time_step",
    "numerics.cfl",
    "numerics.heat_scheme",
    "initial.temperature",
    "name",
    "",
    ".",
    "a..b",
    "fluids.-1",
    "domain.spacing.x",
    "effects.flow.nope",
];

/// The shipped scenes' text, sorted by name.
fn shipped() -> Vec<(String, String)> {
    let mut scenes: Vec<(String, String)> = std::fs::read_dir(repo().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| (p.display().to_string(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    scenes.sort();
    scenes
}

/// Read and plan a scene as `pddo run` does (`pddo::load_scene` on text); Ok or an error,
/// never a panic.
fn load(text: &str, source: &str, overrides: &[String]) {
    if let Ok(scene) = Scene::from_toml_str(text, Path::new(source), overrides) {
        let _ = pddo::solver::plan::Plan::new(&scene);
    }
}

/// One edit of a text: at a fraction of its length, cut some bytes, put in a token, or double
/// the line there.
#[derive(Debug, Clone)]
enum Edit {
    Cut(f64, usize),
    Put(f64, usize),
    Double(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0, 1usize..40).prop_map(|(at, n)| Edit::Cut(at, n)),
        (0.0..1.0, 0..TOKENS.len()).prop_map(|(at, t)| Edit::Put(at, t)),
        (0.0..1.0).prop_map(Edit::Double),
    ]
}

/// The byte index at fraction `at` of `text`, moved back to a character boundary.
fn boundary(text: &str, at: f64) -> usize {
    let mut i = (at * text.len() as f64) as usize;
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &mut String, edit: &Edit) {
    match *edit {
        Edit::Cut(at, n) => {
            let start = boundary(text, at);
            let mut end = (start + n).min(text.len());
            while !text.is_char_boundary(end) {
                end += 1;
            }
            text.replace_range(start..end, "");
        }
        Edit::Put(at, token) => text.insert_str(boundary(text, at), TOKENS[token]),
        Edit::Double(at) => {
            let i = boundary(text, at);
            let start = text[..i].rfind('\n').map_or(0, |j| j + 1);
            let end = text[i..].find('\n').map_or(text.len(), |j| i + j + 1);
            let line = text[start..end].to_string();
            text.insert_str(start, &line);
        }
    }
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    })
}

/// Draw a shipped scene and a value of `drawn` `cases` times and try `case` on each (source,
/// text, value); a panic fails with the smallest case proptest finds.
fn fuzz<S: Strategy>(cases: u32, drawn: S, case: impl Fn(&str, &str, S::Value)) {
    let scenes = shipped();
    runner(cases)
        .run(&(0..scenes.len(), drawn), |(i, value)| {
            let (source, text) = &scenes[i];
            case(source, text, value);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

fn fuzz_text(cases: u32) {
    fuzz(
        cases,
        prop::collection::vec(edit(), 1..6),
        |source, text, edits| {
            let mut text = text.to_string();
            for e in &edits {
                apply(&mut text, e);
            }
            load(&text, source, &[]);
        },
    );
}

/// Strings the scenes use as values.
const WORDS: &[&str] = &[
    "\"gas\"",
    "\"liquid\"",
    "\"drop\"",
    "\"no-slip\"",
    "\"free-slip\"",
    "\"insulated\"",
    "\"explicit\"",
    "\"implicit\"",
    "\"vtk\"",
    "\"hdf5\"",
    "\"x\"",
    "\"bottom\"",
    "\"top\"",
];

/// One value: mostly a number of a physical size (1e-12 to 1e12, either sign), else a word of
/// the scenes, a token, any float or integer, or garbage.
fn leaf() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-12i32..12, -1.0..1.0f64).prop_map(|(e, m)| format!("{:e}", m * 10f64.powi(e))),
        2 => (0..WORDS.len()).prop_map(|w| WORDS[w].to_string()),
        2 => (0..TOKENS.len()).prop_map(|t| TOKENS[t].to_string()),
        1 => any::<f64>().prop_map(|x| format!("{x:e}")),
        1 => any::<i64>().prop_map(|n| n.to_string()),
        1 => "[a-z_\"' =.\\[\\]{}-]{0,12}",
    ]
}

/// A value of an override: a value, or an array or a table of them.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => leaf(),
        2 => prop::collection::vec(leaf(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => prop::collection::vec(("[a-z_]{1,8}", leaf()), 0..3).prop_map(|v| {
            let pairs: Vec<String> = v.into_iter().map(|(k, x)| format!("{k} = {x}")).collect();
            format!("{{{}}}", pairs.join(", "))
        }),
    ]
}

/// `KEY=VALUE`, now and then without the `=` or with a made-up last part.
fn assignment() -> impl Strategy<Value = String> {
    (0..KEYS.len(), value(), 0u8..10, "[a-z_0-9]{1,6}").prop_map(|(k, v, form, part)| match form {
        0 => format!("{}{v}", KEYS[k]),
        1 => format!("{}.{part}={v}", KEYS[k]),
        _ => format!("{}={v}", KEYS[k]),
    })
}

fn fuzz_overrides(cases: u32) {
    fuzz(
        cases,
        prop::collection::vec(assignment(), 1..4),
        |source, text, overrides| load(text, source, &overrides),
    );
}

#[test]
fn fuzz_scene_text() {
    fuzz_text(SHORT);
}

#[test]
fn fuzz_set_overrides() {
    fuzz_overrides(SHORT);
}

#[test]
#[ignore = "1e5 cases, 5 to 30 s in release: cargo test --release --test reliability -- --ignored fuzz"]
fn fuzz_scene_text_long() {
    fuzz_text(LONG);
}

#[test]
#[ignore = "1e5 cases, 5 to 30 s in release: cargo test --release --test reliability -- --ignored fuzz"]
fn fuzz_set_overrides_long() {
    fuzz_overrides(LONG);
}
