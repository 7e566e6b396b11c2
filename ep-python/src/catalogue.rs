//! `ep.systems()`: the built-in systems as Python dicts, from the summaries `ep list` shows
//! (ep-cli's [`list::run`]).

use ep_cli::commands::list::{self, ListRequest, SystemSummary};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// One system: `name`, `description`, `algebra`, `state_names`, `parameters` (name -> default
/// value, in declaration order), `conserved` (the invariants besides the energy, as
/// `SimulationResult.conserved` keys them), `default_state` and `defaults` (`method`, `dt`,
/// `t_end` that `ep simulate` uses).
pub fn describe<'py>(py: Python<'py>, system: &SystemSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", system.name)?;
    d.set_item("description", system.description)?;
    d.set_item("algebra", &system.algebra)?;
    d.set_item("state_names", &system.state_names)?;
    let parameters = PyDict::new(py);
    for (name, value) in &system.parameters {
        parameters.set_item(name, value)?;
    }
    d.set_item("parameters", parameters)?;
    d.set_item("conserved", &system.invariants)?;
    d.set_item("default_state", &system.default_state)?;
    let run = system.defaults;
    let defaults = PyDict::new(py);
    defaults.set_item("method", run.method.name())?;
    defaults.set_item("dt", run.dt)?;
    defaults.set_item("t_end", run.t_end)?;
    d.set_item("defaults", defaults)?;
    Ok(d)
}

/// Every built-in system, in `ep list`'s order, as a list of dicts (see [`describe`]).
#[pyfunction]
pub fn systems(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let list = PyList::empty(py);
    for system in list::run(&ListRequest) {
        list.append(describe(py, &system)?)?;
    }
    Ok(list)
}
