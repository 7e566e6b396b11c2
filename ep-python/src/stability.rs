//! `ep.stability`: the spectrum of the linearization of a built-in system at an
//! equilibrium: the arguments fill ep-cli's [`StabilityRequest`], and the result is the JSON
//! object `ep stability --json` prints (read by Python's `json` module, so every number is
//! the command line's), with the eigenvalues as a complex NumPy array.

use ep_cli::commands::stability::{self as command, StabilityRequest};
use ep_cli::values;
use numpy::{Complex64, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arguments::{numbers, parameters};
use crate::errors::{bad_input, to_py_err};
use crate::system_arg::builtin_name;

/// The linearization of `system` (a built-in system's name) at an equilibrium: `equilibrium`
/// is a family as `ep stability --equilibrium` takes it (`"upright"`, `"upright,spin=5"`,
/// `"axis=2"`; `None`: the system's first family with its defaults, see
/// `ep.systems()`), or a state (a sequence of numbers) that is an equilibrium. `params` sets
/// system parameters and family parameters by name (like `--set`).
///
/// Returns the dict `ep stability --json` prints: `eigenvalues` (a complex NumPy array, by
/// decreasing real part), `spectrally_stable` (no real part above the neutral tolerance
/// times `jacobian_norm`), `largest_real_part`, `jacobian_norm`, `equilibrium_state`,
/// `state_names`, `system`, `equilibrium` and `parameters`.
#[pyfunction]
#[pyo3(signature = (system, equilibrium = None, params = None))]
pub fn stability<'py>(
    py: Python<'py>,
    system: &Bound<'py, PyAny>,
    equilibrium: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut request = StabilityRequest {
        system: builtin_name(system, "a stability analysis")?,
        set: parameters(params)?,
        equilibrium: None,
        sweep: None,
        state: None,
        // Unused without a sweep; the command line's defaults.
        rtol: 1e-12,
        samples: 64,
    };
    match equilibrium {
        None => {}
        Some(e) if e.is_none() => {}
        Some(e) if e.is_instance_of::<PyString>() => {
            let spec: String = e.extract()?;
            request.equilibrium = Some(values::equilibrium(&spec).map_err(bad_input)?);
        }
        Some(e) => request.state = Some(numbers(e, "equilibrium")?),
    }
    let text = py
        .detach(move || command::run(&request).map(|s| s.json().to_string()))
        .map_err(to_py_err)?;
    let d = py
        .import("json")?
        .call_method1("loads", (text,))?
        .cast_into::<PyDict>()?;
    if let Some(pairs) = d.get_item("eigenvalues")? {
        let pairs: Vec<Vec<f64>> = pairs.extract()?;
        let z: Vec<Complex64> = pairs.iter().map(|p| Complex64::new(p[0], p[1])).collect();
        d.set_item("eigenvalues", z.into_pyarray(py))?;
    }
    Ok(d.into_any())
}
