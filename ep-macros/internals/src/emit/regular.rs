//! Emission for a regular Lagrangian: `impl ::ep_core::LiePoisson<N>` and
//! `impl ::ep_core::EulerPoincare<N>`, one small function per generated method, plus the hidden
//! velocity solve and the self-test module.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::lit;
use super::info::info_tokens;
use super::method;
use super::sources;
use super::{params, self_tests, velocity};
use crate::checked::{display_name, CheckedSystem};
use crate::derive::Derived;
use crate::methods::{self, info, Method, RegularMethods};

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

/// The body of method `m` of `methods`, its inputs read as its description says.
pub(super) fn body_of(
    decl: &CheckedSystem,
    d: &mut Derived,
    methods: &RegularMethods,
    m: &Method,
) -> (TokenStream, Vec<TokenStream>) {
    let sources = sources::of(decl, &d.syms, &m.inputs);
    method::body(d, &methods.velocity_form, &sources, m)
}

fn rhs_method(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.rhs);
    let vector = &ty.vector;
    quote! {
        #[inline]
        fn rhs(&self, x: &#vector) -> #vector {
            #stmts
            <#vector>::from([#(#outs),*])
        }
    }
}

/// The assignments of the Jacobian's nonzero entries `outs` to `__ep_j`.
pub(super) fn jacobian_sets(m: &RegularMethods, outs: &[TokenStream]) -> TokenStream {
    let sets = m
        .jacobian_at
        .iter()
        .zip(outs)
        .map(|(&(r, c), out)| quote! { __ep_j[(#r, #c)] = #out; });
    quote! { #(#sets)* }
}

/// Only the nonzero entries are assigned.
fn jacobian_method(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.jacobian);
    let sets = jacobian_sets(m, &outs);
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

pub(super) fn energy_method(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.energy);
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
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let Some(power) = &m.power else {
        return TokenStream::new();
    };
    let (stmts, outs) = body_of(decl, d, m, power);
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
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.conserved);
    let names = &m.conserved_names;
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
    m: &RegularMethods,
    ty: &StateTypes,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.velocity);
    let vector = &ty.vector;
    quote! {
        fn velocity(&self, x: &#vector) -> ::std::vec::Vec<f64> {
            #stmts
            ::std::vec![#(#outs),*]
        }
    }
}

/// `coadjoint_generator(x)`: `(xi, dl/da)` at the state, the algebra element a coadjoint-orbit
/// method steps by (zeros pad any further state entries), and `system_info()`.
fn orbit_methods(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
    ty: &StateTypes,
    big_n: usize,
) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.coadjoint_generator);
    let xi = decl
        .velocity
        .iter()
        .map(|v| super::body::ident(&v.to_string()));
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
fn lagrangian_methods(decl: &CheckedSystem, d: &mut Derived, m: &RegularMethods) -> TokenStream {
    let (lag_stmts, lag_outs) = body_of(decl, d, m, &m.lagrangian);
    let lag_out = &lag_outs[0];
    let (mom_stmts, mom_outs) = body_of(decl, d, m, &m.momentum);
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

fn ad_star_method(decl: &CheckedSystem, d: &mut Derived, m: &RegularMethods) -> TokenStream {
    let (stmts, outs) = body_of(decl, d, m, &m.ad_star);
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

fn info_method(decl: &CheckedSystem, d: &Derived) -> TokenStream {
    let info = info_tokens(&info::regular(decl, d));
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
    let m = methods::regular(decl, &d);
    let latex = methods::text::equations_latex(decl, &d);
    let rhs = rhs_method(decl, &mut d, &m, &ty);
    let jacobian = jacobian_method(decl, &mut d, &m, &ty);
    let energy = energy_method(decl, &mut d, &m, &ty);
    let power = power_method(decl, &mut d, &m, &ty);
    let param_jacobian = params::param_jacobian_impl(decl, &mut d, &m);
    let conserved = conserved_methods(decl, &mut d, &m, &ty);
    let velocity = velocity_method(decl, &mut d, &m, &ty);
    let orbit = orbit_methods(decl, &mut d, &m, &ty, big_n);
    let lagrangian = lagrangian_methods(decl, &mut d, &m);
    let ad_star = ad_star_method(decl, &mut d, &m);
    let parameters = parameter_methods(decl);
    let solve_items = velocity::solve_items(decl, &mut d, &m.velocity_form);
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
