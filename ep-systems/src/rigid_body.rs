//! The free rigid body: Euler's equations as the Euler–Poincaré equation on so(3).
//!
//! The configuration is the attitude `R ∈ SO(3)`, the body angular velocity is
//! `Omega^ = R^-1 dR/dt`, and the kinetic energy `l(Omega) = 1/2 Omega · I Omega` is
//! left-invariant, so it reduces to so(3) (seed, section 3.1). With `Pi = dl/dOmega = I Omega` and
//! `ad*_Omega Pi = Pi × Omega` the EP equation is Euler's
//!
//! ```text
//! dPi/dt = Pi × Omega,      Omega_i = Pi_i / I_i.
//! ```
//!
//! Conserved: the energy `1/2 Pi · I^-1 Pi` and the Casimir `|Pi|^2`, declared below and proved
//! at compile time. Steady rotations about the principal axes are relative equilibria; the one
//! about the middle axis is unstable (the "tennis racket" or Dzhanibekov effect).

use ep_core::prelude::*;

/// The free rigid body with principal moments of inertia `(i1, i2, i3)`; state `Pi = (p1, p2, p3)`.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::FreeRigidBody;
///
/// // The Hairer–Lubich–Wanner benchmark body.
/// let body = FreeRigidBody { i1: 2.0, i2: 1.0, i3: 2.0 / 3.0 };
/// let pi0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
/// let traj = Simulation::new(&body, pi0)
///     .method(Method::ImplicitMidpoint)
///     .dt(0.1)
///     .t_end(10.0)
///     .run()?;
/// // The Casimir |Pi|^2 is kept to round-off by the implicit midpoint rule.
/// let casimir = body.conserved(traj.last())[0];
/// assert!((casimir - 1.0).abs() < 1e-13);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
    conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeRigidBody {
    /// Principal moment of inertia about body axis 1.
    pub i1: f64,
    /// Principal moment of inertia about body axis 2.
    pub i2: f64,
    /// Principal moment of inertia about body axis 3.
    pub i3: f64,
}

impl Default for FreeRigidBody {
    /// The Hairer–Lubich–Wanner benchmark body, `I = (2, 1, 2/3)`.
    fn default() -> Self {
        FreeRigidBody { i1: 2.0, i2: 1.0, i3: 2.0 / 3.0 }
    }
}
