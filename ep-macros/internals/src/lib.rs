//! The engine behind `#[euler_poincare]`, and behind declarations read from text at run time
//! (`ep-declare`): one pipeline, `parse → check → derive → methods → emit`, each a module with
//! one job.
//!
//! - [`parse`]: the attribute's tokens into the attribute as written ([`syntax`]), with the
//!   `define(..)`s substituted ([`defines`]);
//! - [`check`]: every compile-time check, into the checked IR [`checked::CheckedSystem`] (the
//!   algebra with exact structure constants, representations, and every expression lowered to
//!   resolved symbols and exact numbers, with spans on every symbol);
//! - [`symbolic`]: a hash-consed expression DAG over exact rationals with differentiation,
//!   canonical simplification, an exact zero test, common-subexpression elimination, the one
//!   lowering of a straight-line program to a back end ([`symbolic::lowering`]) and LaTeX /
//!   Unicode printing;
//! - [`derive`](mod@derive): the Euler–Poincaré derivation (ad*, diamond, Legendre map and
//!   inverse, Lie–Poisson right-hand side, Jacobians, energy, invariant proofs);
//! - [`methods`]: what each generated method computes and the metadata, as a description both
//!   back ends read;
//! - [`emit`]: the generated impl blocks (Rust tokens).
//!
//! Vocabulary: *generated* code is what the macro writes at compile time; a *declared*
//! system is one read from text at run time; the *checked* IR is what both are made from.
//!
//! Use [`expand`] for the macro's output. A run-time path runs [`parse::parse_attr`],
//! [`check::build`] (with a struct whose fields are the parameters),
//! [`derive::derive`](derive::derive()) and reads [`methods`]. Supporting modules:
//! [`builtins`] (the built-in algebras as matrices), [`linalg`] (exact matrices), [`ctxt`]
//! (the error context that collects every error), [`limits`] (the bounds on one declaration's
//! work), [`idents`] (raw identifiers), [`stub`] (the output for a rejected declaration).
//!
//! Every failure is a `syn::Error` carrying the span of the user's offending tokens.

pub mod builtins;
pub mod check;
pub mod checked;
pub mod ctxt;
pub mod defines;
pub mod derive;
pub mod emit;
pub mod idents;
pub mod limits;
pub mod linalg;
pub mod methods;
pub mod modp;
pub mod parse;
pub mod rational;
pub mod stub;
pub mod symbolic;
pub mod syntax;

pub use stub::{error_output, error_output_with_len};

use proc_macro2::TokenStream;

/// Expand `#[euler_poincare(attr)] item`.
///
/// On any error the output is the item unchanged, one `compile_error!` per independent
/// mistake, and stub impls (see [`stub`]), so that the user sees only the errors.
pub fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
    let declaration = attr.to_string();
    let bounded = limits::check_tokens(&attr);
    let attr = if bounded.is_ok() {
        idents::unraw_tokens(attr)
    } else {
        attr
    };
    let item = idents::unraw_tokens(item);
    let parsed: syn::Item = match syn::parse2(item.clone()) {
        Ok(parsed) => parsed,
        Err(err) => {
            let err = err.to_compile_error();
            return quote::quote! { #item #err };
        }
    };
    if let Err(err) = bounded {
        return stub::error_output_item(&parsed, err, None);
    }
    let cx = ctxt::Ctxt::new();
    let raw = parse::parse_attr(&cx, attr);
    let len = check::state_len_hint(&raw);
    let inputs = raw.input.as_ref().map(|list| list.names.len());
    let decl = check::build(&cx, raw, &parsed);
    let decl = match (cx.finish(), decl, inputs) {
        (Ok(()), Some(mut decl), _) => {
            decl.declaration = declaration;
            decl
        }
        (Err(errors), _, Some(u)) => return stub::error_output_controlled(&parsed, errors, len, u),
        (Err(errors), _, None) => return stub::error_output_item(&parsed, errors, len),
        // As serde_derive's `ctxt.check().unwrap_err()`: the checks return nothing only after
        // reporting why (`check::build`'s contract, tested by its unit tests).
        (Ok(()), None, _) => unreachable!("check::build returned no declaration and no error"),
    };
    match derive::derive(&decl) {
        Ok(derived) => emit::emit(&decl, derived),
        Err(err) if decl.is_controlled() => stub::error_output_controlled(
            &syn::Item::Struct(decl.item.clone()),
            err,
            Some(decl.state_len()),
            decl.inputs.len(),
        ),
        Err(err) => stub::error_output_with_len(&decl.item, err, Some(decl.state_len())),
    }
}
