//! The JSON the program prints and writes: the summary of a run (`ep simulate --json`, whose
//! keys scripts rely on), the whole trajectory (`--out FILE.json`), a linearization
//! (`ep stability --json`) and a system's parameters.

use crate::interface::{CliSystem, Linearization, RunResult, Series};
use serde_json::{json, Map, Value};

/// The parameters as a JSON object, name -> value.
pub fn parameters(sys: &dyn CliSystem) -> Value {
    Value::Object(
        sys.parameters()
            .into_iter()
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect(),
    )
}

/// The summary of a run (`ep simulate --json`). Pinned keys: `system`, `method`, `t_end`,
/// `state_names`, `final_state`, `max_energy_deviation`, `max_invariant_deviation`, `steps`,
/// `wall_time_s`. Deviations are `max |q(t) - q(0)| / |q(0)|` over the recorded states
/// (absolute when `q(0) = 0`); `energy` and `invariants` also give the absolute values.
pub fn summary_json(sys: &dyn CliSystem, run: &RunResult, settings: Value) -> Value {
    let detail = |s: &Series| {
        json!({
            "initial": s.deviation.initial,
            "max_abs": s.deviation.absolute,
            "max_rel": s.deviation.relative,
            "at_t": s.deviation.time,
        })
    };
    let max_inv: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), json!(s.deviation.relative)))
        .collect();
    let inv_detail: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), detail(s)))
        .collect();
    let stats = &run.stats;
    json!({
        "system": sys.name(),
        "algebra": sys.algebra(),
        "method": run.method.name(),
        "t_end": run.times.last().copied().unwrap_or(0.0),
        "settings": settings,
        "parameters": parameters(sys),
        "state_names": run.state_names,
        "initial_state": run.state(0),
        "final_state": run.final_state(),
        "max_energy_deviation": run.energy.as_ref().map(|s| s.deviation.relative),
        "energy_conserved": run.energy_conserved,
        "max_invariant_deviation": max_inv,
        "energy": run.energy.as_ref().map(detail),
        "invariants": inv_detail,
        "steps": stats.steps,
        "evaluations": stats.evaluations,
        "rejections": stats.rejections,
        "newton_iterations": stats.newton_iterations,
        "recorded": run.times.len(),
        "wall_time_s": stats.wall_time.as_secs_f64(),
        "steps_per_second": stats.steps_per_second(),
    })
}

/// The whole trajectory as JSON (`--out FILE.json`): the summary plus `times`, `states` (one
/// array per time), `energy_values` and `invariant_values`.
pub fn trajectory_json(sys: &dyn CliSystem, run: &RunResult, settings: Value) -> Value {
    let mut v = summary_json(sys, run, settings);
    let states: Vec<&[f64]> = (0..run.times.len()).map(|k| run.state(k)).collect();
    let invariants: Map<String, Value> = run
        .invariants
        .iter()
        .map(|s| (s.name.to_string(), json!(s.values)))
        .collect();
    if let Value::Object(m) = &mut v {
        m.insert("times".into(), json!(run.times));
        m.insert("states".into(), json!(states));
        m.insert(
            "energy_values".into(),
            json!(run.energy.as_ref().map(|s| &s.values)),
        );
        m.insert("invariant_values".into(), Value::Object(invariants));
    }
    v
}

/// A linearization as JSON: `eigenvalues` as `[re, im]` pairs (pinned), the state, `|J|_F`
/// and the verdict.
pub fn linearization_json(state_names: &[&str], lin: &Linearization) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert(
        "eigenvalues".into(),
        json!(lin
            .eigenvalues
            .iter()
            .map(|&(re, im)| [re, im])
            .collect::<Vec<_>>()),
    );
    m.insert("state_names".into(), json!(state_names));
    m.insert("equilibrium_state".into(), json!(lin.state));
    m.insert("jacobian_norm".into(), json!(lin.jacobian_norm));
    m.insert(
        "largest_real_part".into(),
        json!(lin
            .eigenvalues
            .iter()
            .map(|e| e.0)
            .fold(f64::NEG_INFINITY, f64::max)),
    );
    m.insert("spectrally_stable".into(), json!(lin.spectrally_stable));
    m
}
