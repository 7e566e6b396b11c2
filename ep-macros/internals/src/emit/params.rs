//! Emission of `impl ::ep_core::ParamJacobian<N, P>`: the exact `d rhs / d p` for the struct's
//! `f64` fields, columns in field order (derived in [`crate::derive::params`], described in
//! [`crate::methods::RegularMethods::param_jacobian`]). With a velocity solved at run time the
//! body first solves the velocity, then binds `d xi / d p` from the implicit-function theorem
//! with the Hessian the solve returned.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::lit;
use super::method;
use super::sources::Sources;
use crate::checked::CheckedSystem;
use crate::derive::Derived;
use crate::methods::RegularMethods;

/// The statements of the parameter Jacobian's body and the assignments of its nonzero entries
/// to `__ep_dp` (`sources` reads the state, and the inputs and time of a controlled system).
pub fn param_jacobian_body(
    d: &mut Derived,
    m: &RegularMethods,
    sources: &Sources,
) -> (TokenStream, TokenStream) {
    let (stmts, outs) = method::body(d, &m.velocity_form, sources, &m.param_jacobian);
    let sets = m
        .param_jacobian_at
        .iter()
        .zip(&outs)
        .map(|(&(r, c), out)| quote! { __ep_dp[(#r, #c)] = #out; });
    (stmts, quote! { #(#sets)* })
}

/// `impl ParamJacobian<N, P>`; only the nonzero entries are assigned.
pub fn param_jacobian_impl(
    decl: &CheckedSystem,
    d: &mut Derived,
    m: &RegularMethods,
) -> TokenStream {
    let name = &decl.name;
    let (bl, pl) = (lit(decl.state_len()), lit(decl.fields.len()));
    let sources = super::sources::of(decl, &d.syms, &m.param_jacobian.inputs);
    let (stmts, sets) = param_jacobian_body(d, m, &sources);
    quote! {
        #[automatically_derived]
        // `unused_mut`: a struct without fields (or parameters that do not move the rhs)
        // assigns no entry.
        #[allow(unused_variables, unused_mut, clippy::all, clippy::pedantic)]
        impl ::ep_core::ParamJacobian<#bl, #pl> for #name {
            #[inline]
            fn param_jacobian(
                &self,
                x: &::ep_core::nalgebra::SVector<f64, #bl>,
            ) -> ::ep_core::nalgebra::SMatrix<f64, #bl, #pl> {
                #stmts
                let mut __ep_dp = ::ep_core::nalgebra::SMatrix::<f64, #bl, #pl>::zeros();
                #sets
                __ep_dp
            }
        }
    }
}
