//! `ep.simulate`: one run of a built-in or declared system: the keywords fill ep-cli's typed
//! [`SimulateRequest`] (the request `ep simulate` fills from its flags), and
//! [`runner::execute`] builds the system, fills in its defaults and integrates with the GIL
//! released, locating the events and watching for Ctrl-C.

use ep_cli::commands::simulate::SimulateRequest;
use ep_cli::values;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arguments::{count, non_negative, numbers, parameters, positive};
use crate::errors::bad_input;
use crate::events::{self, Event};
use crate::result::SimulationResult;
use crate::runner::{self, RunInputs};
use crate::system_arg::target;

/// Integrate `system` (a name from `ep.systems()` or a system from `ep.declare`) from
/// `state` (default: the system's default state) to `t_end` with `method` and step `dt`
/// (the first step for the adaptive `dopri5` and `dop853`, which then keep `rtol`/`atol`),
/// recording every `record_every`-th step; `params` overrides parameters by name. At most
/// `max_steps` steps (default: about ten seconds of work).
///
/// `events` is a list of `ep.Event`s located during the run (`result.events`; a terminal one
/// ends the run at its hit). `control` is for systems with inputs (none of the systems ep
/// runs has one yet, so anything but `None` is refused). `progress=True` shows a progress bar
/// (tqdm when installed, else a line on stderr). `dense_output=True` keeps every step's
/// interpolant at once for `result.at(t)` (otherwise the first `at` runs again to get it).
/// Ctrl-C stops the run within a fraction of a second with `KeyboardInterrupt`.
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
    events = None,
    control = None,
    progress = false,
    *,
    max_steps = None,
    dense_output = false,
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
    events: Option<Vec<Py<Event>>>,
    control: Option<&Bound<'_, PyAny>>,
    progress: bool,
    max_steps: Option<i64>,
    dense_output: bool,
) -> PyResult<SimulationResult> {
    if control.is_some_and(|c| !c.is_none()) {
        return Err(bad_input(
            "control: none of the systems ep runs takes inputs (a declaration with `input = [..]` is refused at run time), so there is nothing to control",
        ));
    }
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
    let inputs = RunInputs {
        request,
        events: events::specs(py, events.as_deref().unwrap_or_default())?,
    };
    let run = runner::execute(py, &inputs, dense_output, progress)?;
    SimulationResult::new(py, run, inputs)
}
