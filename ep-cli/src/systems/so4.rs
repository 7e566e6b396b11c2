//! The free rigid bodies in four dimensions (diagonal inertia, and Manakov's integrable case)
//! in the `ep` program, with their steady rotations in a coordinate plane.

use super::rotation::spin;
use crate::generated_system::{Generated, Spec};
use crate::integrate::sensitivity_of;
use crate::interface::{
    CliSystem, EquilibriumChoice, FamilyInfo, FamilyParam, ParamDomain, RunDefaults,
};
use ep_core::nalgebra::SVector;
use ep_core::Method;
use ep_systems::{ManakovTop, RigidBodySo4};

const INERTIA: &str = "a principal moment of inertia";
const MASS_TENSOR: &str = "an eigenvalue of the mass tensor J";

const PLANES: &[f64] = &[12.0, 13.0, 14.0, 23.0, 24.0, 34.0];

/// The so(4) bodies: rotation in a coordinate plane.
static FAMILIES: [FamilyInfo; 1] = [FamilyInfo {
    name: "plane",
    help: "steady rotation in the coordinate plane ij: M = I_ij spin e_ij",
    params: &[
        FamilyParam {
            name: "plane",
            default: 12.0,
            choices: PLANES,
            help: "the plane: 12, 13, 14, 23, 24 or 34",
        },
        spin(1.0),
    ],
}];

static RIGID_BODY_SO4: Spec<RigidBodySo4, 6> = Spec {
    name: "rigid-body-so4",
    description: "free rigid body in four dimensions, diagonal inertia in the basis e_ij",
    algebra: Some("so(4)"),
    state_label: "M = body angular momentum in so(4)*",
    default_state: [0.3, -0.5, 0.2, 0.7, 0.1, -0.4],
    defaults: RunDefaults::new(Method::Gauss6, 0.01, 20.0),
    families: &FAMILIES,
    equilibrium: plane_rotation,
    panels: None,
    domains: &[
        ParamDomain::positive("i12", INERTIA),
        ParamDomain::positive("i13", INERTIA),
        ParamDomain::positive("i14", INERTIA),
        ParamDomain::positive("i23", INERTIA),
        ParamDomain::positive("i24", INERTIA),
        ParamDomain::positive("i34", INERTIA),
    ],
    joint_domain: None,
    sensitivity: Some(sensitivity_of::<RigidBodySo4, 6, 6>),
};

static MANAKOV_TOP: Spec<ManakovTop, 6> = Spec {
    name: "manakov-top",
    description: "so(4) rigid body with Manakov's integrable inertia M = J Ω + Ω J",
    algebra: Some("so(4)"),
    state_label: "M = body angular momentum in so(4)*",
    default_state: [0.3, -0.5, 0.2, 0.7, 0.1, -0.4],
    defaults: RunDefaults::new(Method::Gauss6, 0.01, 20.0),
    families: &FAMILIES,
    equilibrium: manakov_plane_rotation,
    panels: None,
    domains: &[
        ParamDomain::non_negative("j1", MASS_TENSOR),
        ParamDomain::non_negative("j2", MASS_TENSOR),
        ParamDomain::non_negative("j3", MASS_TENSOR),
        ParamDomain::non_negative("j4", MASS_TENSOR),
    ],
    joint_domain: Some(manakov_pair_sums),
    sensitivity: Some(sensitivity_of::<ManakovTop, 6, 4>),
};

/// Index of `plane` (12, 13, ..., 34) in the basis `e12, e13, e14, e23, e24, e34`.
fn plane_index(at: &EquilibriumChoice) -> usize {
    let p = at.get("plane");
    PLANES.iter().position(|&q| q == p).unwrap_or(0)
}

/// Rotation of the so(4) body in a coordinate plane.
fn plane_rotation(s: &RigidBodySo4, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let k = plane_index(at);
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = [s.i12, s.i13, s.i14, s.i23, s.i24, s.i34][k] * at.get("spin");
    Ok(x)
}

/// Rotation of the Manakov body in a coordinate plane (`m_ij = (j_i + j_j) w_ij`).
fn manakov_plane_rotation(
    s: &ManakovTop,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 6>, String> {
    let k = plane_index(at);
    let j = [s.j1, s.j2, s.j3, s.j4];
    let (a, b) = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)][k];
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = (j[a] + j[b]) * at.get("spin");
    Ok(x)
}

/// Manakov's inertia of the plane `ab` is `j_a + j_b`: the run needs every one of them `> 0`
/// (with every `j >= 0`, no two may vanish together).
fn manakov_pair_sums(s: &ManakovTop) -> Result<(), String> {
    let j = [s.j1, s.j2, s.j3, s.j4];
    for a in 0..4 {
        for b in a + 1..4 {
            // `<= 0` or NaN: the plane has no inertia.
            if (j[a] + j[b]).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(format!(
                    "j{} + j{} = {} must be > 0 (the inertia of the plane {}{})",
                    a + 1,
                    b + 1,
                    j[a] + j[b],
                    a + 1,
                    b + 1
                ));
            }
        }
    }
    Ok(())
}

/// The so(4) body with its default inertia.
pub fn rigid_body_so4() -> Box<dyn CliSystem> {
    Box::new(Generated::new(RigidBodySo4::default(), &RIGID_BODY_SO4))
}

/// Manakov's top with its default inertia.
pub fn manakov_top() -> Box<dyn CliSystem> {
    Box::new(Generated::new(ManakovTop::default(), &MANAKOV_TOP))
}
