//! The heavy top written through its attitude R: the Lagrangian `L(R, Omega) = 1/2 Omega · I
//! Omega - m g chi · (R^T e3)` depends on the group element, and `#[euler_poincare]` derives the
//! seed's general equation `dPi/dt = Pi × Omega + T_e^*L_R(dL/dR)`, `dR/dt = R hat(Omega)`
//! directly, without the semidirect-product reduction of [`super::HeavyTop`].
//!
//! With `R` body-to-space, `R^T e3` is R's third row `(r31, r32, r33)`; the torque term is
//! `sum_ab (dL/dR_ab) (R hat(e_i))_ab = m g (Gamma × chi)_i` with `Gamma = R^T e3`, and the third
//! row moves as `dGamma/dt = Gamma × Omega`: the two systems agree pointwise and along
//! trajectories (`tests/tests/systems/group_heavy_top.rs`). The other six entries of R carry the
//! attitude about the vertical that the reduced top forgets.
//!
//! Conserved identically (no use of `R^T R = 1`): the energy, `Pi · Gamma` (the vertical spin)
//! and `|Gamma|^2` (a diagonal entry of `R R^T`, which `dR/dt = R hat(Omega)` keeps for every
//! R, on the group or not).

use ep_core::prelude::*;

/// The heavy top of [`super::HeavyTop`] (same parameters) with the attitude R in the state:
/// `(p1, p2, p3, r11, .., r33)`, R row by row, body-to-space.
///
/// # Example
///
/// ```
/// use ep_core::prelude::*;
/// use ep_systems::HeavyTopInSpace;
///
/// let top = HeavyTopInSpace::default();
/// // Pi = (0.4, -0.3, 2), R = identity.
/// let mut x0 = SVector::<f64, 12>::zeros();
/// x0[0] = 0.4;
/// x0[1] = -0.3;
/// x0[2] = 2.0;
/// for k in [3, 7, 11] {
///     x0[k] = 1.0;
/// }
/// let traj = Simulation::new(&top, x0).method(Method::Gauss6).dt(0.05).t_end(5.0).run()?;
/// let (c0, c1) = (top.conserved(&x0), top.conserved(traj.last()));
/// assert!((c1[0] - c0[0]).abs() < 1e-12);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = so3,
    group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
    velocity = [w1, w2, w3],
    momentum = [p1, p2, p3],
    lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        - m * g * (chi1 * r31 + chi2 * r32 + chi3 * r33),
    conserved(
        vertical_spin = p1 * r31 + p2 * r32 + p3 * r33,
        vertical_norm = r31 * r31 + r32 * r32 + r33 * r33,
    ),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavyTopInSpace {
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

impl Default for HeavyTopInSpace {
    /// The parameters of [`super::HeavyTop::default`].
    fn default() -> Self {
        let top = super::heavy::HeavyTop::default();
        HeavyTopInSpace {
            i1: top.i1,
            i2: top.i2,
            i3: top.i3,
            m: top.m,
            g: top.g,
            chi1: top.chi1,
            chi2: top.chi2,
            chi3: top.chi3,
        }
    }
}
