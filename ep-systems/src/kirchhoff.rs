//! Kirchhoff's equations: a rigid body moving in an ideal incompressible fluid at rest at
//! infinity, as the Euler–Poincaré equation on se(3).
//!
//! The fluid's effect is an added mass and added inertia; for a body with three planes of
//! symmetry the total kinetic energy is diagonal, `l(Omega, v) = 1/2 Σ I_k Omega_k^2 +
//! 1/2 Σ m_k v_k^2`. With `[R_i, T_j] = eps_ijk T_k` the EP equations are Kirchhoff's (Lamb,
//! *Hydrodynamics*, §126):
//!
//! ```text
//! dPi/dt = Pi × Omega + P × v,      dP/dt = P × Omega,
//! ```
//!
//! with the Casimirs `|P|^2` and `Pi · P` of se(3)*.

use ep_core::prelude::*;

/// A rigid body in ideal fluid with inertia `(i1, i2, i3)` and masses `(m1, m2, m3)` (body plus
/// added mass along each axis); state `(pi1, pi2, pi3, p1, p2, p3) = (Pi, P)`.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::Kirchhoff;
///
/// let body = Kirchhoff { i1: 1.0, i2: 2.0, i3: 3.0, m1: 1.0, m2: 1.5, m3: 2.5 };
/// let x0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
/// let traj = Simulation::new(&body, x0).method(Method::Gauss4).dt(0.01).t_end(5.0).run()?;
/// let (c0, c1) = (body.conserved(&x0), body.conserved(traj.last()));
/// assert!((c0[0] - c1[0]).abs() < 1e-12 && (c0[1] - c1[1]).abs() < 1e-12);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = se3,
    velocity = [w1, w2, w3, v1, v2, v3],
    momentum = [pi1, pi2, pi3, p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        + 0.5 * (m1 * v1 * v1 + m2 * v2 * v2 + m3 * v3 * v3),
    conserved(
        impulse_norm = p1 * p1 + p2 * p2 + p3 * p3,
        impulse_dot_momentum = pi1 * p1 + pi2 * p2 + pi3 * p3,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kirchhoff {
    /// Moment of inertia (body plus added) about axis 1.
    pub i1: f64,
    /// Moment of inertia about axis 2.
    pub i2: f64,
    /// Moment of inertia about axis 3.
    pub i3: f64,
    /// Mass (body plus added) along axis 1.
    pub m1: f64,
    /// Mass along axis 2.
    pub m2: f64,
    /// Mass along axis 3.
    pub m3: f64,
}

impl Default for Kirchhoff {
    fn default() -> Self {
        Kirchhoff { i1: 1.0, i2: 2.0, i3: 3.0, m1: 1.0, m2: 1.5, m3: 2.5 }
    }
}
