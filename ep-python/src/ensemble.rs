//! `ep.ensemble`: many runs of one system from the rows of a state array (and per-run
//! parameter values), on a thread pool of `threads` workers. Each row is the request
//! `ep.simulate` would make for it, run by the same function ([`runner::run`]), so its
//! numbers are those of `ep.simulate` of that row, bit for bit, whatever the number of
//! threads; the rows are collected in order. The calling thread watches for Ctrl-C and moves
//! the progress bar while the workers run ([`Watcher::supervise`]).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use ep_cli::commands::simulate::SimulateRequest;
use ep_cli::interface::RunResult;
use ep_cli::values;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use crate::arguments::{count, non_negative, positive};
use crate::errors::bad_input;
use crate::result::{stats_dict, SimulationResult};
use crate::runner::{self, RunInputs};
use crate::system_arg::target;
use crate::watch::Watcher;

/// The runs of an ensemble: `final_states` (M x N, row k the final state of run k), `stats`
/// (one dict per run, as `SimulationResult.stats`) and, when `record_every` was given, `runs`
/// (one `SimulationResult` per run; else `None`).
#[pyclass(module = "ep", frozen)]
pub struct Ensemble {
    /// The final states, one row per run.
    #[pyo3(get)]
    final_states: Py<PyArray2<f64>>,
    /// Each run's cost.
    #[pyo3(get)]
    stats: Py<PyList>,
    /// Each run's trajectory (with `record_every`), else `None`.
    #[pyo3(get)]
    runs: Option<Py<PyList>>,
    /// The state components' names, the columns of `final_states`.
    #[pyo3(get)]
    state_names: Vec<&'static str>,
}

#[pymethods]
impl Ensemble {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Ensemble(runs={}, state_names={:?})",
            self.stats.bind(py).len(),
            self.state_names
        ))
    }
}

/// Per-run parameter values: a dict name -> a sequence of M numbers (or one number for
/// every run).
fn per_run_parameters(
    params: Option<&Bound<'_, PyDict>>,
    runs: usize,
) -> PyResult<Vec<Vec<(String, f64)>>> {
    let mut out = vec![Vec::new(); runs];
    let Some(params) = params else {
        return Ok(out);
    };
    for (key, value) in params.iter() {
        let name: String = key
            .extract()
            .map_err(|_| bad_input(format!("parameter names must be strings, got {key}")))?;
        let values: Vec<f64> = match value.extract::<f64>() {
            Ok(v) => vec![v; runs],
            Err(_) => crate::arguments::numbers(&value, &format!("params[{name:?}]"))?,
        };
        if values.len() != runs {
            return Err(bad_input(format!(
                "params[{name:?}] has {} values but states has {runs} rows",
                values.len()
            )));
        }
        for (k, v) in values.into_iter().enumerate() {
            if !v.is_finite() {
                return Err(bad_input(format!(
                    "params[{name:?}][{k}] = {v} is not finite"
                )));
            }
            out[k].push((name.clone(), v));
        }
    }
    Ok(out)
}

/// Run `system` (a name from `ep.systems()` or a system from `ep.declare`) from every row of
/// `states` (an M x N array), with `params` a dict of per-run values (arrays of length M, or
/// one number for all) or `None`. `method`, `dt`, `t_end`, `rtol`, `atol` as for
/// `ep.simulate`, with its defaults (`"gauss6"`, 0.01, 10.0). `threads` workers (default:
/// one per core). With `record_every`, every run keeps every `record_every`-th step in
/// `runs`; without, only the final states are kept. At most `max_steps` steps per run.
/// `progress=True` shows a bar over the
/// runs; Ctrl-C stops the ensemble with `KeyboardInterrupt`.
///
/// Each row equals `ep.simulate(system, params=<that row's>, state=row, ...)` bit for bit,
/// whatever `threads` is. Returns an `Ensemble`.
#[pyfunction]
#[pyo3(signature = (
    system,
    states,
    params = None,
    method = None,
    dt = None,
    t_end = None,
    rtol = 1e-10,
    atol = 1e-12,
    threads = None,
    record_every = None,
    *,
    max_steps = None,
    progress = false,
))]
#[allow(clippy::too_many_arguments)] // the pinned keyword arguments of ep.ensemble
pub fn ensemble(
    py: Python<'_>,
    system: &Bound<'_, PyAny>,
    states: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyDict>>,
    method: Option<&str>,
    dt: Option<f64>,
    t_end: Option<f64>,
    rtol: f64,
    atol: f64,
    threads: Option<i64>,
    record_every: Option<i64>,
    max_steps: Option<i64>,
    progress: bool,
) -> PyResult<Ensemble> {
    let system = target(system)?;
    let array = py
        .import("numpy")?
        .call_method1("asarray", (states, "float64"))
        .map_err(|_| bad_input("states must be a 2-D array of numbers (one row per run)"))?;
    let array: PyReadonlyArray2<f64> = array
        .extract()
        .map_err(|_| bad_input("states must be a 2-D array of numbers (one row per run)"))?;
    let view = array.as_array();
    let rows: Vec<Vec<f64>> = view.rows().into_iter().map(|r| r.to_vec()).collect();
    if let Some((k, _)) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.iter().any(|v| !v.is_finite()))
    {
        return Err(bad_input(format!("states[{k}] is not finite")));
    }
    let per_run = per_run_parameters(params, rows.len())?;
    let base = SimulateRequest {
        method: Some(values::method(method.unwrap_or("gauss6")).map_err(bad_input)?),
        dt: Some(positive("dt", dt.unwrap_or(0.01))?),
        t_end: Some(non_negative("t_end", t_end.unwrap_or(10.0))?),
        rtol: Some(positive("rtol", rtol)?),
        atol: Some(positive("atol", atol)?),
        // Without `record_every`, only the first and the last state are kept.
        record_every: match record_every {
            Some(k) => count("record_every", k)?,
            None => usize::MAX,
        },
        max_steps: max_steps.map(|n| count("max_steps", n)).transpose()?,
        ..SimulateRequest::new(system)
    };
    let inputs: Vec<RunInputs> = rows
        .into_iter()
        .zip(per_run)
        .map(|(row, set)| RunInputs {
            request: SimulateRequest {
                set,
                state: Some(row),
                ..base.clone()
            },
            events: Vec::new(),
        })
        .collect();
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            b = b.num_threads(count("threads", t)?);
        }
        b.build()
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("thread pool: {e}")))?
    };
    let watcher = Arc::new(Watcher::new(py, progress, "ep.ensemble"));
    watcher.set_span(0.0, 1.0);
    let done = AtomicUsize::new(0);
    let total = inputs.len().max(1) as f64;
    let results: Vec<PyResult<RunResult>> = {
        let (watcher, inputs, done) = (&watcher, &inputs, &done);
        py.detach(move || {
            watcher.supervise(
                || {
                    pool.install(|| {
                        inputs
                            .par_iter()
                            .map(|run| {
                                if watcher.stopped() {
                                    // Stopped: the result is the watcher's failure.
                                    return Err(bad_input("stopped"));
                                }
                                let watch = |t: f64| watcher.flag_only(t);
                                let r = runner::run(run, false, watcher, &watch);
                                done.fetch_add(1, Ordering::Relaxed);
                                r
                            })
                            .collect()
                    })
                },
                || done.load(Ordering::Relaxed) as f64 / total,
            )
        })
    };
    watcher.finish(py)?;
    let results: Vec<RunResult> = results.into_iter().collect::<PyResult<_>>()?;
    collect(py, results, inputs, record_every.is_some())
}

/// The runs as an [`Ensemble`].
fn collect(
    py: Python<'_>,
    results: Vec<RunResult>,
    inputs: Vec<RunInputs>,
    keep_runs: bool,
) -> PyResult<Ensemble> {
    let n = results.first().map_or(0, RunResult::dim);
    let state_names = results
        .first()
        .map(|r| r.state_names.clone())
        .unwrap_or_default();
    let finals: Vec<f64> = results
        .iter()
        .flat_map(|r| r.final_state().to_vec())
        .collect();
    let final_states = Array2::from_shape_vec((results.len(), n), finals)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("final states: {e}")))?
        .into_pyarray(py)
        .unbind();
    let stats = PyList::empty(py);
    for r in &results {
        stats.append(stats_dict(py, &r.stats)?)?;
    }
    let runs = if keep_runs {
        let list = PyList::empty(py);
        for (r, i) in results.into_iter().zip(inputs) {
            list.append(Py::new(py, SimulationResult::new(py, r, i)?)?)?;
        }
        Some(list.unbind())
    } else {
        None
    };
    Ok(Ensemble {
        final_states,
        stats: stats.unbind(),
        runs,
        state_names,
    })
}
