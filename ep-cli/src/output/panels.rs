//! The standard panels of a run (plain [`Panel`] descriptions, drawn by `output::plot` with the
//! feature `cli`): the state against time, the deviations of the energy and invariants on a log
//! scale, and the figure `ep simulate --plot` draws from them and the system's own panels.

use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::interface::RunResult;

/// The state components against time.
pub fn time_series_panel(run: &RunResult, state_label: &str) -> Panel {
    time_series_panel_of(run, state_label, None)
}

/// The state components `shown` (all when `None`) against time.
pub fn time_series_panel_of(run: &RunResult, state_label: &str, shown: Option<&[usize]>) -> Panel {
    let curves = run
        .state_names
        .iter()
        .enumerate()
        .filter(|(i, _)| shown.is_none_or(|s| s.contains(i)))
        .map(|(i, name)| Curve {
            label: name.to_string(),
            points: run
                .times
                .iter()
                .enumerate()
                .map(|(k, &t)| (t, run.state(k)[i]))
                .collect(),
            style: LineStyle::Solid,
        })
        .collect();
    Panel {
        title: format!("State ({}), {}", run.method, state_label),
        x_label: "time t".to_string(),
        y_label: "state components x_i(t)".to_string(),
        curves,
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Envelope,
    }
}

/// `|q(t) - q(0)| / |q(0)|` for the energy and every invariant, on a log scale. The energy of a
/// forced system is labelled as not conserved: its curve is the work of the force.
pub fn deviation_panel(run: &RunResult) -> Panel {
    let curves: Vec<Curve> = run
        .energy
        .iter()
        .chain(run.invariants.iter())
        .map(|s| {
            let scale = deviation_scale(&s.deviation);
            let forced = s.name == "energy" && !run.energy_conserved;
            Curve {
                label: if forced {
                    "energy (not conserved: forced)".to_string()
                } else {
                    s.name.to_string()
                },
                points: run
                    .times
                    .iter()
                    .zip(&s.values)
                    .map(|(&t, &v)| (t, (v - s.deviation.initial).abs() / scale))
                    .collect(),
                style: LineStyle::Solid,
            }
        })
        .collect();
    let zeros = curves_have_zeros(&curves);
    Panel {
        title: if zeros {
            format!(
                "Conservation ({}); zero deviation on the bottom edge",
                run.method
            )
        } else {
            format!("Conservation ({})", run.method)
        },
        x_label: "time t".to_string(),
        y_label: "|q(t) - q(0)| / |q(0)|".to_string(),
        curves,
        y_scale: Scale::Log,
        equal_aspect: false,
        thinning: Thinning::Max,
    }
}

/// Whether any curve has an exact zero after its first point (drawn at the log axis' floor).
fn curves_have_zeros(curves: &[Curve]) -> bool {
    curves
        .iter()
        .any(|c| c.points.iter().skip(1).any(|&(_, y)| y == 0.0))
}

/// The divisor that makes a deviation relative: `|q(0)|`, or 1 when `q(0)` is zero (as in
/// [`ep_core::diagnostics::max_deviation`]).
pub fn relative_scale(initial: f64) -> f64 {
    if initial.abs() >= f64::MIN_POSITIVE {
        initial.abs()
    } else {
        1.0
    }
}

/// The divisor the summary used for a deviation, `absolute / relative`: `|q(0)|` for most
/// quantities, 1 for a normalized constraint whose deviation is absolute (its round-off
/// initial value must not become the scale).
pub fn deviation_scale(d: &ep_core::diagnostics::Deviation) -> f64 {
    if d.relative > 0.0 && d.relative.is_finite() && d.absolute.is_finite() {
        d.absolute / d.relative
    } else {
        relative_scale(d.initial)
    }
}

/// The standard figure of a run: the state on top; conservation and the system's own panels
/// below.
pub fn run_figure(run: &RunResult, state_label: &str) -> Vec<Vec<Panel>> {
    run_figure_with(run, state_label, None)
}

/// [`run_figure`] drawing only the state components `shown` (all when `None`).
pub fn run_figure_with(
    run: &RunResult,
    state_label: &str,
    shown: Option<&[usize]>,
) -> Vec<Vec<Panel>> {
    let mut bottom = vec![deviation_panel(run)];
    bottom.extend(run.panels.iter().cloned());
    vec![vec![time_series_panel_of(run, state_label, shown)], bottom]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A normalized constraint judged absolutely: its round-off initial value is no scale.
    #[test]
    fn absolute_deviations_keep_scale_one() {
        let d = |initial: f64, absolute: f64, relative: f64| ep_core::diagnostics::Deviation {
            initial,
            absolute,
            relative,
            time: 0.0,
        };
        assert_eq!(deviation_scale(&d(1e-17, 1e-15, 1e-15)), 1.0);
        assert_eq!(deviation_scale(&d(2.0, 1e-15, 5e-16)), 2.0);
        assert_eq!(deviation_scale(&d(-4.0, 0.0, 0.0)), 4.0);
    }
}
