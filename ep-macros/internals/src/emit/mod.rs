//! Emission: the impl blocks `#[euler_poincare]` generates for a derived system.
//!
//! - `impl ::ep_core::LiePoisson<N>`: `rhs`, `jacobian`, `energy`, `conserved`, `velocity`, ...,
//!   each straight-line `f64` arithmetic after common-subexpression elimination, allocating
//!   nothing in `rhs` and `jacobian` (`regular.rs`);
//! - `impl ::ep_core::EulerPoincare<N>`: the metadata and direct evaluations of the declared `l`;
//! - for a velocity solved at run time, two hidden inherent methods (the Legendre residual with
//!   its Hessian, and the Newton solve) (`velocity.rs`);
//! - for a force that reads inputs or the time, `impl ::ep_core::ControlSystem<N, U>` and
//!   `impl ::ep_core::ControlParamJacobian<N, U, P>` instead of the first three (`control.rs`);
//! - for a first-order Lagrangian, `impl ::ep_core::FirstOrder<A, D>` instead
//!   (`first_order.rs`);
//! - unless `self_tests = false`, a `#[cfg(test)]` module checking the generated code.
//!
//! Generated code names only `::ep_core::...` paths, and binds only the symbols it uses, in
//! the symbols' canonical order, so the output is deterministic. Emission only turns the
//! description of each method ([`crate::methods`]) into tokens, through the engine's lowering
//! with its Rust back end ([`crate::symbolic::tokens`]): what is computed is decided in
//! [`crate::derive`] and [`crate::methods`], which the run-time tapes read too.

mod body;
mod control;
mod first_order;
mod info;
mod method;
mod params;
mod regular;
mod self_tests;
mod sources;
mod velocity;

use crate::checked::CheckedSystem;
use crate::derive::Derivation;
use proc_macro2::TokenStream;

/// The generated items for a checked, derived declaration.
pub fn emit(decl: &CheckedSystem, derivation: Derivation) -> TokenStream {
    match derivation {
        Derivation::Regular(d) if decl.is_controlled() => control::emit(decl, d),
        Derivation::Regular(d) => regular::emit(decl, d),
        Derivation::FirstOrder(d) => first_order::emit(decl, d),
    }
}
