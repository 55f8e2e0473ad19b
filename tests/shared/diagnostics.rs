//! Reading a simulation's `summary.json` diagnostics in tests (shared by the test binaries).

use pddo::solver::Simulation;
use serde_json::Value;
use std::collections::HashMap;

/// Diagnostics as a map of dotted names.
pub fn diagnostics(sim: &Simulation) -> HashMap<String, Value> {
    sim.diagnostics().into_iter().collect()
}

/// One numeric diagnostic (panics naming the key when it is missing).
pub fn number(d: &HashMap<String, Value>, key: &str) -> f64 {
    d.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("diagnostic {key} missing: {d:?}"))
}
