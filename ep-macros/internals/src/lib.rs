//! The engine behind `#[euler_poincare]`.
//!
//! The pipeline is `parse → check → derive → emit`, each a module with one job:
//!
//! - [`parse`]: `syn::parse::Parse` for the attribute language, into the [`model`];
//! - [`model`]: the algebra (basis, exact rational structure constants), representations, the
//!   Lagrangian and the declared invariants, with spans on every symbol;
//! - [`check`]: antisymmetry, Jacobi identity, representation property, symbols;
//! - [`symbolic`]: a hash-consed expression DAG over exact rationals with differentiation,
//!   canonical simplification, an exact zero test, CSE, and token / LaTeX printing;
//! - [`derive`]: the Euler–Poincaré derivation (ad*, diamond, Legendre map and inverse,
//!   Lie–Poisson right-hand side, Jacobian, energy, invariant proofs);
//! - [`emit`]: the generated impl blocks.
//!
//! Every failure is a `syn::Error` carrying the span of the user's offending tokens.

pub mod rational;
pub mod symbolic;

use proc_macro2::TokenStream;

/// Expand `#[euler_poincare(attr)] item`.
pub fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
    let _ = attr;
    let msg = "#[euler_poincare] is being built";
    quote::quote! { ::core::compile_error!(#msg); #item }
}
