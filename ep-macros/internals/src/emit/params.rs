//! Emission of `impl ::ep_core::ParamJacobian<N, P>`: the exact `d rhs / d p` for the struct's
//! `f64` fields, columns in field order (derived in [`crate::derive::params`]). With a velocity
//! solved at run time the body first solves the velocity, then binds `d xi / d p` from the
//! implicit-function theorem with the Hessian the solve returned.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::{lit, Body};
use super::sources::Sources;
use super::velocity;
use crate::checked::CheckedSystem;
use crate::derive::params::ImplicitVelocity;
use crate::derive::Derived;
use crate::symbolic::{Expr, Pool};

/// Bind `d xi^i / d p_k = (-H^-1 ∂(dl/dxi)/∂p)_ik` after the velocity prologue.
fn bind_dxi_dp(body: &mut Body, implicit: &ImplicitVelocity) {
    let n = implicit.dxi_dp.len();
    let p = implicit.dmomentum_dp.first().map_or(0, Vec::len);
    let flat: Vec<Expr> = implicit.dmomentum_dp.iter().flatten().copied().collect();
    let outs = body.compute(&flat);
    let (nl, pl) = (lit(n), lit(p));
    let sets = (0..n).flat_map(|i| {
        let outs = &outs;
        (0..p).map(move |k| {
            let out = &outs[i * p + k];
            quote! { __ep_dmp[(#i, #k)] = -(#out); }
        })
    });
    body.push(quote! {
        let mut __ep_dmp = ::ep_core::nalgebra::SMatrix::<f64, #nl, #pl>::zeros();
        #(#sets)*
        // Implicit-function theorem on dl/dxi(xi, a, p) = mu: dxi/dp = -H^-1 d(dl/dxi)/dp.
        let __ep_dxip = __ep_hess
            .lu()
            .solve(&__ep_dmp)
            .unwrap_or_else(|| ::ep_core::nalgebra::SMatrix::<f64, #nl, #pl>::repeat(f64::NAN));
    });
    for (i, row) in implicit.dxi_dp.iter().enumerate() {
        for (k, &sym) in row.iter().enumerate() {
            body.define(sym, quote!(__ep_dxip[(#i, #k)]));
        }
    }
}

/// The statements of the parameter Jacobian's body and the assignments of its nonzero entries
/// to `__ep_dp` (`state` reads the state, and the inputs and time of a controlled system).
pub fn param_jacobian_body(d: &mut Derived, state: &Sources) -> (TokenStream, TokenStream) {
    let exprs: Vec<Expr> = d.param_jacobian.entries.iter().map(|e| e.2).collect();
    let Derived {
        pool,
        syms,
        legendre,
        param_jacobian,
        ..
    } = d;
    let source = |_: &Pool, e: Expr| state.get(&e).cloned();
    let mut body = Body::new(pool, &source);
    if let Some(implicit) = &param_jacobian.implicit {
        if !exprs.is_empty() {
            velocity::prologue(&mut body, syms, legendre, false);
            bind_dxi_dp(&mut body, implicit);
        }
    }
    let outs = body.compute(&exprs);
    let stmts = body.finish();
    let sets = param_jacobian
        .entries
        .iter()
        .zip(&outs)
        .map(|(&(r, c, _), out)| quote! { __ep_dp[(#r, #c)] = #out; });
    (stmts, quote! { #(#sets)* })
}

/// `impl ParamJacobian<N, P>`; only the nonzero entries are assigned.
pub fn param_jacobian_impl(decl: &CheckedSystem, d: &mut Derived, state: &Sources) -> TokenStream {
    let name = &decl.name;
    let (bl, pl) = (lit(decl.state_len()), lit(decl.fields.len()));
    let (stmts, sets) = param_jacobian_body(d, state);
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
