//! The Lie–Poisson right-hand side `F(mu, a, xi)`, its partial derivatives, the energy and ad*.

// Index loops mirror the tensor formulas (c_ij^k, rho(e_i)_rs, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

use super::group::group_terms;
use super::symbols::Symbols;
use crate::checked::CheckedSystem;
use crate::symbolic::{Expr, Pool};

/// The derived equations, velocity kept as symbols.
pub struct Equations {
    /// `(ad*_xi mu + sum_q dl/da_q ◇ a_q + T_e^*L_g(dl/dg), -xi.a_q ..., g rho(xi))`, state
    /// order.
    pub rhs: Vec<Expr>,
    /// `<mu, xi> - l(xi, a)`.
    pub energy: Expr,
    /// `ad*_xi mu`.
    pub ad_star: Vec<Expr>,
    /// `dl/da` at fixed xi, every advected component in state order: with xi, the algebra
    /// element whose coadjoint action generates the flow (what `Method::Rkmk4` steps by).
    pub advected_gradient: Vec<Expr>,
}

/// The Lie–Poisson equations of `l`. They do not depend on how (or whether) the Legendre map
/// is inverted, so the first-order path uses them too.
pub fn lie_poisson(pool: &mut Pool, syms: &Symbols, decl: &CheckedSystem, l: Expr) -> Equations {
    let n = syms.velocity.len();
    let c = &decl.algebra.structure;

    // (ad*_xi mu)_j = sum_{i,k} xi^i c_ij^k mu_k
    let ad_star: Vec<Expr> = (0..n)
        .map(|j| {
            let mut terms = Vec::new();
            for i in 0..n {
                for k in 0..n {
                    let cijk = c[i][j][k];
                    if !cijk.is_zero() {
                        let t = pool.mul(syms.velocity[i], syms.momentum[k]);
                        terms.push(pool.scale(cijk, t));
                    }
                }
            }
            pool.sum(&terms)
        })
        .collect();

    let mut dmu = ad_star.clone();
    let mut da = Vec::new();
    let mut advected_gradient = Vec::new();
    let mut offset = 0;
    for q in &decl.advected {
        let d = q.components.len();
        let a: Vec<Expr> = syms.advected[offset..offset + d].to_vec();
        // b = ∂l/∂a at fixed xi; (b ◇ a)_j = -b^T rho(e_j) a
        let b: Vec<Expr> = a.iter().map(|&s| pool.diff(l, s)).collect();
        for (j, dmu_j) in dmu.iter_mut().enumerate() {
            let rho = &q.rep[j];
            let mut terms = vec![*dmu_j];
            for r in 0..d {
                for s in 0..d {
                    if !rho[r][s].is_zero() {
                        let t = pool.mul(b[r], a[s]);
                        terms.push(pool.scale(-rho[r][s], t));
                    }
                }
            }
            *dmu_j = pool.sum(&terms);
        }
        // (da/dt)_r = -(xi.a)_r = -sum_i xi^i (rho(e_i) a)_r
        for r in 0..d {
            let mut terms = Vec::new();
            for i in 0..n {
                for s in 0..d {
                    let v = q.rep[i][r][s];
                    if !v.is_zero() {
                        let t = pool.mul(syms.velocity[i], a[s]);
                        terms.push(pool.scale(-v, t));
                    }
                }
            }
            da.push(pool.sum(&terms));
        }
        advected_gradient.extend(b);
        offset += d;
    }

    // T_e^*L_g(dl/dg) and dg/dt = g rho(xi), when l depends on g.
    let mut dg = Vec::new();
    if let Some(group) = &decl.group {
        let terms = group_terms(pool, syms, group, l);
        for (dmu_j, &t) in dmu.iter_mut().zip(&terms.torque) {
            *dmu_j = pool.add(*dmu_j, t);
        }
        dg = terms.motion;
    }

    let rhs: Vec<Expr> = dmu.into_iter().chain(da).chain(dg).collect();
    let pairing: Vec<Expr> = (0..n)
        .map(|i| pool.mul(syms.momentum[i], syms.velocity[i]))
        .collect();
    let pairing = pool.sum(&pairing);
    let energy = pool.sub(pairing, l);
    Equations {
        rhs,
        energy,
        ad_star,
        advected_gradient,
    }
}
