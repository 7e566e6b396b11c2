//! One run as `ep.simulate` and `ep.ensemble` make it: ep-cli's typed [`SimulateRequest`]
//! prepared (system built, state and settings checked, defaults filled in) and run through
//! [`CliSystem::simulate_planned`](ep_cli::interface::CliSystem::simulate_planned) with the
//! events and the watcher of ep-cli's [`RunPlan`]. Both functions go through [`run`], so an
//! ensemble's row is the same computation as `ep.simulate` of that row, bit for bit.

use std::sync::Arc;

use ep_cli::commands::simulate::{prepare, SimulateRequest};
use ep_cli::interface::RunResult;
use ep_cli::run_plan::{RunPlan, Watch};
use pyo3::prelude::*;

use crate::errors::to_py_err;
use crate::events::{self, EventSpec};
use crate::watch::Watcher;

/// What a run is of: the request and the events. Kept by the result so that `.at(t)` can
/// run it again with dense output.
#[derive(Clone)]
pub struct RunInputs {
    /// The system, parameters, state and settings.
    pub request: SimulateRequest,
    /// The events to locate.
    pub events: Vec<EventSpec>,
}

/// Run `inputs` (without the GIL), keeping the dense output when `dense`; `watch` is the
/// plan's watch function (`watcher.go_on` on the calling thread, `watcher.flag_only` on an
/// ensemble's workers), `watcher` what a callback's failure stops.
pub fn run(
    inputs: &RunInputs,
    dense: bool,
    watcher: &Arc<Watcher>,
    watch: Watch<'_>,
) -> PyResult<RunResult> {
    let prepared = prepare(&inputs.request).map_err(to_py_err)?;
    let sys = prepared.system.as_ref();
    watcher.set_span(0.0, prepared.settings.t_end);
    let plan = RunPlan {
        events: events::planned(
            &inputs.events,
            &sys.state_names(),
            &sys.parameters(),
            watcher,
        )?,
        dense,
        watch: Some(watch),
    };
    sys.simulate_planned(&prepared.x0, &prepared.settings, &plan)
        .map_err(|e| to_py_err(e.context(sys.name())))
}

/// Run `inputs` on this thread with the GIL released, watched for Ctrl-C (and shown by a
/// progress bar when `progress`); a `KeyboardInterrupt` or a callback's exception that
/// stopped the run is raised instead of its result.
pub fn execute(
    py: Python<'_>,
    inputs: &RunInputs,
    dense: bool,
    progress: bool,
) -> PyResult<RunResult> {
    let watcher = Arc::new(Watcher::new(py, progress, "ep.simulate"));
    let result = {
        let watcher = Arc::clone(&watcher);
        py.detach(move || {
            let watch = |t: f64| watcher.go_on(t);
            run(inputs, dense, &watcher, &watch)
        })
    };
    watcher.finish(py)?;
    result
}
