//! `ep.Event` (a zero crossing to locate during a run) and `ep.EventHit` (one located), and
//! their translation into the run plan's events for a given system: a string expression
//! compiled against the system's state names and parameter values ([`crate::expression`]),
//! or a Python callable `f(t, x) -> float` called with the GIL taken for each evaluation.

use std::sync::Arc;

use ep_cli::run_plan::{event_name, EventFn, PlannedEvent};
use ep_core::Direction;
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::expression::{self, Scope};
use crate::watch::Watcher;

/// A zero crossing to locate during a run: `expr(t, x) = 0`.
///
/// `name` labels the hits. `expr` is a string over the state's component names, the system's
/// parameters and the time `t` in the attribute language's syntax (`"p2"`,
/// `"p1 * p1 / i1 - 1"`), compiled when the run starts and evaluated without Python, or a
/// callable `f(t, x) -> float` (`x` a NumPy array), called at every step. `direction` is
/// `"rising"` (negative to non-negative), `"falling"` or `"both"`; a `terminal` event ends
/// the run at its first hit. Hits are located on the method's dense output to the
/// integrator's tolerance. Pickles (a callable must pickle too).
#[pyclass(module = "ep", frozen)]
pub struct Event {
    /// The event's name, as its hits carry it.
    #[pyo3(get)]
    name: String,
    /// The expression (a string) or the callable.
    #[pyo3(get)]
    expr: Py<PyAny>,
    /// `"rising"`, `"falling"` or `"both"`.
    #[pyo3(get)]
    direction: String,
    /// Whether the first hit ends the run.
    #[pyo3(get)]
    terminal: bool,
}

/// What `Event.__reduce__` gives pickle: the class and its arguments.
type Reduced<'py> = (Bound<'py, PyAny>, (String, Py<PyAny>, String, bool));

/// `direction` as ep-core's, or a `ValueError` naming the choices.
fn direction_of(direction: &str) -> PyResult<Direction> {
    match direction {
        "rising" => Ok(Direction::Rising),
        "falling" => Ok(Direction::Falling),
        "both" => Ok(Direction::Both),
        other => Err(PyValueError::new_err(format!(
            "direction = {other:?} must be \"rising\", \"falling\" or \"both\""
        ))),
    }
}

#[pymethods]
impl Event {
    #[new]
    #[pyo3(signature = (name, expr, direction = "both", terminal = false))]
    fn new(
        name: String,
        expr: Bound<'_, PyAny>,
        direction: &str,
        terminal: bool,
    ) -> PyResult<Self> {
        direction_of(direction)?;
        if name.starts_with('\0') {
            return Err(PyValueError::new_err(
                "an event's name must not start with NUL",
            ));
        }
        if let Ok(text) = expr.cast::<PyString>() {
            expression::check_syntax(&text.to_cow()?, &format!("event `{name}`"))?;
        } else if !expr.is_callable() {
            return Err(PyTypeError::new_err(format!(
                "event `{name}`: expr must be a string or a callable f(t, x) -> float, got {}",
                expr.get_type().name()?
            )));
        }
        Ok(Event {
            name,
            expr: expr.unbind(),
            direction: direction.to_string(),
            terminal,
        })
    }

    /// Pickled by its arguments.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let e = slf.get();
        Ok((
            slf.get_type().into_any(),
            (
                e.name.clone(),
                e.expr.clone_ref(slf.py()),
                e.direction.clone(),
                e.terminal,
            ),
        ))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Event({:?}, {}, direction={:?}, terminal={})",
            self.name,
            self.expr.bind(py).repr()?,
            self.direction,
            if self.terminal { "True" } else { "False" }
        ))
    }
}

/// One located event: `name`, the time `t` and the state `x` (NumPy) there.
#[pyclass(module = "ep", frozen)]
pub struct EventHit {
    /// The event's name.
    #[pyo3(get)]
    pub name: String,
    /// The time of the crossing.
    #[pyo3(get)]
    pub t: f64,
    /// The state at `t`.
    #[pyo3(get)]
    pub x: Py<PyArray1<f64>>,
}

#[pymethods]
impl EventHit {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "EventHit(name={:?}, t={}, x={})",
            self.name,
            self.t,
            self.x.bind(py).repr()?
        ))
    }
}

/// An event as plain data (`Send`), to cross into the run with the GIL released.
#[derive(Clone)]
pub struct EventSpec {
    name: String,
    source: Source,
    direction: Direction,
    terminal: bool,
}

/// What an event's function is.
#[derive(Clone)]
enum Source {
    /// A string expression, compiled when the run starts.
    Text(String),
    /// A Python callable.
    Callable(Arc<Py<PyAny>>),
}

/// `events` as plain data.
pub fn specs(py: Python<'_>, events: &[Py<Event>]) -> PyResult<Vec<EventSpec>> {
    events
        .iter()
        .map(|event| {
            let e = event.get();
            let expr = e.expr.bind(py);
            let source = match expr.cast::<PyString>() {
                Ok(text) => Source::Text(text.to_cow()?.to_string()),
                Err(_) => Source::Callable(Arc::new(e.expr.clone_ref(py))),
            };
            Ok(EventSpec {
                name: e.name.clone(),
                source,
                direction: direction_of(&e.direction)?,
                terminal: e.terminal,
            })
        })
        .collect()
}

/// The events as the run plan's, for a system with these state names and parameters; a
/// callable's exception stops the run through `watcher` (and is raised after it). Needs no
/// GIL: a callable takes it for each evaluation.
pub fn planned(
    events: &[EventSpec],
    state: &[&str],
    parameters: &[(&str, f64)],
    watcher: &Arc<Watcher>,
) -> PyResult<Vec<PlannedEvent<'static>>> {
    let scope = Scope { state, parameters };
    let n = state.len();
    events
        .iter()
        .map(|e| {
            let g: EventFn<'static> = match &e.source {
                Source::Text(text) => {
                    let compiled =
                        expression::compile(text, &scope, &format!("event `{}`", e.name))?;
                    Box::new(move |t, x| compiled.eval(t, x))
                }
                Source::Callable(f) => {
                    let f = Arc::clone(f);
                    let watcher = Arc::clone(watcher);
                    let name = e.name.clone();
                    Box::new(move |t, x: &[f64]| {
                        if watcher.stopped() {
                            return f64::NAN;
                        }
                        Python::attach(|py| call_event(py, &f, &name, n, t, x)).unwrap_or_else(
                            |err| {
                                watcher.fail(err);
                                f64::NAN
                            },
                        )
                    })
                }
            };
            Ok(PlannedEvent {
                name: event_name(&e.name),
                g,
                direction: e.direction,
                terminal: e.terminal,
            })
        })
        .collect()
}

/// `f(t, x)` as a float.
fn call_event(
    py: Python<'_>,
    f: &Py<PyAny>,
    name: &str,
    n: usize,
    t: f64,
    x: &[f64],
) -> PyResult<f64> {
    let array = PyArray1::from_slice(py, &x[..n]);
    let value = f.call1(py, (t, array))?;
    value.extract::<f64>(py).map_err(|_| {
        PyTypeError::new_err(format!(
            "event `{name}`: the callable must return a float, got {}",
            value
                .bind(py)
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })
}
