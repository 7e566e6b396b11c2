//! matplotlib, when installed: the axes a `plot` method draws on.

use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;

/// `ax`, or the axes of a new figure; an `ImportError` that says what to install when
/// matplotlib is missing.
pub fn axes<'py>(py: Python<'py>, ax: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    if let Some(ax) = ax.filter(|a| !a.is_none()) {
        return Ok(ax);
    }
    let plt = py
        .import("matplotlib.pyplot")
        .map_err(|_| PyImportError::new_err("plot needs matplotlib: pip install matplotlib"))?;
    let (_figure, ax): (Bound<'py, PyAny>, Bound<'py, PyAny>) =
        plt.call_method0("subplots")?.extract()?;
    Ok(ax)
}
