//! `ep.step_map` (one fixed step as a map with its derivatives) and `ep.casadi` (a system's
//! exported CasADi functions, compiled and loaded), for optimal control.
//!
//! - A step map is `ep sensitivity` over one step: the system's one-step run with its tangent
//!   carried by ep-core's sensitivity code (`run_with_param_sensitivity`, which
//!   `ep_core::StepMap::jacobians` is), so `x_next` is the plain run's step bit for bit.
//! - `ep.casadi` exports the system with `ep export --lang casadi`'s code
//!   (`ep_cli::commands::export`), compiles it into a shared library with the C compiler
//!   (`$CC`, else `cc`) and returns `casadi.external("NAME_rhs", library)`.

use std::path::PathBuf;
use std::process::Command;

use ep_cli::commands::export::{ExportSource, Exported, Language};
use ep_cli::commands::simulate::{chosen_system, run_settings, SystemChoice};
use ep_cli::interface::CliSystem;
use ep_cli::values;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arguments::{numbers, parameters, positive};
use crate::declared::DeclaredSystem;
use crate::errors::{bad_input, to_py_err};

/// One step of a fixed-step method as a map `x_next = phi(x)`, with `jacobians(x)` giving
/// `(x_next, A, B, P)`: `A = dphi/dx` (N × N), `B = dphi/du` (N × U; the built-in and
/// declared systems have no inputs, so U = 0), `P = dphi/dp` (N × P, columns in the order of
/// `param_names`). The derivatives are those of the discrete map itself (the Gauss methods'
/// linearized stage equations at the converged stages), not of the exact flow.
#[pyclass(module = "ep", unsendable)]
pub struct StepMap {
    system: Box<dyn CliSystem>,
    settings: ep_cli::interface::RunSettings,
    /// The step size.
    #[pyo3(get)]
    h: f64,
    /// The method's name.
    #[pyo3(get)]
    method: String,
}

impl StepMap {
    fn state(&self, x: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let x = numbers(x, "x")?;
        let n = self.system.state_names().len();
        if x.len() != n {
            return Err(bad_input(format!(
                "x has {} components; {} has {n} ({})",
                x.len(),
                self.system.name(),
                self.system.state_names().join(", ")
            )));
        }
        Ok(x)
    }

    fn no_inputs(&self, u: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        match u.map(|u| numbers(u, "u")).transpose()? {
            Some(u) if !u.is_empty() => Err(bad_input(format!(
                "u has {} components; {} has no control inputs",
                u.len(),
                self.system.name()
            ))),
            _ => Ok(()),
        }
    }
}

#[pymethods]
impl StepMap {
    /// `x_next = phi(x)`; `u` must be `None` (or empty): the system has no inputs.
    #[pyo3(signature = (x, u=None))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.no_inputs(u)?;
        let x = self.state(x)?;
        let run = self
            .system
            .simulate(&x, &self.settings)
            .map_err(to_py_err)?;
        Ok(PyArray1::from_slice(py, run.final_state()))
    }

    /// `(x_next, A, B, P)` as NumPy arrays.
    #[pyo3(signature = (x, u=None))]
    #[allow(clippy::type_complexity)]
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        self.no_inputs(u)?;
        let x = self.state(x)?;
        let n = x.len();
        let s = self
            .system
            .sensitivity(&x, &self.settings)
            .map_err(to_py_err)?;
        let matrix = |rows: &[Vec<f64>], cols: usize| -> PyResult<Bound<'py, PyArray2<f64>>> {
            let flat: Vec<f64> = rows.iter().flatten().copied().collect();
            PyArray1::from_vec(py, flat)
                .reshape([rows.len(), cols])
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))
        };
        let np = self.system.parameters().len();
        Ok((
            PyArray1::from_slice(py, &s.final_state),
            matrix(&s.dx_dx0, n)?,
            matrix(&vec![Vec::new(); n], 0)?,
            matrix(&s.dx_dp, np)?,
        ))
    }

    /// The parameters, in the order of `P`'s columns.
    #[getter]
    fn param_names(&self) -> Vec<&'static str> {
        self.system.parameters().iter().map(|p| p.0).collect()
    }

    /// The state's components, in the order of `x`.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.system.state_names()
    }
}

/// The system argument of `ep.step_map`: a name or a declared system.
fn choice(system: &Bound<'_, PyAny>) -> PyResult<SystemChoice> {
    if system.is_instance_of::<PyString>() {
        return Ok(SystemChoice::Builtin(system.extract()?));
    }
    if let Ok(declared) = system.cast::<DeclaredSystem>() {
        let (declaration, state) = declared.get().parts();
        return Ok(SystemChoice::Declared(declaration, state));
    }
    Err(PyTypeError::new_err(format!(
        "system must be a name from ep.systems() or a system from ep.declare(), got {}",
        system.get_type().name()?
    )))
}

/// `ep.step_map(system, method="gauss6", h=0.01, params={})`: one step of size `h` of
/// `method` (fixed-step methods: rk4, implicit-midpoint, gauss4, gauss6) of `system` (a name
/// from `ep.systems()` or a system from `ep.declare`) with `params` set, as a `StepMap`.
#[pyfunction]
#[pyo3(signature = (system, method = "gauss6", h = 0.01, params = None))]
pub fn step_map(
    system: &Bound<'_, PyAny>,
    method: &str,
    h: f64,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<StepMap> {
    let h = positive("h", h)?;
    let m = values::method(method).map_err(bad_input)?;
    if m.is_adaptive() {
        return Err(bad_input(format!(
            "method `{method}` chooses its own step sizes, so it has no step map of a given h: \
             use rk4, implicit-midpoint, gauss4 or gauss6"
        )));
    }
    let sys = chosen_system(&choice(system)?, &parameters(params)?).map_err(to_py_err)?;
    let settings = run_settings(sys.as_ref(), Some(m), Some(h), Some(h), (None, None), None);
    Ok(StepMap {
        system: sys,
        settings,
        h,
        method: m.name().to_string(),
    })
}

/// What `ep.casadi` exports: a built-in name, a declared system, or a declaration's text.
fn exported(system: &Bound<'_, PyAny>) -> PyResult<Exported> {
    if let Ok(declared) = system.cast::<DeclaredSystem>() {
        let (declaration, _) = declared.get().parts();
        let text = declaration.system_info().declaration;
        return ep_declare::export::export(text, "declared", None, Language::Casadi)
            .map_err(|e| bad_input(e.to_string()));
    }
    let text: String = system.extract().map_err(|_| {
        PyTypeError::new_err(
            "system must be a name from ep.systems(), a system from ep.declare(), or the text of \
             a declaration",
        )
    })?;
    if text.contains('=') {
        // The text of a declaration (it may have inputs, which ep.declare refuses: the export
        // needs no tape).
        return ep_declare::export::export(&text, "declared", None, Language::Casadi)
            .map_err(|e| bad_input(e.to_string()));
    }
    ep_cli::commands::export::run(&ExportSource::System(text), Language::Casadi).map_err(to_py_err)
}

/// `ep.casadi(system)`: the CasADi `Function` `NAME_rhs` of `(x, p)` (`(x, u, p)` for a
/// declaration with inputs) whose `jacobian()` is ep's exact Jacobian: the system exported
/// for CasADi, compiled with the C compiler (`$CC` or `cc`) into a shared library in a
/// temporary directory, loaded with `casadi.external`. `system`: a name from `ep.systems()`,
/// a system from `ep.declare`, or the text of a declaration (inputs allowed). `options` go to
/// `casadi.external` (e.g. `{"enable_fd": True}` for second derivatives by differences of the
/// exact Jacobian). Raises `RuntimeError` without a C compiler, `ImportError` without casadi.
#[pyfunction]
#[pyo3(signature = (system, options = None))]
pub fn casadi<'py>(
    py: Python<'py>,
    system: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let e = exported(system)?;
    let casadi = py.import("casadi")?;
    let library = build_library(&e)?;
    let name = format!("{}_rhs", e.name);
    let path = library.display().to_string();
    match options {
        Some(o) => casadi.call_method1("external", (name, path, o)),
        None => casadi.call_method1("external", (name, path)),
    }
}

/// Write and compile `e` into `NAME.so` in a directory of its own; its path.
fn build_library(e: &Exported) -> PyResult<PathBuf> {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    e.source.hash(&mut hasher);
    let dir = std::env::temp_dir().join(format!(
        "ep-casadi-{}-{:016x}",
        std::process::id(),
        hasher.finish()
    ));
    ep_cli::commands::export::write(e, &dir).map_err(to_py_err)?;
    let library = dir.join(format!("{}.so", e.name));
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let output = Command::new(&compiler)
        .args(["-std=c99", "-O2", "-shared", "-fPIC"])
        .arg(dir.join(format!("{}.c", e.name)))
        .arg("-o")
        .arg(&library)
        .arg("-lm")
        .output()
        .map_err(|err| {
            PyRuntimeError::new_err(format!(
                "ep.casadi compiles the exported functions with a C compiler, and `{compiler}` \
                 cannot be run ({err}); install one (gcc or clang) or set CC"
            ))
        })?;
    if !output.status.success() {
        return Err(PyRuntimeError::new_err(format!(
            "`{compiler}` could not compile the exported functions: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    Ok(library)
}
