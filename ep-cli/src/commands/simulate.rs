//! `ep simulate`: integrate one system from a state, report how well the invariants were
//! kept, and write the trajectory and a picture; the Python package's `ep.simulate`.
//!
//! A [`SimulateRequest`] names the system (built-in, a declaration file, or a declaration made
//! already) and the settings, each `None` meaning the system's default; [`prepare`] builds the
//! system and checks the state and settings, [`Prepared::run`] integrates, and the
//! [`Simulation`] it returns is rendered by [`summary_text`] and [`summary_json`] (and written
//! by `output::csv` and `output::json`). [`run`] does both steps; the command line opens its
//! output files between them, so that an unwritable path costs no run but a wrong system name
//! is still the first thing reported.

use crate::declared_system;
use crate::errors::CliError;
use crate::interface::{CliSystem, RunResult, RunSettings};
use crate::numbers::{assignments, short};
use crate::output::json;
use crate::progress::ProgressDisplay;
use crate::systems;
use ep_core::simulation::{DEFAULT_ATOL, DEFAULT_RTOL};
use ep_core::Method;
use ep_declare::Declaration;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Which system a run is of.
#[derive(Debug, Clone)]
pub enum SystemChoice {
    /// A built-in system by name, as `ep list` shows it; the request's `set` is applied to it.
    Builtin(String),
    /// A declaration file (`--declaration FILE.ep`); the request's `set` overrides its `param`
    /// lines before it is declared.
    DeclarationFile(PathBuf),
    /// A declaration made already (the Python package's `ep.declare`) with its default initial
    /// state; the request's `set` is applied to the declared system.
    Declared(Declaration, Option<Vec<f64>>),
}

/// One run: the system, its parameters and initial state, and the settings (`None`: the
/// system's default for the method, step, end time and step budget, ep-core's for the
/// tolerances).
#[derive(Debug, Clone)]
pub struct SimulateRequest {
    /// The system.
    pub system: SystemChoice,
    /// Parameters set by name, in order.
    pub set: Vec<(String, f64)>,
    /// The initial state (`None`: the system's default).
    pub state: Option<Vec<f64>>,
    /// The method.
    pub method: Option<Method>,
    /// The step (the first step of an adaptive method).
    pub dt: Option<f64>,
    /// The end time, from `t = 0`.
    pub t_end: Option<f64>,
    /// Relative tolerance of the adaptive methods.
    pub rtol: Option<f64>,
    /// Absolute tolerance of the adaptive methods.
    pub atol: Option<f64>,
    /// Keep every k-th step (the first and last state are always kept).
    pub record_every: usize,
    /// Most steps the run may take.
    pub max_steps: Option<usize>,
    /// Compute the system's extra picture panels (the command line's `--plot`).
    pub panels: bool,
    /// How to show progress when the run takes long.
    pub progress: Option<ProgressDisplay>,
}

impl SimulateRequest {
    /// The run of `system` with every default: no parameters set, the default state and
    /// settings, every step recorded.
    pub fn new(system: SystemChoice) -> Self {
        SimulateRequest {
            system,
            set: Vec::new(),
            state: None,
            method: None,
            dt: None,
            t_end: None,
            rtol: None,
            atol: None,
            record_every: 1,
            max_steps: None,
            panels: false,
            progress: None,
        }
    }
}

/// A run ready to go: the system with its parameters, the checked initial state and the
/// settings with every default filled in.
pub struct Prepared {
    /// The system.
    pub system: Box<dyn CliSystem>,
    /// The initial state.
    pub x0: Vec<f64>,
    /// The settings.
    pub settings: RunSettings,
}

/// A finished run: the system it was of, the settings and what the run produced.
pub struct Simulation {
    /// The system, with the parameters of the run.
    pub system: Box<dyn CliSystem>,
    /// The settings.
    pub settings: RunSettings,
    /// The recorded run.
    pub run: RunResult,
}

/// The built-in system `name` with every `set` applied.
pub fn configured_system(
    name: &str,
    set: &[(String, f64)],
) -> Result<Box<dyn CliSystem>, CliError> {
    let mut sys = systems::find(name)?;
    for (param, value) in set {
        sys.set_parameter(param, *value)?;
    }
    Ok(sys)
}

/// The system `choice` names, with `set` applied as the choice says.
pub fn chosen_system(
    choice: &SystemChoice,
    set: &[(String, f64)],
) -> Result<Box<dyn CliSystem>, CliError> {
    match choice {
        SystemChoice::Builtin(name) => configured_system(name, set),
        SystemChoice::DeclarationFile(path) => declared_system::load_declaration(path, set),
        SystemChoice::Declared(declaration, state) => {
            let mut sys = declared_system::from_declaration_with_state(
                declaration.clone(),
                state.as_deref(),
            )?;
            for (param, value) in set {
                sys.set_parameter(param, *value)?;
            }
            Ok(sys)
        }
    }
}

/// The initial state: `given` checked against the system's size, or its default.
pub fn initial_state(sys: &dyn CliSystem, given: Option<&[f64]>) -> Result<Vec<f64>, CliError> {
    let names = sys.state_names();
    match given {
        None => Ok(sys.default_state()),
        Some(x) if x.len() == names.len() => Ok(x.to_vec()),
        Some(x) => Err(CliError::usage(format!(
            "--state has {} components but {} has {} ({})",
            x.len(),
            sys.name(),
            names.len(),
            names.join(", ")
        ))),
    }
}

/// The settings of one run from the caller's choices, each `None` replaced by the system's
/// default (method, step, end time, step budget) or ep-core's (tolerances); every run records
/// each step, with no panels and no progress display, unless the caller says more.
pub fn run_settings(
    sys: &dyn CliSystem,
    method: Option<Method>,
    dt: Option<f64>,
    t_end: Option<f64>,
    (rtol, atol): (Option<f64>, Option<f64>),
    max_steps: Option<usize>,
) -> RunSettings {
    let d = sys.run_defaults();
    let method = method.unwrap_or(d.method);
    RunSettings {
        method,
        dt: dt.or((!method.is_adaptive()).then_some(d.dt)),
        t_end: t_end.unwrap_or(d.t_end),
        rtol: rtol.unwrap_or(DEFAULT_RTOL),
        atol: atol.unwrap_or(DEFAULT_ATOL),
        record_every: 1,
        max_steps: max_steps.unwrap_or(sys.default_max_steps()),
        panels: false,
        progress: None,
    }
}

/// Build the system, set its parameters, check the state against it and fill in the
/// settings: everything that can be refused before the run.
pub fn prepare(request: &SimulateRequest) -> Result<Prepared, CliError> {
    let system = chosen_system(&request.system, &request.set)?;
    let x0 = initial_state(system.as_ref(), request.state.as_deref())?;
    let settings = RunSettings {
        record_every: request.record_every,
        panels: request.panels,
        progress: request.progress,
        ..run_settings(
            system.as_ref(),
            request.method,
            request.dt,
            request.t_end,
            (request.rtol, request.atol),
            request.max_steps,
        )
    };
    Ok(Prepared {
        system,
        x0,
        settings,
    })
}

impl Prepared {
    /// Integrate; a failure names the system.
    pub fn run(self) -> Result<Simulation, CliError> {
        let run = self
            .system
            .simulate(&self.x0, &self.settings)
            .map_err(|e| e.context(self.system.name()))?;
        Ok(Simulation {
            system: self.system,
            settings: self.settings,
            run,
        })
    }
}

/// [`prepare`] and [`Prepared::run`].
pub fn run(request: &SimulateRequest) -> Result<Simulation, CliError> {
    prepare(request)?.run()
}

/// The settings as JSON, for the summary.
pub fn settings_json(st: &RunSettings) -> Value {
    json!({
        "dt": st.dt,
        "rtol": st.rtol,
        "atol": st.atol,
        "record_every": st.record_every,
        "max_steps": st.max_steps,
    })
}

/// The summary `ep simulate --json` prints: [`json::summary_json`] with the files written
/// (`kind -> path`).
pub fn summary_json(sim: &Simulation, files: &[(&str, String)]) -> Value {
    let mut v = json::summary_json(sim.system.as_ref(), &sim.run, settings_json(&sim.settings));
    if let Value::Object(m) = &mut v {
        m.insert(
            "files".into(),
            files
                .iter()
                .map(|(k, p)| (k.to_string(), json!(p)))
                .collect(),
        );
    }
    v
}

/// The summary for people.
pub fn summary_text(sim: &Simulation) -> String {
    let (sys, run, st) = (sim.system.as_ref(), &sim.run, &sim.settings);
    let mut out = String::new();
    let step = match st.dt {
        Some(dt) if !st.method.is_adaptive() => format!("dt = {}", short(dt)),
        _ => format!(
            "adaptive, rtol = {}, atol = {}",
            short(st.rtol),
            short(st.atol)
        ),
    };
    let stats = &run.stats;
    let _ = writeln!(
        out,
        "{} on {}: {}, {step}, t = 0 .. {}",
        sys.name(),
        sys.algebra(),
        run.method,
        short(st.t_end)
    );
    let _ = writeln!(out, "parameters   {}", assignments(&sys.parameters()));
    let pairs = |x: &[f64]| -> Vec<(&str, f64)> {
        run.state_names
            .iter()
            .copied()
            .zip(x.iter().copied())
            .collect()
    };
    let _ = writeln!(out, "initial      {}", assignments(&pairs(run.state(0))));
    let _ = writeln!(
        out,
        "final        {}",
        assignments(&pairs(run.final_state()))
    );
    let _ = writeln!(
        out,
        "cost         {} steps, {} evaluations, {} rejected, {:.3} s ({} steps/s)",
        stats.steps,
        stats.evaluations,
        stats.rejections,
        stats.wall_time.as_secs_f64(),
        short(stats.steps_per_second())
    );
    let _ = writeln!(
        out,
        "conservation over {} recorded states:",
        run.times.len()
    );
    let _ = writeln!(
        out,
        "  {:<22} {:>24} {:>11} {:>11}",
        "quantity", "initial", "max |dev|", "relative"
    );
    for s in run.energy.iter().chain(run.invariants.iter()) {
        let d = &s.deviation;
        let forced = s.name == "energy" && !run.energy_conserved;
        let _ = writeln!(
            out,
            "  {:<22} {:>24.16e} {:>11.3e} {:>11.3e}{}",
            s.name,
            d.initial,
            d.absolute,
            d.relative,
            if forced { "  (not conserved)" } else { "" }
        );
    }
    if !run.energy_conserved {
        let _ = writeln!(
            out,
            "the energy is not conserved: the declared force does work at the rate dh/dt = <f, xi>"
        );
    }
    out
}

/// Where `ep simulate` puts its results besides the summary on stdout.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SimulateOutputs {
    /// The trajectory, CSV or JSON by extension (`--out`).
    pub out: Option<PathBuf>,
    /// The SVG picture (`--plot`).
    pub plot: Option<PathBuf>,
    /// The summary as one JSON object instead of text (`--json`).
    pub json: bool,
}

/// `ep simulate`: prepare the run, open the output files (an unwritable path must not cost a
/// run), run, write the files, print the notes (unless `quiet`) and the summary.
#[cfg(feature = "cli")]
pub fn main(
    request: &SimulateRequest,
    outputs: &SimulateOutputs,
    quiet: bool,
) -> Result<(), CliError> {
    use crate::output::files::{Format, OutputFile};
    use crate::output::{csv, panels, plot};

    let prepared = prepare(request)?;
    let out = outputs
        .out
        .as_deref()
        .map(|p| OutputFile::open(p, "--out", &[Format::Csv, Format::Json]))
        .transpose()?;
    let svg = match outputs
        .plot
        .as_deref()
        .map(|p| OutputFile::open(p, "--plot", &[Format::Svg]))
        .transpose()
    {
        Ok(f) => f,
        Err(e) => {
            if let Some(o) = out {
                o.discard();
            }
            return Err(e);
        }
    };
    let sim = match prepared.run() {
        Ok(sim) => sim,
        Err(e) => {
            out.into_iter().chain(svg).for_each(OutputFile::discard);
            return Err(e);
        }
    };
    let sys = sim.system.as_ref();
    let mut wrote = Vec::new();
    if let Some(o) = out {
        let text = match o.format {
            Format::Json => {
                json::trajectory_json(sys, &sim.run, settings_json(&sim.settings)).to_string()
            }
            _ => csv::csv(&sim.run),
        };
        wrote.push(("trajectory", o.path().display().to_string()));
        o.write_all(text.as_bytes())?;
    }
    if let Some(f) = svg {
        let title = format!("{}: {}", sys.name(), sys.description());
        let shown = sys.plotted_state();
        let figure = panels::run_figure_with(&sim.run, sys.state_label(), shown.as_deref());
        let doc = plot::render_svg(&title, &figure)?;
        wrote.push(("plot", f.path().display().to_string()));
        f.write_all(doc.as_bytes())?;
    }
    if !quiet {
        for note in &sim.run.notes {
            note!("ep: note: {note}");
        }
    }
    if outputs.json {
        say!("{}", summary_json(&sim, &wrote));
    } else {
        say_raw!("{}", summary_text(&sim));
        for (what, path) in &wrote {
            say!("wrote {what}: {path}");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The library path: a request with every default but the end time, run without the
    /// command line; the free rigid body keeps its Casimir |Π|² and the summary has the keys
    /// scripts rely on.
    #[test]
    fn a_request_runs_without_the_command_line() {
        let request = SimulateRequest {
            t_end: Some(1.0),
            ..SimulateRequest::new(SystemChoice::Builtin("free-rigid-body".into()))
        };
        let sim = run(&request).unwrap();
        assert_eq!(sim.settings.method, Method::Gauss4);
        assert_eq!(sim.run.times.last(), Some(&1.0));
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
        let (first, last) = (norm(sim.run.state(0)), norm(sim.run.final_state()));
        assert!((first - last).abs() < 1e-13, "{first} {last}");
        let json = summary_json(&sim, &[]);
        for key in [
            "system",
            "method",
            "t_end",
            "final_state",
            "max_energy_deviation",
        ] {
            assert!(json.get(key).is_some(), "{key}");
        }
        let e = prepare(&SimulateRequest::new(SystemChoice::Builtin(
            "heavy-tp".into(),
        )))
        .err()
        .unwrap();
        assert!(e.message().contains("did you mean `heavy-top`"), "{e}");
    }
}
