//! `#[euler_poincare]`: the attribute that turns a reduced Lagrangian, written in its arguments,
//! into verified, straight-line Rust for its Euler–Poincaré equations.
//!
//! This crate is the thin proc-macro entry. Parsing, the compile-time checks, the symbolic
//! derivation and the emission live in the plain library crate `ep-macros-internals`, so that
//! they can be unit-tested and benchmarked directly. Use the macro through `ep_core`
//! (`use ep_core::prelude::*;`): the attribute language is described in ep-core's crate docs,
//! "The attribute language", its one full description.

use proc_macro::TokenStream;

/// Derive the Euler–Poincaré equations of a reduced Lagrangian, check the declaration and its
/// invariants, and implement `ep_core::LiePoisson` (or the first-order or controlled traits) for
/// the struct. The language is described in ep-core's crate docs, "The attribute language".
#[proc_macro_attribute]
pub fn euler_poincare(attr: TokenStream, item: TokenStream) -> TokenStream {
    ep_macros_internals::expand(attr.into(), item.into()).into()
}
