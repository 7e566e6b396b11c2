//! The built-in families of relative equilibria, and the states they stand for.
//!
//! Each is a steady motion of the full system that is an equilibrium of the reduced equations:
//! a body spinning uniformly about a principal axis, a top spinning upright (or hanging) about
//! the axis through its centre of mass, a body in fluid rotating about and translating along the
//! same principal axis, an so(4) body rotating in a coordinate plane. Their parameters (`spin`,
//! `axis`, ...) are not fields of the system: they pick the member of the family.

use super::system::{EquilibriumChoice, FamilyInfo, FamilyParam};
use crate::{
    FreeRigidBody, HeavyTop, Kirchhoff, KovalevskayaTop, LagrangeTop, ManakovTop, RigidBodySo4,
};
use ep_core::nalgebra::{SVector, Vector3};

const AXES: &[f64] = &[1.0, 2.0, 3.0];
const PLANES: &[f64] = &[12.0, 13.0, 14.0, 23.0, 24.0, 34.0];

const AXIS: FamilyParam = FamilyParam {
    name: "axis",
    default: 3.0,
    choices: AXES,
    help: "principal axis, 1, 2 or 3",
};

const fn spin(default: f64) -> FamilyParam {
    FamilyParam {
        name: "spin",
        default,
        choices: &[],
        help: "angular velocity about the axis",
    }
}

/// The free rigid body's steady rotations.
pub static FREE_RIGID_BODY: [FamilyInfo; 1] = [FamilyInfo {
    name: "steady",
    help: "steady rotation about a principal axis: Pi = I_k spin e_k",
    params: &[AXIS, spin(1.0)],
}];

/// A top's upright and hanging equilibria, with the given default spin.
macro_rules! top_families {
    ($spin:expr, $upright:expr) => {
        [
            FamilyInfo { name: "upright", help: $upright, params: &[spin($spin)] },
            FamilyInfo {
                name: "hanging",
                help: "centre of mass straight below the fixed point, spinning about the axis through it",
                params: &[spin($spin)],
            },
        ]
    };
}

/// The heavy top: at rest by default, since spinning is an equilibrium only when the centre of
/// mass lies on a principal axis.
pub static HEAVY_TOP: [FamilyInfo; 2] = top_families!(
    0.0,
    "centre of mass straight above the fixed point, spinning about the axis through it (spin != 0 needs chi along a principal axis)"
);

/// The Lagrange top: the sleeping top (stable above spin = 2 sqrt(i1 m g l) / i3).
pub static LAGRANGE_TOP: [FamilyInfo; 2] = top_families!(
    5.0,
    "the sleeping top: upright, spinning about the symmetry axis"
);

/// The Kovalevskaya top (centre of mass on body axis 1).
pub static KOVALEVSKAYA_TOP: [FamilyInfo; 2] = top_families!(
    5.0,
    "centre of mass straight above the fixed point, spinning about body axis 1"
);

/// Kirchhoff's body: rotation about and translation along one principal axis.
pub static KIRCHHOFF: [FamilyInfo; 1] = [FamilyInfo {
    name: "steady",
    help: "rotation about and translation along a principal axis: Pi = i_k spin e_k, P = m_k speed e_k",
    params: &[
        AXIS,
        spin(0.0),
        FamilyParam { name: "speed", default: 1.0, choices: &[], help: "velocity along the axis" },
    ],
}];

/// The so(4) bodies: rotation in a coordinate plane.
pub static SO4: [FamilyInfo; 1] = [FamilyInfo {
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

/// `e_k` for `axis = k` (1-based, already checked against the choices).
fn axis_index(at: &EquilibriumChoice) -> usize {
    (at.get("axis") as usize).clamp(1, 3) - 1
}

/// Steady rotation of the free rigid body.
pub fn free_rigid_body(
    s: &FreeRigidBody,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 3>, String> {
    let k = axis_index(at);
    let mut x = SVector::<f64, 3>::zeros();
    x[k] = [s.i1, s.i2, s.i3][k] * at.get("spin");
    Ok(x)
}

/// A top with inertia `diag(inertia)` and centre of mass `chi` spinning at `spin` about
/// `d = chi / |chi|`, with `Gamma = sign d` (`+1` upright, `-1` hanging).
///
/// `Gamma` is the upward vertical seen in the body, so `Gamma = d` puts the centre of mass above
/// the fixed point. The gravity torque `m g Gamma x chi` then vanishes, and `Pi x Omega = 0`
/// with `Omega = spin d` needs `I d` parallel to `d`: `d` on a principal axis, unless the top
/// is at rest.
pub fn top(
    inertia: [f64; 3],
    chi: [f64; 3],
    sign: f64,
    spin: f64,
) -> Result<SVector<f64, 6>, String> {
    let chi = Vector3::from(chi);
    let c = chi.norm();
    if !(c > 0.0 && c.is_finite()) {
        return Err(
            "the centre of mass is at the fixed point (chi = 0), so no attitude is singled out"
                .into(),
        );
    }
    let d = chi / c;
    let pi = Vector3::new(inertia[0] * d[0], inertia[1] * d[1], inertia[2] * d[2]) * spin;
    if spin != 0.0 && pi.cross(&d).norm() > 1e-12 * pi.norm() {
        return Err(format!(
            "spinning about chi = ({}, {}, {}) is not an equilibrium because chi is not on a principal axis; use spin=0 or put chi on an axis (e.g. --set chi1=0 --set chi2=0)",
            chi[0], chi[1], chi[2]
        ));
    }
    let g = d * sign;
    Ok(SVector::<f64, 6>::from([
        pi[0], pi[1], pi[2], g[0], g[1], g[2],
    ]))
}

/// `+1` for `upright`, `-1` for `hanging`.
fn top_sign(at: &EquilibriumChoice) -> f64 {
    if at.family.name == "hanging" {
        -1.0
    } else {
        1.0
    }
}

/// The heavy top's upright and hanging equilibria.
pub fn heavy_top(s: &HeavyTop, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    top(
        [s.i1, s.i2, s.i3],
        [s.chi1, s.chi2, s.chi3],
        top_sign(at),
        at.get("spin"),
    )
}

/// The Lagrange top's sleeping (and hanging) equilibria.
pub fn lagrange_top(s: &LagrangeTop, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    top(
        [s.i1, s.i1, s.i3],
        [0.0, 0.0, s.l],
        top_sign(at),
        at.get("spin"),
    )
}

/// The Kovalevskaya top's upright and hanging equilibria (`I = (2, 2, 1)`).
pub fn kovalevskaya_top(
    s: &KovalevskayaTop,
    at: &EquilibriumChoice,
) -> Result<SVector<f64, 6>, String> {
    top(
        [2.0, 2.0, 1.0],
        [s.l, 0.0, 0.0],
        top_sign(at),
        at.get("spin"),
    )
}

/// Kirchhoff's steady screw motions along a principal axis.
pub fn kirchhoff(s: &Kirchhoff, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let k = axis_index(at);
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = [s.i1, s.i2, s.i3][k] * at.get("spin");
    x[3 + k] = [s.m1, s.m2, s.m3][k] * at.get("speed");
    Ok(x)
}

/// Index of `plane` (12, 13, ..., 34) in the basis `e12, e13, e14, e23, e24, e34`.
fn plane_index(at: &EquilibriumChoice) -> usize {
    let p = at.get("plane");
    PLANES.iter().position(|&q| q == p).unwrap_or(0)
}

/// Rotation of the so(4) body in a coordinate plane.
pub fn rigid_body_so4(s: &RigidBodySo4, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let k = plane_index(at);
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = [s.i12, s.i13, s.i14, s.i23, s.i24, s.i34][k] * at.get("spin");
    Ok(x)
}

/// Rotation of the Manakov body in a coordinate plane (`m_ij = (j_i + j_j) w_ij`).
pub fn manakov_top(s: &ManakovTop, at: &EquilibriumChoice) -> Result<SVector<f64, 6>, String> {
    let k = plane_index(at);
    let j = [s.j1, s.j2, s.j3, s.j4];
    let (a, b) = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)][k];
    let mut x = SVector::<f64, 6>::zeros();
    x[k] = (j[a] + j[b]) * at.get("spin");
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tops_upright_and_hanging() {
        let x = top([1.0, 1.0, 0.5], [0.0, 0.0, 2.0], 1.0, 4.0).unwrap();
        assert_eq!(x.as_slice(), &[0.0, 0.0, 2.0, 0.0, 0.0, 1.0]);
        let x = top([1.0, 1.0, 0.5], [0.0, 0.0, 2.0], -1.0, 4.0).unwrap();
        assert_eq!(x[5], -1.0);
        assert!(top([1.0, 1.5, 2.5], [0.1, 0.2, 0.9], 1.0, 1.0)
            .unwrap_err()
            .contains("principal axis"));
        assert!(top([1.0, 1.5, 2.5], [0.1, 0.2, 0.9], 1.0, 0.0).is_ok());
        assert!(top([1.0, 1.0, 1.0], [0.0, 0.0, 0.0], 1.0, 0.0)
            .unwrap_err()
            .contains("chi = 0"));
    }
}
