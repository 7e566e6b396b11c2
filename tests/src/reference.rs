//! The reference values of `data/reference.json`, a verbatim copy of
//! `shared/references/reference.json`: computed independently of ep (30-digit Taylor
//! integration with mpmath, the closed-form elliptic period, textbook formulas, measured
//! constants); see its `_about` and `sources` fields.

use serde_json::Value;

/// The parsed reference file.
pub fn reference() -> Value {
    let text = include_str!("../data/reference.json");
    serde_json::from_str(text).expect("tests/data/reference.json is valid JSON")
}

/// A numeric array at a JSON pointer, e.g. `/rigid_body/samples/1`.
pub fn vector(pointer: &str) -> Vec<f64> {
    reference()
        .pointer(pointer)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("reference.json has no array at {pointer}"))
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect()
}

/// A number at a JSON pointer.
pub fn number(pointer: &str) -> f64 {
    reference()
        .pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("reference.json has no number at {pointer}"))
}
