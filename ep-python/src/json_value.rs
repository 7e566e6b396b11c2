//! JSON values (what ep-cli's `--json` outputs are built from) as Python objects, so that a
//! dict from `ep.g2` has exactly the keys and numbers of `ep g2 --json`.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyNone};
use pyo3::IntoPyObjectExt;
use serde_json::Value;

/// `null` -> `None`, booleans, integers (as `int`), other numbers (as `float`), strings,
/// arrays -> `list`, objects -> `dict` (keys in the JSON's order).
pub fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    match value {
        Value::Null => Ok(PyNone::get(py).to_owned().into_any()),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)
            }
        }
        Value::String(s) => s.into_bound_py_any(py),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            Ok(list.into_any())
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, to_python(py, item)?)?;
            }
            Ok(dict.into_any())
        }
    }
}
