//! The velocity in generated code: bound in a method's prologue (closed form, or the run-time
//! solve of `mu = dl/dxi` with, for the Jacobian, `d xi / d x` from the implicit-function
//! theorem), and the hidden inherent methods that solve it.

use proc_macro2::TokenStream;
use quote::quote;

use super::body::{lit, straight_line, Body};
use super::sources;
use crate::derive::{Derived, Inverse, Legendre, Symbols};
use crate::model::SystemDecl;
use crate::symbolic::Expr;

/// Bind the velocity `xi` in `body` (closed form, or the run-time solve); with `with_dxi`, also
/// the symbols `d xi^i / d x_l` of the solve path.
pub fn prologue(body: &mut Body, syms: &Symbols, legendre: &Legendre, with_dxi: bool) {
    let n = syms.velocity.len();
    let big_n = syms.state().len();
    match &legendre.inverse {
        Inverse::Explicit(xi) => {
            let outs = body.compute(xi);
            for (i, out) in outs.into_iter().enumerate() {
                body.define(syms.velocity[i], out);
            }
        }
        Inverse::Solve { .. } => {
            body.push(quote! { let (__ep_xi, __ep_hess) = self.__ep_velocity(x); });
            for i in 0..n {
                body.define(syms.velocity[i], quote!(__ep_xi[#i]));
            }
            if with_dxi {
                let flat: Vec<Expr> = legendre.dmu_da.iter().flatten().copied().collect();
                let outs = body.compute(&flat);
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
                for i in 0..n {
                    for l in 0..big_n {
                        body.define(syms.dxi_dx[i][l], quote!(__ep_d[(#i, #l)]));
                    }
                }
            }
        }
    }
}

/// The hidden inherent methods of a run-time velocity solve (none for a closed form).
pub fn solve_items(decl: &SystemDecl, d: &mut Derived) -> TokenStream {
    let Inverse::Solve { quadratic } = d.legendre.inverse else {
        return TokenStream::new();
    };
    let name = &decl.name;
    let n = d.syms.velocity.len();
    let big_n = d.syms.state().len();
    let (nl, bl) = (lit(n), lit(big_n));
    let state = d.syms.state();
    let src = sources::fields_and(
        decl,
        &d.syms,
        &[("x", &state), ("__ep_v", &d.syms.velocity)],
    );
    let mut outputs = Vec::new();
    for i in 0..n {
        let r = d.pool.sub(d.legendre.momentum_map[i], d.syms.momentum[i]);
        outputs.push(r);
    }
    outputs.extend(d.legendre.hessian.iter().flatten().copied());
    let (stmts, outs) = straight_line(&mut d.pool, &src, &outputs);
    let (res, hess) = outs.split_at(n);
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

            /// The velocity solved from `mu = dl/dxi(xi, a)` by Newton's method from `xi = 0`
            /// (exact after one step when `l` is quadratic in xi), with the Hessian at the
            /// solution. A singular Hessian or no convergence in 50 steps gives NaN, which the
            /// integrators report as `Error::NonFiniteState`: never a silently wrong velocity.
            #[doc(hidden)]
            fn __ep_velocity(
                &self,
                x: &::ep_core::nalgebra::SVector<f64, #bl>,
            ) -> (::ep_core::nalgebra::SVector<f64, #nl>, ::ep_core::nalgebra::SMatrix<f64, #nl, #nl>) {
                let mut xi = ::ep_core::nalgebra::SVector::<f64, #nl>::zeros();
                let mut iterations = 0usize;
                loop {
                    let (r, h) = self.__ep_legendre(x, &xi);
                    let step = match h.lu().solve(&r) {
                        ::core::option::Option::Some(s) => s,
                        ::core::option::Option::None => {
                            return (::ep_core::nalgebra::SVector::<f64, #nl>::repeat(f64::NAN), h)
                        }
                    };
                    xi -= step;
                    iterations += 1;
                    let converged = step.amax() <= 8.0 * f64::EPSILON * xi.amax();
                    if #quadratic && iterations == 2 {
                        return (xi, h);
                    }
                    if converged {
                        let (_, h) = self.__ep_legendre(x, &xi);
                        return (xi, h);
                    }
                    if iterations >= 50 || !xi.iter().all(|v| v.is_finite()) {
                        return (::ep_core::nalgebra::SVector::<f64, #nl>::repeat(f64::NAN), h);
                    }
                }
            }
        }
    }
}
