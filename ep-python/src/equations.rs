//! `ep.equations(name)` and the [`Equations`] object a notebook renders: the derived equations
//! as LaTeX, the same text as `ep equations NAME --latex` (ep-cli's [`command::run`]).

use ep_cli::commands::equations::{self as command, EquationsRequest};
use pyo3::prelude::*;

use crate::errors::to_py_err;

/// A system's equations as LaTeX. `str(eq)` is the LaTeX itself; `_repr_latex_` wraps it in
/// display math, so Jupyter and IPython render it.
#[pyclass(module = "ep", frozen)]
pub struct Equations {
    /// The LaTeX (an `aligned` environment for the generated and the declared systems).
    #[pyo3(get)]
    latex: String,
    /// The equations in readable Unicode, for a terminal.
    #[pyo3(get)]
    unicode: String,
}

impl Equations {
    /// The equations with both renderings.
    pub fn new(latex: String, unicode: String) -> Self {
        Equations { latex, unicode }
    }

    /// Display math for a notebook.
    pub fn display_math(&self) -> String {
        format!("$$\n{}\n$$", self.latex.trim())
    }
}

#[pymethods]
impl Equations {
    /// Display math for a notebook.
    fn _repr_latex_(&self) -> String {
        self.display_math()
    }

    fn __str__(&self) -> String {
        self.latex.clone()
    }

    fn __repr__(&self) -> String {
        format!("Equations(\n{}\n)", self.unicode.trim_end())
    }
}

/// The derived equations of the built-in system `name` (as `ep list` names it); `ValueError`
/// with the closest names for an unknown one.
#[pyfunction]
pub fn equations(name: &str) -> PyResult<Equations> {
    let request = EquationsRequest {
        system: name.to_string(),
    };
    let found = command::run(&request).map_err(to_py_err)?;
    Ok(Equations::new(found.latex, found.unicode))
}
