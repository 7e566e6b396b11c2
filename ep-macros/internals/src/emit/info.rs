//! The `SystemInfo` static every generated system returns from `info()`: names, structure
//! constants, representations and the printed equations, for regular and first-order systems.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::f64_lit;
use crate::checked::{display_name, CheckedSystem};

/// The parts of `SystemInfo` that depend on the derivation.
pub struct InfoParts<'a> {
    /// The `ep_core::LegendreInversion` variant.
    pub legendre: TokenStream,
    /// The equations in Unicode.
    pub unicode: &'a str,
    /// The Lagrangian in Unicode.
    pub lagrangian_unicode: &'a str,
    /// Whether the state starts with the momenta: true on the regular path; the first-order
    /// path's state is the configuration alone (advected components, then group entries),
    /// since its momentum is a function of the configuration.
    pub momenta_in_state: bool,
}

/// The defining matrices of a built-in algebra, or the group representation a declared one
/// gave in `group(names = [..], rep(..))`, as `(&[&[f64]], group_dim)` tokens.
fn matrices_tokens(decl: &CheckedSystem) -> (TokenStream, usize) {
    let from_group = decl.group.as_ref().map(|g| &g.generators);
    let Some(ms) = decl.algebra.matrices.as_ref().or(from_group) else {
        return (quote!(&[]), 0);
    };
    let g = ms.first().map_or(0, Vec::len);
    let rows: Vec<TokenStream> = ms
        .iter()
        .map(|m| {
            let entries = m.iter().flatten().map(|v| f64_lit(v.to_f64()));
            quote!(&[#(#entries),*])
        })
        .collect();
    (quote!(&[#(#rows),*]), g)
}

/// The nonzero structure constants as `(i, j, k, c_ij^k)` tokens.
fn structure_tokens(decl: &CheckedSystem) -> Vec<TokenStream> {
    let n = decl.algebra.dim();
    let mut sc = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for (k, c) in decl.algebra.structure[i][j].iter().enumerate() {
                if !c.is_zero() {
                    let v = f64_lit(c.to_f64());
                    sc.push(quote!((#i, #j, #k, #v)));
                }
            }
        }
    }
    sc
}

/// One `AdvectedInfo` per advected quantity, with the nonzero entries of its representation.
fn advected_tokens(decl: &CheckedSystem) -> Vec<TokenStream> {
    decl.advected
        .iter()
        .map(|q| {
            let qn = display_name(&q.name);
            let comps: Vec<String> = q.components.iter().map(display_name).collect();
            let rep_name = q.representation.name();
            let mut entries = Vec::new();
            for (i, m) in q.rep.iter().enumerate() {
                for (r, row) in m.iter().enumerate() {
                    for (s, v) in row.iter().enumerate() {
                        if !v.is_zero() {
                            let v = f64_lit(v.to_f64());
                            entries.push(quote!((#i, #r, #s, #v)));
                        }
                    }
                }
            }
            quote! {
                ::ep_core::AdvectedInfo {
                    name: #qn,
                    components: &[#(#comps),*],
                    rep_name: #rep_name,
                    rep: &[#(#entries),*],
                }
            }
        })
        .collect()
}

/// `static INFO: SystemInfo = ..; &INFO`
pub fn info_tokens(decl: &CheckedSystem, parts: &InfoParts) -> TokenStream {
    let (unicode, lagrangian_unicode) = (parts.unicode, parts.lagrangian_unicode);
    let legendre = &parts.legendre;
    let (matrices, group_dim) = matrices_tokens(decl);
    let name = display_name(&decl.name);
    let algebra = decl.algebra.kind.name();
    let names = |ids: &[syn::Ident]| -> Vec<String> { ids.iter().map(display_name).collect() };
    let basis = names(&decl.algebra.basis);
    let sc = structure_tokens(decl);
    let velocity = names(&decl.velocity);
    let momentum = names(&decl.momentum);
    let advected = advected_tokens(decl);
    let params = names(&decl.fields);
    let state: Vec<String> = if parts.momenta_in_state {
        decl.state_names()
    } else {
        decl.state_names().split_off(decl.momentum.len())
    };
    let group = names(decl.group_names());
    let conserved: Vec<String> = decl
        .conserved
        .iter()
        .map(|c| display_name(&c.name))
        .collect();
    quote! {
        static INFO: ::ep_core::SystemInfo = ::ep_core::SystemInfo {
            name: #name,
            algebra: #algebra,
            basis: &[#(#basis),*],
            structure_constants: &[#(#sc),*],
            velocity: &[#(#velocity),*],
            momentum: &[#(#momentum),*],
            advected: &[#(#advected),*],
            group: &[#(#group),*],
            parameters: &[#(#params),*],
            state: &[#(#state),*],
            conserved: &[#(#conserved),*],
            legendre: #legendre,
            equations_unicode: #unicode,
            lagrangian_unicode: #lagrangian_unicode,
            matrices: #matrices,
            group_dim: #group_dim,
        };
        &INFO
    }
}
