//! `ep.declare(text, params)`: a system declared at run time in the attribute language (the
//! inside of `#[euler_poincare(...)]`), parsed, checked, proved and derived by the macro's own
//! engine through ep-declare, and evaluated by its register tapes. The object evaluates the
//! derived functions directly and runs through `ep.simulate` like a built-in.

use std::collections::BTreeMap;

use ep_cli::errors::CliError;
use ep_declare::{Declaration, DeclareError};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arguments::{numbers, parameters};
use crate::equations::Equations;
use crate::errors::to_py_err;

create_exception!(
    ep,
    DeclarationError,
    PyValueError,
    "A declaration the checker refused: a ValueError whose message is the check's, prefixed \
     with `line L, column C` in the declaration's text; the attributes `message`, `line` and \
     `column` carry the parts, and `errors` lists every independent mistake the checks found \
     as `(message, line, column)` tuples, this one first."
);

/// What `DeclaredSystem.__reduce__` gives pickle: `ep._declared` and its arguments (the
/// text, the parameter values, the default state).
type Reduced<'py> = (
    Bound<'py, PyAny>,
    (String, Bound<'py, PyDict>, Option<Vec<f64>>),
);

/// The refusal as a [`DeclarationError`] with its parts as attributes.
fn declaration_error(py: Python<'_>, e: DeclareError) -> PyErr {
    let err = DeclarationError::new_err(e.to_string());
    let value = err.value(py);
    let all: Vec<(String, usize, usize)> = std::iter::once(&e)
        .chain(&e.more)
        .map(|m| (m.message.clone(), m.line, m.column))
        .collect();
    let parts = [
        value.setattr("message", e.message.as_str()),
        value.setattr("line", e.line),
        value.setattr("column", e.column),
        value.setattr("errors", all),
    ];
    match parts.into_iter().find_map(Result::err) {
        Some(failed) => failed,
        None => err,
    }
}

/// A system declared at run time (from `ep.declare`). `rhs(x)`, `jacobian(x)`, `energy(x)`
/// and `conserved(x)` evaluate the derived functions at a state `x` (momenta, advected
/// components, group entries, in `state_names` order); `equations` renders in a notebook;
/// `ep.simulate(system, ...)` integrates it.
///
/// A first-order Lagrangian (linear in the velocity, with a `gauge(..)`) is its flow with the
/// group motion: the state is the configuration (advected components, group entries) then the
/// group matrix the flow carries (`g00`, `g01`, ..), `rhs` and `jacobian` the flow's
/// derivative and exact Jacobian, `energy` `<dl/dxi, xi> - l` at the solved velocity (minus
/// the Lagrangian's velocity-free part, conserved), `conserved` empty (a first-order
/// declaration has no declared invariants).
#[pyclass(module = "ep", frozen)]
pub struct DeclaredSystem {
    declaration: Declaration,
    default_state: Option<Vec<f64>>,
    /// The text it was declared from (what it pickles as, with its parameter values).
    text: String,
}

impl DeclaredSystem {
    /// The declaration (cheap to clone: its tapes are shared) and the default initial state.
    pub fn parts(&self) -> (Declaration, Option<Vec<f64>>) {
        (self.declaration.clone(), self.default_state.clone())
    }

    /// `x` as a state of this system.
    fn state(&self, x: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        numbers(x, "x")
    }
}

/// An ep-core refusal (a state of the wrong length) as Python sees ep-cli's.
fn core_error(e: ep_core::Error) -> PyErr {
    to_py_err(CliError::from(e))
}

#[pymethods]
impl DeclaredSystem {
    /// `dx/dt` at `x`.
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.state(x)?;
        Ok(self
            .declaration
            .rhs(&x)
            .map_err(core_error)?
            .into_pyarray(py))
    }

    /// The exact Jacobian `d(dx/dt)/dx` at `x`, `J[r, c] = d f_r / d x_c`.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = self.state(x)?;
        let n = x.len();
        let entries = self.declaration.jacobian(&x).map_err(core_error)?;
        let matrix = Array2::from_shape_vec((n, n), entries)
            .map_err(|e| PyValueError::new_err(format!("Jacobian shape: {e}")))?;
        Ok(matrix.into_pyarray(py))
    }

    /// The energy `h = <mu, xi> - l` at `x` (first order: at the solved velocity).
    fn energy(&self, x: &Bound<'_, PyAny>) -> PyResult<f64> {
        let x = self.state(x)?;
        self.declaration.energy(&x).map_err(core_error)
    }

    /// The declared invariants at `x`, name -> value.
    fn conserved<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.state(x)?;
        let values = self.declaration.conserved(&x).map_err(core_error)?;
        let d = PyDict::new(py);
        for (name, v) in self.declaration.conserved_names().iter().zip(values) {
            d.set_item(name, v)?;
        }
        Ok(d)
    }

    /// The derived equations (LaTeX; rendered by a notebook).
    #[getter]
    fn equations(&self) -> Equations {
        Equations::new(
            self.declaration.equations_latex(),
            self.declaration.equations_text(),
        )
    }

    /// The state components' names.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.declaration.state_names().to_vec()
    }

    /// The declared invariants' names.
    #[getter]
    fn conserved_names(&self) -> Vec<String> {
        self.declaration.conserved_names().to_vec()
    }

    /// The parameters (name -> value), in order of first use in the text.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let names = self.declaration.parameter_names();
        for (name, v) in names.iter().zip(self.declaration.parameter_values()) {
            d.set_item(name, *v)?;
        }
        Ok(d)
    }

    /// The algebra's name (`so3`, `se3`, `so31`, `poincare`, `so(4)`, `se(3)`, .., or `declared`).
    #[getter]
    fn algebra(&self) -> String {
        self.declaration.algebra_name().to_string()
    }

    /// The length of the state.
    #[getter]
    fn dimension(&self) -> usize {
        self.declaration.dimension()
    }

    /// Pickled as its text, its parameter values and its default state, declared again when
    /// unpickled (so a worker process derives it once and gets the same tapes).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let restore = py.import("ep")?.getattr("_declared")?;
        Ok((
            restore,
            (
                self.text.clone(),
                self.parameters(py)?,
                self.default_state.clone(),
            ),
        ))
    }

    /// The equations as LaTeX, for a notebook's display.
    fn _repr_latex_(&self) -> String {
        self.equations().display_math()
    }

    fn __repr__(&self) -> String {
        format!(
            "DeclaredSystem(algebra={}, state_names={:?}, conserved={:?})",
            self.declaration.algebra_name(),
            self.declaration.state_names(),
            self.declaration.conserved_names()
        )
    }
}

/// Declare a system from `text`, the inside of `#[euler_poincare(...)]`. Names the
/// expressions use that are not velocities, momenta, advected or group names are parameters,
/// valued from `params` (a dict; a missing or unknown one is an error naming it). `state`, if
/// given, is the initial state `ep.simulate` uses without one (else zeros).
///
/// The checks are the macro's (Jacobi identity, representations, invariant proofs, Legendre
/// map): a refused declaration raises `ep.DeclarationError` (a `ValueError`) with the
/// check's message and its `line L, column C` in `text`. The GIL is released while the
/// engine derives and proves.
#[pyfunction]
#[pyo3(signature = (text, params = None, *, state = None))]
pub fn declare(
    py: Python<'_>,
    text: String,
    params: Option<&Bound<'_, PyDict>>,
    state: Option<&Bound<'_, PyAny>>,
) -> PyResult<DeclaredSystem> {
    let params: BTreeMap<String, f64> = parameters(params)?.into_iter().collect();
    let default_state = state.map(|s| numbers(s, "state")).transpose()?;
    let declaration = py
        .detach(|| ep_declare::declare(&text, &params))
        .map_err(|e| declaration_error(py, e))?;
    if let Some(x) = &default_state {
        if x.len() != declaration.dimension() {
            return Err(PyValueError::new_err(format!(
                "state has {} components but the declaration's state has {} ({})",
                x.len(),
                declaration.dimension(),
                declaration.state_names().join(", ")
            )));
        }
    }
    Ok(DeclaredSystem {
        declaration,
        default_state,
        text,
    })
}

/// A pickled declared system declared again (what `DeclaredSystem.__reduce__` names).
#[pyfunction]
#[pyo3(name = "_declared", signature = (text, params, state = None))]
pub fn declared_again(
    py: Python<'_>,
    text: String,
    params: &Bound<'_, PyDict>,
    state: Option<&Bound<'_, PyAny>>,
) -> PyResult<DeclaredSystem> {
    declare(py, text, Some(params), state)
}
