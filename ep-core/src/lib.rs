//! # ep-core
//!
//! The runtime of ep: the traits that `#[euler_poincare]` implements ([`LiePoisson`]) and that
//! the integrators take ([`VectorField`]), the [`Simulation`] builder with structure-preserving
//! integrators (implicit midpoint and Gauss–Legendre collocation with Newton on the exact
//! Jacobian, explicit RK4, adaptive Dormand–Prince 5(4)), and diagnostics for conserved
//! quantities.
//!
//! Conventions (pinned, see DESIGN.md): the state is `x = (mu, a)`, momenta in basis order then
//! each advected quantity; `(ad*_xi mu)_j = sum_{i,k} xi^i c_ij^k mu_k`; `da/dt = -xi.a`.

pub use nalgebra;

/// The attribute that derives and generates a system's equations; see the crate docs.
pub use ep_macros::euler_poincare;

pub mod declared;
pub mod diagnostics;
pub mod error;
pub mod first_order;
pub mod groups;
pub mod integrators;
pub mod method;
pub mod reconstruction;
#[doc(hidden)]
pub mod self_test;
pub mod simulation;
pub mod stability;
pub mod system;
pub mod trajectory;

pub use declared::{AdvectedInfo, EulerPoincare, LegendreInversion, SystemInfo};
pub use error::Error;
pub use first_order::{FirstOrder, FirstOrderFlow};
pub use method::Method;
pub use simulation::Simulation;
pub use system::{FnField, FnFieldWithJacobian, LiePoisson, VectorField};
pub use trajectory::{Stats, Trajectory};

/// `use ep_core::prelude::*;` brings what a user needs to declare and run a system.
pub mod prelude {
    pub use crate::euler_poincare;
    pub use crate::{Error, LiePoisson, Method, Simulation, Trajectory, VectorField};
    pub use nalgebra::{SMatrix, SVector};
}

/// The README's examples are compiled and run as doctests, so it stays true.
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

