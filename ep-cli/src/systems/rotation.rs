//! The parameters the families of steady rotation share: the `spin` (every family) and which
//! principal `axis` (the free rigid body, Kirchhoff's body).

use crate::interface::{EquilibriumChoice, FamilyParam};

const AXES: &[f64] = &[1.0, 2.0, 3.0];

/// The principal axis, 1, 2 or 3.
pub const AXIS: FamilyParam = FamilyParam {
    name: "axis",
    default: 3.0,
    choices: AXES,
    help: "principal axis, 1, 2 or 3",
};

/// The angular velocity about the axis, `default` unless given.
pub const fn spin(default: f64) -> FamilyParam {
    FamilyParam {
        name: "spin",
        default,
        choices: &[],
        help: "angular velocity about the axis",
    }
}

/// `e_k` for `axis = k` (1-based, already checked against the choices).
pub fn axis_index(at: &EquilibriumChoice) -> usize {
    (at.get("axis") as usize).clamp(1, 3) - 1
}
