//! The free rigid body (Euler's equations on so(3)) in the `ep` program, with its steady
//! rotations about the principal axes.

use super::rotation::{axis_index, spin, AXIS};
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{CliSystem, EquilibriumChoice, FamilyInfo, ParamDomain, RunDefaults};
use ep_core::nalgebra::SVector;
use ep_core::Method;
use ep_systems::FreeRigidBody;

const INERTIA: &str = "a principal moment of inertia";

/// The free rigid body's steady rotations.
static FAMILIES: [FamilyInfo; 1] = [FamilyInfo {
    name: "steady",
    help: "steady rotation about a principal axis: Pi = I_k spin e_k",
    params: &[AXIS, spin(1.0)],
}];

/// The Hairer–Lubich–Wanner benchmark: `Pi0 = (cos 1.1, 0, sin 1.1)`.
static SPEC: Spec<FreeRigidBody, 3> = Spec {
    name: "free-rigid-body",
    description: "Euler's equations of a free rigid body (Hairer-Lubich-Wanner body by default)",
    algebra: None,
    state_label: "Π = body angular momentum",
    default_state: [0.453_596_121_425_577_3, 0.0, 0.891_207_360_061_435_4],
    defaults: RunDefaults::new(Method::Gauss4, 0.01, 50.0),
    families: &FAMILIES,
    equilibrium: steady,
    panels: None,
    domains: &[
        ParamDomain::positive("i1", INERTIA),
        ParamDomain::positive("i2", INERTIA),
        ParamDomain::positive("i3", INERTIA),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<FreeRigidBody, 3, 3>),
};

/// Steady rotation of the free rigid body.
fn steady(s: &FreeRigidBody, at: &EquilibriumChoice) -> Result<SVector<f64, 3>, String> {
    let k = axis_index(at);
    let mut x = SVector::<f64, 3>::zeros();
    x[k] = [s.i1, s.i2, s.i3][k] * at.get("spin");
    Ok(x)
}

/// The free rigid body with its default inertia.
pub fn free_rigid_body() -> Box<dyn CliSystem> {
    Box::new(Generated::new(FreeRigidBody::default(), &SPEC))
}
