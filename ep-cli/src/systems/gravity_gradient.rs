//! The rigid body in a gravity gradient (`ep_systems::GravityGradientBody`, derived by the macro
//! from a Lagrangian through the attitude R) in the `ep` program, with its relative equilibria:
//! at rest, a principal axis along the vertical.

use super::rotation::{axis_index, AXIS};
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{CliSystem, EquilibriumChoice, FamilyInfo, ParamDomain, RunDefaults};
use ep_core::nalgebra::{Matrix3, SVector, Vector3};
use ep_core::Method;
use ep_systems::GravityGradientBody;

const INERTIA: &str = "a principal moment of inertia";

static FAMILIES: [FamilyInfo; 1] = [FamilyInfo {
    name: "vertical-axis",
    help:
        "at rest with principal axis k along the vertical e (stable for the axis of least inertia)",
    params: &[AXIS],
}];

/// Librating about the stable attitude: body axis 1 (least inertia) along e = e3, a small spin.
static SPEC: Spec<GravityGradientBody, 12> = Spec {
    name: "gravity-gradient",
    description: "rigid body in a gravity gradient, V = (3 mu / 2 r^3) e.(R I R^T)e, derived through the attitude R",
    algebra: None,
    state_label: "Π = body angular momentum, R = attitude (body to space) row by row",
    default_state: [0.05, -0.03, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0],
    defaults: RunDefaults::new(Method::Gauss6, 0.01, 50.0),
    families: &FAMILIES,
    equilibrium: vertical_axis,
    panels: None,
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i2", INERTIA),
        ParamDomain::positive("i3", INERTIA),
        ParamDomain::positive("mu", "the gravitational parameter"),
        ParamDomain::positive("r", "the distance from the attracting mass"),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<GravityGradientBody, 12, 8>),
};

/// At rest with body axis k along e: R's column k is e / |e| (R body-to-space), completed to a
/// rotation.
fn vertical_axis(
    s: &GravityGradientBody,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 12>, String> {
    let e = Vector3::new(s.e1, s.e2, s.e3);
    let norm = e.norm();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err("the vertical (e1, e2, e3) is zero, so no attitude is singled out".into());
    }
    let e = e / norm;
    let helper = if e.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = e.cross(&helper).normalize();
    let v = e.cross(&u);
    let k = axis_index(at);
    let mut r = Matrix3::zeros();
    r.set_column(k, &e);
    r.set_column((k + 1) % 3, &u);
    r.set_column((k + 2) % 3, &v);
    let mut x = SVector::<f64, 12>::zeros();
    for a in 0..3 {
        for b in 0..3 {
            x[3 + 3 * a + b] = r[(a, b)];
        }
    }
    Ok(x)
}

/// The body of `GravityGradientBody::default()`: I = (1, 2, 3), 3 mu / r^3 = 3, e = e3.
pub fn gravity_gradient() -> Box<dyn CliSystem> {
    Box::new(Generated::new(GravityGradientBody::default(), &SPEC))
}
