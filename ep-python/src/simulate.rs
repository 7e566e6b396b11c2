//! `ep.simulate`: one run of a built-in or declared system through ep-cli's
//! [`CliSystem::simulate`], the same path as `ep simulate`, with the GIL released.

use ep_cli::errors::CliError;
use ep_cli::registry;
use ep_cli::runtime_system::from_declaration_with_state;
use ep_cli::simulate::{initial_state, run_settings};
use ep_cli::system::{CliSystem, RunResult, RunSettings};
use ep_cli::values;
use ep_core::Method;
use ep_declare::Declaration;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arguments::{count, non_negative, numbers, parameters, positive};
use crate::declared::DeclaredSystem;
use crate::errors::{bad_input, to_py_err};
use crate::result::SimulationResult;

/// Which system a run is of. Plain data (`Send`), so that the system itself is built and run
/// on the far side of [`Python::detach`]: ep-cli's `Box<dyn CliSystem>` is not `Send`.
enum Target {
    /// A registry name, as `ep list` shows it.
    Builtin(String),
    /// A declaration with its default initial state.
    Declared(Declaration, Option<Vec<f64>>),
}

impl Target {
    /// The system, with its own default parameters.
    fn build(&self) -> Result<Box<dyn CliSystem>, CliError> {
        match self {
            Target::Builtin(name) => registry::find(name),
            Target::Declared(declaration, state) => {
                from_declaration_with_state(declaration.clone(), state.as_deref())
            }
        }
    }
}

/// Everything a run needs, validated as far as it can be without the system.
struct Request {
    target: Target,
    params: Vec<(String, f64)>,
    state: Option<Vec<f64>>,
    method: Method,
    dt: Option<f64>,
    t_end: f64,
    rtol: f64,
    atol: f64,
    record_every: usize,
    max_steps: Option<usize>,
}

impl Request {
    /// Build the system, set its parameters, check the state against it, fill in the
    /// system's defaults (ep-cli's [`run_settings`]) and integrate.
    fn run(self) -> Result<RunResult, CliError> {
        let mut system = self.target.build()?;
        for (name, value) in &self.params {
            system.set_parameter(name, *value)?;
        }
        let x0 = initial_state(system.as_ref(), self.state.as_deref())?;
        let settings = RunSettings {
            record_every: self.record_every,
            ..run_settings(
                system.as_ref(),
                Some(self.method),
                self.dt,
                Some(self.t_end),
                (Some(self.rtol), Some(self.atol)),
                self.max_steps,
            )
        };
        system
            .simulate(&x0, &settings)
            .map_err(|e| e.context(system.name()))
    }
}

/// The system argument: a name (`str`) or a declared system.
fn target(system: &Bound<'_, PyAny>) -> PyResult<Target> {
    if system.is_instance_of::<PyString>() {
        return Ok(Target::Builtin(system.extract()?));
    }
    if let Ok(declared) = system.cast::<DeclaredSystem>() {
        let (declaration, state) = declared.get().parts();
        return Ok(Target::Declared(declaration, state));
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
    let request = Request {
        target: target(system)?,
        params: parameters(params)?,
        state: state.map(|s| numbers(s, "state")).transpose()?,
        method: values::method(method).map_err(bad_input)?,
        dt: dt.map(|h| positive("dt", h)).transpose()?,
        t_end: non_negative("t_end", t_end)?,
        rtol: positive("rtol", rtol)?,
        atol: positive("atol", atol)?,
        record_every: count("record_every", record_every)?,
        max_steps: max_steps.map(|n| count("max_steps", n)).transpose()?,
    };
    let run = py.detach(move || request.run()).map_err(to_py_err)?;
    SimulationResult::new(py, run)
}
