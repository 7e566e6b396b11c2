//! Where the symbols of a generated function body are read from: the struct's fields
//! (`self.i1`), the state vector (`x[3]`), or the slices of the `EulerPoincare` methods
//! (`xi[0]`, `a[2]`, `mu[1]`), as a method's description lists its inputs
//! ([`crate::methods::Method::inputs`]).

use std::collections::BTreeMap;

use proc_macro2::TokenStream;
use quote::quote;

use crate::checked::CheckedSystem;
use crate::derive::Symbols;
use crate::methods::Slice;
use crate::symbolic::Expr;

/// Where each symbol of a function's inputs is read from.
pub type Sources = BTreeMap<Expr, TokenStream>;

/// The fields, read as `self.NAME`.
pub fn fields(decl: &CheckedSystem, syms: &Symbols) -> Sources {
    decl.fields
        .iter()
        .zip(&syms.fields)
        .map(|(f, &s)| (s, quote!(self.#f)))
        .collect()
}

/// The fields and `symbols[i]` read as `SLICE[i]` (`xi`, `a`, `mu`, `x`, ...).
pub fn fields_and(decl: &CheckedSystem, syms: &Symbols, slices: &[(&str, &[Expr])]) -> Sources {
    let mut sources = fields(decl, syms);
    for (slice, symbols) in slices {
        let slice = proc_macro2::Ident::new(slice, proc_macro2::Span::call_site());
        for (i, &s) in symbols.iter().enumerate() {
            sources.insert(s, quote!(#slice[#i]));
        }
    }
    sources
}

/// The inputs of a generated method: the fields and each slice's symbols read as
/// `SLICE[i]`.
pub fn of(decl: &CheckedSystem, syms: &Symbols, inputs: &[Slice]) -> Sources {
    let slices: Vec<(&str, &[Expr])> = inputs
        .iter()
        .map(|s| (s.name, s.symbols.as_slice()))
        .collect();
    fields_and(decl, syms, &slices)
}
