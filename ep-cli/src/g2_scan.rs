//! `ep g2 --ring --scan QUANTITY=V1,V2,.. [--plot FILE]`: one tracked particle per value of a
//! vertical or radial betatron amplitude or a momentum offset, the measured shift of `f_a`
//! beside the analytic estimate `C_p + C_e`, as a table (or JSON) and, with `--plot`, an SVG of
//! the shift and of its ratio to the estimate against the quantity: the picture of where the
//! estimates hold and where they stop.

use std::path::Path;

use ep_systems::relativistic::ring::{run as run_ring, RingConfig, RingResult};
use serde_json::{json, Value};

use crate::args::G2Args;
use crate::errors::CliError;
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::plot::render_svg;

/// The quantities a scan can vary: name, axis label, and the field of the configuration.
const QUANTITIES: [(&str, &str); 3] = [
    ("vertical-amplitude", "vertical betatron amplitude A (m)"),
    ("radial-amplitude", "radial betatron amplitude (m)"),
    ("momentum-offset", "momentum offset delta = dp/p"),
];

/// The most points a scan tracks (each is a full run).
const MAX_POINTS: usize = 200;

/// `QUANTITY=V1,V2,..` parsed: the quantity's index in [`QUANTITIES`] and the values.
fn parse(spec: &str) -> Result<(usize, Vec<f64>), CliError> {
    let names: Vec<&str> = QUANTITIES.iter().map(|q| q.0).collect();
    let bad = |why: &str| {
        CliError::usage(format!(
            "--scan `{spec}`: {why} (give QUANTITY=V1,V2,.. with QUANTITY one of {})",
            names.join(", ")
        ))
    };
    let (name, list) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let which = names
        .iter()
        .position(|n| *n == name.trim())
        .ok_or_else(|| bad("unknown quantity"))?;
    let values = list
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<Vec<f64>, _>>()
        .map_err(|_| bad("a value is not a number"))?;
    if values.len() < 2 || values.len() > MAX_POINTS {
        return Err(bad(&format!("give 2 to {MAX_POINTS} values")));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad("values must be finite"));
    }
    Ok((which, values))
}

/// `base` with quantity `which` set to `value`.
fn with_value(base: &RingConfig, which: usize, value: f64) -> RingConfig {
    let mut c = base.clone();
    match which {
        0 => c.vertical_amplitude_m = value,
        1 => c.radial_amplitude_m = value,
        _ => c.momentum_offset = value,
    }
    c
}

fn point_json(value: f64, r: &RingResult) -> Value {
    let estimate = r.pitch_correction + r.electric_correction;
    json!({
        "value": value,
        "f_a_hz": r.f_a_hz,
        "measured_shift": r.measured_shift,
        "pitch_correction": r.pitch_correction,
        "electric_correction": r.electric_correction,
        "estimate": estimate,
        "ratio": r.measured_shift / estimate,
    })
}

/// The two panels: shift and estimate in parts per billion, and their ratio.
fn figure(label: &str, model: &str, points: &[(f64, RingResult)]) -> Vec<Vec<Panel>> {
    let ppb = |f: &dyn Fn(&RingResult) -> f64| -> Vec<(f64, f64)> {
        points.iter().map(|(v, r)| (*v, 1e9 * f(r))).collect()
    };
    let shifts = Panel {
        title: "shift of f_a: tracked (circles) and estimate C_p + C_e (line)".to_string(),
        x_label: label.to_string(),
        y_label: "1 - f_a / (a e B / 2 pi m)  (ppb)".to_string(),
        curves: vec![
            Curve {
                label: "estimate C_p + C_e".to_string(),
                points: ppb(&|r| r.pitch_correction + r.electric_correction),
                style: LineStyle::Solid,
            },
            Curve {
                label: format!("tracked ({model})"),
                points: ppb(&|r| r.measured_shift),
                style: LineStyle::Markers,
            },
        ],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    let ratio = Panel {
        title: "tracked shift / estimate".to_string(),
        x_label: label.to_string(),
        y_label: "ratio".to_string(),
        curves: vec![Curve {
            label: "tracked / (C_p + C_e)".to_string(),
            points: points
                .iter()
                .map(|(v, r)| {
                    (
                        *v,
                        r.measured_shift / (r.pitch_correction + r.electric_correction),
                    )
                })
                .collect(),
            style: LineStyle::Markers,
        }],
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    vec![vec![shifts, ratio]]
}

/// Run the scan.
pub fn run(
    args: &G2Args,
    base: &RingConfig,
    spec: &str,
    plot: Option<&Path>,
) -> Result<(), CliError> {
    let (which, values) = parse(spec)?;
    let (name, label) = QUANTITIES[which];
    let mut points = Vec::with_capacity(values.len());
    for &v in &values {
        let r = run_ring(&with_value(base, which, v))
            .map_err(|e| CliError::from(e).context(format!("{name} {v}")))?;
        points.push((v, r));
    }
    if let Some(path) = plot {
        let title = format!(
            "{} in the ring (n = {}, {} turns, model {})",
            base.particle.name, base.field_index, base.turns, base.model
        );
        let svg = render_svg(&title, &figure(label, base.model.name(), &points))?;
        std::fs::write(path, svg)
            .map_err(|e| CliError::usage(format!("cannot write `{}`: {e}", path.display())))?;
    }
    if args.json {
        let rows: Vec<Value> = points.iter().map(|(v, r)| point_json(*v, r)).collect();
        say!("{}", json!({ "scan": name, "points": rows }));
    } else {
        say!(
            "{name:>20} {:>16} {:>14} {:>14} {:>10}",
            "f_a_hz",
            "shift",
            "estimate",
            "ratio"
        );
        for (v, r) in &points {
            let estimate = r.pitch_correction + r.electric_correction;
            say!(
                "{v:>20} {:>16.6} {:>14.6e} {:>14.6e} {:>10.6}",
                r.f_a_hz,
                r.measured_shift,
                estimate,
                r.measured_shift / estimate
            );
        }
    }
    Ok(())
}
