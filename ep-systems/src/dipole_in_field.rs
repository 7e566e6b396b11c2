//! A rigid magnetic dipole free to move and turn in a static magnetic field B(x): a rigid body
//! on SE(3) whose Lagrangian `1/2 Omega · I Omega + 1/2 m |v|^2 + (R d) · B(x)` depends on the
//! group element `g = [[R, x], [0, 1]]` through the attitude R (body-to-space) and the position
//! x, with `d` the dipole moment in the body. `#[euler_poincare]` derives the torque and the
//! force (the gradient force `grad((R d) · B)`, Stern–Gerlach's) from `T_e^*L_g (dL/dg)`.
//!
//! Two declarations of the same system:
//!
//! - [`DipoleInQuadrupole`]: the analytic quadrupole `B = b (x2, x1, 0)` written out;
//! - [`DipoleInFieldMap`]: the field known only at run time, `external(bx(x, y, z), ..)`,
//!   supplied by a [`FieldMap`] sampled on a grid (any field; the tests sample the
//!   quadrupole, which the tricubic interpolant reproduces to round-off, and check that the
//!   two agree pointwise and along trajectories, and the Jacobian against finite differences).
//!
//! State (both): `(p1, p2, p3, q1, q2, q3)` the body angular and linear momenta, then the top
//! three rows of g row by row, `(r11, r12, r13, x1, r21, .., x3)`.

use ep_core::prelude::*;

use crate::field_map::FieldMap;

/// The dipole in the analytic quadrupole `B = b (x2, x1, 0)` (gradient `b`).
#[euler_poincare(
    algebra = se3,
    group = [r11, r12, r13, x1, r21, r22, r23, x2, r31, r32, r33, x3],
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [p1, p2, p3, q1, q2, q3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        + 0.5 * m * (v1 * v1 + v2 * v2 + v3 * v3)
        + b * ((r11 * d1 + r12 * d2 + r13 * d3) * x2 + (r21 * d1 + r22 * d2 + r23 * d3) * x1),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DipoleInQuadrupole {
    /// Principal moments of inertia.
    pub i1: f64,
    /// See `i1`.
    pub i2: f64,
    /// See `i1`.
    pub i3: f64,
    /// The mass.
    pub m: f64,
    /// The dipole moment in the body frame.
    pub d1: f64,
    /// See `d1`.
    pub d2: f64,
    /// See `d1`.
    pub d3: f64,
    /// The field gradient of the quadrupole.
    pub b: f64,
}

/// The dipole in a field given on a grid: the components of B are the external functions
/// `bx, by, bz` of the position, supplied by `field`.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::dipole_in_field::DipoleInFieldMap;
/// use ep_systems::field_map::FieldMap;
///
/// // A uniform field B = (0, 0, 1) on a coarse grid.
/// let field = FieldMap::<3>::sample([-1.0; 3], [0.5; 3], [5; 3], |_| [0.0, 0.0, 1.0])?;
/// let dipole = DipoleInFieldMap { i1: 1.0, i2: 1.0, i3: 1.0, m: 1.0, d1: 1.0, d2: 0.0, d3: 0.0, field };
/// // At rest at the origin with R = 1: the dipole along e1 feels the torque d × B = -e2.
/// let mut x = SVector::<f64, 18>::zeros();
/// for k in [6, 11, 16] {
///     x[k] = 1.0;
/// }
/// let f = dipole.rhs(&x);
/// assert!((f[1] + 1.0).abs() < 1e-14 && f[0].abs() < 1e-14);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = se3,
    group = [r11, r12, r13, x1, r21, r22, r23, x2, r31, r32, r33, x3],
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [p1, p2, p3, q1, q2, q3],
    external(bx(x, y, z), by(x, y, z), bz(x, y, z)),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        + 0.5 * m * (v1 * v1 + v2 * v2 + v3 * v3)
        + (r11 * d1 + r12 * d2 + r13 * d3) * bx(x1, x2, x3)
        + (r21 * d1 + r22 * d2 + r23 * d3) * by(x1, x2, x3)
        + (r31 * d1 + r32 * d2 + r33 * d3) * bz(x1, x2, x3),
)]
#[derive(Debug, Clone, PartialEq)]
pub struct DipoleInFieldMap {
    /// Principal moments of inertia.
    pub i1: f64,
    /// See `i1`.
    pub i2: f64,
    /// See `i1`.
    pub i3: f64,
    /// The mass.
    pub m: f64,
    /// The dipole moment in the body frame.
    pub d1: f64,
    /// See `d1`.
    pub d2: f64,
    /// See `d1`.
    pub d3: f64,
    /// The field B on a grid (components 0, 1, 2 are `bx`, `by`, `bz`).
    pub field: FieldMap<3>,
}

impl ExternalFunctions for DipoleInFieldMap {
    fn external(&self, function: usize, orders: &[u8], args: &[f64]) -> f64 {
        self.field.external(function, orders, args)
    }
}
