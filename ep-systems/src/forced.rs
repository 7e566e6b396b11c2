//! Forced systems (Lagrange–d'Alembert, `force = [..]`): the forces read only the state and the
//! parameters, so each is still a `LiePoisson` system, whose energy changes at the derived power
//! `<f, xi>` (`LiePoisson::power`).
//!
//! - [`DampedSpacecraft`]: a symmetric spacecraft (inertia `(a, a, c)`) with linear damping `k`
//!   and a constant axial torque `tau`. Its steady state is the spin `w3 = tau / k` about the symmetry
//!   axis; the transverse rate turns at `(a - c) w3 / a` and decays at `k / a`
//!   (tests/tests/core/forces_closed_forms.rs checks the closed form).
//! - [`FrictionTop`]: the heavy top with viscous friction `-k Omega` at its pivot: the energy
//!   falls at `k |Omega|^2`, while `|Gamma|^2` stays 1 (declared and proved along the forced
//!   flow); the spin about the vertical, `Pi · Gamma`, is not conserved any more.

use ep_core::prelude::*;

/// A symmetric spacecraft (`I = (a, a, c)`) with damping `k` and an axial torque `tau`; state
/// `Pi = (p1, p2, p3)`.
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::DampedSpacecraft;
///
/// let craft = DampedSpacecraft::default();
/// let x0 = SVector::<f64, 3>::new(0.2, -0.1, 0.0);
/// let traj = Simulation::new(&craft, x0).method(Method::Gauss6).dt(0.05).t_end(400.0).run()?;
/// // Spun up to w3 = tau / k (error e^{-k t / c}), transverse motion damped out (e^{-k t / a}).
/// let w = craft.velocity(traj.last());
/// assert!((w[2] - craft.tau / craft.k).abs() < 1e-6 && w[0].abs() < 1e-6);
/// assert!(craft.has_force());
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (a * (w1 * w1 + w2 * w2) + c * w3 * w3),
    force = [-k * w1, -k * w2, tau - k * w3],
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedSpacecraft {
    /// Transverse moment of inertia.
    pub a: f64,
    /// Axial moment of inertia.
    pub c: f64,
    /// Linear damping coefficient (torque `-k Omega`).
    pub k: f64,
    /// Constant torque about the symmetry axis.
    pub tau: f64,
}

impl Default for DampedSpacecraft {
    /// `a = 2`, `c = 1`, `k = 0.1`, `tau = 0.05`: spins up to `w3 = 0.5`.
    fn default() -> Self {
        DampedSpacecraft {
            a: 2.0,
            c: 1.0,
            k: 0.1,
            tau: 0.05,
        }
    }
}

/// The heavy top of [`HeavyTop`](crate::HeavyTop) with viscous friction `-k Omega` at the
/// pivot; state `(Pi, Gamma)`.
#[euler_poincare(
    algebra = so3,
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    advected(gamma = [g1, g2, g3], rep = vector),
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
    force = [-k * w1, -k * w2, -k * w3],
    conserved(gravity_norm = g1 * g1 + g2 * g2 + g3 * g3),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionTop {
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
    /// Friction coefficient at the pivot (torque `-k Omega`).
    pub k: f64,
}

impl Default for FrictionTop {
    /// The heavy top of `reference.json` with `k = 0.05`.
    fn default() -> Self {
        FrictionTop {
            i1: 1.0,
            i2: 1.5,
            i3: 2.5,
            m: 1.0,
            g: 1.0,
            chi1: 0.1,
            chi2: 0.2,
            chi3: 0.9,
            k: 0.05,
        }
    }
}
