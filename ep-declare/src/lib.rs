//! Run-time Euler–Poincaré declarations: the attribute language of `#[euler_poincare(...)]`
//! given as a string, parsed, checked (Jacobi identity, representations, invariant proofs,
//! Legendre map, group, forces: the same checks with the same messages, pointing into the
//! string) and derived by the macro's engine (`ep-macros-internals`), then evaluated by a
//! register tape instead of compiled code.
//!
//! - [`declare`] turns text and parameter values into a [`Declaration`] (or a
//!   [`DeclareError`] with the check's message and its line and column);
//! - [`Declaration`] evaluates the right-hand side, exact Jacobian, energy, invariants on
//!   slices;
//! - [`Sized<N>`] is a declaration as a `LiePoisson<N>` (so a `VectorField<N>`) for every
//!   ep-core integrator, and [`dispatch_sized!`] picks `N` from a run-time dimension.
//!
//! The tapes are the engine's own straight-line programs after its common-subexpression
//! elimination (the same ones the macro turns into Rust), one per method: see [`tape`].
//!
//! A first-order (gauge) Lagrangian, linear in the velocity, compiles into the tapes of the
//! constraint `K(a) xi = b(a)`, momentum, advection and partial derivatives that the macro's
//! `impl ep_core::FirstOrder` evaluates; [`Declaration::first_order_system`] is it as an
//! `ep_core::FirstOrder<A, D>` ([`FirstOrderSized`]), and the declaration itself evaluates
//! its `ep_core::FirstOrderFlow` for the shapes [`FIRST_ORDER_SHAPES`].

mod compile;
mod declaration;
mod error;
mod first_order;
mod first_order_shapes;
mod first_order_sized;
mod from_text;
mod info;
mod interned;
mod op;
mod parameters;
mod schedule;
mod sized;
pub mod tape;
mod tape_builder;
mod velocity;

pub use declaration::Declaration;
pub use error::DeclareError;
pub use first_order_shapes::FIRST_ORDER_SHAPES;
pub use first_order_sized::FirstOrderSized;
pub use from_text::{declare, parameters};
pub use sized::{sized, unsupported_dimension, Sized, MAX_DISPATCH_DIMENSION};
pub use velocity::MAX_NEWTON_DIM;
