//! Declared systems: Euler–Poincaré systems declared from text at run time, in the attribute
//! language of `#[euler_poincare(...)]`. The text runs through the macro's own engine
//! (`ep-macros-internals`: the same parser, the same checks and messages, pointing into the
//! text, the same derivation and the same description of each generated method), and every
//! method is then evaluated by a register tape instead of generated code, with the generated
//! code's values bit for bit.
//!
//! - [`declare`] turns text and parameter values into a [`Declaration`], or a [`DeclareError`]
//!   with each mistake's message, line and column; [`parameters`] lists the names a text needs
//!   values for (the names its expressions use that it does not declare);
//! - [`Declaration`] evaluates the right-hand side, exact Jacobian, energy, invariants and the
//!   other generated methods on slices;
//! - [`DeclaredSystem`] is a declaration as an `ep_core::VectorFieldOf<Dyn>`: every ep-core
//!   integrator runs it at its run-time state size, whatever that is (no list of sizes);
//! - a first-order (gauge) Lagrangian, linear in the velocity, declares too:
//!   [`Declaration::first_order_system`] is it as an `ep_core::FirstOrder<A, D>`
//!   ([`DeclaredFirstOrder`]), and the declaration itself evaluates its flow,
//!   `ep_core::FirstOrderFlowOf` at its run-time sizes (`Dyn`), for any shape: the code of the
//!   compiled `ep_core::FirstOrderFlow`, so both agree bit for bit.
//!
//! - [`export::export`] writes a declaration's equations as C source (plain, or behind
//!   CasADi's external-function interface) with the generated code's operations in its order.
//!
//! What only a struct can supply is refused, after the checks: `external(..)` functions and
//! forces that read control inputs or the time.

mod backend;
mod cache;
mod compile;
mod declaration;
mod declared_first_order;
mod declared_system;
mod error;
pub mod export;
mod first_order;
mod first_order_flow;
mod from_text;
mod info;
mod interned;
mod native;
mod op;
mod parameters;
mod schedule;
mod tape;
mod tape_builder;
mod velocity;

pub use backend::Backend;
pub use cache::{clear as clear_cache, CAPACITY as CACHE_CAPACITY};
pub use declaration::Declaration;
pub use declared_first_order::DeclaredFirstOrder;
pub use declared_system::DeclaredSystem;
pub use error::DeclareError;
pub use from_text::{declare, declare_with, parameters, MAX_TEXT_BYTES};
pub use native::MAX_NATIVE_OPS;
pub use velocity::MAX_NEWTON_DIM;
