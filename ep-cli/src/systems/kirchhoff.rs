//! Kirchhoff's equations (a rigid body in an ideal fluid, on se(3)) in the `ep` program, with
//! the steady screw motions along a principal axis.

use super::rotation::{axis_index, spin, AXIS};
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{
    CliSystem, EquilibriumChoice, FamilyInfo, FamilyParam, ParamDomain, RunDefaults,
};
use ep_core::nalgebra::SVector;
use ep_core::Method;
use ep_systems::Kirchhoff;

const ADDED_MASS: &str = "a mass of the body with its added mass";
const INERTIA: &str = "a principal moment of inertia";

/// Kirchhoff's body: rotation about and translation along one principal axis.
static FAMILIES: [FamilyInfo; 1] = [FamilyInfo {
    name: "steady",
    help: "rotation about and translation along a principal axis: Pi = i_k spin e_k, P = m_k speed e_k",
    params: &[
        AXIS,
        spin(0.0),
        FamilyParam { name: "speed", default: 1.0, choices: &[], help: "velocity along the axis" },
    ],
}];

static SPEC: Spec<Kirchhoff, 6> = Spec {
    name: "kirchhoff",
    description: "rigid body in an ideal fluid at rest (Kirchhoff's equations)",
    algebra: None,
    state_label: "Π = angular impulse, P = linear impulse (body frame)",
    default_state: [0.3, 0.1, -0.2, 1.0, 0.2, 0.1],
    defaults: RunDefaults::new(Method::Gauss4, 0.01, 50.0),
    families: &FAMILIES,
    equilibrium: screw,
    panels: None,
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i2", INERTIA),
        ParamDomain::positive("i3", INERTIA),
        ParamDomain::positive("m1", ADDED_MASS),
        ParamDomain::positive("m2", ADDED_MASS),
        ParamDomain::positive("m3", ADDED_MASS),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<Kirchhoff, 6, 6>),
};

/// Kirchhoff's steady screw motions along a principal axis.
fn screw(s: &Kirchhoff, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let k = axis_index(at);
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = [s.i1, s.i2, s.i3][k] * at.get("spin");
    x[3 + k] = [s.m1, s.m2, s.m3][k] * at.get("speed");
    Ok(x)
}

/// Kirchhoff's body with its default added masses and inertia.
pub fn kirchhoff() -> Box<dyn CliSystem> {
    Box::new(Generated::new(Kirchhoff::default(), &SPEC))
}
