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
//!   midpoint rule's only stage value *is* `(x_n + x_{n+1}) / 2`, and for the rigid body
//!   `Pi_{n+1} - Pi_n = h Pi_mid x Omega_mid = -h A (Pi_n + Pi_{n+1}) / 2` with
//!   `A = hat(Omega_mid)`, i.e. `(I + hA/2) Pi_{n+1} = (I - hA/2) Pi_n`, so
//!   `Q Pi_{n+1} = Pi_n` *exactly* for `Q = cay(hA) = (I - hA/2)^{-1} (I + hA/2)`. The same
//!   holds for every quantity advected as `dGamma/dt = Gamma x Omega` (the heavy top's
//!   `Gamma`, Kirchhoff's `P`). Hence `R_{n+1} Pi_{n+1} = R_n Pi_n` and
//!   `R_{n+1} Gamma_{n+1} = R_n Gamma_n`: the spatial angular momentum `R Pi` of the free body
//!   and `R Gamma = e3` (so `R^T e3 = Gamma`) of the heavy top are kept to round-off at *any*
//!   step size, as the continuous flow keeps them (`d(R Pi)/dt = R (Omega x Pi + Pi x Omega) = 0`).
//!   This holds up to the implicit solver's residual, not just to `O(h^2)`, and needs no
//!   linearity of `xi(x)`: the rule evaluates the field at `x_mid`, hence at `xi(x_mid)`, which
//!   is what the scheme uses. The reconstruction is second order, the same as the method, so
//!   nothing is lost. Measured (tests `reconstruction_rigid_body`): HLW body, h = 0.1,
//!   t in [0, 100]: `|R Pi - R0 Pi0| <= 4e-15` (exponential midpoint: `1.1e-3`); heavy top:
//!   `|R^T e3 - Gamma| <= 1.5e-14` (exponential midpoint: `6.6e-2`). On SE(3) the same identity
//!   keeps Kirchhoff's spatial impulse `R P` exactly, but not the spatial angular momentum
//!   `R Pi + x x R P` (an `O(h^3)` defect per step remains in the translation).
//! - [`Scheme::ExponentialMidpoint`]: `Q = exp(h xi_mid)`, second order; it has no such exact
//!   property, and is here for comparison and for groups where `I - h xi / 2` can be singular.
//! - [`Scheme::Magnus4`]: the fourth-order Magnus method (Hairer, Lubich, Wanner, *Geometric
//!   Numerical Integration*, IV.7, eq. (7.4), transposed for right multiplication):
//!   `Q = exp(h/2 (xi_1 + xi_2) + sqrt(3)/12 h^2 [xi_1, xi_2])`, with `xi_i` at the Gauss points
//!   `t_n + (1/2 ∓ sqrt(3)/6) h`. The states there come from the cubic Hermite interpolant of
//!   `(x_n, f(x_n))` and `(x_{n+1}, f(x_{n+1}))`, accurate to `O(h^4)`, so the scheme is fourth
//!   order in `h` on top of the reduced method's error. **Use it with `Gauss4`, `Gauss6`, `Rk4`
//!   or `Dopri5`**, whose trajectories are accurate beyond second order. With `Gauss6` the
//!   reconstruction (order 4) dominates the error, so either take a smaller step or prefer the
//!   midpoint pair when exact space-frame invariants matter more than the phase. Measured:
//!   observed order 4.00 on the HLW body; heavy top with Gauss6 at h = 0.005:
//!   `|R^T e3 - Gamma| <= 2.6e-11` over t in [0, 100].
//!
//! [`Scheme::for_method`] picks this pairing. Reconstruct from every step (`record_every(1)`,
//! the default): with coarser records each interval spans several steps, the midpoint trick
//! no longer applies and the interpolation error grows with the interval.
//!
//! For systems declared with `#[euler_poincare]` nothing needs restating:
//! [`Reconstruction::attitude`], [`Reconstruction::rigid_motion`],
//! [`Reconstruction::defining`] (any built-in algebra) and [`Reconstruction::adjoint`] (any
//! algebra, including one declared by brackets) take the velocity from the generated code and
//! the algebra from the declaration. In the adjoint representation, Cayley midpoint keeps the
//! spatial momentum `Ad*_{g^-1} mu` of *every* free Lie–Poisson system exactly (see
//! [`declared_systems`] and [`spatial_momentum`]).
//!
//! The group exponential is Rodrigues' formula on SO(3), its closed-form extension on SE(3),
//! and the general matrix exponential ([`groups::expm`](mod@crate::groups::expm)) otherwise; the
//! Cayley transform is closed-form on SO(3) and SE(3) and a small LU solve otherwise. Group
//! elements stay in their group to round-off for every scheme, since `exp` and `cay` map the
//! algebra into it; the error `|R^T R - I|` random-walks with the number of steps (measured:
//! `7e-14` after 10^5 steps, see [`orthogonality_error`]).

pub mod declared_systems;
mod lifting;

pub use declared_systems::{adjoint_matrices, momentum_part, spatial_momentum};
pub use lifting::{
    body_vertical, orthogonality_error, spatial_angular_momentum, vertical_angular_momentum,
    Reconstruction, Scheme,
};
