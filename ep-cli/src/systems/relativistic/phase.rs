//! The spin-precession phase: the angle of the rest-frame spin from the momentum direction about
//! an axis, its panel against lab time with the textbook rate beside it, and a note with the
//! fitted rates (see the [module docs](super)).
//! It sees a run as its recorded times and states only, so it sits below [`run`](super::run).

use super::frame::transverse;
use crate::figure::{Curve, LineStyle, Panel, Scale, Thinning};
use crate::numbers::short;
use ep_core::nalgebra::{SVector, Vector3};
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::observe::{
    fit_line, momentum_angle, relative_angle, unwrap, SpinObservables,
};
use ep_systems::relativistic::tensor::rest_frame_spin;

/// What the spin-phase picture and note need to know about a run.
pub struct PhaseSetup {
    /// The textbook rate `dθ/dt` when it applies, with its formula for the legend.
    pub closed_form: Option<(f64, String)>,
    /// The magnetic field (its direction is the axis when it is nonzero).
    pub b: Vector3<f64>,
    /// No torque acts (the free particle): the phase must stay at `θ(0)`, drawn as a guide.
    pub torque_free: bool,
    /// The textbook cyclotron rate `dφ/dt = −e|B|/(γ m)` of the momentum direction about `B`,
    /// when the closed form applies.
    pub cyclotron: Option<f64>,
}

/// The closed forms of a charged particle in a uniform field: BMT's `Ω_a = −a e|B|/m` with
/// `a = g/2 − 1` when `E = 0`, `B ≠ 0` and the momentum is ⟂ B at `t = 0`.
pub fn charged_phase(
    mass: f64,
    charge: f64,
    g: f64,
    field: &UniformField,
    u0: &[f64; 4],
) -> PhaseSetup {
    let b = field.b;
    let v = Vector3::new(u0[1], u0[2], u0[3]);
    let transverse = b.norm() > 0.0 && v.dot(&b).abs() <= 1e-9 * v.norm() * b.norm();
    let applies = field.e.norm() == 0.0 && transverse;
    let closed_form = applies.then(|| {
        let a = g / 2.0 - 1.0;
        (
            // `+ 0.0` turns the -0 of g = 2 into 0 for the report.
            -a * charge * b.norm() / mass + 0.0,
            "BMT: θ(0) − a (e/m)|B| t".to_string(),
        )
    });
    PhaseSetup {
        closed_form,
        b,
        torque_free: false,
        cyclotron: applies.then(|| -charge * b.norm() / (u0[0] * mass)),
    }
}

/// The axis the phase is measured about: `B/|B|`, else the normal of the plane of the momentum
/// and the rest-frame spin at `t = 0`, else `z`.
fn phase_axis<S: SpinObservables<N>, const N: usize>(
    sys: &S,
    x0: &[f64; N],
    b: &Vector3<f64>,
) -> Vector3<f64> {
    if let Some(n) = b.try_normalize(1e-300) {
        return n;
    }
    let u = sys.four_velocity(x0);
    let s = rest_frame_spin(&u, &sys.spin_vector(x0));
    let v = Vector3::new(u[1], u[2], u[3]);
    let s = Vector3::new(s[0], s[1], s[2]);
    v.cross(&s)
        .try_normalize(1e-9 * (v.norm() * s.norm()).max(1e-300))
        .unwrap_or_else(|| transverse(&v))
}

/// The spin-precession phase of a run: the panel, and a note with the fitted rates.
pub fn phase<S: SpinObservables<N>, const N: usize>(
    sys: &S,
    times: &[f64],
    states: &[SVector<f64, N>],
    setup: &PhaseSetup,
) -> (Option<Panel>, String) {
    let arr = |x: &SVector<f64, N>| -> [f64; N] { std::array::from_fn(|i| x[i]) };
    let x0 = arr(&states[0]);
    let n = phase_axis(sys, &x0, &setup.b);
    let u = sys.four_velocity(&x0);
    let s = rest_frame_spin(&u, &sys.spin_vector(&x0));
    let v = Vector3::new(u[1], u[2], u[3]);
    let s = Vector3::new(s[0], s[1], s[2]);
    let (v_perp, s_perp) = ((v - n * n.dot(&v)).norm(), (s - n * n.dot(&s)).norm());
    let clean = |v: f64| short(if v.abs() < 1e-12 { 0.0 } else { v });
    let axis = format!("({}, {}, {})", clean(n[0]), clean(n[1]), clean(n[2]));
    if v_perp <= 1e-9 * v.norm().max(1e-300) || v.norm() < 1e-12 {
        return (
            None,
            format!(
                "no spin-phase picture: the momentum has no direction about n = {axis} at t = 0"
            ),
        );
    }
    if s_perp <= 1e-9 * s.norm().max(1e-300) {
        return (
            None,
            format!("no spin-phase picture: the rest-frame spin is along n = {axis} and does not turn about it"),
        );
    }
    let theta = unwrap(
        &states
            .iter()
            .map(|x| relative_angle(sys, &arr(x), &n))
            .collect::<Vec<_>>(),
    );
    let phi = unwrap(
        &states
            .iter()
            .map(|x| momentum_angle(sys, &arr(x), &n))
            .collect::<Vec<_>>(),
    );
    let mut note = format!("spin phase θ about n = {axis} (lab time):");
    let mut curves = vec![Curve {
        label: "θ(t), this model".to_string(),
        points: times.iter().copied().zip(theta.iter().copied()).collect(),
        style: LineStyle::Solid,
    }];
    let guide = |rate: f64| -> Vec<(f64, f64)> {
        times.iter().map(|&t| (t, theta[0] + rate * t)).collect()
    };
    if times.len() >= 3 && times[times.len() - 1] > 0.0 {
        let (rate, _, rms) = fit_line(times, &theta);
        note.push_str(&format!(
            " fitted dθ/dt = {rate:.9e} (rms residual {rms:.1e} rad)"
        ));
        if let Some((exact, formula)) = &setup.closed_form {
            let difference = if *exact == 0.0 {
                format!("difference {:.1e}", rate - exact)
            } else {
                format!("relative difference {:.1e}", (rate - exact) / exact)
            };
            note.push_str(&format!(
                ", closed form {formula} gives {exact:.9e} ({difference})"
            ));
        }
        if let Some(w) = setup.cyclotron {
            let (omega_c, _, _) = fit_line(times, &phi);
            note.push_str(&format!(
                "; momentum dφ/dt = {omega_c:.9e}, closed form −e|B|/(γm) = {w:.9e}"
            ));
        }
    } else {
        note.push_str(" too few samples to fit a rate");
    }
    if setup.torque_free {
        note.push_str(&format!(
            "; no torque acts, so θ must stay at θ(0) = {:.6}",
            theta[0]
        ));
    }
    let title = match &setup.closed_form {
        Some((rate, formula)) => {
            curves.push(Curve {
                label: formula.clone(),
                points: guide(*rate),
                style: LineStyle::Markers,
            });
            format!("Spin precession relative to the momentum, about n = {axis}")
        }
        None if setup.torque_free => {
            curves.push(Curve {
                label: "no torque: θ(0)".to_string(),
                points: guide(0.0),
                style: LineStyle::Markers,
            });
            format!("Spin phase about n = {axis}: constant for the free particle")
        }
        None => format!("Spin precession relative to p̂ about n = {axis}"),
    };
    let panel = Panel {
        title,
        x_label: "lab time t = z⁰ − z⁰(0)  (c = 1)".to_string(),
        y_label: "θ = ∠(p̂, s_rest) about n [rad]".to_string(),
        curves,
        y_scale: Scale::Linear,
        equal_aspect: false,
        thinning: Thinning::Stride,
    };
    (Some(panel), note)
}
