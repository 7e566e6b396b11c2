//! A rigid body in a gravity gradient: the attitude potential of an extended body at distance
//! `r` from a point mass (gravitational parameter `mu`) in the static direction `e` (the local
//! vertical, a unit vector in space), to leading order in the body's size,
//! `V(R) = (3 mu / 2 r^3) e · (R I R^T) e`, with `R` body-to-space and `I = diag(i1, i2, i3)`.
//!
//! `V` depends on the attitude R itself, so the Lagrangian `1/2 Omega · I Omega - V(R)` is not
//! invariant under rotations, only under those about `e`: the declaration names R's entries
//! (`group = [..]`) and `#[euler_poincare]` derives the torque `T_e^*L_R(dL/dR)`. Written out,
//! with `gamma = R^T e` the vertical in the body, the torque is `3 mu / r^3 (gamma × I gamma)`
//! (the classical gravity-gradient torque).
//!
//! Relative equilibria: the body at rest with a principal axis along `e`. Without orbital
//! motion the energy `1/2 Omega · I Omega + V` is then extremal, and the axis of minimum inertia
//! along the vertical is the stable one (the potential's minimum: a body in a gravity gradient
//! hangs with its long axis along the local vertical); the other two axes along `e` are saddles
//! or the maximum of `V`, unstable. Linearized at body axis 3 along `e` the attitude errors
//! oscillate with `omega^2 = (3 mu / r^3) (i2 - i3) / i1` and `(3 mu / r^3) (i1 - i3) / i2`
//! (imaginary frequencies, growth, when `i3` is not the smallest):
//! `tests/tests/systems/group_gravity_gradient.rs` checks these against `ep_core::stability`.
//!
//! Conserved identically: the energy, the spin about the vertical `e · (R Pi)` and `|R^T e|^2`.

use ep_core::prelude::*;

/// A rigid body with principal inertia `(i1, i2, i3)` at distance `r` from a point mass of
/// gravitational parameter `mu` in the space direction `(e1, e2, e3)` (unit); state `(p1, p2, p3,
/// r11, .., r33)`: body angular momentum, then R row by row (body-to-space).
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::GravityGradientBody;
///
/// let body = GravityGradientBody::default();
/// // At rest with body axis 1 (the smallest inertia) along the vertical e = e3: R maps e1 to e3.
/// let x = SVector::<f64, 12>::from([0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0]);
/// assert!(body.rhs(&x).amax() < 1e-15);
/// let spectrum = ep_core::stability::spectrum(&body, &x)?;
/// assert!(spectrum.is_spectrally_stable());
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - 1.5 * mu / (r * r * r) * (
            i1 * (e1 * r11 + e2 * r21 + e3 * r31).powi(2)
            + i2 * (e1 * r12 + e2 * r22 + e3 * r32).powi(2)
            + i3 * (e1 * r13 + e2 * r23 + e3 * r33).powi(2)
        ),
    conserved(
        vertical_spin = e1 * (r11 * p1 + r12 * p2 + r13 * p3)
            + e2 * (r21 * p1 + r22 * p2 + r23 * p3)
            + e3 * (r31 * p1 + r32 * p2 + r33 * p3),
        vertical_norm = (e1 * r11 + e2 * r21 + e3 * r31).powi(2)
            + (e1 * r12 + e2 * r22 + e3 * r32).powi(2)
            + (e1 * r13 + e2 * r23 + e3 * r33).powi(2),
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityGradientBody {
    /// Principal moment of inertia about body axis 1.
    pub i1: f64,
    /// Principal moment of inertia about body axis 2.
    pub i2: f64,
    /// Principal moment of inertia about body axis 3.
    pub i3: f64,
    /// Gravitational parameter `G M` of the attracting mass.
    pub mu: f64,
    /// Distance from the attracting mass.
    pub r: f64,
    /// The vertical `e` in space, component 1 (with `e2`, `e3` a unit vector).
    pub e1: f64,
    /// The vertical in space, component 2.
    pub e2: f64,
    /// The vertical in space, component 3.
    pub e3: f64,
}

impl Default for GravityGradientBody {
    /// `I = (1, 2, 3)`, `3 mu / r^3 = 3` (`mu = r = 1`), vertical `e = e3`.
    fn default() -> Self {
        GravityGradientBody {
            i1: 1.0,
            i2: 2.0,
            i3: 3.0,
            mu: 1.0,
            r: 1.0,
            e1: 0.0,
            e2: 0.0,
            e3: 1.0,
        }
    }
}
