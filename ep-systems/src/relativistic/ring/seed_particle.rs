//! The seed's charged spinning particle in the storage-ring field, derived by `#[euler_poincare]`
//! like the field families of [`seed_particle`](crate::relativistic::seed_particle) (same Lagrangian, same
//! group state, gauge and maps to the hand model's `(z, p, S / lambda)`), with the field of
//! [`RingField`] written as expressions in the event `z` through the struct's parameters: with
//! `r = sqrt(x^2 + z^2)` and `rho = r - R0`,
//!
//! ```text
//! phi = (kappa / 2) (y^2 - rho^2),   E = kappa (rho x / r, -y, rho z / r),   B = (0, B0, 0),
//! A^0 = phi,   A = B x r / 2 = (B0 z, 0, -B0 x) / 2.
//! ```
//!
//! The electric dipole moment enters like the magnetic one: with `Phi~ = S'.G'`, `G` the dual
//! field tensor `(E, B) -> (-B, E)`, the mass is `M = m - (e g / 4m) Phi - (e eta / 4m) Phi~`,
//! so the macro derives its torque (`d x E` in the rest frame) and its force from the same
//! Lagrangian.
//!
//! The macro differentiates `phi` itself (the field enters the Lagrangian through `A^0 = phi`
//! and through `Phi = S'.F'`), so its force, torque and exact Jacobian are derived from the
//! potential alone, independently of [`RingField`]'s written-out gradients that the hand model
//! uses (test `tests/tests/relativistic/ring_seed_derived.rs`).

use ep_core::prelude::*;

use super::field::RingField;

/// The seed particle in the storage-ring field: uniform `B0` along `+y` and the continuous
/// electrostatic quadrupole `phi = (kappa / 2) (y^2 - rho^2)` about the circle `r = R0` in the
/// `x-z` plane (the pinned ring model, [`RingField`]).
///
/// ```
/// use ep_core::nalgebra::{Matrix4, Vector4};
/// use ep_systems::relativistic::ring::RingField;
/// use ep_systems::relativistic::seed_particle::{group_state, SeedFlow};
/// use ep_systems::relativistic::ring::SeedParticleRing;
///
/// let field = RingField::new(1.0, 29.3, 0.108, 0.9994, 1.0)?;
/// let particle = SeedParticleRing::in_field(1.0, 1.0, 2.0023, 1e-3, &field);
/// let flow = SeedFlow::new(&particle)?;
/// // At rest on the ring's circle (where E = 0) with the spin along B: no force, xi = P0.
/// let x0 = group_state(&Matrix4::identity(), &Vector4::new(0.0, 29.3, 0.0, 0.0));
/// let xi = flow.velocity(&x0)?;
/// assert!((xi[6] - 1.0).abs() < 1e-15);
/// # Ok::<(), ep_core::Error>(())
/// ```
#[euler_poincare(
    algebra = poincare,
    group = [
        l00, l01, l02, l03, z0,
        l10, l11, l12, l13, z1,
        l20, l21, l22, l23, z2,
        l30, l31, l32, l33, z3,
    ],
    velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
    momentum = [sj1, sj2, sj3, sk1, sk2, sk3, q0, q1, q2, q3],
    define(
        // The lab velocity zdot = Lambda v.
        zd0 = l00 * v0 + l01 * v1 + l02 * v2 + l03 * v3,
        zd1 = l10 * v0 + l11 * v1 + l12 * v2 + l13 * v3,
        zd3 = l30 * v0 + l31 * v1 + l32 * v2 + l33 * v3,
        // The ring: r = sqrt(x^2 + z^2), rho = r - R0, phi = (kappa / 2) (y^2 - rho^2).
        r = (z1 * z1 + z3 * z3).sqrt(),
        rho = r - r0,
        phi = kappa / 2 * (z2 * z2 - rho * rho),
        // E = -grad phi, B = (0, B0, 0); A^0 = phi, A = B x r / 2.
        fe1 = kappa * rho * z1 / r, fe2 = -kappa * z2, fe3 = kappa * rho * z3 / r, fb2 = b0,
        a1 = b0 * z3 / 2,
        a3 = -b0 * z1 / 2,
        // (Lambda^-1 F Lambda)^1_2 (Phi = 2 lambda f12): E.(Lambda^0_2 u1 - Lambda^0_1 u2) + B.(u1 x u2),
        // u_k the spatial part of Lambda's column k (Lambda^-1 = eta Lambda^T eta on the group).
        f12 = fe1 * (l02 * l11 - l01 * l12) + fe2 * (l02 * l21 - l01 * l22) + fe3 * (l02 * l31 - l01 * l32)
            + fb2 * (l31 * l12 - l11 * l32),
        // The same component of the dual tensor (E, B) -> (-B, E), which the electric dipole
        // moment couples to: Phi~ = 2 lambda f12d.
        f12d = -fb2 * (l02 * l21 - l01 * l22)
            + fe1 * (l21 * l32 - l31 * l22) + fe2 * (l31 * l12 - l11 * l32) + fe3 * (l11 * l22 - l21 * l12),
    ),
    lagrangian = -(m - e * g_factor / (4 * m) * 2 * lambda * f12 - e * eta / (4 * m) * 2 * lambda * f12d) * v0
        + lambda * wj3
        + e * (-phi * zd0 + a1 * zd1 + a3 * zd3),
    gauge(v0 = 1, wj3 = 0),
)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedParticleRing {
    /// Rest mass.
    pub m: f64,
    /// Spin magnitude: `S^{12} = +lambda` in the rest frame.
    pub lambda: f64,
    /// Charge.
    pub e: f64,
    /// Gyromagnetic factor g (`alpha = e g / (4 m)`).
    pub g_factor: f64,
    /// The vertical field `B0`.
    pub b0: f64,
    /// The quadrupole strength `kappa` (signed with the charge, [`RingField::kappa`]).
    pub kappa: f64,
    /// The nominal radius `R0`.
    pub r0: f64,
    /// The electric dipole moment `d = eta e hbar / (4 m c)` in units of the magnetic
    /// moment's `g`: the mass gains `-(e eta / 4m) Phi~` beside `-(e g / 4m) Phi`.
    pub eta: f64,
}

impl SeedParticleRing {
    /// The particle of mass `m`, charge `e`, gyromagnetic factor `g_factor` and spin `lambda`
    /// in `field` (the parameters the hand model
    /// [`ChargedSpinningParticle::new`](crate::relativistic::charged::ChargedSpinningParticle::new)
    /// takes, in its order).
    pub fn in_field(m: f64, e: f64, g_factor: f64, lambda: f64, field: &RingField) -> Self {
        SeedParticleRing {
            m,
            lambda,
            e,
            g_factor,
            b0: field.b0(),
            kappa: field.kappa(),
            r0: field.radius(),
            eta: 0.0,
        }
    }

    /// The particle with an electric dipole moment `eta` (see the field's docs).
    pub fn with_edm(self, eta: f64) -> Self {
        SeedParticleRing { eta, ..self }
    }
}
