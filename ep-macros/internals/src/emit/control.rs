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
use super::regular::{self, StateTypes};
use super::sources::{self, Sources};
use super::{params, self_tests, text, velocity};
use crate::checked::{display_name, CheckedSystem};
use crate::derive::Derived;
use crate::symbolic::Expr;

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
    forced: &Sources,
    ty: &StateTypes,
    input_vector: &TokenStream,
    input_matrix: &TokenStream,
) -> TokenStream {
    let (vector, matrix) = (&ty.vector, &ty.matrix);
    let rhs = d.rhs.clone();
    let (rhs_stmts, rhs_outs) = regular::state_body(d, forced, true, false, &rhs);
    let (jac_stmts, jac_sets) = regular::jacobian_body(d, forced);
    let b_exprs: Vec<Expr> = d.input_jacobian.entries.iter().map(|e| e.2).collect();
    let reads_velocity = d.input_jacobian.reads_velocity && !b_exprs.is_empty();
    let (b_stmts, b_outs) = regular::state_body(d, forced, reads_velocity, false, &b_exprs);
    let b_sets = d
        .input_jacobian
        .entries
        .iter()
        .zip(&b_outs)
        .map(|(&(r, c, _), out)| quote! { __ep_b[(#r, #c)] = #out; })
        .collect::<Vec<_>>();
    let power = d.power;
    let (power_stmts, power_outs) = regular::state_body(d, forced, true, false, &[power]);
    let power_out = &power_outs[0];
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
    let state = sources::state(decl, &d.syms);
    let forced = forced_sources(decl, &d, &state);
    let latex = text::equations_latex(decl, &d);
    let methods = forced_methods(&mut d, &forced, &ty, &input_vector, &input_matrix);
    let energy = regular::energy_method(&mut d, &state, &ty);
    let conserved = regular::conserved_methods(decl, &mut d, &state, &ty);
    let velocity_fn = regular::velocity_method(decl, &mut d, &state, &ty);
    let (dp_stmts, dp_sets) = params::param_jacobian_body(&mut d, &forced);
    let solve_items = velocity::solve_items(decl, &mut d);
    let info = regular::info_static(decl, &d);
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
