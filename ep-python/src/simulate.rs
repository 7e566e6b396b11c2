//! `ep.simulate`: one run of a built-in or declared system: the keywords fill ep-cli's typed
//! [`SimulateRequest`] (the request `ep simulate` fills from its flags) and
//! [`ep_cli::commands::simulate::run`] builds the system, fills in its defaults and
//! integrates, with the GIL released.

use ep_cli::commands::simulate::{SimulateRequest, SystemChoice};
use ep_cli::values;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arguments::{count, non_negative, numbers, parameters, positive};
use crate::declared::DeclaredSystem;
use crate::errors::{bad_input, to_py_err};
use crate::result::SimulationResult;

/// The system argument: a name (`str`) or a declared system. Plain data (`Send`), so that the
/// system itself is built and run on the far side of [`Python::detach`].
fn target(system: &Bound<'_, PyAny>) -> PyResult<SystemChoice> {
    if system.is_instance_of::<PyString>() {
        return Ok(SystemChoice::Builtin(system.extract()?));
    }
    if let Ok(declared) = system.cast::<DeclaredSystem>() {
        let (declaration, state) = declared.get().parts();
        return Ok(SystemChoice::Declared(declaration, state));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "system must be a name from ep.systems() or a system from ep.declare(), got {}",
        system.get_type().name()?
    )))
}

/// Integrate `system` (a name from `ep.systems()` or a system from `ep.declare`) from
/// `state` (default: the system's default state) to `t_end` with `method` and step `dt`
/// (the first step for the adaptive `dopri5` and `dop853`, which then keep `rtol`/`atol`),
/// recording every `record_every`-th step; `params` overrides parameters by name. At most
/// `max_steps` steps (default: about ten seconds of work).
///
/// Returns a `SimulationResult`. Raises `ValueError` for bad input (unknown system, method or
/// parameter, a state of the wrong length, a setting out of its domain) and
/// `ep.NumericalError` when the run fails (step budget, Newton iteration, overflow). The GIL
/// is released while the system integrates.
#[pyfunction]
#[pyo3(signature = (
    system,
    params = None,
    state = None,
    method = "gauss6",
    dt = Some(0.01),
    t_end = 10.0,
    rtol = 1e-10,
    atol = 1e-12,
    record_every = 1,
    *,
    max_steps = None,
))]
#[allow(clippy::too_many_arguments)] // the pinned keyword arguments of ep.simulate
pub fn simulate(
    py: Python<'_>,
    system: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyDict>>,
    state: Option<&Bound<'_, PyAny>>,
    method: &str,
    dt: Option<f64>,
    t_end: f64,
    rtol: f64,
    atol: f64,
    record_every: i64,
    max_steps: Option<i64>,
) -> PyResult<SimulationResult> {
    let system = target(system)?;
    let request = SimulateRequest {
        set: parameters(params)?,
        state: state.map(|s| numbers(s, "state")).transpose()?,
        method: Some(values::method(method).map_err(bad_input)?),
        dt: dt.map(|h| positive("dt", h)).transpose()?,
        t_end: Some(non_negative("t_end", t_end)?),
        rtol: Some(positive("rtol", rtol)?),
        atol: Some(positive("atol", atol)?),
        record_every: count("record_every", record_every)?,
        max_steps: max_steps.map(|n| count("max_steps", n)).transpose()?,
        ..SimulateRequest::new(system)
    };
    // The system (a `Box<dyn CliSystem>`, not `Send`) stays on the far side; the run comes back.
    let run = py
        .detach(move || ep_cli::commands::simulate::run(&request).map(|sim| sim.run))
        .map_err(to_py_err)?;
    SimulationResult::new(py, run)
}
