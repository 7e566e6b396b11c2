//! The relativistic spinning particle of the seed paper in an external field: the charged
//! particle of the seed in spacetime variables
//! ([`ChargedSpinningParticle`](charged::ChargedSpinningParticle), hand-derived), the
//! Thomas–BMT reference it must reproduce ([`Bmt`](bmt::Bmt)), the seed's alternative coupling
//! ([`alternative`]), the fields ([`fields`]), the models `#[euler_poincare]` generates on the
//! Poincaré group ([`spinning`]: the free particle and the fully reduced particle in a
//! homogeneous field; [`seed_particle`]: the seed's Lagrangian with the group in the state), the
//! g-2 measurement ([`g2`]) and spin tracking in a storage ring ([`ring`]).
//!
//! # Conventions
//!
//! - Natural units `c = 1`; metric `eta = diag(-1, 1, 1, 1)` on `(t, x, y, z)`; `a.b =
//!   eta_{mu nu} a^mu b^nu`; `a ^ b = a b^T - b a^T` for contravariant components.
//! - The field is the mixed tensor `F^mu_nu`: `F^0_i = F^i_0 = E_i`, `F^i_j = eps_ijk B_k`, i.e.
//!   `F_{mu nu} = d_mu A_nu - d_nu A_mu` with `A^mu = (phi, A)`. Then `e F^mu_nu u^nu` is the
//!   Lorentz force `e gamma (E + v x B)`: a positive charge in `B` along `+z` circles clockwise
//!   seen from `+z` (`v = x` gives `v x B = -y`), as it must.
//! - Spin tensor `S^{mu nu} = Lambda^mu_a Lambda^nu_b sigma^{ab}` with `sigma^{12} = +lambda`,
//!   so in the rest frame `S^{ij} = eps_ijk s_k` and `s = lambda e_3` for the reference
//!   orientation. The spin 4-vector is `W^mu = 1/2 eps^{mu nu a b} u_nu S_{ab}` with
//!   `eps^{0123} = +1`, `W = (0, s)` in the rest frame ([`tensor::spin_vector`]).
//! - `p^mu = M Lambda^mu_0`, `M = m - alpha Phi`, `Phi = S_{mu nu} F^{mu nu}`,
//!   `alpha = e g / (4 m)`. In the rest frame `Phi = 2 s.B`, so `M - m = -(g e / 2m) s.B =
//!   -mu.B`: the magnetic energy of the moment `mu = (g e / 2m) s`.
//!
//! # The equations
//!
//! Varying the seed's Lagrangian `L = M(Phi) u.zdot + e A.zdot + L_s` gives, with `zdot` closed
//! in the gauge `u.zdot = -1` by demanding `d(S p)/dtau = 0`,
//!
//! ```text
//! S-dot = p ^ zdot - 2 alpha (u.zdot) (F S + S F^T),               (torque)
//! p-dot_sigma = e F_{sigma nu} zdot^nu - alpha (u.zdot) d_sigma Phi.    (force)
//! ```
//!
//! The seed's boxed torque equation has the opposite sign of the `alpha` term, and its boxed
//! force equation lacks the factor `e`:
//! [`Equations::Corrected`](charged::Equations::Corrected) integrates the derived equations,
//! [`Equations::SeedTypeset`](charged::Equations::SeedTypeset) the typeset ones (kept only for
//! the tests that show it fails). The derivation, the three independent confirmations of the
//! sign, the closure of the velocity and the alternative coupling are in docs/derivations.md,
//! "The relativistic spinning particle".
//!
//! State layout (14): `z^mu`, `p^mu`, and `S / lambda` in so(3,1) order `(23, 31, 12, 01, 02,
//! 03)`, so the rest-frame spin direction reads `(s^23, s^31, s^12)` and every component is of
//! order one even for a physical `lambda ~ hbar/2` (about `4e-15` in natural units for the muon
//! in 1.45 T). The Jacobian is exact: the right-hand side is written once over [`real::Real`]
//! and evaluated on dual numbers, the field's second derivatives entering through
//! [`ExternalField::second_gradient`](fields::ExternalField::second_gradient).
//!
//! The step size must resolve the fast modes `+-gamma sqrt(g/2) e B / m` of the frozen
//! Jacobian (bounded along the flow, but a step that misses them loses accuracy and Newton
//! convergence): [`g2::fastest_rate`] includes them, and 32 steps per turn of the fastest rate
//! give `omega_a` to `1e-9` or better with Gauss6.
//!
//! # Units of the g-2 measurement
//!
//! The integrator runs with `c = m = 1`, `e = sign(Q)`, `|B| = 1`, time in units of
//! `1/omega_0 = m / (|Q| e B)`; [`g2`] converts to SI with the constants of [`constants`].

pub mod alternative;
pub mod bmt;
pub mod charged;
pub mod constants;
pub mod fields;
pub mod g2;
pub mod observe;
pub mod real;
pub mod ring;
pub mod seed_particle;
pub mod spinning;
pub mod tensor;
