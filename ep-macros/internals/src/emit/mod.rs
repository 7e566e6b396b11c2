//! Emission: the impl blocks `#[euler_poincare]` generates for a derived system.
//!
//! - `impl ::ep_core::LiePoisson<N>`: `rhs`, `jacobian`, `energy`, `conserved`, `velocity`, ...,
//!   each straight-line `f64` arithmetic after common-subexpression elimination, allocating
//!   nothing in `rhs` and `jacobian`;
//! - `impl ::ep_core::EulerPoincare<N>`: the metadata and direct evaluations of the declared `l`;
//! - for a velocity solved at run time, two hidden inherent methods (the Legendre residual with
//!   its Hessian, and the Newton solve);
//! - unless `self_tests = false`, a `#[cfg(test)]` module checking the generated code.
//!
//! Generated code names only `::ep_core::...` paths, and binds only the symbols it uses, in
//! the symbols' canonical order, so the output is deterministic.

mod body;
mod first_order;
mod self_tests;
mod text;

use crate::derive::{Derivation, Derived, Inverse, Legendre, Symbols};
use crate::model::SystemDecl;
use crate::symbolic::{Expr, Pool};
use body::{ident, Body};
use proc_macro2::{Literal, TokenStream};
use quote::quote;
use std::collections::BTreeMap;

/// Where each symbol of a function's inputs is read from.
type Sources = BTreeMap<Expr, TokenStream>;

fn field_sources(decl: &SystemDecl, d: &Derived) -> Sources {
    decl.fields
        .iter()
        .zip(&d.syms.fields)
        .map(|(f, &s)| (s, quote!(self.#f)))
        .collect()
}

/// Inputs of the `LiePoisson` methods: the state vector `x` and the fields.
fn state_sources(decl: &SystemDecl, d: &Derived) -> Sources {
    let mut m = field_sources(decl, d);
    for (k, s) in d.syms.state().into_iter().enumerate() {
        m.insert(s, quote!(x[#k]));
    }
    m
}

/// Inputs of `lagrangian(xi, a)` / `momentum(xi, a)`: slices `xi`, `a`, and the fields.
fn slice_sources(decl: &SystemDecl, d: &Derived) -> Sources {
    let mut m = field_sources(decl, d);
    for (i, &s) in d.syms.velocity.iter().enumerate() {
        m.insert(s, quote!(xi[#i]));
    }
    for (i, &s) in d.syms.advected.iter().enumerate() {
        m.insert(s, quote!(a[#i]));
    }
    m
}

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn f64_lit(v: f64) -> Literal {
    Literal::f64_suffixed(v)
}

/// Bind the velocity `xi` in `body` (closed form, or the run-time solve); with `with_dxi`, also
/// the symbols `d xi^i / d x_l` of the solve path.
fn velocity_prologue(body: &mut Body, syms: &Symbols, legendre: &Legendre, with_dxi: bool) {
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

/// The Jacobian entries `dF_k/dx_l = ∂F_k/∂x_l + sum_i ∂F_k/∂xi^i dxi^i/dx_l`, row-major.
fn jacobian_entries(d: &mut Derived) -> Vec<Expr> {
    let n = d.syms.velocity.len();
    let big_n = d.syms.state().len();
    let mut out = Vec::with_capacity(big_n * big_n);
    for k in 0..big_n {
        for l in 0..big_n {
            let mut terms = vec![d.drhs_dx[k][l]];
            for i in 0..n {
                let dxi = match &d.legendre.dxi_dx {
                    Some(closed) => closed[i][l],
                    None => d.syms.dxi_dx[i][l],
                };
                let t = d.pool.mul(d.drhs_dxi[k][i], dxi);
                terms.push(t);
            }
            out.push(d.pool.sum(&terms));
        }
    }
    out
}

/// One `LiePoisson`-style method body over the state `x`: optional velocity prologue, then
/// `outputs`; returns the statements and one expression per output.
fn state_body(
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
        velocity_prologue(&mut body, syms, legendre, with_dxi);
    }
    let outs = body.compute(outputs);
    (body.finish(), outs)
}

/// A body over explicit sources only (no velocity solve).
fn plain_body(
    pool: &mut Pool,
    sources: &Sources,
    outputs: &[Expr],
) -> (TokenStream, Vec<TokenStream>) {
    let source = |_: &Pool, e: Expr| sources.get(&e).cloned();
    let mut body = Body::new(pool, &source);
    let outs = body.compute(outputs);
    (body.finish(), outs)
}

/// The generated items for a checked, derived declaration.
pub fn emit(decl: &SystemDecl, derivation: Derivation) -> TokenStream {
    match derivation {
        Derivation::Regular(d) => emit_regular(decl, d),
        Derivation::FirstOrder(d) => first_order::emit(decl, d),
    }
}

/// The defining matrices of a built-in algebra as `(&[&[f64]], group_dim)` tokens.
fn matrices_tokens(decl: &SystemDecl) -> (TokenStream, usize) {
    let Some(ms) = &decl.algebra.matrices else {
        return (quote!(&[]), 0);
    };
    let g = ms.first().map_or(0, Vec::len);
    let rows: Vec<TokenStream> = ms
        .iter()
        .map(|m| {
            let entries: Vec<Literal> = m.iter().flatten().map(|v| f64_lit(v.to_f64())).collect();
            quote!(&[#(#entries),*])
        })
        .collect();
    (quote!(&[#(#rows),*]), g)
}

/// `SystemInfo` for any derivation: the parts that depend on it are passed in.
pub(crate) struct InfoParts<'a> {
    pub legendre: TokenStream,
    pub unicode: &'a str,
    pub lagrangian_unicode: &'a str,
}

fn emit_regular(decl: &SystemDecl, mut d: Derived) -> TokenStream {
    let item = &decl.item;
    let name = &decl.name;
    let big_n = d.syms.state().len();
    let bl = lit(big_n);
    let vector = quote!(::ep_core::nalgebra::SVector<f64, #bl>);
    let matrix = quote!(::ep_core::nalgebra::SMatrix<f64, #bl, #bl>);
    let state_src = state_sources(decl, &d);
    let slice_src = slice_sources(decl, &d);

    let latex = text::equations_latex(decl, &d);
    let unicode = text::equations_unicode(decl, &d);
    let lagrangian_unicode = text::unicode(&d.pool, d.lagrangian);

    // rhs
    let outputs = d.rhs.clone();
    let (rhs_stmts, rhs_outs) = state_body(&mut d, &state_src, true, false, &outputs);

    // jacobian: only nonzero entries are assigned
    let mut entries = jacobian_entries(&mut d);
    // With a closed-form velocity, substitute it: one CSE then sees every use of each
    // parameter reciprocal (1/i1, ...) and computes it once, instead of dividing again in a
    // velocity prologue (divisions dominate the cost of these small Jacobians).
    let closed_form = if let Inverse::Explicit(xi) = &d.legendre.inverse {
        let map: BTreeMap<Expr, Expr> = d
            .syms
            .velocity
            .iter()
            .copied()
            .zip(xi.iter().copied())
            .collect();
        entries = entries
            .iter()
            .map(|&e| d.pool.substitute(e, &map))
            .collect();
        true
    } else {
        false
    };
    let nonzero: Vec<(usize, Expr)> = entries
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, e)| !d.pool.is_zero_node(*e))
        .collect();
    let nz_exprs: Vec<Expr> = nonzero.iter().map(|(_, e)| *e).collect();
    let (jac_stmts, jac_outs) = state_body(&mut d, &state_src, !closed_form, true, &nz_exprs);
    let jac_sets: Vec<TokenStream> = nonzero
        .iter()
        .zip(&jac_outs)
        .map(|((idx, _), out)| {
            let (r, c) = (idx / big_n, idx % big_n);
            quote! { __ep_j[(#r, #c)] = #out; }
        })
        .collect();

    // energy, velocity, conserved
    let energy = d.energy;
    let (energy_stmts, energy_outs) = state_body(&mut d, &state_src, true, false, &[energy]);
    let energy_out = &energy_outs[0];
    let (vel_stmts, _) = state_body(&mut d, &state_src, true, false, &[]);
    let vel_idents: Vec<_> = decl
        .velocity
        .iter()
        .map(|v| ident(&v.to_string()))
        .collect();
    let invariants = d.invariants.clone();
    let (cons_stmts, cons_outs) = state_body(&mut d, &state_src, false, false, &invariants);
    let conserved_names: Vec<String> = decl.conserved.iter().map(|c| c.name.to_string()).collect();

    // EulerPoincare: the declared l, its Legendre map, ad*
    let (lag_stmts, lag_outs) = plain_body(&mut d.pool, &slice_src, &[d.lagrangian]);
    let lag_out = &lag_outs[0];
    let momentum_map = d.legendre.momentum_map.clone();
    let (mom_stmts, mom_outs) = plain_body(&mut d.pool, &slice_src, &momentum_map);
    let mut ad_src = field_sources(decl, &d);
    for (i, &s) in d.syms.velocity.iter().enumerate() {
        ad_src.insert(s, quote!(xi[#i]));
    }
    for (i, &s) in d.syms.momentum.iter().enumerate() {
        ad_src.insert(s, quote!(mu[#i]));
    }
    let ad_star = d.ad_star.clone();
    let (ad_stmts, ad_outs) = plain_body(&mut d.pool, &ad_src, &ad_star);

    let solve_items = solve_items(decl, &mut d);
    let legendre = match d.legendre.inverse {
        Inverse::Explicit(_) => quote!(::ep_core::LegendreInversion::Explicit),
        Inverse::Solve { quadratic: true } => quote!(::ep_core::LegendreInversion::LinearSolve),
        Inverse::Solve { quadratic: false } => quote!(::ep_core::LegendreInversion::Newton),
    };
    let info = info_tokens(
        decl,
        &InfoParts {
            legendre,
            unicode: &unicode,
            lagrangian_unicode: &lagrangian_unicode,
        },
    );
    let params: Vec<String> = decl.fields.iter().map(ToString::to_string).collect();
    let fields = &decl.fields;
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
            #[inline]
            fn rhs(&self, x: &#vector) -> #vector {
                #rhs_stmts
                <#vector>::from([#(#rhs_outs),*])
            }

            #[inline]
            fn jacobian(&self, x: &#vector) -> #matrix {
                #jac_stmts
                let mut __ep_j = <#matrix>::zeros();
                #(#jac_sets)*
                __ep_j
            }

            fn energy(&self, x: &#vector) -> f64 {
                #energy_stmts
                #energy_out
            }

            fn conserved(&self, x: &#vector) -> ::std::vec::Vec<f64> {
                #cons_stmts
                ::std::vec![#(#cons_outs),*]
            }

            fn conserved_names(&self) -> &'static [&'static str] {
                &[#(#conserved_names),*]
            }

            fn velocity(&self, x: &#vector) -> ::std::vec::Vec<f64> {
                #vel_stmts
                ::std::vec![#(#vel_idents),*]
            }

            fn equations_latex(&self) -> &'static str {
                #latex
            }
        }

        #[automatically_derived]
        #[allow(unused_variables, clippy::all, clippy::pedantic)]
        impl ::ep_core::EulerPoincare<#bl> for #name {
            fn info(&self) -> &'static ::ep_core::SystemInfo {
                #info
            }

            /// `xi` has the algebra's dimension and `a` the advected components' count.
            fn lagrangian(&self, xi: &[f64], a: &[f64]) -> f64 {
                #lag_stmts
                #lag_out
            }

            fn momentum(&self, xi: &[f64], a: &[f64]) -> ::std::vec::Vec<f64> {
                #mom_stmts
                ::std::vec![#(#mom_outs),*]
            }

            fn ad_star(&self, xi: &[f64], mu: &[f64]) -> ::std::vec::Vec<f64> {
                #ad_stmts
                ::std::vec![#(#ad_outs),*]
            }

            fn parameters(&self) -> ::std::vec::Vec<(&'static str, f64)> {
                ::std::vec![#((#params, self.#fields)),*]
            }

            fn set_parameter(&mut self, name: &str, value: f64) -> ::core::result::Result<(), ::ep_core::Error> {
                match name {
                    #(#params => self.#fields = value,)*
                    _ => return ::core::result::Result::Err(::ep_core::Error::UnknownParameter { name: name.to_string() }),
                }
                ::core::result::Result::Ok(())
            }
        }

        #self_tests
    }
}

/// The hidden inherent methods of a run-time velocity solve (none for a closed form).
fn solve_items(decl: &SystemDecl, d: &mut Derived) -> TokenStream {
    let Inverse::Solve { quadratic } = d.legendre.inverse else {
        return TokenStream::new();
    };
    let name = &decl.name;
    let n = d.syms.velocity.len();
    let big_n = d.syms.state().len();
    let (nl, bl) = (lit(n), lit(big_n));
    let mut src = state_sources(decl, d);
    for (i, &s) in d.syms.velocity.iter().enumerate() {
        src.insert(s, quote!(__ep_v[#i]));
    }
    let mut outputs = Vec::new();
    for i in 0..n {
        let r = d.pool.sub(d.legendre.momentum_map[i], d.syms.momentum[i]);
        outputs.push(r);
    }
    outputs.extend(d.legendre.hessian.iter().flatten().copied());
    let (stmts, outs) = plain_body(&mut d.pool, &src, &outputs);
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

/// `static INFO: SystemInfo = ..; &INFO`
pub(crate) fn info_tokens(decl: &SystemDecl, parts: &InfoParts) -> TokenStream {
    let (unicode, lagrangian_unicode) = (parts.unicode, parts.lagrangian_unicode);
    let legendre = &parts.legendre;
    let (matrices, group_dim) = matrices_tokens(decl);
    let name = decl.name.to_string();
    let algebra = &decl.algebra.name;
    let basis: Vec<String> = decl.algebra.basis.iter().map(ToString::to_string).collect();
    let n = basis.len();
    let mut sc = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let c = decl.algebra.structure[i][j][k];
                if !c.is_zero() {
                    let v = f64_lit(c.to_f64());
                    sc.push(quote!((#i, #j, #k, #v)));
                }
            }
        }
    }
    let velocity: Vec<String> = decl.velocity.iter().map(ToString::to_string).collect();
    let momentum: Vec<String> = decl.momentum.iter().map(ToString::to_string).collect();
    let advected: Vec<TokenStream> = decl
        .advected
        .iter()
        .map(|q| {
            let qn = q.name.to_string();
            let comps: Vec<String> = q.components.iter().map(ToString::to_string).collect();
            let rep_name = &q.rep_name;
            let mut entries = Vec::new();
            for (i, m) in q.rep.iter().enumerate() {
                for (r, row) in m.iter().enumerate() {
                    for (s, v) in row.iter().enumerate() {
                        if !v.is_zero() {
                            let v = f64_lit(v.to_f64());
                            entries.push(quote!((#i, #r, #s, #v)));
                        }
                    }
                }
            }
            quote! {
                ::ep_core::AdvectedInfo {
                    name: #qn,
                    components: &[#(#comps),*],
                    rep_name: #rep_name,
                    rep: &[#(#entries),*],
                }
            }
        })
        .collect();
    let params: Vec<String> = decl.fields.iter().map(ToString::to_string).collect();
    let state: Vec<String> = momentum
        .iter()
        .cloned()
        .chain(
            decl.advected
                .iter()
                .flat_map(|q| q.components.iter().map(ToString::to_string)),
        )
        .collect();
    let conserved: Vec<String> = decl.conserved.iter().map(|c| c.name.to_string()).collect();
    quote! {
        static INFO: ::ep_core::SystemInfo = ::ep_core::SystemInfo {
            name: #name,
            algebra: #algebra,
            basis: &[#(#basis),*],
            structure_constants: &[#(#sc),*],
            velocity: &[#(#velocity),*],
            momentum: &[#(#momentum),*],
            advected: &[#(#advected),*],
            parameters: &[#(#params),*],
            state: &[#(#state),*],
            conserved: &[#(#conserved),*],
            legendre: #legendre,
            equations_unicode: #unicode,
            lagrangian_unicode: #lagrangian_unicode,
            matrices: #matrices,
            group_dim: #group_dim,
        };
        &INFO
    }
}
