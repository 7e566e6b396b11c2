//! What each generated method computes, independent of how it is evaluated: the one
//! description the macro's emitter ([`crate::emit`], Rust tokens) and the run-time declaration
//! path (`ep-declare`, register tapes) both read, so the two cannot compute different things.
//!
//! A [`Method`] is the inputs a method reads (besides the struct's fields, the parameters),
//! what it binds first (its [`Prologue`]: the velocity, and for a Jacobian its derivative) and
//! the expressions it returns, in order. [`regular()`] describes the methods of a regular
//! Lagrangian (`LiePoisson`, `EulerPoincare`, `ParamJacobian`, and `ControlSystem` for a
//! controlled one), [`first_order()`] those of a first-order one (`FirstOrder`), [`info`] the
//! `SystemInfo` both return and [`text`] the printed equations.
//!
//! A back end turns each method into code with the engine's one lowering
//! ([`crate::symbolic::lowering`]): the emitter reads a method's inputs from `x`, `xi`, `a`,
//! `mu` and `self`, a tape from its input registers.

pub mod first_order;
pub mod info;
mod method;
pub mod regular;
pub mod text;

pub use first_order::{first_order, FirstOrderMethods, PartialTarget};
pub use method::{Method, Prologue, Slice};
pub use regular::{legendre_residual, regular, RegularMethods, VelocityForm};
