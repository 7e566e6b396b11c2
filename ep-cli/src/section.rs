//! `ep section`: a Poincaré section on one energy surface, as a CSV of crossings, an SVG
//! scatter plot (one colour per orbit) and a summary. The computation is
//! [`CliSystem::section`]; this file reads the command line and writes the results.

use crate::args::{DirectionArg, SectionArgs};
use crate::errors::{unknown_name, CliError};
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::numbers::short;
use crate::output::{Format, OutputFile};
use crate::plot;
use crate::simulate::{configured_system, initial_state};
use crate::system::{CliSystem, Crossing, RunSettings, SectionQuery, SectionResult};
use serde_json::json;
use std::fmt::Write as _;

/// The most crossings one command collects (a CSV of about 100 MB for a state of size 6):
/// beyond it the command is refused before anything runs.
pub const MAX_POINTS: usize = 1_000_000;

/// The picture's size in pixels: nearly square, since both axes are coordinates.
const SVG_WIDTH: u32 = 1000;
const SVG_HEIGHT: u32 = 860;

/// The default `--t-max`, in units of the system's default run length.
const T_MAX_RUNS: f64 = 100.0;

/// The index of state component `name`, or a usage error listing them.
fn component(sys: &dyn CliSystem, name: &str, flag: &str) -> Result<usize, CliError> {
    let names = sys.state_names();
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| unknown_name("state component", name, &names).context(flag))
}

/// The crossings as CSV: `orbit,t,` then the state components.
fn csv(names: &[&str], result: &SectionResult) -> String {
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
fn panel(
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

/// Run `ep section`.
pub fn run(args: &SectionArgs) -> Result<(), CliError> {
    let sys = configured_system(&args.system, &args.set)?;
    let plane = component(sys.as_ref(), &args.plane.0, "--plane")?;
    if args.count > MAX_POINTS {
        return Err(CliError::usage(format!(
            "--count {} is more than the {MAX_POINTS} crossings one command collects",
            args.count
        )));
    }
    if args.orbits > args.count {
        return Err(CliError::usage(format!(
            "--orbits {} is more than --count {}: every orbit must give at least one crossing",
            args.orbits, args.count
        )));
    }
    let axes = match &args.axes {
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
    let base = initial_state(sys.as_ref(), args.state.as_ref().map(|s| s.0.as_slice()))?;
    let d = sys.run_defaults();
    let method = args.method.unwrap_or(d.method);
    let query = SectionQuery {
        plane,
        value: args.plane.1,
        crossing: match args.direction {
            DirectionArg::Rising => Crossing::Rising,
            DirectionArg::Falling => Crossing::Falling,
            DirectionArg::Both => Crossing::Both,
        },
        count: args.count,
        orbits: args.orbits,
        energy: args.energy,
        base,
        spread: args.spread,
        seed: args.seed,
        t_max: args.t_max.unwrap_or(T_MAX_RUNS * d.t_end),
        settings: RunSettings {
            method,
            dt: args.dt.or(Some(d.dt)),
            t_end: d.t_end,
            rtol: args.rtol.unwrap_or(1e-10),
            atol: args.atol.unwrap_or(1e-12),
            record_every: 1,
            max_steps: args.max_steps.unwrap_or(sys.default_max_steps()),
            panels: false,
            progress: false,
        },
    };
    if !query.t_max.is_finite() {
        return Err(CliError::usage("--t-max must be finite".to_string()));
    }
    let out = args
        .out
        .as_deref()
        .map(|p| OutputFile::open(p, "--out", &[Format::Csv]))
        .transpose()?;
    let svg = match args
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
    let result = match sys.section(&query) {
        Ok(r) => r,
        Err(e) => {
            out.into_iter().chain(svg).for_each(OutputFile::discard);
            return Err(e.context(sys.name()));
        }
    };
    let names = sys.state_names();
    let mut wrote = Vec::new();
    if let Some(o) = out {
        wrote.push(("crossings", o.path().display().to_string()));
        o.write_all(csv(&names, &result).as_bytes())?;
    }
    if let Some(f) = svg {
        let title = format!("{}: {}", sys.name(), sys.description());
        let rows = [vec![panel(sys.as_ref(), &query, &result, axes)]];
        let doc = plot::render_svg_sized(&title, &rows, SVG_WIDTH, SVG_HEIGHT)?;
        wrote.push(("plot", f.path().display().to_string()));
        f.write_all(doc.as_bytes())?;
    }
    let direction = match query.crossing {
        Crossing::Rising => "rising",
        Crossing::Falling => "falling",
        Crossing::Both => "both",
    };
    if args.json {
        let invariants: serde_json::Map<String, serde_json::Value> = result
            .invariants
            .iter()
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect();
        let v = json!({
            "system": sys.name(),
            "method": method.name(),
            "plane": { "component": names[plane], "value": query.value },
            "direction": direction,
            "energy": result.energy,
            "invariants": invariants,
            "points": result.points.len(),
            "orbits": query.orbits,
            "short_orbits": result.short_orbits,
            "energy_drift": result.energy_drift,
            "steps": result.stats.steps,
            "wall_time_s": result.stats.wall_time.as_secs_f64(),
            "files": wrote.iter().map(|(k, p)| (k.to_string(), json!(p))).collect::<serde_json::Map<_, _>>(),
        });
        say!("{v}");
    } else {
        say!(
            "{} section {} = {} ({direction}) on energy {}: {} crossings of {} orbits ({} ended short at t-max {}), {method}",
            sys.name(),
            names[plane],
            short(query.value),
            short(result.energy),
            result.points.len(),
            query.orbits,
            result.short_orbits,
            short(query.t_max),
        );
        say!(
            "energy kept to {:.1e} (relative) at the crossings; {} steps, {:.3} s",
            result.energy_drift,
            result.stats.steps,
            result.stats.wall_time.as_secs_f64()
        );
        for (what, path) in &wrote {
            say!("wrote {what}: {path}");
        }
    }
    Ok(())
}
