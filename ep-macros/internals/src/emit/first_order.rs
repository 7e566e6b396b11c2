//! Emission for a first-order Lagrangian: `impl ::ep_core::FirstOrder<A, D>` with the
//! constraint `K(a) xi = b(a)`, the momentum `mu(a)`, the advection, the gauge, and the partial
//! derivatives `∂R/∂a`, `∂(-xi.a)/∂a`, `∂(-xi.a)/∂xi` that the flow's exact Jacobian is built
//! from (one CSE over all three; only nonzero entries are assigned, in index order). With
//! `group = [..]` the trait's `a` is the configuration (advected components, then the group
//! entries), whose "advection" includes `g rho(xi)`: the flow then carries g inside `a`
//! (`ep_core::FirstOrderFlow` with `G = 0`).

use super::body::{f64_lit, ident, lit, straight_line};
use super::info::{info_tokens, InfoParts};
use super::sources::{self, Sources};
use super::text;
use crate::checked::CheckedSystem;
use crate::derive::FirstOrderDerived;
use crate::symbolic::Expr;
use proc_macro2::TokenStream;
use quote::quote;

pub fn emit(decl: &CheckedSystem, mut d: FirstOrderDerived) -> TokenStream {
    let item = &decl.item;
    let name = &decl.name;
    let n = d.syms.velocity.len();
    // The trait's `a` is the configuration: advected components, then group entries.
    let configuration = d.syms.configuration();
    let m = configuration.len();
    let (nl, ml) = (lit(n), lit(m));
    let a_src = sources::fields_and(decl, &d.syms, &[("a", &configuration)]);
    let axi_src = sources::fields_and(
        decl,
        &d.syms,
        &[("a", &configuration), ("xi", &d.syms.velocity)],
    );

    let mut outputs: Vec<Expr> = d.forms.constraint.iter().flatten().copied().collect();
    outputs.extend(d.forms.offset.iter().copied());
    let (k_stmts, k_outs) = straight_line(&mut d.pool, &a_src, &outputs);
    let (k_entries, b_entries) = k_outs.split_at(n * n);
    let momentum = d.forms.momentum.clone();
    let (mu_stmts, mu_outs) = straight_line(&mut d.pool, &a_src, &momentum);
    let advection = d.forms.advection.clone();
    let (adv_stmts, adv_outs) = straight_line(&mut d.pool, &axi_src, &advection);
    let (partial_stmts, partial_sets) = partials(&mut d, &axi_src);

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
            momenta_in_state: false,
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

/// The statements computing the nonzero partial derivatives and the assignments
/// `__ep_p.<matrix>[(r, c)] = ..;`, in the order constraint, advection in a, advection in xi,
/// each row-major (deterministic).
fn partials(d: &mut FirstOrderDerived, sources: &Sources) -> (TokenStream, Vec<TokenStream>) {
    let blocks: [(&str, &Vec<Vec<Expr>>); 3] = [
        ("constraint_a", &d.forms.residual_da),
        ("advection_a", &d.forms.advection_da),
        ("advection_xi", &d.forms.advection_dxi),
    ];
    let mut targets = Vec::new();
    let mut outputs = Vec::new();
    for (name, matrix) in blocks {
        for (r, row) in matrix.iter().enumerate() {
            for (c, &e) in row.iter().enumerate() {
                if !d.pool.is_zero_node(e) {
                    targets.push((ident(name), r, c));
                    outputs.push(e);
                }
            }
        }
    }
    let (stmts, outs) = straight_line(&mut d.pool, sources, &outputs);
    let sets = targets
        .iter()
        .zip(&outs)
        .map(|((name, r, c), out)| quote! { __ep_p.#name[(#r, #c)] = #out; })
        .collect();
    (stmts, sets)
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
