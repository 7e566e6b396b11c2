//! A run's trajectory as CSV (`ep simulate --out FILE.csv`): `t`, the state components, then
//! the energy and the invariants, one row per recorded time, numbers in Rust's shortest
//! round-trip form (so a script reads back exactly the computed doubles).

use crate::interface::{RunResult, Series};

/// The diagnostic series of a run: energy (when there is one) then the invariants.
fn diagnostics(run: &RunResult) -> impl Iterator<Item = &Series> {
    run.energy.iter().chain(run.invariants.iter())
}

/// The trajectory as CSV: `t`, the state components, then energy and invariants; one row per
/// recorded time; numbers in Rust's shortest round-trip form.
pub fn csv(run: &RunResult) -> String {
    let mut header: Vec<&str> = vec!["t"];
    header.extend(run.state_names.iter().copied());
    header.extend(diagnostics(run).map(|s| s.name));
    let mut out = header.join(",");
    out.push('\n');
    for (k, t) in run.times.iter().enumerate() {
        let mut row: Vec<String> = vec![t.to_string()];
        row.extend(run.state(k).iter().map(f64::to_string));
        row.extend(diagnostics(run).map(|s| s.values[k].to_string()));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}
