//! The demonstration `ep` runs with no arguments: the heavy top integrated with every method,
//! and a summary table of what each one keeps.

use crate::HeavyTop;
use ep_core::diagnostics::invariant_report;
use ep_core::prelude::*;
use std::fmt::Write as _;

/// One row of the summary.
#[derive(Debug, Clone)]
pub struct DemoRow {
    /// The method.
    pub method: Method,
    /// Accepted steps.
    pub steps: usize,
    /// The final state.
    pub final_state: SVector<f64, 6>,
    /// Maximum relative energy deviation.
    pub energy_deviation: f64,
    /// Maximum absolute deviation over the Casimirs.
    pub casimir_deviation: f64,
    /// Steps per second of wall time.
    pub steps_per_second: f64,
}

/// The demonstration top and initial state (`reference.json`'s heavy top).
pub fn demo_problem() -> (HeavyTop, SVector<f64, 6>) {
    (
        HeavyTop::default(),
        SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]),
    )
}

/// Integrate the demonstration problem to `t_end` with every method.
pub fn run_demo(t_end: f64) -> Result<Vec<DemoRow>, Error> {
    let (top, x0) = demo_problem();
    let mut rows = Vec::new();
    for method in Method::ALL {
        let traj = Simulation::new(&top, x0)
            .method(method)
            .dt(0.01)
            .tolerance(1e-10, 1e-12)
            .t_end(t_end)
            .run()?;
        let report = invariant_report(&top, &traj);
        let casimir_deviation = report.invariants.iter().map(|(_, d)| d.absolute).fold(0.0, f64::max);
        rows.push(DemoRow {
            method,
            steps: traj.stats().steps,
            final_state: *traj.last(),
            energy_deviation: report.energy.relative,
            casimir_deviation,
            steps_per_second: traj.stats().steps_per_second(),
        });
    }
    Ok(rows)
}

/// The summary table as text.
pub fn format_table(rows: &[DemoRow]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<10} {:<18} {:>7}  {:<44} {:>10} {:>10} {:>10}",
        "system", "method", "steps", "final state (Pi, Gamma)", "max |dE/E|", "max |dC|", "steps/s"
    );
    for r in rows {
        let state: Vec<String> = r.final_state.iter().map(|v| format!("{v:+.3}")).collect();
        let _ = writeln!(
            out,
            "{:<10} {:<18} {:>7}  {:<44} {:>10.2e} {:>10.2e} {:>10.2e}",
            "heavy-top",
            r.method.name(),
            r.steps,
            state.join(" "),
            r.energy_deviation,
            r.casimir_deviation,
            r.steps_per_second
        );
    }
    out
}
