//! The Kovalevskaya top: `I1 = I2 = 2 I3` with the centre of mass in the equatorial plane.
//!
//! Kovalevskaya (1889) found its fourth integral, quartic in the angular velocity,
//!
//! ```text
//! K = (Omega1^2 - Omega2^2 - c Gamma1)^2 + (2 Omega1 Omega2 - c Gamma2)^2,   c = m g l / I3,
//! ```
//!
//! (S. Kowalevski, *Sur le problème de la rotation d'un corps solide autour d'un point fixe*,
//! Acta Math. 12 (1889) 177–232; in this form, with `xi = (Omega1 + i Omega2)^2 - c (Gamma1 + i
//! Gamma2)` and `K = |xi|^2`, see M. Audin, *Spinning Tops*, Cambridge 1996, ch. IV). With ep's
//! conventions (`dPi/dt = Pi × Omega + m g Gamma × chi`, `chi = (l, 0, 0)`) one checks
//! `d xi/dt = -i Omega3 xi`, so `|xi|^2` is constant; the macro proves it at compile time.
//! Units: `I3 = 1`, so `I = (2, 2, 1)`.
//!
//! `K` is quartic, so no Runge–Kutta method keeps it exactly; `Gauss6` keeps it to its accuracy
//! (docs/measurements.md, "The Kovalevskaya top").

use ep_core::prelude::*;

/// The Kovalevskaya top, `I = (2, 2, 1)`, centre of mass at distance `l` on body axis 1.
///
/// # Derived equations
///
/// What `#[euler_poincare]` derives from the declaration below (`info().equations_unicode`;
/// `equations_latex()` returns the same in LaTeX): the Lagrangian, the Legendre map and its
/// inverse, and the Lie–Poisson equations `dx/dt = (ad*_xi mu + dl/da ◇ a, -xi.a)`.
/// `tests/tests/systems/equations.rs` compares this block with the generated text.
///
/// ```text
/// l = −g·g1·l·m + w1² + w2² + (1/2)·w3²
/// p1 = ∂l/∂w1 = 2·w1
/// p2 = ∂l/∂w2 = 2·w2
/// p3 = ∂l/∂w3 = w3
/// w1 = (1/2)·p1
/// w2 = (1/2)·p2
/// w3 = p3
/// dp1/dt = p2·w3 − p3·w2
/// dp2/dt = g·g3·l·m − p1·w3 + p3·w1
/// dp3/dt = −g·g2·l·m + p1·w2 − p2·w1
/// dg1/dt = g2·w3 − g3·w2
/// dg2/dt = −g1·w3 + g3·w1
/// dg3/dt = g1·w2 − g2·w1
/// ```
///
/// With `chi = (l, 0, 0)` the torque is `m g l (0, Gamma3, -Gamma2)`, and with `I = (2, 2, 1)` the
/// gyroscopic terms are `(I2 - I3) Omega2 Omega3 = Omega2 Omega3` and
/// `(I3 - I1) Omega3 Omega1 = -Omega3 Omega1`, so for `Omega = Omega1 + i Omega2`:
/// `2 dOmega/dt = -i Omega3 Omega + i c Gamma3` (`c = m g l`). With
/// `d(Gamma1 + i Gamma2)/dt = -i Omega3 (Gamma1 + i Gamma2) + i Omega Gamma3` this gives
/// `d xi/dt = -i Omega3 xi` for `xi = Omega^2 - c (Gamma1 + i Gamma2)`, hence `|xi|^2` is conserved.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::KovalevskayaTop;
///
/// let top = KovalevskayaTop { m: 1.0, g: 1.0, l: 1.0 };
/// let x0 = SVector::<f64, 6>::from([0.5, 1.0, 1.5, 0.6, 0.0, 0.8]);
/// let traj = Simulation::new(&top, x0).method(Method::Gauss6).dt(0.01).t_end(10.0).run()?;
/// let k = |x| top.conserved(x)[2];
/// assert!((k(traj.last()) - k(&x0)).abs() < 1e-10);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (2 * w1 * w1 + 2 * w2 * w2 + w3 * w3) - m * g * l * g1,
    conserved(
        gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
        spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
        kovalevskaya = (p1 * p1 / 4 - p2 * p2 / 4 - m * g * l * g1).powi(2)
            + (p1 * p2 / 2 - m * g * l * g2).powi(2),
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KovalevskayaTop {
    /// Mass.
    pub m: f64,
    /// Gravitational acceleration.
    pub g: f64,
    /// Distance of the centre of mass from the fixed point, along body axis 1 (units with I3 = 1).
    pub l: f64,
}

impl Default for KovalevskayaTop {
    fn default() -> Self {
        KovalevskayaTop {
            m: 1.0,
            g: 1.0,
            l: 1.0,
        }
    }
}
