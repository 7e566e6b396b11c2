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
//!
//! How well Gauss6 keeps the Casimirs and the energy, and what the reconstructed motion keeps:
//! docs/measurements.md, "Kirchhoff's body".

use ep_core::prelude::*;

/// A rigid body in ideal fluid with inertia `(i1, i2, i3)` and masses `(m1, m2, m3)` (body plus
/// added mass along each axis); state `(pi1, pi2, pi3, p1, p2, p3) = (Pi, P)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = (1/2)·i1·w1² + (1/2)·i2·w2² + (1/2)·i3·w3² + (1/2)·m1·v1² + (1/2)·m2·v2² + (1/2)·m3·v3²
/// pi1 = ∂l/∂w1 = i1·w1
/// pi2 = ∂l/∂w2 = i2·w2
/// pi3 = ∂l/∂w3 = i3·w3
/// p1 = ∂l/∂v1 = m1·v1
/// p2 = ∂l/∂v2 = m2·v2
/// p3 = ∂l/∂v3 = m3·v3
/// w1 = i1⁻¹·pi1
/// w2 = i2⁻¹·pi2
/// w3 = i3⁻¹·pi3
/// v1 = m1⁻¹·p1
/// v2 = m2⁻¹·p2
/// v3 = m3⁻¹·p3
/// dpi1/dt = p2·v3 − p3·v2 + pi2·w3 − pi3·w2
/// dpi2/dt = −p1·v3 + p3·v1 − pi1·w3 + pi3·w1
/// dpi3/dt = p1·v2 − p2·v1 + pi1·w2 − pi2·w1
/// dp1/dt = p2·w3 − p3·w2
/// dp2/dt = −p1·w3 + p3·w1
/// dp3/dt = p1·w2 − p2·w1
/// ```
///
/// That is, `dPi/dt = Pi × Omega + P × v` and `dP/dt = P × Omega`: the translational coadjoint
/// term `P × v` of se(3) is the fluid's "Munk moment" that turns a body broadside to its motion.
///
/// # Example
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
        Kirchhoff {
            i1: 1.0,
            i2: 2.0,
            i3: 3.0,
            m1: 1.0,
            m2: 1.5,
            m3: 2.5,
        }
    }
}
