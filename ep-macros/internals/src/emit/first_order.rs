//! Emission for a first-order Lagrangian: `impl ::ep_core::FirstOrder<A, D>` with the
//! constraint `K(a) xi = b(a)`, the momentum `mu(a)`, the advection, the gauge, and the partial
//! derivatives `∂R/∂a`, `∂(-xi.a)/∂a`, `∂(-xi.a)/∂xi` that the flow's exact Jacobian is built
//! from (one CSE over all three; only nonzero entries are assigned, in index order). With
//! `group = [..]` the trait's `a` is the configuration (advected components, then the group
//! entries), whose "advection" includes `g rho(xi)`: the flow then carries g inside `a`
//! (`ep_core::FirstOrderFlow` with `G = 0`).

use super::body::{f64_lit, ident, lit, straight_line};
use super::info::info_tokens;
use super::sources;
use crate::checked::CheckedSystem;
use crate::derive::FirstOrderDerived;
use crate::methods::{self, info, Method};
use proc_macro2::TokenStream;
use quote::quote;

/// The body of method `m`: its inputs read as its description says, no prologue.
fn body_of(
    decl: &CheckedSystem,
    d: &mut FirstOrderDerived,
    m: &Method,
) -> (TokenStream, Vec<TokenStream>) {
    let sources = sources::of(decl, &d.syms, &m.inputs);
    straight_line(&mut d.pool, &sources, &m.outputs)
}

pub fn emit(decl: &CheckedSystem, mut d: FirstOrderDerived) -> TokenStream {
    let item = &decl.item;
    let name = &decl.name;
    let n = d.syms.velocity.len();
    // The trait's `a` is the configuration: advected components, then group entries.
    let m = d.syms.configuration().len();
    let (nl, ml) = (lit(n), lit(m));
    let methods = methods::first_order(&d);

    let (k_stmts, k_outs) = body_of(decl, &mut d, &methods.constraint);
    let (k_entries, b_entries) = k_outs.split_at(n * n);
    let (mu_stmts, mu_outs) = body_of(decl, &mut d, &methods.momentum);
    let (adv_stmts, adv_outs) = body_of(decl, &mut d, &methods.advection);
    let (partial_stmts, partial_outs) = body_of(decl, &mut d, &methods.partials);
    let partial_sets =
        methods
            .partials_at
            .iter()
            .zip(&partial_outs)
            .map(|((target, r, c), out)| {
                let field = ident(target.field());
                quote! { __ep_p.#field[(#r, #c)] = #out; }
            });

    let gauge: Vec<TokenStream> = decl
        .gauge
        .iter()
        .map(|g| {
            let i = g.index;
            let v = f64_lit(g.value.to_f64());
            quote!((#i, #v))
        })
        .collect();
    let latex = methods::text::first_order_latex(decl, &mut d);
    let info = info_tokens(&info::first_order(decl, &mut d));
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

            fn partial_derivatives(
                &self,
                a: &#av,
                xi: &#xv,
            ) -> ::core::option::Option<::ep_core::first_order::FirstOrderPartials<#ml, #nl>> {
                #partial_stmts
                let mut __ep_p = ::ep_core::first_order::FirstOrderPartials::<#ml, #nl>::zeros();
                #(#partial_sets)*
                ::core::option::Option::Some(__ep_p)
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

#[cfg(test)]
mod tests {
    use proc_macro2::TokenStream;
    use quote::ToTokens;

    /// Each `#[euler_poincare]` declaration of ep-systems' spinning module (the first-order
    /// systems), as the attribute's tokens and the item without it, named by the struct.
    fn spinning_declarations() -> Vec<(String, TokenStream, TokenStream)> {
        let file = syn::parse_file(include_str!(
            "../../../../ep-systems/src/relativistic/spinning.rs"
        ))
        .expect("spinning.rs parses");
        file.items
            .into_iter()
            .filter_map(|item| {
                let syn::Item::Struct(mut s) = item else {
                    return None;
                };
                let at = s
                    .attrs
                    .iter()
                    .position(|a| a.path().is_ident("euler_poincare"))?;
                let syn::Meta::List(list) = s.attrs.remove(at).meta else {
                    return None;
                };
                Some((s.ident.to_string(), list.tokens, s.into_token_stream()))
            })
            .collect()
    }

    /// The text of the generated `partial_derivatives` method.
    fn partials_text(expansion: &str) -> &str {
        let start = expansion
            .find("fn partial_derivatives")
            .expect("partial_derivatives is emitted");
        let len = expansion[start..].find("fn gauge").expect("gauge follows");
        &expansion[start..start + len]
    }

    /// Two expansions of the same declaration give the same tokens (no hash-map order or
    /// other run-to-run state leaks into the output), including the partial derivatives.
    #[test]
    fn first_order_expansion_is_deterministic() {
        let decls = spinning_declarations();
        let names: Vec<&str> = decls.iter().map(|(n, _, _)| n.as_str()).collect();
        assert_eq!(names, ["FreeSpinningParticle", "ReducedChargedParticle"]);
        for (name, attr, item) in decls {
            let first = crate::expand(attr.clone(), item.clone()).to_string();
            let second = crate::expand(attr, item).to_string();
            assert!(!first.contains("compile_error"), "{name}: {first}");
            let partials = partials_text(&first);
            println!(
                "{name}: expansion {} bytes, partial_derivatives {} bytes, {} lets, {} entries",
                first.len(),
                partials.len(),
                partials.matches("let ").count(),
                partials.matches("__ep_p .").count(),
            );
            assert!(first == second, "{name}: two expansions differ");
        }
    }
}
