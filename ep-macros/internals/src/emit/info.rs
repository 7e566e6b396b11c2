//! The `SystemInfo` static every generated system returns from `info()`, written from the
//! metadata's one description ([`crate::methods::info`]).

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::body::f64_lit;
use crate::methods::info::Info;

/// `static INFO: SystemInfo = ..; &INFO`
pub fn info_tokens(info: &Info) -> TokenStream {
    let variant = Ident::new(info.legendre.name(), Span::call_site());
    let legendre = quote!(::ep_core::LegendreInversion::#variant);
    let (unicode, lagrangian_unicode) = (&info.equations_unicode, &info.lagrangian_unicode);
    let rows = info.matrices.iter().map(|m| {
        let entries = m.iter().map(|&v| f64_lit(v));
        quote!(&[#(#entries),*])
    });
    let matrices = quote!(&[#(#rows),*]);
    let group_dim = info.group_dim;
    let name = &info.name;
    let algebra = info.algebra;
    let basis = &info.basis;
    let sc = info.structure_constants.iter().map(|&(i, j, k, c)| {
        let v = f64_lit(c);
        quote!((#i, #j, #k, #v))
    });
    let velocity = &info.velocity;
    let momentum = &info.momentum;
    let advected = info.advected.iter().map(|q| {
        let (qn, comps, rep_name) = (&q.name, &q.components, q.rep_name);
        let entries = q.rep.iter().map(|&(i, r, s, v)| {
            let v = f64_lit(v);
            quote!((#i, #r, #s, #v))
        });
        quote! {
            ::ep_core::AdvectedInfo {
                name: #qn,
                components: &[#(#comps),*],
                rep_name: #rep_name,
                rep: &[#(#entries),*],
            }
        }
    });
    let params = &info.parameters;
    let state = &info.state;
    let group = &info.group;
    let conserved = &info.conserved;
    let declaration = &info.declaration;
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
            declaration: #declaration,
        };
        &INFO
    }
}
