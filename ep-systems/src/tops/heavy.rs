//! The heavy top: a rigid body with a fixed point in uniform gravity, as the Euler–Poincaré
//! equation on the semidirect product `SO(3) ⋉ R^3` with the direction of gravity advected.
//!
//! Gravity breaks the rotational symmetry of the free body; extending the configuration by the
//! vertical `v` (seed, section 3.2) restores it, and in body coordinates `Gamma = R^-1 e3` the
//! reduced Lagrangian is `l(Omega, Gamma) = 1/2 Omega · I Omega - m g chi · Gamma`, with `chi` the
//! body-frame vector from the fixed point to the centre of mass. The EP equations with the
//! diamond term are
//!
//! ```text
//! dPi/dt    = Pi × Omega + m g Gamma × chi,
//! dGamma/dt = Gamma × Omega.
//! ```
//!
//! Conserved: the energy, the Casimirs `|Gamma|^2` and `Pi · Gamma` (the vertical component of
//! the spatial angular momentum).
//!
//! # Reconstruction
//!
//! The attitude follows from `dR/dt = R hat(Omega)` along the reduced run
//! ([`Reconstruction::attitude`](ep_core::reconstruction::Reconstruction::attitude), which takes
//! `Omega` from the generated velocity), and must reproduce the advected quantity:
//! `R(t)^T e3 = Gamma(t)`. Implicit midpoint with the Cayley-midpoint reconstruction keeps that
//! to round-off at any step (docs/measurements.md, "The heavy top").

use ep_core::prelude::*;

/// The heavy top with principal inertia `(i1, i2, i3)`, mass `m`, gravity `g` and centre of mass
/// `(chi1, chi2, chi3)` in the body frame; state `(p1, p2, p3, g1, g2, g3) = (Pi, Gamma)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = −g·m·(chi1·g1 + chi2·g2 + chi3·g3) + (1/2)·i1·w1² + (1/2)·i2·w2² + (1/2)·i3·w3²
/// p1 = ∂l/∂w1 = i1·w1
/// p2 = ∂l/∂w2 = i2·w2
/// p3 = ∂l/∂w3 = i3·w3
/// w1 = i1⁻¹·p1
/// w2 = i2⁻¹·p2
/// w3 = i3⁻¹·p3
/// dp1/dt = −chi2·g·g3·m + chi3·g·g2·m + p2·w3 − p3·w2
/// dp2/dt = chi1·g·g3·m − chi3·g·g1·m − p1·w3 + p3·w1
/// dp3/dt = −chi1·g·g2·m + chi2·g·g1·m + p1·w2 − p2·w1
/// dg1/dt = g2·w3 − g3·w2
/// dg2/dt = −g1·w3 + g3·w1
/// dg3/dt = g1·w2 − g2·w1
/// ```
///
/// The first three are `dPi/dt = Pi × Omega + m g Gamma × chi` (the diamond term
/// `dl/dGamma ◇ Gamma` is the gravity torque), the last three `dGamma/dt = Gamma × Omega`: docs/ARCHITECTURE.md's
/// check of the conventions.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::HeavyTop;
///
/// let top = HeavyTop::default();
/// let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
/// let traj = Simulation::new(&top, x0)
///     .method(Method::Gauss6)
///     .dt(0.05)
///     .t_end(10.0)
///     .run()?;
/// let c0 = top.conserved(&x0);
/// let c1 = top.conserved(traj.last());
/// assert!((c1[0] - c0[0]).abs() < 1e-12 && (c1[1] - c0[1]).abs() < 1e-12);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavyTop {
    /// Principal moment of inertia about body axis 1.
    pub i1: f64,
    /// Principal moment of inertia about body axis 2.
    pub i2: f64,
    /// Principal moment of inertia about body axis 3.
    pub i3: f64,
    /// Mass.
    pub m: f64,
    /// Gravitational acceleration.
    pub g: f64,
    /// Centre of mass, body axis 1.
    pub chi1: f64,
    /// Centre of mass, body axis 2.
    pub chi2: f64,
    /// Centre of mass, body axis 3.
    pub chi3: f64,
}

impl Default for HeavyTop {
    /// The top of `reference.json`: `I = (1, 1.5, 2.5)`, `chi = (0.1, 0.2, 0.9)`, `m g = 1`.
    fn default() -> Self {
        HeavyTop {
            i1: 1.0,
            i2: 1.5,
            i3: 2.5,
            m: 1.0,
            g: 1.0,
            chi1: 0.1,
            chi2: 0.2,
            chi3: 0.9,
        }
    }
}
