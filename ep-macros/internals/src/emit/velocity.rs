//! The velocity in generated code: bound in a method's prologue (closed form, or the run-time
//! solve of `mu = dl/dxi` with, for the Jacobian, `d xi / d x` from the implicit-function
//! theorem), and the hidden inherent methods that solve it.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::{lit, straight_line, Body};
use super::sources;
use crate::checked::CheckedSystem;
use crate::derive::params::ImplicitVelocity;
use crate::derive::Derived;
use crate::methods::{legendre_residual, VelocityForm};
use crate::symbolic::Expr;

/// Bind the velocity `xi` (the symbols `velocity`) in `body` as `form` says, for a state of
/// `big_n` components; with `with_dxi`, also the symbols `d xi^i / d x_l` of a run-time solve.
pub fn prologue(
    body: &mut Body,
    form: &VelocityForm,
    velocity: &[Expr],
    big_n: usize,
    with_dxi: bool,
) {
    let n = velocity.len();
    match form {
        VelocityForm::ClosedForm(xi) => {
            let outs = body.compute(xi);
            for (i, out) in outs.into_iter().enumerate() {
                body.define(velocity[i], out);
            }
        }
        VelocityForm::Solved { dmu_da, dxi_dx, .. } => {
            body.push(quote! { let (__ep_xi, __ep_hess) = self.__ep_velocity(x); });
            for (i, &v) in velocity.iter().enumerate() {
                body.define(v, quote!(__ep_xi[#i]));
            }
            if with_dxi {
                let outs = body.compute(dmu_da);
                let (nl, bl) = (lit(n), lit(big_n));
                let mut sets = Vec::new();
                for i in 0..n {
                    sets.push(quote! { __ep_m[(#i, #i)] = 1.0; });
                }
                let m = big_n - n;
                for i in 0..n {
                    for l in 0..m {
                        let out = &outs[i * m + l];
                        let col = n + l;
                        sets.push(quote! { __ep_m[(#i, #col)] = -(#out); });
                    }
                }
                body.push(quote! {
                    let mut __ep_m = ::ep_core::nalgebra::SMatrix::<f64, #nl, #bl>::zeros();
                    #(#sets)*
                    // Implicit-function theorem: dxi/dmu = H^-1, dxi/da = -H^-1 dmu/da.
                    let __ep_d = __ep_hess
                        .lu()
                        .solve(&__ep_m)
                        .unwrap_or_else(|| ::ep_core::nalgebra::SMatrix::<f64, #nl, #bl>::repeat(f64::NAN));
                });
                for (i, row) in dxi_dx.iter().enumerate() {
                    for (l, &sym) in row.iter().enumerate() {
                        body.define(sym, quote!(__ep_d[(#i, #l)]));
                    }
                }
            }
        }
    }
}

/// Bind `d xi^i / d p_k = (-H^-1 ∂(dl/dxi)/∂p)_ik` after the velocity prologue.
pub fn bind_dxi_dp(body: &mut Body, implicit: &ImplicitVelocity) {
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

/// The hidden inherent methods of a run-time velocity solve (none for a closed form):
/// `__ep_legendre`, the residual and Hessian of [`legendre_residual`], and `__ep_velocity`.
pub fn solve_items(decl: &CheckedSystem, d: &mut Derived, form: &VelocityForm) -> TokenStream {
    let VelocityForm::Solved { quadratic, .. } = *form else {
        return TokenStream::new();
    };
    let Some(residual) = legendre_residual(d) else {
        return TokenStream::new();
    };
    let name = &decl.name;
    let n = d.syms.velocity.len();
    let big_n = d.syms.state().len();
    let (nl, bl) = (lit(n), lit(big_n));
    let src = sources::of(decl, &d.syms, &residual.inputs);
    let (stmts, outs) = straight_line(&mut d.pool, &src, &residual.outputs);
    let (res, hess) = outs.split_at(n);
    let velocity_fn = if quadratic {
        linear_solve_tokens(n, big_n)
    } else {
        newton_tokens(n, big_n)
    };
    quote! {
        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl #name {
            /// The Legendre residual `dl/dxi(xi, a) - mu` and the Hessian `d²l/dxi²` at `xi`.
            #[doc(hidden)]
            #[inline]
            fn __ep_legendre(
                &self,
                x: &::ep_core::nalgebra::SVector<f64, #bl>,
                __ep_v: &::ep_core::nalgebra::SVector<f64, #nl>,
            ) -> (::ep_core::nalgebra::SVector<f64, #nl>, ::ep_core::nalgebra::SMatrix<f64, #nl, #nl>) {
                #stmts
                (
                    ::ep_core::nalgebra::SVector::<f64, #nl>::from([#(#res),*]),
                    ::ep_core::nalgebra::SMatrix::<f64, #nl, #nl>::from_row_slice(&[#(#hess),*]),
                )
            }

            #velocity_fn
        }
    }
}

/// `__ep_velocity` for a Hessian independent of xi: one Newton step from `xi = 0` is exact (a
/// second one polishes the rounding). A singular Hessian gives NaN.
fn linear_solve_tokens(n: usize, big_n: usize) -> TokenStream {
    let (nl, bl) = (lit(n), lit(big_n));
    quote! {
        /// The velocity solved from `mu = dl/dxi(xi, a)` (linear in xi: two Newton steps from
        /// `xi = 0`), with the Hessian. A singular Hessian gives NaN, which the integrators
        /// report as `Error::NonFiniteState`: never a silently wrong velocity.
        #[doc(hidden)]
        fn __ep_velocity(
            &self,
            x: &::ep_core::nalgebra::SVector<f64, #bl>,
        ) -> (::ep_core::nalgebra::SVector<f64, #nl>, ::ep_core::nalgebra::SMatrix<f64, #nl, #nl>) {
            let mut xi = ::ep_core::nalgebra::SVector::<f64, #nl>::zeros();
            let mut h = ::ep_core::nalgebra::SMatrix::<f64, #nl, #nl>::zeros();
            for _ in 0..2 {
                let (r, hessian) = self.__ep_legendre(x, &xi);
                h = hessian;
                match h.lu().solve(&r) {
                    ::core::option::Option::Some(step) => xi -= step,
                    ::core::option::Option::None => {
                        return (::ep_core::nalgebra::SVector::<f64, #nl>::repeat(f64::NAN), h)
                    }
                }
            }
            (xi, h)
        }
    }
}

/// `__ep_velocity` for a non-quadratic Lagrangian: `ep_core::legendre::invert` (damped Newton
/// from several starts). A failed inversion gives NaN (see that module for how it surfaces).
fn newton_tokens(n: usize, big_n: usize) -> TokenStream {
    let (nl, bl) = (lit(n), lit(big_n));
    quote! {
        /// The velocity solved from `mu = dl/dxi(xi, a)` by `ep_core::legendre::invert`, with
        /// the Hessian at the solution; NaN where no velocity is found, which the integrators
        /// report as `Error::NonFiniteState`: never a silently wrong velocity.
        #[doc(hidden)]
        fn __ep_velocity(
            &self,
            x: &::ep_core::nalgebra::SVector<f64, #bl>,
        ) -> (::ep_core::nalgebra::SVector<f64, #nl>, ::ep_core::nalgebra::SMatrix<f64, #nl, #nl>) {
            let mu = ::ep_core::nalgebra::SVector::<f64, #nl>::from_fn(|i, _| x[i]);
            match ::ep_core::legendre::invert(&mu, |xi| self.__ep_legendre(x, xi)) {
                ::core::result::Result::Ok(found) => found,
                ::core::result::Result::Err(_) => (
                    ::ep_core::nalgebra::SVector::<f64, #nl>::repeat(f64::NAN),
                    ::ep_core::nalgebra::SMatrix::<f64, #nl, #nl>::repeat(f64::NAN),
                ),
            }
        }
    }
}
