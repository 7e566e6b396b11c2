//! Emission for a regular Lagrangian: `impl ::ep_core::LiePoisson<N>` and
//! `impl ::ep_core::EulerPoincare<N>`, one small function per generated method, plus the hidden
//! velocity solve and the self-test module.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::{ident, lit, straight_line, Body};
use super::info::{info_tokens, InfoParts};
use super::sources::{self, Sources};
use super::{params, self_tests, text, velocity};
use crate::checked::{display_name, CheckedSystem};
use crate::derive::{Derived, Inverse};
use crate::symbolic::{Expr, Pool};

/// The `SVector<f64, N>` and `SMatrix<f64, N, N>` types of the state.
pub(super) struct StateTypes {
    pub(super) vector: TokenStream,
    pub(super) matrix: TokenStream,
}

impl StateTypes {
    /// The types for a state of length `big_n`.
    pub(super) fn new(big_n: usize) -> Self {
        let bl = lit(big_n);
        StateTypes {
            vector: quote!(::ep_core::nalgebra::SVector<f64, #bl>),
            matrix: quote!(::ep_core::nalgebra::SMatrix<f64, #bl, #bl>),
        }
    }
}

/// One `LiePoisson` method body over the state `x`: the velocity prologue (with `d xi / d x`
/// when `with_dxi`) if `with_velocity`, then `outputs`; the statements and one expression per
/// output.
pub(super) fn state_body(
    d: &mut Derived,
    sources: &Sources,
    with_velocity: bool,
    with_dxi: bool,
    outputs: &[Expr],
) -> (TokenStream, Vec<TokenStream>) {
    let Derived {
        pool,
        syms,
        legendre,
        ..
    } = d;
    let source = |_: &Pool, e: Expr| sources.get(&e).cloned();
    let mut body = Body::new(pool, &source);
    if with_velocity {
        velocity::prologue(&mut body, syms, legendre, with_dxi);
    }
    let outs = body.compute(outputs);
    (body.finish(), outs)
}

fn rhs_method(d: &mut Derived, state: &Sources, ty: &StateTypes) -> TokenStream {
    let outputs = d.rhs.clone();
    let (stmts, outs) = state_body(d, state, true, false, &outputs);
    let vector = &ty.vector;
    quote! {
        #[inline]
        fn rhs(&self, x: &#vector) -> #vector {
            #stmts
            <#vector>::from([#(#outs),*])
        }
    }
}

/// The statements of the Jacobian's body and the assignments of its nonzero entries to
/// `__ep_j` (`sources` reads the state, and the inputs and time of a controlled system).
pub(super) fn jacobian_body(d: &mut Derived, sources: &Sources) -> (TokenStream, TokenStream) {
    let exprs: Vec<Expr> = d.jacobian.entries.iter().map(|&(_, _, e)| e).collect();
    let reads_velocity = d.jacobian.reads_velocity;
    let (stmts, outs) = state_body(d, sources, reads_velocity, true, &exprs);
    let sets = d
        .jacobian
        .entries
        .iter()
        .zip(&outs)
        .map(|(&(r, c, _), out)| quote! { __ep_j[(#r, #c)] = #out; });
    (stmts, quote! { #(#sets)* })
}

/// Only the nonzero entries are assigned.
fn jacobian_method(d: &mut Derived, state: &Sources, ty: &StateTypes) -> TokenStream {
    let (stmts, sets) = jacobian_body(d, state);
    let (vector, matrix) = (&ty.vector, &ty.matrix);
    quote! {
        #[inline]
        fn jacobian(&self, x: &#vector) -> #matrix {
            #stmts
            let mut __ep_j = <#matrix>::zeros();
            #sets
            __ep_j
        }
    }
}

pub(super) fn energy_method(d: &mut Derived, state: &Sources, ty: &StateTypes) -> TokenStream {
    let energy = d.energy;
    let (stmts, outs) = state_body(d, state, true, false, &[energy]);
    let (vector, out) = (&ty.vector, &outs[0]);
    quote! {
        fn energy(&self, x: &#vector) -> f64 {
            #stmts
            #out
        }
    }
}

/// `power(x) = <f, xi>` and `has_force() = true` for a forced system (the trait's defaults, 0
/// and `false`, otherwise).
fn power_method(
    decl: &CheckedSystem,
    d: &mut Derived,
    state: &Sources,
    ty: &StateTypes,
) -> TokenStream {
    if decl.force.is_empty() {
        return TokenStream::new();
    }
    let power = d.power;
    let (stmts, outs) = state_body(d, state, true, false, &[power]);
    let (vector, out) = (&ty.vector, &outs[0]);
    quote! {
        fn power(&self, x: &#vector) -> f64 {
            #stmts
            #out
        }

        fn has_force(&self) -> bool {
            true
        }
    }
}

pub(super) fn conserved_methods(
    decl: &CheckedSystem,
    d: &mut Derived,
    state: &Sources,
    ty: &StateTypes,
) -> TokenStream {
    let invariants = d.invariants.clone();
    let (stmts, outs) = state_body(d, state, false, false, &invariants);
    let names: Vec<String> = decl
        .conserved
        .iter()
        .map(|c| display_name(&c.name))
        .collect();
    let vector = &ty.vector;
    quote! {
        fn conserved(&self, x: &#vector) -> ::std::vec::Vec<f64> {
            #stmts
            ::std::vec![#(#outs),*]
        }

        fn conserved_names(&self) -> &'static [&'static str] {
            &[#(#names),*]
        }
    }
}

pub(super) fn velocity_method(
    decl: &CheckedSystem,
    d: &mut Derived,
    state: &Sources,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, _) = state_body(d, state, true, false, &[]);
    let names = decl.velocity.iter().map(|v| ident(&v.to_string()));
    let vector = &ty.vector;
    quote! {
        fn velocity(&self, x: &#vector) -> ::std::vec::Vec<f64> {
            #stmts
            ::std::vec![#(#names),*]
        }
    }
}

/// `coadjoint_generator(x)`: `(xi, dl/da)` at the state, the algebra element a coadjoint-orbit
/// method steps by (zeros pad any further state entries), and `system_info()`.
fn orbit_methods(
    decl: &CheckedSystem,
    d: &mut Derived,
    state: &Sources,
    ty: &StateTypes,
    big_n: usize,
) -> TokenStream {
    let gradient = d.advected_gradient.clone();
    let (stmts, outs) = state_body(d, state, true, false, &gradient);
    let xi = decl.velocity.iter().map(|v| ident(&v.to_string()));
    let padding = (decl.velocity.len() + outs.len()..big_n).map(|_| quote!(0.0));
    let vector = &ty.vector;
    let bl = lit(big_n);
    quote! {
        fn coadjoint_generator(&self, x: &#vector) -> ::core::option::Option<#vector> {
            #stmts
            ::core::option::Option::Some(<#vector>::from([#(#xi,)* #(#outs,)* #(#padding),*]))
        }

        fn system_info(&self) -> ::core::option::Option<&'static ::ep_core::SystemInfo> {
            ::core::option::Option::Some(<Self as ::ep_core::EulerPoincare<#bl>>::info(self))
        }
    }
}

/// `lagrangian(xi, a)` and `momentum(xi, a)`: the declared `l` and its Legendre map (`a` the
/// state after the momenta: advected components, then group entries).
fn lagrangian_methods(decl: &CheckedSystem, d: &mut Derived) -> TokenStream {
    let configuration = d.syms.configuration();
    let slices = sources::fields_and(
        decl,
        &d.syms,
        &[("xi", &d.syms.velocity), ("a", &configuration)],
    );
    let (lag_stmts, lag_outs) = straight_line(&mut d.pool, &slices, &[d.lagrangian]);
    let lag_out = &lag_outs[0];
    let momentum_map = d.legendre.momentum_map.clone();
    let (mom_stmts, mom_outs) = straight_line(&mut d.pool, &slices, &momentum_map);
    quote! {
        /// `xi` has the algebra's dimension and `a` the advected components then the group
        /// entries (the state after the momenta).
        fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
            #lag_stmts
            #lag_out
        }

        fn momentum(&self, xi: &[f64], a: &[f64]) -> ::std::vec::Vec<f64> {
            #mom_stmts
            ::std::vec![#(#mom_outs),*]
        }
    }
}

fn ad_star_method(decl: &CheckedSystem, d: &mut Derived) -> TokenStream {
    let slices = sources::fields_and(
        decl,
        &d.syms,
        &[("xi", &d.syms.velocity), ("mu", &d.syms.momentum)],
    );
    let ad_star = d.ad_star.clone();
    let (stmts, outs) = straight_line(&mut d.pool, &slices, &ad_star);
    quote! {
        fn ad_star(&self, xi: &[f64], mu: &[f64]) -> ::std::vec::Vec<f64> {
            #stmts
            ::std::vec![#(#outs),*]
        }
    }
}

/// `parameters()` and `set_parameter(name, value)` over the struct's fields (each arm returns,
/// so a struct without fields has no unreachable code).
fn parameter_methods(decl: &CheckedSystem) -> TokenStream {
    let params: Vec<String> = decl.fields.iter().map(display_name).collect();
    let fields = &decl.fields;
    quote! {
        fn parameters(&self) -> ::std::vec::Vec<(&'static str, f64)> {
            ::std::vec![#((#params, self.#fields)),*]
        }

        fn set_parameter(&mut self, name: &str, value: f64) -> ::core::result::Result<(), ::ep_core::Error> {
            match name {
                #(#params => {
                    self.#fields = value;
                    ::core::result::Result::Ok(())
                })*
                _ => ::core::result::Result::Err(::ep_core::Error::UnknownParameter { name: name.to_string() }),
            }
        }
    }
}

/// The `static INFO: SystemInfo` of the declaration and a reference to it.
pub(super) fn info_static(decl: &CheckedSystem, d: &Derived) -> TokenStream {
    let legendre = match d.legendre.inverse {
        Inverse::Explicit(_) => quote!(::ep_core::LegendreInversion::Explicit),
        Inverse::Solve { quadratic: true } => quote!(::ep_core::LegendreInversion::LinearSolve),
        Inverse::Solve { quadratic: false } => quote!(::ep_core::LegendreInversion::Newton),
    };
    let unicode = text::equations_unicode(decl, d);
    let lagrangian_unicode = text::unicode(&d.pool, d.lagrangian);
    info_tokens(
        decl,
        &InfoParts {
            legendre,
            unicode: &unicode,
            lagrangian_unicode: &lagrangian_unicode,
            momenta_in_state: true,
        },
    )
}

fn info_method(decl: &CheckedSystem, d: &Derived) -> TokenStream {
    let info = info_static(decl, d);
    quote! {
        fn info(&self) -> &'static ::ep_core::SystemInfo {
            #info
        }
    }
}

/// The generated items for a regular declaration.
pub fn emit(decl: &CheckedSystem, mut d: Derived) -> TokenStream {
    let (item, name) = (&decl.item, &decl.name);
    let big_n = decl.state_len();
    let bl = lit(big_n);
    let ty = StateTypes::new(big_n);
    let state = sources::state(decl, &d.syms);
    let latex = text::equations_latex(decl, &d);
    let rhs = rhs_method(&mut d, &state, &ty);
    let jacobian = jacobian_method(&mut d, &state, &ty);
    let energy = energy_method(&mut d, &state, &ty);
    let power = power_method(decl, &mut d, &state, &ty);
    let param_jacobian = params::param_jacobian_impl(decl, &mut d, &state);
    let conserved = conserved_methods(decl, &mut d, &state, &ty);
    let velocity = velocity_method(decl, &mut d, &state, &ty);
    let orbit = orbit_methods(decl, &mut d, &state, &ty, big_n);
    let lagrangian = lagrangian_methods(decl, &mut d);
    let ad_star = ad_star_method(decl, &mut d);
    let parameters = parameter_methods(decl);
    let solve_items = velocity::solve_items(decl, &mut d);
    let info = info_method(decl, &d);
    let self_tests = if decl.self_tests {
        self_tests::module(decl, big_n)
    } else {
        TokenStream::new()
    };
    quote! {
        #item

        #solve_items

        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl ::ep_core::LiePoisson<#bl> for #name {
            #rhs
            #jacobian
            #energy
            #power
            #conserved
            #velocity
            #orbit

            fn equations_latex(&self) -> &'static str {
                #latex
            }
        }

        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl ::ep_core::EulerPoincare<#bl> for #name {
            #info
            #lagrangian
            #ad_star
            #parameters
        }

        #param_jacobian

        #self_tests
    }
}
