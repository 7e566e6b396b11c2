//! Building one generated function body: bind the inputs a computation uses, run CSE over its
//! outputs, and emit straight-line `let` statements.

use super::sources::Sources;
use crate::symbolic::{cse, tokens, Expr, Pool};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use std::collections::BTreeSet;

/// The identifier a symbol is read through in generated code (raw for a keyword).
pub fn ident(name: &str) -> Ident {
    crate::idents::ident(name)
}

/// Tokens reading symbol `name` (a local bound earlier in the body).
pub fn read(name: &str) -> TokenStream {
    let id = ident(name);
    quote!(#id)
}

/// An unsuffixed `usize` literal (array lengths, indices).
pub fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// An `f64` literal.
pub fn f64_lit(v: f64) -> Literal {
    Literal::f64_suffixed(v)
}

/// A body computing `outputs` from `sources` alone: the statements and one expression per
/// output.
pub fn straight_line(
    pool: &mut Pool,
    sources: &Sources,
    outputs: &[Expr],
) -> (TokenStream, Vec<TokenStream>) {
    let source = |_: &Pool, e: Expr| sources.get(&e).cloned();
    let mut body = Body::new(pool, &source);
    let outs = body.compute(outputs);
    (body.finish(), outs)
}

/// A function body under construction.
pub struct Body<'a> {
    pool: &'a mut Pool,
    bound: BTreeSet<Expr>,
    stmts: Vec<TokenStream>,
    source: &'a dyn Fn(&Pool, Expr) -> Option<TokenStream>,
}

impl<'a> Body<'a> {
    /// `source` says where an input symbol comes from (`x[3]`, `self.i1`, `xi[0]`, ...);
    /// symbols it returns `None` for must be [`Body::define`]d before use.
    pub fn new(pool: &'a mut Pool, source: &'a dyn Fn(&Pool, Expr) -> Option<TokenStream>) -> Self {
        Body {
            pool,
            bound: BTreeSet::new(),
            stmts: Vec::new(),
            source,
        }
    }

    /// Bind every free symbol of `outputs` that has a source and is not bound yet, in the
    /// symbols' canonical order (deterministic).
    fn bind_free(&mut self, outputs: &[Expr]) {
        let free: BTreeSet<Expr> = outputs
            .iter()
            .flat_map(|&e| self.pool.free_symbols(e))
            .collect();
        for s in free {
            if self.bound.contains(&s) {
                continue;
            }
            if let Some(src) = (self.source)(self.pool, s) {
                let id = ident(self.pool.symbol_name(s).expect("free symbols are symbols"));
                self.stmts.push(quote! { let #id: f64 = #src; });
                self.bound.insert(s);
            }
        }
    }

    /// Emit the computation of `outputs` (after CSE) and return one expression per output.
    pub fn compute(&mut self, outputs: &[Expr]) -> Vec<TokenStream> {
        self.bind_free(outputs);
        let program = cse::cse(self.pool, outputs);
        let (lets, outs) = tokens::emit(self.pool, &program, &read);
        self.stmts.push(lets);
        outs
    }

    /// Bind symbol `sym` to `value` (a tokens expression of type f64).
    pub fn define(&mut self, sym: Expr, value: TokenStream) {
        let id = ident(
            self.pool
                .symbol_name(sym)
                .expect("only symbols are defined"),
        );
        self.stmts.push(quote! { let #id: f64 = #value; });
        self.bound.insert(sym);
    }

    /// Append a raw statement.
    pub fn push(&mut self, stmt: TokenStream) {
        self.stmts.push(stmt);
    }

    /// The statements so far.
    pub fn finish(self) -> TokenStream {
        let stmts = self.stmts;
        quote! { #(#stmts)* }
    }
}
