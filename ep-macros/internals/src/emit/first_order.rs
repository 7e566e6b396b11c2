//! Emission for a first-order Lagrangian: `impl ::ep_core::FirstOrder<A, D>` with the
//! constraint `K(a) xi = b(a)`, the momentum `mu(a)`, the advection and the gauge.

use super::body::Body;
use super::{f64_lit, info_tokens, lit, text, InfoParts, Sources};
use crate::derive::FirstOrderDerived;
use crate::model::SystemDecl;
use crate::symbolic::{Expr, Pool};
use proc_macro2::TokenStream;
use quote::quote;

fn body(pool: &mut Pool, sources: &Sources, outputs: &[Expr]) -> (TokenStream, Vec<TokenStream>) {
    let source = |_: &Pool, e: Expr| sources.get(&e).cloned();
    let mut b = Body::new(pool, &source);
    let outs = b.compute(outputs);
    (b.finish(), outs)
}

pub fn emit(decl: &SystemDecl, mut d: FirstOrderDerived) -> TokenStream {
    let item = &decl.item;
    let name = &decl.name;
    let n = d.syms.velocity.len();
    let m = d.syms.advected.len();
    let (nl, ml) = (lit(n), lit(m));
    let mut a_src = field_sources_fo(decl, &d);
    for (i, &s) in d.syms.advected.iter().enumerate() {
        a_src.insert(s, quote!(a[#i]));
    }
    let mut axi_src = a_src.clone();
    for (i, &s) in d.syms.velocity.iter().enumerate() {
        axi_src.insert(s, quote!(xi[#i]));
    }

    let mut outputs: Vec<Expr> = d.forms.constraint.iter().flatten().copied().collect();
    outputs.extend(d.forms.offset.iter().copied());
    let (k_stmts, k_outs) = body(&mut d.pool, &a_src, &outputs);
    let (k_entries, b_entries) = k_outs.split_at(n * n);
    let momentum = d.forms.momentum.clone();
    let (mu_stmts, mu_outs) = body(&mut d.pool, &a_src, &momentum);
    let advection = d.forms.advection.clone();
    let (adv_stmts, adv_outs) = body(&mut d.pool, &axi_src, &advection);

    let gauge: Vec<TokenStream> = decl
        .gauge
        .iter()
        .map(|g| {
            let i = g.index;
            let v = f64_lit(g.value.to_f64());
            quote!((#i, #v))
        })
        .collect();
    let latex = text::first_order_latex(decl, &mut d);
    let unicode = text::first_order_unicode(decl, &mut d);
    let lagrangian_unicode = text::unicode(&d.pool, d.lagrangian);
    let info = info_tokens(
        decl,
        &InfoParts {
            legendre: quote!(::ep_core::LegendreInversion::FirstOrder),
            unicode: &unicode,
            lagrangian_unicode: &lagrangian_unicode,
        },
    );
    let av = quote!(::ep_core::nalgebra::SVector<f64, #ml>);
    let xv = quote!(::ep_core::nalgebra::SVector<f64, #nl>);
    let km = quote!(::ep_core::nalgebra::SMatrix<f64, #nl, #nl>);
    quote! {
        #item

        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl ::ep_core::FirstOrder<#ml, #nl> for #name {
            fn constraint(&self, a: &#av) -> (#km, #xv) {
                #k_stmts
                (
                    <#km>::from_row_slice(&[#(#k_entries),*]),
                    <#xv>::from([#(#b_entries),*]),
                )
            }

            fn momentum(&self, a: &#av) -> #xv {
                #mu_stmts
                <#xv>::from([#(#mu_outs),*])
            }

            fn advection(&self, a: &#av, xi: &#xv) -> #av {
                #adv_stmts
                <#av>::from([#(#adv_outs),*])
            }

            fn gauge(&self) -> &'static [(usize, f64)] {
                &[#(#gauge),*]
            }

            fn info(&self) -> &'static ::ep_core::SystemInfo {
                #info
            }

            fn equations_latex(&self) -> &'static str {
                #latex
            }
        }
    }
}

fn field_sources_fo(decl: &SystemDecl, d: &FirstOrderDerived) -> Sources {
    decl.fields
        .iter()
        .zip(&d.syms.fields)
        .map(|(f, &s)| (s, quote!(self.#f)))
        .collect()
}
