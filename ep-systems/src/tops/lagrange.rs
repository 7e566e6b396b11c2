//! The Lagrange top: a symmetric heavy top (`I1 = I2`) with its centre of mass on the symmetry
//! axis, at distance `l` from the fixed point.
//!
//! Besides the energy and the two Casimirs it has the spin about the symmetry axis,
//! `Pi_3 = I3 Omega_3`, conserved (declared below and proved at compile time), which makes it
//! integrable. The upright "sleeping" top spinning at rate `omega` is a relative equilibrium that
//! is stable exactly when `I3^2 omega^2 > 4 I1 m g l` (Kibble & Berkshire, *Classical Mechanics*,
//! eq. 12.26), i.e. above the critical spin `omega_c = 2 sqrt(I1 m g l) / I3`.
//!
//! `ep_core::stability::loss_of_stability` finds `omega_c` from the generated Jacobian, and
//! `loss_of_stability_in_parameter` the critical `l` or `I3` at fixed spin (accuracy:
//! docs/measurements.md, "The Lagrange top").

use ep_core::prelude::*;

/// The Lagrange top: equatorial inertia `i1` (for both axes 1 and 2), axial inertia `i3`, mass
/// `m`, gravity `g`, centre of mass at distance `l` on the symmetry axis; state `(Pi, Gamma)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = −g·g3·l·m + (1/2)·i1·w1² + (1/2)·i1·w2² + (1/2)·i3·w3²
/// p1 = ∂l/∂w1 = i1·w1
/// p2 = ∂l/∂w2 = i1·w2
/// p3 = ∂l/∂w3 = i3·w3
/// w1 = i1⁻¹·p1
/// w2 = i1⁻¹·p2
/// w3 = i3⁻¹·p3
/// dp1/dt = g·g2·l·m + p2·w3 − p3·w2
/// dp2/dt = −g·g1·l·m − p1·w3 + p3·w1
/// dp3/dt = p1·w2 − p2·w1
/// dg1/dt = g2·w3 − g3·w2
/// dg2/dt = −g1·w3 + g3·w1
/// dg3/dt = g1·w2 − g2·w1
/// ```
///
/// With `chi = (0, 0, l)` the torque `m g l Gamma × e3 = m g l (Gamma2, -Gamma1, 0)` has no
/// axial component, and with `I1 = I2` the gyroscopic term of `dp3/dt` vanishes too
/// (`p1 w2 - p2 w1 = 0`), which is why `p3` is conserved.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::LagrangeTop;
///
/// let top = LagrangeTop { i1: 1.0, i3: 0.5, m: 1.0, g: 1.0, l: 1.0 };
/// let tilt = 0.3f64;
/// let x0 = SVector::<f64, 6>::from([0.1, 0.0, 3.0, tilt.sin(), 0.0, tilt.cos()]);
/// let traj = Simulation::new(&top, x0).method(Method::Gauss6).dt(0.01).t_end(10.0).run()?;
/// // The axial spin p3 is conserved.
/// assert!((traj.last()[2] - 3.0).abs() < 1e-12);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i1 * w2 * w2 + i3 * w3 * w3) - m * g * l * g3,
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
        axial_spin = p3,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagrangeTop {
    /// Equatorial moment of inertia (axes 1 and 2).
    pub i1: f64,
    /// Axial moment of inertia.
    pub i3: f64,
    /// Mass.
    pub m: f64,
    /// Gravitational acceleration.
    pub g: f64,
    /// Distance of the centre of mass from the fixed point, along the symmetry axis.
    pub l: f64,
}

impl Default for LagrangeTop {
    /// The sleeping top of `reference.json`: `I1 = 1`, `I3 = 0.5`, `m g l = 1` (critical spin 4).
    fn default() -> Self {
        LagrangeTop {
            i1: 1.0,
            i3: 0.5,
            m: 1.0,
            g: 1.0,
            l: 1.0,
        }
    }
}
