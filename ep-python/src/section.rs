//! `ep.section`: a Poincaré section of a built-in system: the keywords fill ep-cli's
//! [`SectionRequest`] (the request `ep section` fills from its flags) and
//! [`command::run`] computes it; the crossings come back as the rows and columns of
//! `ep section --out FILE.csv` (`orbit`, `t`, the state), the summary as the dict of
//! `ep section --json`.

use ep_cli::commands::section::{self as command, SectionRequest};
use ep_cli::interface::Crossing;
use ep_cli::values;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arguments::{count, finite, numbers, parameters, positive};
use crate::errors::{bad_input, to_py_err};
use crate::system_arg::builtin_name;

/// A computed section: `crossings` (one row per crossing: orbit, t, then the state, the
/// columns `columns` names), `axes` (the two state components `plot` draws), `summary` (the
/// dict `ep section --json` prints) and `plot(ax=None)`.
#[pyclass(module = "ep", frozen)]
pub struct Section {
    /// The crossings, one row each: `orbit`, `t`, the state components.
    #[pyo3(get)]
    crossings: Py<PyArray2<f64>>,
    /// The columns' names.
    #[pyo3(get)]
    columns: Vec<&'static str>,
    /// The two state components the picture shows.
    #[pyo3(get)]
    axes: (&'static str, &'static str),
    /// `ep section --json`'s summary: system, method, plane, direction, energy,
    /// invariants, points, orbits, short_orbits, energy_drift, steps, wall_time_s.
    #[pyo3(get)]
    summary: Py<PyAny>,
}

#[pymethods]
impl Section {
    /// Scatter `axes` of every crossing, one colour per orbit, on the matplotlib axes `ax`
    /// (default: a new figure's). Returns the axes. Needs matplotlib.
    #[pyo3(signature = (ax = None))]
    fn plot<'py>(
        &self,
        py: Python<'py>,
        ax: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let ax = crate::plotting::axes(py, ax)?;
        let rows = self.crossings.bind(py);
        let k = |name: &str| self.columns.iter().position(|c| *c == name).unwrap_or(0);
        let (a, b) = (k(self.axes.0), k(self.axes.1));
        let slice = pyo3::types::PySlice::full(py);
        let orbit = rows.get_item((&slice, 0))?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("c", orbit)?;
        kwargs.set_item("s", 2.0)?;
        kwargs.set_item("cmap", "tab20")?;
        ax.call_method(
            "scatter",
            (rows.get_item((&slice, a))?, rows.get_item((&slice, b))?),
            Some(&kwargs),
        )?;
        ax.call_method1("set_xlabel", (self.axes.0,))?;
        ax.call_method1("set_ylabel", (self.axes.1,))?;
        let summary = self.summary.bind(py);
        let title = format!("Poincaré section of {}", summary.get_item("system")?.str()?);
        ax.call_method1("set_title", (title,))?;
        Ok(ax)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Section(crossings={} rows, columns={:?})",
            self.crossings.bind(py).len()?,
            self.columns
        ))
    }
}

/// Which crossings count.
fn crossing(direction: &str) -> PyResult<Crossing> {
    match direction {
        "rising" => Ok(Crossing::Rising),
        "falling" => Ok(Crossing::Falling),
        "both" => Ok(Crossing::Both),
        other => Err(bad_input(format!(
            "direction = {other:?} must be \"rising\", \"falling\" or \"both\""
        ))),
    }
}

/// The plane: `"p2=0"` (as `ep section --plane`) or `("p2", 0.0)`.
fn plane(value: &Bound<'_, PyAny>) -> PyResult<(String, f64)> {
    if let Ok(text) = value.cast::<PyString>() {
        return values::assignment(&text.to_cow()?).map_err(bad_input);
    }
    let (name, v): (String, f64) = value
        .extract()
        .map_err(|_| bad_input("plane must be \"NAME=VALUE\" or a (name, value) pair"))?;
    Ok((name, finite("plane", v)?))
}

/// A Poincaré section of `system` (a built-in system's name): `orbits` orbits on one energy
/// surface (`energy`, default the energy of the base `state`, which also fixes the
/// invariants), started scattered about the base state by `spread` (relative; seeded by
/// `seed`), each followed until it has given its share of `count` crossings of `plane`
/// (`"p2=0"` or `("p2", 0.0)`) in `direction` (`"rising"`, `"falling"` or `"both"`), or for at
/// most `t_max`. `axes` picks the two components `plot` draws (default: the first two besides
/// the plane's); `params`, `method`, `dt`, `rtol`, `atol` and `max_steps` as for `ep section`.
///
/// Returns a `Section`: `crossings` has the rows and columns of `ep section --out FILE.csv`
/// (orbit, t, the state), `summary` the dict of `ep section --json`.
#[pyfunction]
#[pyo3(signature = (
    system,
    plane,
    direction = "rising",
    count = 2000,
    axes = None,
    params = None,
    method = None,
    seed = 0,
    *,
    orbits = 40,
    energy = None,
    state = None,
    spread = 0.3,
    t_max = None,
    dt = None,
    rtol = None,
    atol = None,
    max_steps = None,
))]
#[allow(clippy::too_many_arguments)] // the keywords of `ep section`'s flags
pub fn section(
    py: Python<'_>,
    system: &Bound<'_, PyAny>,
    plane: &Bound<'_, PyAny>,
    direction: &str,
    count: i64,
    axes: Option<(String, String)>,
    params: Option<&Bound<'_, PyDict>>,
    method: Option<&str>,
    seed: u64,
    orbits: i64,
    energy: Option<f64>,
    state: Option<&Bound<'_, PyAny>>,
    spread: f64,
    t_max: Option<f64>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_steps: Option<i64>,
) -> PyResult<Section> {
    let request = SectionRequest {
        system: builtin_name(system, "a Poincaré section")?,
        set: parameters(params)?,
        plane: self::plane(plane)?,
        crossing: crossing(direction)?,
        count: self::count("count", count)?,
        orbits: self::count("orbits", orbits)?,
        energy: energy.map(|e| finite("energy", e)).transpose()?,
        state: state.map(|s| numbers(s, "state")).transpose()?,
        spread: positive("spread", spread)?,
        seed,
        t_max: t_max.map(|t| positive("t_max", t)).transpose()?,
        axes,
        method: method
            .map(|m| values::method(m).map_err(bad_input))
            .transpose()?,
        dt: dt.map(|h| positive("dt", h)).transpose()?,
        rtol: rtol.map(|r| positive("rtol", r)).transpose()?,
        atol: atol.map(|a| positive("atol", a)).transpose()?,
        max_steps: max_steps.map(|n| self::count("max_steps", n)).transpose()?,
    };
    let (columns, rows, axes, summary) = py
        .detach(move || {
            command::run(&request).map(|s| {
                let names = s.system.state_names();
                let mut columns = vec!["orbit", "t"];
                columns.extend(&names);
                let rows: Vec<f64> = s
                    .result
                    .points
                    .iter()
                    .flat_map(|p| {
                        [p.orbit as f64, p.t]
                            .into_iter()
                            .chain(p.state.iter().copied())
                    })
                    .collect();
                let axes = (names[s.axes.0], names[s.axes.1]);
                (columns, rows, axes, s.json(&[]).to_string())
            })
        })
        .map_err(to_py_err)?;
    let width = columns.len();
    let crossings = Array2::from_shape_vec((rows.len() / width, width), rows)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("crossings: {e}")))?
        .into_pyarray(py)
        .unbind();
    let summary = py.import("json")?.call_method1("loads", (summary,))?;
    Ok(Section {
        crossings,
        columns,
        axes,
        summary: summary.unbind(),
    })
}
