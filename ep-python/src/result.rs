//! [`SimulationResult`]: what `ep.simulate` returns, ep-cli's [`RunResult`] as NumPy arrays.

use ep_cli::interface::RunResult;
use ep_core::Stats;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// One run: `t` (recorded times, 1-D), `x` (one row per recorded time), `final_state`,
/// `energy` (`None` for a system without one), `conserved` (invariant name -> values along
/// `t`), `stats` (the run's cost), `state_names` and `method`.
#[pyclass(module = "ep", frozen)]
pub struct SimulationResult {
    /// The recorded times.
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// The recorded states, `x[k]` at `t[k]`.
    #[pyo3(get)]
    x: Py<PyArray2<f64>>,
    /// The state at the end of the run (recorded whatever `record_every` is).
    #[pyo3(get)]
    final_state: Py<PyArray1<f64>>,
    /// The energy at every recorded time.
    #[pyo3(get)]
    energy: Option<Py<PyArray1<f64>>>,
    /// The declared invariants at every recorded time, by name.
    #[pyo3(get)]
    conserved: Py<PyDict>,
    /// Steps, evaluations, rejections, Newton iterations, wall time.
    #[pyo3(get)]
    stats: Py<PyDict>,
    /// The state components' names, the columns of `x`.
    #[pyo3(get)]
    state_names: Vec<&'static str>,
    /// The method that ran.
    #[pyo3(get)]
    method: &'static str,
    /// The number of recorded times (for the repr).
    recorded: usize,
}

/// The run's cost as a dict (the counters of [`Stats`], `wall_time_s`, `steps_per_second`).
fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", s.steps)?;
    d.set_item("evaluations", s.evaluations)?;
    d.set_item("jacobian_evaluations", s.jacobian_evaluations)?;
    d.set_item("finite_difference_jacobians", s.finite_difference_jacobians)?;
    d.set_item("factorizations", s.factorizations)?;
    d.set_item("rejections", s.rejections)?;
    d.set_item("newton_iterations", s.newton_iterations)?;
    d.set_item(
        "max_newton_iterations_per_step",
        s.max_newton_iterations_per_step,
    )?;
    d.set_item("wall_time_s", s.wall_time.as_secs_f64())?;
    d.set_item("steps_per_second", s.steps_per_second())?;
    Ok(d)
}

impl SimulationResult {
    /// The arrays of `run`, moved into NumPy without copying the trajectory.
    pub fn new(py: Python<'_>, run: RunResult) -> PyResult<Self> {
        let rows = run.times.len();
        let final_state = run.final_state().to_vec().into_pyarray(py).unbind();
        let conserved = PyDict::new(py);
        for series in run.invariants {
            conserved.set_item(series.name, series.values.into_pyarray(py))?;
        }
        let x = Array2::from_shape_vec((rows, run.state_names.len()), run.states)
            .map_err(|e| {
                pyo3::exceptions::PyRuntimeError::new_err(format!("trajectory shape: {e}"))
            })?
            .into_pyarray(py)
            .unbind();
        Ok(SimulationResult {
            t: run.times.into_pyarray(py).unbind(),
            x,
            final_state,
            energy: run.energy.map(|s| s.values.into_pyarray(py).unbind()),
            conserved: conserved.unbind(),
            stats: stats_dict(py, &run.stats)?.unbind(),
            state_names: run.state_names,
            method: run.method.name(),
            recorded: rows,
        })
    }
}

#[pymethods]
impl SimulationResult {
    fn __repr__(&self) -> String {
        format!(
            "SimulationResult(method={}, recorded={}, state_names={:?})",
            self.method, self.recorded, self.state_names
        )
    }
}
