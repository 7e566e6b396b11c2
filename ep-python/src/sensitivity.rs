//! `ep.sensitivity`: one run of a built-in system with `dx(T)/dx0` and `dx(T)/dp` carried
//! along: the keywords fill ep-cli's [`SensitivityRequest`], and the result is the JSON
//! object `ep sensitivity` prints (read by Python's `json` module, so every number is the
//! command line's), with the two matrices as NumPy arrays and `param_names` beside
//! `parameters`.

use ep_cli::commands::sensitivity::{self as command, SensitivityRequest};
use ep_cli::values;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arguments::{count, non_negative, numbers, parameters, positive};
use crate::errors::{bad_input, to_py_err};
use crate::system_arg::builtin_name;

/// The derivatives of the final state of one run of `system` (a built-in system's name):
/// `dx_dx0` (N x N, `d x(T)_i / d x(0)_j`) and `dx_dp` (N x P, columns in the order of
/// `param_names`), integrated along the run with the system's exact Jacobian and parameter
/// Jacobian (the variational equations, by the same method). `params` sets parameters,
/// `state` the initial state (default: the system's), `method`, `dt` and `t_end` the run
/// (default: the system's, as `ep simulate`); `rtol`/`atol` for the adaptive methods;
/// at most `max_steps` steps.
///
/// Returns the dict `ep sensitivity --json` prints (`system`, `method`, `t_end`, `dt`,
/// `state_names`, `parameters`, `initial_state`, `final_state`, `dx_dx0`, `dx_dp`, `steps`)
/// with `dx_dx0` and `dx_dp` as 2-D NumPy arrays and `param_names` (= `parameters`).
#[pyfunction]
#[pyo3(signature = (
    system,
    params = None,
    state = None,
    method = None,
    dt = None,
    t_end = None,
    *,
    rtol = None,
    atol = None,
    max_steps = None,
))]
#[allow(clippy::too_many_arguments)] // the pinned keyword arguments of ep.sensitivity
pub fn sensitivity<'py>(
    py: Python<'py>,
    system: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyDict>>,
    state: Option<&Bound<'py, PyAny>>,
    method: Option<&str>,
    dt: Option<f64>,
    t_end: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_steps: Option<i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let request = SensitivityRequest {
        system: builtin_name(system, "a sensitivity analysis")?,
        set: parameters(params)?,
        state: state.map(|s| numbers(s, "state")).transpose()?,
        method: method
            .map(|m| values::method(m).map_err(bad_input))
            .transpose()?,
        dt: dt.map(|h| positive("dt", h)).transpose()?,
        t_end: t_end.map(|t| non_negative("t_end", t)).transpose()?,
        rtol: rtol.map(|r| positive("rtol", r)).transpose()?,
        atol: atol.map(|a| positive("atol", a)).transpose()?,
        max_steps: max_steps.map(|n| count("max_steps", n)).transpose()?,
    };
    let text = py
        .detach(move || command::run(&request).map(|s| s.json().to_string()))
        .map_err(to_py_err)?;
    let d = py
        .import("json")?
        .call_method1("loads", (text,))?
        .cast_into::<PyDict>()?;
    let np = py.import("numpy")?;
    for key in ["dx_dx0", "dx_dp"] {
        if let Some(rows) = d.get_item(key)? {
            let matrix = np.call_method1("array", (rows, "float64"))?;
            // A system without parameters: an N x 0 matrix, not a 1-D array of N empty rows.
            let n = d
                .get_item("state_names")?
                .map(|s| s.len())
                .transpose()?
                .unwrap_or(0);
            let matrix = matrix.call_method1("reshape", (n, -1))?;
            let _: &Bound<'_, PyArray2<f64>> = matrix.cast()?;
            d.set_item(key, matrix)?;
        }
    }
    if let Some(names) = d.get_item("parameters")? {
        d.set_item("param_names", names)?;
    }
    Ok(d.into_any())
}
