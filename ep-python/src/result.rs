//! [`SimulationResult`]: what `ep.simulate` returns, ep-cli's [`RunResult`] as NumPy arrays,
//! with the located events and the dense output (`at(t)`).

use std::sync::Mutex;

use ep_cli::interface::RunResult;
use ep_cli::run_plan::DenseRun;
use ep_core::Stats;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{bad_input, to_py_err};
use crate::events::EventHit;
use crate::runner::{execute, RunInputs};

/// One run: `t` (recorded times, 1-D), `x` (one row per recorded time), `final_state`,
/// `energy` (`None` for a system without one), `conserved` (invariant name -> values along
/// `t`), `stats` (the run's cost), `state_names`, `method`, `events` (the located hits, in
/// time order) and `at(t)` (the dense output between the recorded times).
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
    /// The located events (`EventHit`s), in time order.
    #[pyo3(get)]
    events: Py<PyList>,
    /// The number of recorded times (for the repr).
    recorded: usize,
    /// The dense output, once computed (with the run, or by the first `at`).
    dense: Mutex<Option<DenseRun>>,
    /// What the run was, to compute the dense output when first asked for.
    inputs: RunInputs,
}

/// The run's cost as a dict (the counters of [`Stats`], `wall_time_s`, `steps_per_second`).
pub fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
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
    /// The dense output, computed by running the inputs again when the run did not keep it.
    fn dense_output(&self, py: Python<'_>) -> PyResult<DenseRun> {
        if let Some(d) = self
            .dense
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .as_ref()
        {
            return Ok(d.clone());
        }
        let run = execute(py, &self.inputs, true, false)?;
        let dense = run.dense.ok_or_else(|| {
            pyo3::exceptions::PyRuntimeError::new_err("the run kept no dense output")
        })?;
        *self.dense.lock().unwrap_or_else(|e| e.into_inner()) = Some(dense.clone());
        Ok(dense)
    }

    /// The arrays of `run` (a run of `inputs`), moved into NumPy without copying the
    /// trajectory.
    pub fn new(py: Python<'_>, run: RunResult, inputs: RunInputs) -> PyResult<Self> {
        let rows = run.times.len();
        let events = PyList::empty(py);
        for hit in &run.events {
            let hit = EventHit {
                name: hit.name.to_string(),
                t: hit.t,
                x: hit.x.clone().into_pyarray(py).unbind(),
            };
            events.append(Py::new(py, hit)?)?;
        }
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
            events: events.unbind(),
            recorded: rows,
            dense: Mutex::new(run.dense),
            inputs,
        })
    }
}

#[pymethods]
impl SimulationResult {
    /// The state at time `t` of the run from the method's dense output (its continuous
    /// extension: the collocation polynomial of the Gauss methods, order 4 for dopri5 and 7
    /// for dop853, cubic Hermite for rk4 and the midpoint rule). `t` a float gives a 1-D array
    /// (the state), an array of times a 2-D one (one row per time). Every `t` must lie in the
    /// run's interval. The first call runs the same computation again with dense output
    /// (the same steps, bit for bit) unless `ep.simulate` was given `dense_output=True`.
    fn at<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let dense = self.dense_output(py)?;
        let eval = |t: f64| -> PyResult<Vec<f64>> {
            if !t.is_finite() {
                return Err(bad_input(format!("t = {t} is not finite")));
            }
            dense
                .at(t)
                .map_err(|e| to_py_err(ep_cli::errors::CliError::from(e)))
        };
        if let Ok(t) = t.extract::<f64>() {
            return Ok(eval(t)?.into_pyarray(py).into_any());
        }
        let times = crate::arguments::times(t)?;
        let n = self.state_names.len();
        let mut rows = Vec::with_capacity(times.len() * n);
        for &t in &times {
            rows.extend(eval(t)?);
        }
        let matrix = Array2::from_shape_vec((times.len(), n), rows)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("shape: {e}")))?;
        Ok(matrix.into_pyarray(py).into_any())
    }

    /// Every state component against `t`, one line each labelled by its name, on the
    /// matplotlib axes `ax` (default: a new figure's). Returns the axes. Needs matplotlib.
    #[pyo3(signature = (ax = None))]
    fn plot<'py>(
        &self,
        py: Python<'py>,
        ax: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let ax = crate::plotting::axes(py, ax)?;
        let t = self.t.bind(py);
        let x = self.x.bind(py);
        let all = pyo3::types::PySlice::full(py);
        for (k, name) in self.state_names.iter().enumerate() {
            let kwargs = PyDict::new(py);
            kwargs.set_item("label", name)?;
            ax.call_method("plot", (t, x.get_item((&all, k))?), Some(&kwargs))?;
        }
        ax.call_method1("set_xlabel", ("t",))?;
        ax.call_method0("legend")?;
        Ok(ax)
    }

    fn __repr__(&self) -> String {
        format!(
            "SimulationResult(method={}, recorded={}, state_names={:?})",
            self.method, self.recorded, self.state_names
        )
    }
}
