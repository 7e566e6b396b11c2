//! `ep simulate`: integrate one system from a state, report how well the invariants were
//! kept, and write the trajectory and a picture.

use crate::args::SimulateArgs;
use crate::errors::CliError;
use crate::numbers::short;
use crate::output::{self, assignments, Format, OutputFile};
use crate::plot;
use crate::registry;
use crate::runtime_system;
use crate::system::{CliSystem, RunResult, RunSettings};
use ep_core::simulation::{DEFAULT_ATOL, DEFAULT_RTOL};
use ep_core::Method;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::io::IsTerminal;

/// The system with every `--set` applied.
pub fn configured_system(
    name: &str,
    set: &[(String, f64)],
) -> Result<Box<dyn CliSystem>, CliError> {
    let mut sys = registry::find(name)?;
    for (param, value) in set {
        sys.set_parameter(param, *value)?;
    }
    Ok(sys)
}

/// The initial state: `--state` checked against the system's size, or its default.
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

/// The settings of one run from the command line's choices, each `None` replaced by the
/// system's default (method, step, end time, step budget) or ep-core's (tolerances); every
/// run records each step, with no panels and no progress bar, unless the caller says more.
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
        progress: false,
    }
}

/// The settings as JSON, for the summary.
fn settings_json(st: &RunSettings) -> Value {
    json!({
        "dt": st.dt,
        "rtol": st.rtol,
        "atol": st.atol,
        "record_every": st.record_every,
        "max_steps": st.max_steps,
    })
}

/// Run `ep simulate`.
pub fn run(args: &SimulateArgs, quiet: bool) -> Result<(), CliError> {
    let sys = match (&args.declaration, &args.system) {
        (Some(path), _) => runtime_system::load_declaration(path, &args.set)?,
        (None, Some(name)) => configured_system(name, &args.set)?,
        (None, None) => {
            return Err(CliError::usage(
                "ep simulate needs a system name or --declaration FILE.ep",
            ))
        }
    };
    let x0 = initial_state(sys.as_ref(), args.state.as_ref().map(|s| s.0.as_slice()))?;
    let settings = RunSettings {
        record_every: args.record_every,
        panels: args.plot.is_some(),
        progress: !quiet && std::io::stderr().is_terminal(),
        ..run_settings(
            sys.as_ref(),
            args.method,
            args.dt,
            args.t_end,
            (args.rtol, args.atol),
            args.max_steps,
        )
    };
    // Open the outputs first: an unwritable path must not cost a run.
    let out = args
        .out
        .as_deref()
        .map(|p| OutputFile::open(p, "--out", &[Format::Csv, Format::Json]))
        .transpose()?;
    let svg = match args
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
    let run = match sys.simulate(&x0, &settings) {
        Ok(run) => run,
        Err(e) => {
            out.into_iter().chain(svg).for_each(OutputFile::discard);
            return Err(e.context(sys.name()));
        }
    };
    let mut wrote = Vec::new();
    if let Some(o) = out {
        let text = match o.format {
            Format::Json => {
                output::trajectory_json(sys.as_ref(), &run, settings_json(&settings)).to_string()
            }
            _ => output::csv(&run),
        };
        wrote.push(("trajectory", o.path().display().to_string()));
        o.write_all(text.as_bytes())?;
    }
    if let Some(f) = svg {
        let title = format!("{}: {}", sys.name(), sys.description());
        let shown = sys.plotted_state();
        let figure = plot::run_figure_with(&run, sys.state_label(), shown.as_deref());
        let doc = plot::render_svg(&title, &figure)?;
        wrote.push(("plot", f.path().display().to_string()));
        f.write_all(doc.as_bytes())?;
    }
    if !quiet {
        for note in &run.notes {
            note!("ep: note: {note}");
        }
    }
    if args.json {
        let mut v = output::summary_json(sys.as_ref(), &run, settings_json(&settings));
        if let Value::Object(m) = &mut v {
            m.insert(
                "files".into(),
                wrote
                    .iter()
                    .map(|(k, p)| (k.to_string(), json!(p)))
                    .collect(),
            );
        }
        say!("{v}");
    } else {
        say_raw!("{}", summary_text(sys.as_ref(), &run, &settings));
        for (what, path) in &wrote {
            say!("wrote {what}: {path}");
        }
    }
    Ok(())
}

/// The summary for people.
pub fn summary_text(sys: &dyn CliSystem, run: &RunResult, st: &RunSettings) -> String {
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
        let _ = writeln!(
            out,
            "  {:<22} {:>24.16e} {:>11.3e} {:>11.3e}",
            s.name, d.initial, d.absolute, d.relative
        );
    }
    out
}
