//! # ep-core
//!
//! The runtime of ep: the traits that `#[euler_poincare]` implements ([`LiePoisson`],
//! [`EulerPoincare`], [`FirstOrder`], [`ControlSystem`]) and that the integrators take
//! ([`VectorField`]), the [`Simulation`] builder with structure-preserving integrators
//! ([`Method`]: implicit midpoint and Gauss–Legendre collocation with Newton on the exact
//! Jacobian, explicit RK4, adaptive Dormand–Prince 5(4) and 8(5,3), methods on the coadjoint
//! orbit), Lie-group reconstruction ([`reconstruction`]), linear stability of relative
//! equilibria ([`stability`]), sensitivities ([`sensitivity`]), ensembles ([`ensemble`]) and
//! diagnostics for conserved quantities ([`diagnostics`]). A user's crate depends on ep-core
//! alone: it re-exports the macro and [`nalgebra`], and `use ep_core::prelude::*;` brings what
//! a declaration and a run need.
//!
//! ## Conventions
//!
//! Fixed for every crate (written out with the built-in algebras' bases in docs/ARCHITECTURE.md,
//! "Conventions"): basis `e_1..e_n`, `[e_i, e_j] = sum_k c_ij^k e_k` (exact rationals);
//! `<mu, xi> = sum mu_i xi^i`; `(ad*_xi mu)_j = sum_{i,k} xi^i c_ij^k mu_k` (on so(3):
//! `ad*_Omega Pi = Pi × Omega`); `xi.a = sum_i xi^i rho(e_i) a`, advection `da/dt = -xi.a`;
//! diamond `(b ◇ a)_i = -b^T rho(e_i) a`; EP equation `d/dt dl/dxi = ad*_xi dl/dxi + dl/da ◇ a`;
//! state `x = (mu, then each advected quantity in declaration order, then group entries)`;
//! energy `h = <mu, xi> - l`.
//!
//! ## The attribute language
//!
//! This is the one full description of `#[euler_poincare(...)]`; the README and
//! docs/ARCHITECTURE.md link here. The attribute takes comma-separated entries in any order:
//!
//! ```text
//! #[euler_poincare(
//!     algebra = so3 | se3 | so31 | poincare | so(N) | se(N)    // 2 ≤ N ≤ 20
//!             | algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, ...]),
//!     velocity = [..],                  // xi, basis order
//!     momentum = [..],                  // mu, basis order
//!     advected(NAME = [..], rep = vector | adjoint),            // zero or more
//!     advected(NAME = [..], rep(e1 = [[..], ..], e2 = [[..], ..])),
//!     group = [..],                     // g's entries in a built-in's defining matrices,
//!                                       // row by row (an affine g without its last row)
//!     group(names = [..], rep(e1 = [[..], ..], ..)),  // a declared algebra: g in the matrices
//!                                       // of a faithful representation, one per basis element
//!     external(NAME(ARG, ..), ..),      // functions known at run time, called NAME(EXPR, ..)
//!     define(NAME = EXPR, ..),          // named subexpressions, substituted before checking
//!     lagrangian = EXPR,                // over velocities, advected and group entries, fields
//!     force = [EXPR, ..],               // one per momentum, body frame; over velocities,
//!                                       // momenta, advected components, fields, inputs, `t`
//!     input = [u1, ..],                 // control inputs the force reads (each must be used)
//!     conserved(NAME = EXPR, ..),       // over momenta, advected and group entries, fields;
//!                                       // each one proved at compile time
//!     gauge(COMPONENT = VALUE, ..),     // first-order Lagrangians only
//!     self_tests = false,               // default true
//! )]
//! ```
//!
//! - **Algebras.** A built-in name, or a declared algebra: a basis and the brackets between
//!   its elements. A bracket's right side is a linear combination with rational coefficients
//!   (`2 * e3 - e1 / 2`); brackets not listed are zero; antisymmetry is implied. The built-ins'
//!   bases are fixed (docs/ARCHITECTURE.md, "Conventions"), and `rep(..)` refers to their names.
//! - **`so(N)` and `se(N)`** (`2 ≤ N ≤ 20`, the bound `MAX_BUILTIN_N` of the engine's limits):
//!   the basis of `so(N)` is `E_ij = e_i e_j^T - e_j e_i^T` for `i < j`, lexicographic
//!   (`E12, E13, .., E1N, E23, ..`; written `E1_2, ..` when `N ≥ 10`), the bracket the matrix
//!   commutator, so velocities and momenta are the upper triangles of the antisymmetric
//!   matrices `Omega` and `M`, row by row. For a kinetic Lagrangian the equation is
//!   `dM/dt = [M, Omega]` (the sign of so3's `dPi/dt = Pi × Omega`); with
//!   `l = 1/2 sum_{i<j} (J_i + J_j) w_ij^2` it is Manakov's n-dimensional rigid body,
//!   `M = J Omega + Omega J`. `se(N) = so(N) ⋉ R^N`: those rotations, then the translations
//!   `T1..TN`, in the `(N+1) × (N+1)` affine matrices `[[Omega, v], [0, 0]]`. The defining
//!   matrices (what `group = [..]`, the reconstruction and `Method::Rkmk4` use) are these
//!   matrices; `rep = vector` is `R^N` (translations act by zero). `so(3)` is `so3` in another
//!   basis, `E12 = -e3`, `E13 = e2`, `E23 = -e1`: a so3 vector `(x1, x2, x3)` has the `so(3)`
//!   coordinates `(-x3, x2, -x1)`, the upper triangle of `hat(x)`. `so3` and `se3` keep their
//!   own basis.
//! - **Expressions** use Rust syntax over the declared names, the struct's `f64` fields and
//!   numeric literals: `+ - * /`, unary minus, `.powi(n)`, `.sqrt()`, `.sin()`, `.cos()`,
//!   `.exp()`, `.ln()`. Literals are exact rationals (`0.5` is 1/2), so identities are decided
//!   exactly.
//! - **`group(names = [..], rep(..))`** gives a declared algebra the matrices g is written in;
//!   they must be a representation (brackets to commutators) and faithful (linearly
//!   independent), and the names are g's entries row by row (the top rows only when every
//!   matrix's last row is zero: an affine group such as `[[s, t], [0, 1]]` for aff(1)).
//! - **`external(bx(x, y, z), ..)`** declares functions whose values and partial derivatives
//!   the struct supplies at run time through [`ExternalFunctions`] (a field map:
//!   `ep_systems::field_map`). They may be called in the Lagrangian (with arguments free of
//!   velocities), the forces and the invariants; an invariant is accepted only if it holds for
//!   every choice of the functions. Such a struct may have fields of other types (the data);
//!   they are not parameters.
//! - **`define(NAME = EXPR, ..)`** is notation: each later use is replaced by `(EXPR)`, and an
//!   error inside a define points into it.
//!
//! Everything is checked at compile time, each mistake an error at the offending tokens: names
//! and list lengths, antisymmetry and the Jacobi identity of declared brackets, the
//! representation property, the regularity of the Legendre map, and every declared invariant
//! (its time derivative along the derived flow must vanish identically; how the zero test
//! decides that, and its error bounds: docs/ARCHITECTURE.md, "The macro's pipeline").
//!
//! ## What is generated
//!
//! For a regular Lagrangian: `impl LiePoisson<N>` (straight-line `rhs`, exact `jacobian`,
//! `energy`, `conserved`, `velocity`, `equations_latex`; no allocation in `rhs` and `jacobian`),
//! `impl EulerPoincare<N>` (metadata, the declared `l`, the Legendre map, `ad*`, parameters
//! by name) and `impl ParamJacobian<N, P>` (the exact `d rhs / d p` for the `P` fields, in
//! field order). A `force = [..]` is added to the momentum equation (Lagrange–d'Alembert,
//! `d/dt dl/dxi = ad*_xi dl/dxi + dl/da ◇ a + f`): the energy then changes at the derived power
//! `LiePoisson::power` `= <f, xi>`, and declared invariants are proved along the forced flow.
//! A force that reads inputs (`input = [..]`) or the time `t` makes the system a
//! [`ControlSystem<N, U>`] instead (`rhs`, `jacobian`, `input_jacobian`, `power` at `(t, x, u)`)
//! with [`ControlParamJacobian<N, U, P>`]; [`control::ClosedLoop`] closes it with a law
//! `u = k(t, x)` into a [`VectorField`] ([`control`]). The invariants are proved with `t` and
//! `u` free, so they hold for every input.
//!
//! The velocity `xi(mu, a)` is a closed form when the Hessian `d²l/dxi²` is diagonal or a
//! matrix of numbers, a generated linear solve when it is constant otherwise, and
//! [`legendre::invert`] (Newton's method) when `l` is not quadratic; the Jacobian is exact in
//! every case. For a Lagrangian linear in the velocity (first order): `impl FirstOrder<A, D>`
//! with the constraint `K(a) xi = b(a)`, solved with the declared gauge by [`first_order`],
//! whose [`FirstOrderFlow`] has an exact Jacobian too. With `group = [..]` the torque
//! `T_e^*L_g(dl/dg)` joins the momentum equation (or the constraint), and the group entries,
//! whose rate is `g rho(xi)`, join the state.
//!
//! [`Simulation::run_with_sensitivity`] and [`Simulation::run_with_param_sensitivity`] carry
//! `dx/dx0` and `dx/dp` along a run ([`sensitivity`]).
//!
//! ## Self-tests
//!
//! Unless the attribute says `self_tests = false`, a `#[cfg(test)]` module is emitted beside each
//! regular system, so `cargo test` in your crate checks the generated code at seeded random
//! states and parameters in `[0.5, 2)`: the Jacobian against central differences, `<ad*_xi mu,
//! eta> = <mu, [xi, eta]>`, `dl/dxi(xi(mu, a), a) = mu`, the energy identity `h = <mu, xi> - l`,
//! and conservation of the energy and the declared invariants along a short `Gauss6` run. Turn
//! them off for a Lagrangian whose domain excludes those parameters or states (e.g. a `ln` or
//! `sqrt` that needs a sign).
//!
//! ## One path per item
//!
//! Each public item has one home: the module that defines it, or, for a module that is a
//! facade over private files ([`control`], [`reconstruction`], [`groups`]' matrix functions),
//! that module. The crate root re-exports the vocabulary (the traits, [`Simulation`],
//! [`Method`], [`Error`], ...) and [`prelude`] a subset of it; nothing else is re-exported.

#![warn(missing_docs)]

pub use nalgebra;

/// The attribute that derives, checks and generates a system's equations; its language is
/// described in [the crate docs](crate#the-attribute-language).
pub use ep_macros::euler_poincare;

pub mod control;
pub(crate) mod dense;
pub mod diagnostics;
pub mod dim;
pub mod ensemble;
mod erased_field;
pub mod error;
pub mod events;
pub mod external;
pub mod first_order;
pub mod groups;
mod integrators;
pub mod legendre;
pub mod method;
pub(crate) mod orbit_algebra;
pub mod param_jacobian;
pub mod reconstruction;
// Called by the `#[cfg(test)]` module the macro generates in the user's crate, so public; an
// implementation detail of the macro (its signatures follow the generated code), so hidden.
#[doc(hidden)]
pub mod self_test;
pub mod sensitivity;
pub mod simulation;
pub mod simulation_with_events;
pub mod stability;
pub mod stability_scan;
pub mod step_map;
pub mod system;
pub mod system_info;
pub mod trajectory;

pub use system_info::{AdvectedInfo, LegendreInversion, SystemInfo};

pub use control::{ControlParamJacobian, ControlSystem};
pub use dim::VectorFieldOf;
pub use error::Error;
pub use events::{Direction, Event, EventOf};
pub use external::ExternalFunctions;
pub use first_order::{FirstOrder, FirstOrderFlow, FirstOrderFlowOf, FirstOrderOf};
pub use method::Method;
pub use param_jacobian::ParamJacobian;
pub use sensitivity::ParamSensitivity;
pub use simulation::{Simulation, SimulationOf};
pub use simulation_with_events::{SimulationWithEvents, SimulationWithEventsOf};
pub use step_map::{StepJacobians, StepMap};
pub use system::{EulerPoincare, FnField, FnFieldWithJacobian, LiePoisson, VectorField};
pub use trajectory::{EventHit, EventHitOf, Stats, Trajectory, TrajectoryOf};

/// `use ep_core::prelude::*;` brings what a user needs to declare and run a system.
pub mod prelude {
    pub use crate::euler_poincare;
    pub use crate::{
        ControlParamJacobian, ControlSystem, Error, EulerPoincare, ExternalFunctions, LiePoisson,
        Method, ParamJacobian, Simulation, Trajectory, VectorField,
    };
    pub use nalgebra::{SMatrix, SVector};
}

/// The README's examples are compiled and run as doctests, so it stays true.
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
