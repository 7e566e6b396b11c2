//! Reconstruction of the group motion from a reduced trajectory: solve `dg/dt = g xi(t)` with
//! `xi(t) = xi(x(t))` along recorded reduced states `x_0, x_1, ..`, giving the attitude `R(t)` of
//! a rigid body (SO(3)), a rigid motion (SE(3), 4x4 affine), a Lorentz frame and worldline
//! (Poincaré, 5x5 affine), or a path in any matrix group given by its algebra's basis matrices.
//!
//! # Schemes, and which to use with which integrator
//!
//! Each recorded interval `[t_n, t_{n+1}]`, `h = t_{n+1} - t_n`, gives `g_{n+1} = g_n Q_n`:
//!
//! - [`Scheme::CayleyMidpoint`]: `Q = cay(h xi((x_n + x_{n+1}) / 2))`, second order.
//!   **Use it with [`Method::ImplicitMidpoint`](crate::Method), recording every step.** The
//!   midpoint rule's update and the Cayley factor are then the same map, so the space-frame
//!   quantities the flow keeps (the free body's `R Pi`, the heavy top's `R Gamma = e3`,
//!   Kirchhoff's `R P`, and in the adjoint representation the spatial momentum of every free
//!   Lie–Poisson system) are kept to round-off at any step size.
//! - [`Scheme::ExponentialMidpoint`]: `Q = exp(h xi_mid)`, second order; it has no such exact
//!   property, and is here for comparison and for groups where `I - h xi / 2` can be singular.
//! - [`Scheme::Magnus4`]: the fourth-order Magnus method (Hairer, Lubich, Wanner, *Geometric
//!   Numerical Integration*, IV.7, eq. (7.4), transposed for right multiplication), with the
//!   states at the Gauss points from the cubic Hermite interpolant of the interval's ends.
//!   **Use it with `Gauss4`, `Gauss6`, `Rk4` or `Dopri5`**, whose trajectories are accurate
//!   beyond second order. With `Gauss6` the reconstruction (order 4) dominates the error, so
//!   either take a smaller step or prefer the midpoint pair when exact space-frame invariants
//!   matter more than the phase.
//!
//! [`Scheme::for_method`] picks this pairing. Reconstruct from every step (`record_every(1)`,
//! the default): with coarser records each interval spans several steps, the midpoint identity
//! no longer applies and the interpolation error grows with the interval.
//!
//! For a system with [`EulerPoincare`](crate::EulerPoincare) metadata (every system the macro
//! generates) nothing needs restating: the velocity comes from the system and the algebra from
//! its metadata, so a hand-written `omega` closure cannot silently disagree with the inertia.
//!
//! - [`Reconstruction::attitude`]: `R(t)` in SO(3) for a system on `so3` or `se3` (the rotations
//!   come first in both bases): the free rigid body, every heavy top, Kirchhoff's body.
//! - [`Reconstruction::rigid_motion`]: `g(t) = [[R, x], [0, 1]]` in SE(3) for a system on `se3`.
//! - [`Reconstruction::defining`]: any built-in algebra, in the defining matrices its metadata
//!   carries (`SystemInfo::matrices`).
//! - [`Reconstruction::adjoint`]: any algebra, declared by brackets or built in, in its adjoint
//!   representation `(ad e_i)_{kj} = c_ij^k` ([`adjoint_matrices`]). The result is `Ad_{g(t)}`,
//!   the only matrix group brackets alone determine; it forgets the centre of the group and
//!   nothing a space-frame momentum needs ([`spatial_momentum`]).
//!
//! Group elements stay in their group to round-off for every scheme, since `exp` and `cay` map
//! the algebra into it ([`orthogonality_error`] measures the drift). Why the Cayley midpoint
//! pair is exact, and in which group `cay(ad X)` lies: docs/derivations.md, "Reconstruction";
//! the errors measured for each pairing: docs/measurements.md, "Reconstruction".

mod from_metadata;
mod lifting;

pub use from_metadata::{adjoint_matrices, momentum_part, spatial_momentum};
pub use lifting::{
    Reconstruction, Scheme, body_vertical, orthogonality_error, spatial_angular_momentum,
    vertical_angular_momentum,
};
