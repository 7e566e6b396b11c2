//! `ep sensitivity`: one run of a generated system with `dx(T)/dx0` and `dx(T)/dp` carried
//! along (ep-core's `run_with_param_sensitivity` with the generated Jacobian and parameter
//! Jacobian), printed as one JSON object ([`Sensitivity::json`]).

use crate::commands::simulate::{configured_system, initial_state, run_settings};
use crate::errors::CliError;
use crate::interface::{RunSettings, SensitivityResult};
use ep_core::Method;
use serde_json::{json, Value};

/// One run with its sensitivities: the system, its parameters and initial state, and the
/// settings (`None`: the system's default).
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityRequest {
    /// The system, as `ep list` names it.
    pub system: String,
    /// Parameters set by name, in order.
    pub set: Vec<(String, f64)>,
    /// The initial state (`None`: the system's default).
    pub state: Option<Vec<f64>>,
    /// The method.
    pub method: Option<Method>,
    /// The step (the first step of an adaptive method).
    pub dt: Option<f64>,
    /// The end time `T`.
    pub t_end: Option<f64>,
    /// Relative tolerance of the adaptive methods.
    pub rtol: Option<f64>,
    /// Absolute tolerance of the adaptive methods.
    pub atol: Option<f64>,
    /// Most steps the run may take.
    pub max_steps: Option<usize>,
}

/// The run's sensitivities with what they are of.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The system's name.
    pub system: &'static str,
    /// The settings of the run.
    pub settings: RunSettings,
    /// The state components' names (the rows, and the columns of `dx_dx0`).
    pub state_names: Vec<&'static str>,
    /// The parameters' names (the columns of `dx_dp`).
    pub parameters: Vec<&'static str>,
    /// `x(0)`.
    pub initial_state: Vec<f64>,
    /// `x(T)` and the derivatives.
    pub result: SensitivityResult,
}

impl Sensitivity {
    /// The JSON object `ep sensitivity` prints.
    pub fn json(&self) -> Value {
        let st = &self.settings;
        json!({
            "system": self.system,
            "method": st.method.name(),
            "t_end": st.t_end,
            "dt": st.dt,
            "state_names": self.state_names,
            "parameters": self.parameters,
            "initial_state": self.initial_state,
            "final_state": self.result.final_state,
            "dx_dx0": self.result.dx_dx0,
            "dx_dp": self.result.dx_dp,
            "steps": self.result.stats.steps,
        })
    }
}

/// Run the request; a usage error for a system without a generated parameter Jacobian.
pub fn run(request: &SensitivityRequest) -> Result<Sensitivity, CliError> {
    let sys = configured_system(&request.system, &request.set)?;
    let x0 = initial_state(sys.as_ref(), request.state.as_deref())?;
    let settings = run_settings(
        sys.as_ref(),
        request.method,
        request.dt,
        request.t_end,
        (request.rtol, request.atol),
        request.max_steps,
    );
    let result = sys
        .sensitivity(&x0, &settings)
        .map_err(|e| e.context(sys.name()))?;
    Ok(Sensitivity {
        system: sys.name(),
        settings,
        state_names: sys.state_names(),
        parameters: sys.parameters().iter().map(|(name, _)| *name).collect(),
        initial_state: x0,
        result,
    })
}

/// `ep sensitivity`: print [`Sensitivity::json`].
#[cfg(feature = "cli")]
pub fn main(request: &SensitivityRequest) -> Result<(), CliError> {
    say!("{}", run(request)?.json());
    Ok(())
}
