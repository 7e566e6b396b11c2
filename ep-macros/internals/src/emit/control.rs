//! Emission for a system whose force reads inputs or the time: `impl
//! ::ep_core::ControlSystem<N, U>` and `impl ::ep_core::ControlParamJacobian<N, U, P>` instead
//! of `LiePoisson<N>`, `EulerPoincare<N>` and `ParamJacobian<N, P>` (which have no `t` and `u`).
//!
//! The bodies are those of a regular system with two more sources: the input `u_k` is read as
//! `__ep_u[k]` and the time as `__ep_t` (names no field can shadow). The energy, the invariants
//! and the velocity read neither, so they are emitted exactly as for a `LiePoisson` system.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::lit;
use super::info::info_tokens;
use super::method;
use super::regular::{self, StateTypes};
use super::sources::{self, Sources};
use super::{params, self_tests, velocity};
use crate::checked::{display_name, CheckedSystem};
use crate::derive::Derived;
use crate::methods::{self, info, RegularMethods};

/// The state sources plus the inputs (`__ep_u[k]`) and, if the force reads it, the time.
fn forced_sources(decl: &CheckedSystem, d: &Derived, state: &Sources) -> Sources {
    let mut forced = state.clone();
    for (k, &u) in d.syms.input.iter().enumerate() {
        forced.insert(u, quote!(__ep_u[#k]));
    }
    if decl.uses_time {
        forced.insert(d.syms.time, quote!(__ep_t));
    }
    forced
}

/// `rhs(t, x, u)`, `jacobian(t, x, u)`, `input_jacobian(t, x, u)` and `power(t, x, u)`.
fn forced_methods(
    d: &mut Derived,
    m: &RegularMethods,
    forced: &Sources,
    ty: &StateTypes,
    input_vector: &TokenStream,
    input_matrix: &TokenStream,
) -> TokenStream {
    let (vector, matrix) = (&ty.vector, &ty.matrix);
    let form = &m.velocity_form;
    let (rhs_stmts, rhs_outs) = method::body(d, form, forced, &m.rhs);
    let (jac_stmts, jac_outs) = method::body(d, form, forced, &m.jacobian);
    let jac_sets = regular::jacobian_sets(m, &jac_outs);
    let (b_stmts, b_outs) = method::body(d, form, forced, &m.input_jacobian);
    let b_sets = m
        .input_jacobian_at
        .iter()
        .zip(&b_outs)
        .map(|(&(r, c), out)| quote! { __ep_b[(#r, #c)] = #out; })
        .collect::<Vec<_>>();
    // A controlled system's force reads its inputs or the time, so it has one.
    let (power_stmts, power_out) = match &m.power {
        Some(power) => {
            let (stmts, mut outs) = method::body(d, form, forced, power);
            (stmts, outs.pop().unwrap_or_else(|| quote!(0.0)))
        }
        None => (TokenStream::new(), quote!(0.0)),
    };
    quote! {
        #[inline]
        fn rhs(&self, __ep_t: f64, x: &#vector, __ep_u: &#input_vector) -> #vector {
            #rhs_stmts
            <#vector>::from([#(#rhs_outs),*])
        }

        #[inline]
        fn jacobian(&self, __ep_t: f64, x: &#vector, __ep_u: &#input_vector) -> #matrix {
            #jac_stmts
            let mut __ep_j = <#matrix>::zeros();
            #jac_sets
            __ep_j
        }

        #[inline]
        fn input_jacobian(&self, __ep_t: f64, x: &#vector, __ep_u: &#input_vector) -> #input_matrix {
            #b_stmts
            let mut __ep_b = <#input_matrix>::zeros();
            #(#b_sets)*
            __ep_b
        }

        fn power(&self, __ep_t: f64, x: &#vector, __ep_u: &#input_vector) -> f64 {
            #power_stmts
            #power_out
        }
    }
}

/// The generated items for a declaration whose force reads inputs or time.
pub fn emit(decl: &CheckedSystem, mut d: Derived) -> TokenStream {
    let (item, name) = (&decl.item, &decl.name);
    let big_n = decl.state_len();
    let (bl, ul, pl) = (lit(big_n), lit(decl.inputs.len()), lit(decl.fields.len()));
    let ty = StateTypes::new(big_n);
    let input_vector = quote!(::ep_core::nalgebra::SVector<f64, #ul>);
    let input_matrix = quote!(::ep_core::nalgebra::SMatrix<f64, #bl, #ul>);
    let param_matrix = quote!(::ep_core::nalgebra::SMatrix<f64, #bl, #pl>);
    let m = methods::regular(decl, &d);
    let state = sources::of(decl, &d.syms, &m.rhs.inputs);
    let forced = forced_sources(decl, &d, &state);
    let latex = methods::text::equations_latex(decl, &d);
    let methods = forced_methods(&mut d, &m, &forced, &ty, &input_vector, &input_matrix);
    let energy = regular::energy_method(decl, &mut d, &m, &ty);
    let conserved = regular::conserved_methods(decl, &mut d, &m, &ty);
    let velocity_fn = regular::velocity_method(decl, &mut d, &m, &ty);
    let (dp_stmts, dp_sets) = params::param_jacobian_body(&mut d, &m, &forced);
    let solve_items = velocity::solve_items(decl, &mut d, &m.velocity_form);
    let info = info_tokens(&info::regular(decl, &d));
    let inputs: Vec<String> = decl.inputs.iter().map(display_name).collect();
    let self_tests = if decl.self_tests {
        self_tests::control_module(decl, big_n)
    } else {
        TokenStream::new()
    };
    let vector = &ty.vector;
    quote! {
        #item

        #solve_items

        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl ::ep_core::ControlSystem<#bl, #ul> for #name {
            #methods
            #energy
            #conserved
            #velocity_fn

            fn input_names(&self) -> &'static [&'static str] {
                &[#(#inputs),*]
            }

            fn equations_latex(&self) -> &'static str {
                #latex
            }

            fn system_info(&self) -> ::core::option::Option<&'static ::ep_core::SystemInfo> {
                ::core::option::Option::Some({ #info })
            }
        }

        #[automatically_derived]
        #[allow(unused_variables, unused_mut, clippy::all, clippy::pedantic)]
        impl ::ep_core::ControlParamJacobian<#bl, #ul, #pl> for #name {
            #[inline]
            fn param_jacobian(&self, __ep_t: f64, x: &#vector, __ep_u: &#input_vector) -> #param_matrix {
                #dp_stmts
                let mut __ep_dp = <#param_matrix>::zeros();
                #dp_sets
                __ep_dp
            }
        }

        #self_tests
    }
}
