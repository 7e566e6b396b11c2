//! `ep section`: a Poincaré section on one energy surface, as a CSV of crossings, an SVG
//! scatter plot (one colour per orbit) and a summary. The computation is
//! [`CliSystem::section`]; a [`SectionRequest`] names the system, the plane and the settings,
//! [`prepare`] checks them against the system, [`Prepared::run`] computes the [`Section`], and
//! [`csv`], [`panel`], [`Section::json`] and [`Section::text`] render it.

use crate::commands::simulate::{configured_system, initial_state};
use crate::errors::{unknown_name, CliError};
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::interface::{CliSystem, Crossing, RunSettings, SectionQuery, SectionResult};
use crate::numbers::short;
use ep_core::Method;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The most crossings one command collects (a CSV of about 100 MB for a state of size 6):
/// beyond it the command is refused before anything runs.
pub const MAX_POINTS: usize = 1_000_000;

/// The picture's size in pixels: nearly square, since both axes are coordinates.
pub const SVG_WIDTH: u32 = 1000;
/// See [`SVG_WIDTH`].
pub const SVG_HEIGHT: u32 = 860;

/// The default `--t-max`, in units of the system's default run length.
const T_MAX_RUNS: f64 = 100.0;

/// A section to compute: the system with its parameters, the plane, how many crossings of how
/// many orbits, the energy surface and the scatter of the starts, and the settings (`None`:
/// the system's default, or the section's own for the tolerances and `t_max`).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionRequest {
    /// The system, as `ep list` names it (a generated one: its energy and invariants fix the
    /// surface).
    pub system: String,
    /// Parameters set by name, in order.
    pub set: Vec<(String, f64)>,
    /// The plane: a state component and its value.
    pub plane: (String, f64),
    /// Which crossings count.
    pub crossing: Crossing,
    /// Crossings to collect in all.
    pub count: usize,
    /// Orbits they are spread over.
    pub orbits: usize,
    /// The energy surface (`None`: the energy of the base state).
    pub energy: Option<f64>,
    /// The base state the starts scatter about (`None`: the system's default state).
    pub state: Option<Vec<f64>>,
    /// The scatter about the base state, relative to its size.
    pub spread: f64,
    /// The seed of the scatter.
    pub seed: u64,
    /// The longest time one orbit is followed (`None`: 100 times the system's run length).
    pub t_max: Option<f64>,
    /// The two state components plotted (`None`: the first two besides the plane's).
    pub axes: Option<(String, String)>,
    /// The method.
    pub method: Option<Method>,
    /// The step (the first step of an adaptive method).
    pub dt: Option<f64>,
    /// Relative tolerance of the adaptive methods (`None`: 1e-10).
    pub rtol: Option<f64>,
    /// Absolute tolerance of the adaptive methods (`None`: 1e-12).
    pub atol: Option<f64>,
    /// Most steps all orbits together may take.
    pub max_steps: Option<usize>,
}

/// A section ready to compute: the system and the query with every name resolved.
pub struct Prepared {
    /// The system.
    pub system: Box<dyn CliSystem>,
    /// What to compute.
    pub query: SectionQuery,
    /// The state components plotted, by index.
    pub axes: (usize, usize),
}

/// A computed section with what it is of.
pub struct Section {
    /// The system.
    pub system: Box<dyn CliSystem>,
    /// What was computed.
    pub query: SectionQuery,
    /// The state components plotted, by index.
    pub axes: (usize, usize),
    /// The crossings and the surface.
    pub result: SectionResult,
}

/// The index of state component `name`, or a usage error listing them.
fn component(sys: &dyn CliSystem, name: &str, flag: &str) -> Result<usize, CliError> {
    let names = sys.state_names();
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| unknown_name("state component", name, &names).context(flag))
}

/// The crossings as CSV: `orbit,t,` then the state components.
pub fn csv(names: &[&str], result: &SectionResult) -> String {
    let mut out = format!("orbit,t,{}\n", names.join(","));
    for p in &result.points {
        let _ = write!(out, "{},{:e}", p.orbit, p.t);
        for v in &p.state {
            let _ = write!(out, ",{v:e}");
        }
        out.push('\n');
    }
    out
}

/// The scatter plot's one panel: `axes` of every crossing, a curve (of dots) per orbit.
pub fn panel(
    sys: &dyn CliSystem,
    q: &SectionQuery,
    result: &SectionResult,
    axes: (usize, usize),
) -> Panel {
    let names = sys.state_names();
    let curves = (0..q.orbits)
        .map(|orbit| Curve {
            label: String::new(),
            points: result
                .points
                .iter()
                .filter(|p| p.orbit == orbit)
                .map(|p| (p.state[axes.0], p.state[axes.1]))
                .collect(),
            style: LineStyle::Dots,
        })
        .collect();
    let direction = match q.crossing {
        Crossing::Rising => "rising",
        Crossing::Falling => "falling",
        Crossing::Both => "both ways",
    };
    Panel {
        title: format!(
            "Poincaré section {} = {} ({direction}), energy {}, {} orbits",
            names[q.plane],
            short(q.value),
            short(result.energy),
            q.orbits
        ),
        x_label: names[axes.0].to_string(),
        y_label: names[axes.1].to_string(),
        curves,
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    }
}

/// Check the request against the system and resolve every name and default.
pub fn prepare(request: &SectionRequest) -> Result<Prepared, CliError> {
    let sys = configured_system(&request.system, &request.set)?;
    let plane = component(sys.as_ref(), &request.plane.0, "--plane")?;
    if request.count > MAX_POINTS {
        return Err(CliError::usage(format!(
            "--count {} is more than the {MAX_POINTS} crossings one command collects",
            request.count
        )));
    }
    if request.orbits > request.count {
        return Err(CliError::usage(format!(
            "--orbits {} is more than --count {}: every orbit must give at least one crossing",
            request.orbits, request.count
        )));
    }
    let axes = match &request.axes {
        Some(a) => (
            component(sys.as_ref(), &a.0, "--axes")?,
            component(sys.as_ref(), &a.1, "--axes")?,
        ),
        None => {
            let mut others = (0..sys.state_names().len()).filter(|&i| i != plane);
            match (others.next(), others.next()) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(CliError::usage(format!(
                        "{} has too few state components for a section",
                        sys.name()
                    )))
                }
            }
        }
    };
    let base = initial_state(sys.as_ref(), request.state.as_deref())?;
    let d = sys.run_defaults();
    let method = request.method.unwrap_or(d.method);
    let query = SectionQuery {
        plane,
        value: request.plane.1,
        crossing: request.crossing,
        count: request.count,
        orbits: request.orbits,
        energy: request.energy,
        base,
        spread: request.spread,
        seed: request.seed,
        t_max: request.t_max.unwrap_or(T_MAX_RUNS * d.t_end),
        settings: RunSettings {
            method,
            dt: request.dt.or(Some(d.dt)),
            t_end: d.t_end,
            rtol: request.rtol.unwrap_or(1e-10),
            atol: request.atol.unwrap_or(1e-12),
            record_every: 1,
            max_steps: request.max_steps.unwrap_or(sys.default_max_steps()),
            panels: false,
            progress: None,
        },
    };
    if !query.t_max.is_finite() {
        return Err(CliError::usage("--t-max must be finite".to_string()));
    }
    Ok(Prepared {
        system: sys,
        query,
        axes,
    })
}

impl Prepared {
    /// Compute the section; a failure names the system.
    pub fn run(self) -> Result<Section, CliError> {
        let result = self
            .system
            .section(&self.query)
            .map_err(|e| e.context(self.system.name()))?;
        Ok(Section {
            system: self.system,
            query: self.query,
            axes: self.axes,
            result,
        })
    }
}

/// [`prepare`] and [`Prepared::run`].
pub fn run(request: &SectionRequest) -> Result<Section, CliError> {
    prepare(request)?.run()
}

impl Section {
    /// `rising`, `falling` or `both`.
    fn direction(&self) -> &'static str {
        match self.query.crossing {
            Crossing::Rising => "rising",
            Crossing::Falling => "falling",
            Crossing::Both => "both",
        }
    }

    /// The summary as one JSON object, with the files written (`kind -> path`).
    pub fn json(&self, files: &[(&str, String)]) -> Value {
        let (sys, query, result) = (self.system.as_ref(), &self.query, &self.result);
        let names = sys.state_names();
        let invariants: serde_json::Map<String, Value> = result
            .invariants
            .iter()
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect();
        json!({
            "system": sys.name(),
            "method": query.settings.method.name(),
            "plane": { "component": names[query.plane], "value": query.value },
            "direction": self.direction(),
            "energy": result.energy,
            "invariants": invariants,
            "points": result.points.len(),
            "orbits": query.orbits,
            "short_orbits": result.short_orbits,
            "energy_drift": result.energy_drift,
            "steps": result.stats.steps,
            "wall_time_s": result.stats.wall_time.as_secs_f64(),
            "files": files.iter().map(|(k, p)| (k.to_string(), json!(p))).collect::<serde_json::Map<_, _>>(),
        })
    }

    /// The summary for people, with a line for each file written.
    pub fn text(&self, files: &[(&str, String)]) -> String {
        let (sys, query, result) = (self.system.as_ref(), &self.query, &self.result);
        let names = sys.state_names();
        let mut out = format!(
            "{} section {} = {} ({}) on energy {}: {} crossings of {} orbits ({} ended short at t-max {}), {}\n",
            sys.name(),
            names[query.plane],
            short(query.value),
            self.direction(),
            short(result.energy),
            result.points.len(),
            query.orbits,
            result.short_orbits,
            short(query.t_max),
            query.settings.method,
        );
        let _ = writeln!(
            out,
            "energy kept to {:.1e} (relative) at the crossings; {} steps, {:.3} s",
            result.energy_drift,
            result.stats.steps,
            result.stats.wall_time.as_secs_f64()
        );
        for (what, path) in files {
            let _ = writeln!(out, "wrote {what}: {path}");
        }
        out
    }
}

/// Where `ep section` puts its results besides the summary on stdout.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SectionOutputs {
    /// The crossings as CSV (`--out`).
    pub out: Option<PathBuf>,
    /// The scatter plot as SVG (`--plot`).
    pub plot: Option<PathBuf>,
    /// The summary as one JSON object instead of text (`--json`).
    pub json: bool,
}

/// `ep section`: prepare, open the output files, compute, write the files and print the
/// summary.
#[cfg(feature = "cli")]
pub fn main(request: &SectionRequest, outputs: &SectionOutputs) -> Result<(), CliError> {
    use crate::output::files::{Format, OutputFile};
    use crate::output::plot;

    let prepared = prepare(request)?;
    let out = outputs
        .out
        .as_deref()
        .map(|p| OutputFile::open(p, "--out", &[Format::Csv]))
        .transpose()?;
    let svg = match outputs
        .plot
        .as_deref()
        .map(|p| OutputFile::open(p, "--plot", &[Format::Svg]))
        .transpose()
    {
        Ok(f) => f,
        Err(e) => {
            out.into_iter().for_each(OutputFile::discard);
            return Err(e);
        }
    };
    let section = match prepared.run() {
        Ok(r) => r,
        Err(e) => {
            out.into_iter().chain(svg).for_each(OutputFile::discard);
            return Err(e);
        }
    };
    let sys = section.system.as_ref();
    let names = sys.state_names();
    let mut wrote = Vec::new();
    if let Some(o) = out {
        wrote.push(("crossings", o.path().display().to_string()));
        o.write_all(csv(&names, &section.result).as_bytes())?;
    }
    if let Some(f) = svg {
        let title = format!("{}: {}", sys.name(), sys.description());
        let rows = [vec![panel(
            sys,
            &section.query,
            &section.result,
            section.axes,
        )]];
        let doc = plot::render_svg_sized(&title, &rows, SVG_WIDTH, SVG_HEIGHT)?;
        wrote.push(("plot", f.path().display().to_string()));
        f.write_all(doc.as_bytes())?;
    }
    if outputs.json {
        say!("{}", section.json(&wrote));
    } else {
        say_raw!("{}", section.text(&wrote));
    }
    Ok(())
}
