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
//! about the middle axis is unstable (the "tennis racket" or Dzhanibekov effect): for
//! `I1 < I2 < I3` and `Pi = (0, I2 Omega2, 0)` the linearization has eigenvalues `0` and
//! `±Omega2 sqrt((I2 - I1)(I3 - I2) / (I1 I3))`, while the other two axes give `0, ±i mu`.
//!
//! Its accuracy against the closed form in Jacobi elliptic functions, and its long-time
//! behaviour under implicit midpoint and RK4 (`cargo run --release -p ep-systems --example
//! long_time`): docs/measurements.md, "The free rigid body".

use ep_core::prelude::*;

/// The free rigid body with principal moments of inertia `(i1, i2, i3)`; state `Pi = (p1, p2, p3)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = (1/2)·i1·w1² + (1/2)·i2·w2² + (1/2)·i3·w3²
/// p1 = ∂l/∂w1 = i1·w1
/// p2 = ∂l/∂w2 = i2·w2
/// p3 = ∂l/∂w3 = i3·w3
/// w1 = i1⁻¹·p1
/// w2 = i2⁻¹·p2
/// w3 = i3⁻¹·p3
/// dp1/dt = p2·w3 − p3·w2
/// dp2/dt = −p1·w3 + p3·w1
/// dp3/dt = p1·w2 − p2·w1
/// ```
///
/// These are Euler's equations `dPi/dt = Pi × Omega` with `Omega_i = Pi_i / I_i`: the
/// coadjoint term `ad*_Omega Pi` of so(3) is the cross product.
///
/// # Example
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
        FreeRigidBody {
            i1: 2.0,
            i2: 1.0,
            i3: 2.0 / 3.0,
        }
    }
}
