//! `ep sensitivity`: one run of a declared system with `dx(T)/dx0` and `dx(T)/dp` carried
//! along (ep-core's `run_with_param_sensitivity` with the generated Jacobian and parameter
//! Jacobian), printed as one JSON object.

use crate::args::SensitivityArgs;
use crate::errors::CliError;
use crate::simulate::{configured_system, initial_state, run_settings};
use serde_json::json;

/// Run `ep sensitivity`.
pub fn run(args: &SensitivityArgs) -> Result<(), CliError> {
    let sys = configured_system(&args.system, &args.set)?;
    let x0 = initial_state(sys.as_ref(), args.state.as_ref().map(|s| s.0.as_slice()))?;
    let settings = run_settings(
        sys.as_ref(),
        args.method,
        args.dt,
        args.t_end,
        (args.rtol, args.atol),
        args.max_steps,
    );
    let method = settings.method;
    let result = sys
        .sensitivity(&x0, &settings)
        .map_err(|e| e.context(sys.name()))?;
    let parameters: Vec<&str> = sys.parameters().iter().map(|(name, _)| *name).collect();
    let out = json!({
        "system": sys.name(),
        "method": method.name(),
        "t_end": settings.t_end,
        "dt": settings.dt,
        "state_names": sys.state_names(),
        "parameters": parameters,
        "initial_state": x0,
        "final_state": result.final_state,
        "dx_dx0": result.dx_dx0,
        "dx_dp": result.dx_dp,
        "steps": result.stats.steps,
    });
    println!("{out}");
    Ok(())
}
