//! The `system` argument every function takes: a built-in system's name (`str`) or a system
//! from `ep.declare`, as ep-cli's [`SystemChoice`] (plain data, `Send`, so that the system
//! itself is built and run on the far side of `Python::detach`).

use ep_cli::commands::simulate::SystemChoice;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::declared::DeclaredSystem;

/// `system` as a [`SystemChoice`]; a `TypeError` for anything else.
pub fn target(system: &Bound<'_, PyAny>) -> PyResult<SystemChoice> {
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

/// The built-in system's name `system` must be, for the analyses that run only those
/// (sections, sensitivities, stability need the system's own tables: equilibria, the
/// parameter Jacobian); a `ValueError` for a declared system, a `TypeError` otherwise.
pub fn builtin_name(system: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    match target(system)? {
        SystemChoice::Builtin(name) => Ok(name),
        _ => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what} runs the built-in systems (a name from ep.systems()); a declared system has no {what} in ep yet"
        ))),
    }
}
