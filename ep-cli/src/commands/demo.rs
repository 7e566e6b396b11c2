//! The demonstration `ep` runs with no arguments: the heavy top integrated with every method,
//! a summary table of what each keeps, and a picture.
//!
//! The point it makes is the one ep is built for: the Gauss–Legendre methods (implicit
//! midpoint included) keep the energy and both Casimirs to round-off for all time, while the
//! explicit methods drift, however accurate they are per step; `rkmk4`, stepping by the
//! coadjoint action, keeps both Casimirs to round-off while its energy error is of order 4
//! (`lie-poisson-variational` is left out: it takes no advected quantities). It goes through the same
//! list of systems and adapter as `ep simulate heavy-top`, so what it shows is what the program
//! does.
//!
//! [`run`] integrates ([`DemoRequest`] says how far), [`Demo::text`] is the table and
//! [`figure`] the picture.

use crate::errors::CliError;
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::interface::{RunResult, RunSettings, DEFAULT_MAX_STEPS};
use crate::numbers::short;
use crate::output::panels;
use crate::systems;
use ep_core::Method;
use std::fmt::Write as _;

/// End time of the demonstration.
pub const T_END: f64 = 100.0;
/// Step of the fixed-step methods (and the first step of Dormand–Prince).
pub const DT: f64 = 0.01;

/// One row of the summary.
#[derive(Debug, Clone)]
pub struct DemoRow {
    /// The method.
    pub method: Method,
    /// Accepted steps.
    pub steps: usize,
    /// The final state.
    pub final_state: Vec<f64>,
    /// Maximum relative energy deviation.
    pub energy_deviation: f64,
    /// Maximum absolute deviation over the Casimirs.
    pub casimir_deviation: f64,
    /// Steps per second of wall time.
    pub steps_per_second: f64,
}

/// How far the demonstration integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemoRequest {
    /// The end time ([`T_END`] for `ep demo`).
    pub t_end: f64,
}

impl Default for DemoRequest {
    fn default() -> Self {
        DemoRequest { t_end: T_END }
    }
}

/// The demonstration's runs, one per method, and the heavy top's parameters.
pub struct Demo {
    /// The end time.
    pub t_end: f64,
    /// The heavy top's parameters.
    pub parameters: Vec<(&'static str, f64)>,
    /// One run per method.
    pub runs: Vec<RunResult>,
}

impl Demo {
    /// The heading and the summary table, as `ep demo` prints them.
    pub fn text(&self) -> String {
        let params: Vec<String> = self
            .parameters
            .iter()
            .map(|(n, v)| format!("{n}={}", short(*v)))
            .collect();
        let rows: Vec<DemoRow> = self.runs.iter().map(row).collect();
        let mut text = format!(
            "ep demo: the heavy top ({}) from Pi = (0.4, -0.3, 2), Gamma = (0.1, 0.2, 0.975) to t = {}, h = {}\n",
            params.join(" "),
            short(self.t_end),
            short(DT)
        );
        text.push_str(&format_table(&rows));
        text
    }
}

/// The demonstration: the heavy top with every method that takes its advected vector.
pub fn run(request: &DemoRequest) -> Result<Demo, CliError> {
    let runs = run_all(request.t_end)?;
    let parameters = systems::find("heavy-top")?.parameters();
    Ok(Demo {
        t_end: request.t_end,
        parameters,
        runs,
    })
}

/// The runs of the demonstration, one per method, to `t_end`.
pub fn run_all(t_end: f64) -> Result<Vec<RunResult>, CliError> {
    let sys = systems::find("heavy-top")?;
    let x0 = sys.default_state();
    Method::ALL
        .iter()
        .filter(|m| m.handles_advected_quantities())
        .map(|&method| {
            let settings = RunSettings {
                method,
                dt: Some(DT),
                t_end,
                rtol: 1e-10,
                atol: 1e-12,
                record_every: 1,
                max_steps: DEFAULT_MAX_STEPS,
                panels: method == Method::Gauss4,
                progress: None,
            };
            sys.simulate(&x0, &settings)
        })
        .collect()
}

/// The summary row of one run.
pub fn row(run: &RunResult) -> DemoRow {
    DemoRow {
        method: run.method,
        steps: run.stats.steps,
        final_state: run.final_state().to_vec(),
        energy_deviation: run
            .energy
            .as_ref()
            .map_or(f64::NAN, |e| e.deviation.relative),
        casimir_deviation: run
            .invariants
            .iter()
            .map(|s| s.deviation.absolute)
            .fold(0.0, f64::max),
        steps_per_second: run.stats.steps_per_second(),
    }
}

/// The summary table as text.
pub fn format_table(rows: &[DemoRow]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<10} {:<23} {:>7}  {:<44} {:>10} {:>10} {:>10}",
        "system", "method", "steps", "final state (Pi, Gamma)", "max |dE/E|", "max |dC|", "steps/s"
    );
    for r in rows {
        let state: Vec<String> = r.final_state.iter().map(|v| format!("{v:+.3}")).collect();
        let _ = writeln!(
            out,
            "{:<10} {:<23} {:>7}  {:<44} {:>10.2e} {:>10.2e} {:>10.2e}",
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

/// `|q(t) - q(0)| / |q(0)|` of a run's energy, or of the worst Casimir at each time.
fn deviation_curve(run: &RunResult, casimirs: bool) -> Curve {
    let series: Vec<_> = if casimirs {
        run.invariants.iter().collect()
    } else {
        run.energy.iter().collect()
    };
    let points = run
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let worst = series
                .iter()
                .map(|s| {
                    (s.values[k] - s.deviation.initial).abs()
                        / panels::relative_scale(s.deviation.initial)
                })
                .fold(0.0, f64::max);
            (t, worst)
        })
        .collect();
    Curve {
        label: run.method.name().to_string(),
        points,
        style: LineStyle::Solid,
    }
}

/// The demonstration's figure: the Gauss4 state and nutation curve on top, the energy and
/// Casimir deviations of every method below.
pub fn figure(runs: &[RunResult]) -> Vec<Vec<Panel>> {
    let reference = runs
        .iter()
        .find(|r| r.method == Method::Gauss4)
        .unwrap_or(&runs[0]);
    let mut top = vec![panels::time_series_panel(
        reference,
        "Π = body angular momentum, Γ = vertical in the body",
    )];
    top.extend(reference.panels.iter().cloned());
    let deviations = |casimirs: bool, title: &str, y: &str| Panel {
        title: title.to_string(),
        x_label: "time t".to_string(),
        y_label: y.to_string(),
        curves: runs.iter().map(|r| deviation_curve(r, casimirs)).collect(),
        y_scale: Scale::Log,
        equal_aspect: false,
        thinning: Thinning::Max,
    };
    vec![
        top,
        vec![
            deviations(
                false,
                "Energy error, every method (h = 0.01)",
                "|H(t) - H(0)| / |H(0)|",
            ),
            deviations(
                true,
                "Casimir error: worst of |Γ|², Π·Γ",
                "|C(t) - C(0)| / |C(0)|",
            ),
        ],
    ]
}

/// `ep demo` (and `ep` alone): print the table, write the picture `heavy-top.svg` into
/// `out_dir` (created if missing). It prints only results, so `--quiet` changes nothing.
#[cfg(feature = "cli")]
pub fn main(request: &DemoRequest, out_dir: &std::path::Path) -> Result<(), CliError> {
    use crate::output::plot;

    let demo = run(request)?;
    let mut text = demo.text();
    std::fs::create_dir_all(out_dir).map_err(|e| {
        CliError::usage(format!(
            "cannot create the output directory `{}`: {e}",
            out_dir.display()
        ))
    })?;
    let path = out_dir.join("heavy-top.svg");
    let svg = plot::render_svg(
        "ep demo: heavy top, I = (1, 1.5, 2.5), χ = (0.1, 0.2, 0.9), m g = 1",
        &figure(&demo.runs),
    )?;
    crate::output::files::write_atomically(&path, svg.as_bytes())?;
    text.push_str(&format!("wrote picture: {}\n", path.display()));
    crate::console::emit(&text);
    Ok(())
}
