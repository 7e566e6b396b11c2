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
//! # Measured
//!
//! - Against the closed form in Jacobi elliptic functions (Landau & Lifshitz §37, test
//!   `systems_free_body`): `Gauss6` at h = 0.1 over t in [0, 20] for five bodies in both regimes
//!   `M^2 ≷ 2 E I2`, worst state error 2.2e-15..8.4e-11 (observed order 6.00 from h = 0.2, so
//!   this is the method's error, not round-off); against the 30-digit mpmath samples of
//!   `reference.json`, 6.4e-14 (t = 1) .. 2.6e-12 (t = 20). The period `4 K(k) / lambda`,
//!   measured on the h = 0.1 trajectory as the return time of `Pi_2`, to 3.9e-14..8.9e-11
//!   (reference.json's 10.754208224565629 to 4.5e-12).
//! - Stability (`systems_stability`): the middle axis's growth rate to 2.8e-15 relative; real
//!   parts at the other axes exactly 0.
//! - Reconstruction (`systems_reconstruction`, `ep_core::reconstruction`): on the HLW benchmark
//!   over t in [0, 100], the spatial angular momentum `R Pi` is constant to 4.4e-15 with
//!   implicit midpoint + Cayley midpoint at h = 0.1 (1.1e-3 with the exponential midpoint; 1.9e-12
//!   with Gauss6 + Magnus4 at h = 0.005); over 10^5 steps `|R^T R - I| <= 1.1e-13`.
//!
//! # Long-time behaviour: implicit midpoint against RK4
//!
//! The Hairer–Lubich–Wanner benchmark (*Geometric Numerical Integration*, IV.1 and VII.5):
//! `I = (2, 1, 2/3)` ([`FreeRigidBody::default`]), `Pi0 = (cos 1.1, 0, sin 1.1)`, 10^6 steps of
//! h = 0.1 (t in [0, 10^5]), from `cargo run --release -p ep-systems --example long_time`. The
//! drift is the least-squares slope of the deviation against time, over the whole run and over
//! each half:
//!
//! ```text
//! method             quantity    max |dev|   drift / time       1st half       2nd half
//! implicit-midpoint  energy      6.994e-15     -6.464e-20     -6.271e-20     -5.571e-20
//! implicit-midpoint  casimir     1.155e-14     -1.223e-19     -8.656e-20     -1.158e-19
//! rk4                energy       8.958e-5     -8.954e-10     -8.956e-10     -8.952e-10
//! rk4                casimir      2.041e-4      -2.041e-9      -2.041e-9      -2.040e-9
//! ```
//!
//! Both quantities are quadratic, so the implicit midpoint rule (like every Gauss–Legendre
//! method) keeps them up to round-off: after 10^6 steps the deviation is 1e-14, and the fitted
//! drift (6e-15 over the whole run) is round-off too. RK4 loses energy and `|Pi|^2` at a constant
//! rate, `-9.0e-10` and `-2.0e-9` per unit time, the same in both halves: a linear drift, which
//! after 10^6 steps is ten orders of magnitude above the midpoint rule's deviation. The test
//! `systems_long_time` runs 10^5 steps of the same and asserts both behaviours.

use ep_core::prelude::*;

/// The free rigid body with principal moments of inertia `(i1, i2, i3)`; state `Pi = (p1, p2, p3)`.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems_equations.rs` compares this block with the generated text.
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
