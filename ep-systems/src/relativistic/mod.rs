//! The relativistic spinning particle of the seed paper in an external field, in spacetime
//! variables: the charged particle of the seed ([`ChargedSpinningParticle`]), the Thomas–BMT
//! reference it must reproduce ([`Bmt`]), the seed's alternative coupling
//! ([`AlternativeSpinningParticle`]), the fields ([`fields`]) and the g-2 measurement
//! ([`g2`]). The reductions on the Poincaré group (the free particle, the fully reduced particle
//! in a homogeneous field) live with the macro; this module needs no reduction.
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
//! # The equations, derived from the seed's Lagrangian
//!
//! The seed's Lagrangian is `L = M(Phi) u.zdot + e A.zdot + L_s` with `u = Lambda e_0` and the
//! spin term `L_s = 1/2 sigma^{ab} (Lambda^{-1} Lambda-dot)_{ba}` (for `Lambda` a rotation by
//! `phi` about the body 3-axis, `L_s = lambda phi-dot`, so `lambda` is the angular momentum
//! conjugate to `phi` and the sign of `sigma^{12}` is that of the spin). Vary `Lambda` from
//! the left, `delta Lambda = theta Lambda` with `theta_{mu nu} = -theta_{nu mu}` (no
//! generators, no factors of `i`):
//!
//! ```text
//! delta u = theta u,   delta S = theta S + S theta^T,   delta(Lambda^-1 Lambda-dot) = Lambda^-1 theta-dot Lambda,
//! delta L_s   = 1/2 S^{nu rho} theta-dot_{rho nu}  ~  1/2 S-dot^{mu nu} theta_{mu nu}      (by parts),
//! delta(u.zdot) = theta_{mu nu} zdot^mu u^nu = 1/2 theta_{mu nu} (zdot^mu u^nu - zdot^nu u^mu),
//! delta Phi   = 2 theta^rho_k S^{k nu} F_{rho nu} = -theta_{mu nu} (F S + S F^T)^{mu nu}.
//! ```
//!
//! The coefficient of `theta_{mu nu}` in `delta L`, with `delta(M u.zdot) = M delta(u.zdot) -
//! alpha (u.zdot) delta Phi`, must vanish:
//!
//! ```text
//! S-dot = p ^ zdot - 2 alpha (u.zdot) (F S + S F^T),               (torque)
//! ```
//!
//! and the Euler–Lagrange equation of `z` (`dL/dzdot = p + e A`, `dL/dz = e dA.zdot - alpha
//! (u.zdot) dPhi`) gives
//!
//! ```text
//! p-dot_sigma = e F_{sigma nu} zdot^nu - alpha (u.zdot) d_sigma Phi.    (force)
//! ```
//!
//! # The sign finding
//!
//! The seed's boxed torque equation, read with the natural index order, is
//! `S-dot_{mu nu} = p_mu zdot_nu - p_nu zdot_mu - 2 alpha (p.zdot / M) (S_{mu s} F^s_nu -
//! S_{nu s} F^s_mu)`. Since `S_{mu s} F^s_nu - S_{nu s} F^s_mu = -(F S + S F^T)_{mu nu}`, that
//! is `S-dot = p ^ zdot + 2 alpha (u.zdot) (F S + S F^T)`: the alpha term has the **opposite
//! sign** to the one derived above. (The seed's appendix evaluates the same term through
//! `Tr(M^12 [Lambda^-1 F Lambda, Sigma])`; its sign depends on how the matrix `F^mu_nu` is
//! written in terms of the generators `M^{mu nu}` and their factor `i`, which the seed does not
//! fix. The derivation above does not use generators.) The boxed force equation
//! `p-dot_sigma = zdot^a F_{sigma a} - ...` has **no factor `e`**; the appendix line before it
//! has it, so this one is a typo. [`Equations::Corrected`] integrates the derived equations;
//! [`Equations::SeedTypeset`] integrates the typeset ones and is kept only for the tests that
//! show it fails. The correct sign is confirmed independently of BMT:
//!
//! - at rest the torque term gives `ds/dt = 2 alpha s x B = (g e / 2m) s x B = mu x B`, the
//!   Larmor precession of the moment whose energy `-mu.B` is the seed's own `M - m`; the
//!   typeset sign gives `-mu x B`;
//! - integrated in a uniform `B` the typeset form precesses exactly as BMT with `g -> -g`
//!   (test `relativistic_seed_sign`), while at `g = 2` the corrected form has no relative
//!   precession, the Dirac value;
//! - the mass shell `p^2 = -M^2` is an identity of the Lagrangian (`p = M Lambda e_0`) that the
//!   integrated equations only keep if force and torque are consistent: the corrected form keeps
//!   it to round-off in a quadrupole, the typeset form loses it at `1e-4` (same test). In the rest
//!   frame `d(p^2 + M^2)/dtau = 2 M w.[(2 alpha M - e) E - alpha grad Phi]` for the hidden
//!   velocity `w` below, which vanishes because the closure makes `w` orthogonal to that vector
//!   exactly when the torque has the derived sign.
//!
//! The seed's boxed BMT equation itself is right (our [`Bmt`]); integrated literally its typeset
//! torque would give BMT with `g -> -g`, so the seed's step from the torque to BMT must contain a
//! compensating sign (not traced here).
//!
//! # Closing the velocity
//!
//! `S^{mu nu} p_nu = 0` is an identity (`sigma^{a0} = 0`); the equations above are linear in
//! `zdot`, and demanding `d(S p)/dtau = 0` in the gauge `p.zdot = -M` (`u.zdot = -1`) fixes it.
//! Write `zdot = p / M + w` (`p ^ p = 0` drops out of the torque exactly, which avoids cancelling
//! `O(|p|^2)` against `O(lambda)` in floating point) and `T = 2 alpha (F S + S F^T)`:
//!
//! ```text
//! (-p^2 I + e S eta F) w = -T eta p - (e/M) S eta F p - alpha S eta grad(Phi),
//! zdot = p/M + w,   p-dot = e F zdot + alpha grad(Phi),   S-dot = p ^ w + T,
//! ```
//!
//! a 4x4 solve ([`tensor::solve4`]); contracting with `p` shows `w.p = 0` on the constraints, so
//! the gauge holds. In the rest frame `w = [(2 alpha M - e) E - alpha grad Phi] x s / M^2 + ...`:
//! the hidden velocity, `O(e lambda F / m^2)`, zero at `g = 2` in a uniform field.
//!
//! State layout (14): `z^mu`, `p^mu`, and `S / lambda` in so(3,1) order `(23, 31, 12, 01, 02,
//! 03)`, so the rest-frame spin direction reads `(s^23, s^31, s^12)` and every component is of
//! order one even for a physical `lambda ~ hbar/2` (about `4e-15` in natural units for the muon
//! in 1.45 T). The Jacobian is exact: the right-hand side is written once over [`real::Real`] and
//! evaluated on dual numbers, the field's second derivatives entering through
//! [`ExternalField::second_gradient`].
//!
//! # What limits the step size
//!
//! In lab components the frozen Jacobian of the seed particle has real eigenvalues
//! `+-gamma sqrt(g/2) e B / m` per unit `tau` (the rest-frame field `gamma beta B` coupling the
//! spin components to the boost components of `S`). The motion does not grow: the constraint
//! manifold is invariant and along the flow these modes are rotated away, but a step that does
//! not resolve them loses accuracy and Newton convergence. [`g2::fastest_rate`] includes them;
//! with 32 steps per turn of the fastest rate, Gauss6 measures `omega_a` to `1e-9` or better.
//!
//! # The alternative coupling
//!
//! See [`alternative`]: `alpha sqrt(-zdot^2) S.F` gives the same force and torque with the
//! kinetic momentum `P = m u - alpha Phi zdot/|zdot|` in place of `p`; its identity `S u = 0`
//! becomes `S P = O(e^2)`, which is the supplementary condition used. Its spin rate differs from
//! BMT's at second order in the field, like the corrected seed equations', whereas the typeset
//! equations differ at first order.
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
