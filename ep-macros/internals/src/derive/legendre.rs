//! The Legendre map `mu = dl/dxi` and its inverse `xi = xi(mu, a)`.
//!
//! Three cases, decided from the Hessian `H = ∂²l/∂xi²`:
//! - `H` independent of xi and either a matrix of numbers (inverted exactly over the
//!   rationals) or diagonal (each entry divided out): a closed form `xi(mu, a)`;
//! - `H` independent of xi otherwise: a linear solve at run time (one Newton step is exact);
//! - `H` depending on xi (a regular but non-quadratic `l`): Newton's method at run time.
//!
//! Regularity is decided by the rank of `H` at random points (exactly, modulo a prime, when
//! `H` is rational in the symbols; in floating point otherwise). `H ≡ 0` means `l` is linear in
//! the velocity: a first-order Lagrangian.

// Index loops mirror the tensor formulas (c_ij^k, rho(e_i)_rs, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

use super::modular::{self, Residues};
use super::symbols::Symbols;
use crate::checked::CheckedSystem;
use crate::rational::Rational;
use crate::symbolic::{Expr, Pool, ZeroTest};
use std::collections::BTreeMap;

/// How `xi` is obtained from `(mu, a)`.
pub enum Inverse {
    /// `xi^i(mu, a)` in closed form.
    Explicit(Vec<Expr>),
    /// Solved at run time by Newton's method on `dl/dxi(xi, a) = mu` with the generated Hessian.
    /// `quadratic`: the Hessian is independent of xi, so the first step is already exact.
    Solve {
        /// Whether `l` is quadratic in xi.
        quadratic: bool,
    },
}

/// The Legendre map and what the emitter needs to invert and differentiate it.
pub struct Legendre {
    /// `mu_i = ∂l/∂xi^i (xi, a)`.
    pub momentum_map: Vec<Expr>,
    /// `H_ij = ∂mu_i/∂xi^j (xi, a)`.
    pub hessian: Vec<Vec<Expr>>,
    /// `∂mu_i/∂a_l (xi, a)`, `n × (number of advected components and group entries)`.
    pub dmu_da: Vec<Vec<Expr>>,
    /// The inverse.
    pub inverse: Inverse,
}

/// Whether `l` is linear in the velocity: every second derivative in xi vanishes identically.
pub fn is_first_order(pool: &mut Pool, syms: &Symbols, l: Expr) -> bool {
    let momentum: Vec<Expr> = syms.velocity.iter().map(|&v| pool.diff(l, v)).collect();
    momentum.iter().all(|&m| {
        syms.velocity.iter().all(|&v| {
            let h = pool.diff(m, v);
            matches!(pool.zero_test(h), ZeroTest::Zero { .. })
        })
    })
}

/// Seed of the deterministic random points used by the regularity test.
const SEED: u64 = 0x4c65_6765_6e64_7265;

pub fn legendre(
    pool: &mut Pool,
    syms: &Symbols,
    l: Expr,
    decl: &CheckedSystem,
) -> syn::Result<Legendre> {
    let n = syms.velocity.len();
    let span = decl.lagrangian_span;
    let momentum_map: Vec<Expr> = syms.velocity.iter().map(|&v| pool.diff(l, v)).collect();
    let hessian: Vec<Vec<Expr>> = momentum_map
        .iter()
        .map(|&m| syms.velocity.iter().map(|&v| pool.diff(m, v)).collect())
        .collect();
    let dmu_da: Vec<Vec<Expr>> = momentum_map
        .iter()
        .map(|&m| {
            let configuration = syms.configuration();
            configuration.iter().map(|&a| pool.diff(m, a)).collect()
        })
        .collect();

    let names: Vec<String> = decl.velocity.iter().map(ToString::to_string).collect();
    let rank = hessian_rank(pool, &hessian);
    if rank < n {
        let zero_rows: Vec<&str> = (0..n)
            .filter(|&i| {
                hessian[i]
                    .iter()
                    .all(|&h| matches!(pool.zero_test(h), ZeroTest::Zero { .. }))
            })
            .map(|i| names[i].as_str())
            .collect();
        let detail = if zero_rows.is_empty() {
            String::new()
        } else {
            format!(" (l has no quadratic term in {})", zero_rows.join(", "))
        };
        return Err(syn::Error::new(
            span,
            format!(
                "the Legendre map mu = dl/dxi is singular: the Hessian d²l/dxi² has rank {rank}, not {n}{detail}; \
                 a regular Lagrangian needs an invertible Hessian in ({}), a first-order one must be linear in all of them",
                names.join(", ")
            ),
        ));
    }

    let depends_on_xi = hessian
        .iter()
        .flatten()
        .any(|&h| syms.velocity.iter().any(|&v| pool.depends_on(h, v)));
    let inverse = if depends_on_xi {
        Inverse::Solve { quadratic: false }
    } else {
        closed_form(pool, syms, &momentum_map, &hessian)
            .unwrap_or(Inverse::Solve { quadratic: true })
    };
    Ok(Legendre {
        momentum_map,
        hessian,
        dmu_da,
        inverse,
    })
}

/// `xi = H^-1 (mu - b)` in closed form when `H` is a matrix of numbers or diagonal.
fn closed_form(
    pool: &mut Pool,
    syms: &Symbols,
    momentum_map: &[Expr],
    hessian: &[Vec<Expr>],
) -> Option<Inverse> {
    let n = syms.velocity.len();
    let at_rest: BTreeMap<Expr, Expr> = syms.velocity.iter().map(|&v| (v, pool.zero())).collect();
    let offset: Vec<Expr> = momentum_map
        .iter()
        .map(|&m| pool.substitute(m, &at_rest))
        .collect();
    let shifted: Vec<Expr> = (0..n)
        .map(|i| pool.sub(syms.momentum[i], offset[i]))
        .collect();

    let numeric: Option<Vec<Vec<Rational>>> = hessian
        .iter()
        .map(|row| row.iter().map(|&h| pool.as_rational(h)).collect())
        .collect();
    if let Some(h) = numeric {
        let inv = invert_rational(h)?;
        let xi = (0..n)
            .map(|i| {
                let terms: Vec<Expr> = (0..n)
                    .filter(|&j| !inv[i][j].is_zero())
                    .map(|j| pool.scale(inv[i][j], shifted[j]))
                    .collect();
                pool.sum(&terms)
            })
            .collect();
        return Some(Inverse::Explicit(xi));
    }

    let diagonal = (0..n).all(|i| {
        (0..n).all(|j| i == j || matches!(pool.zero_test(hessian[i][j]), ZeroTest::Zero { .. }))
    });
    if diagonal {
        let mut xi = Vec::with_capacity(n);
        for i in 0..n {
            xi.push(pool.div(shifted[i], hessian[i][i]).ok()?);
        }
        return Some(Inverse::Explicit(xi));
    }
    None
}

/// Exact inverse by Gauss–Jordan elimination; `None` if singular or on overflow.
fn invert_rational(mut a: Vec<Vec<Rational>>) -> Option<Vec<Vec<Rational>>> {
    let n = a.len();
    let mut inv: Vec<Vec<Rational>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        Rational::ONE
                    } else {
                        Rational::ZERO
                    }
                })
                .collect()
        })
        .collect();
    for c in 0..n {
        let p = (c..n).find(|&r| !a[r][c].is_zero())?;
        a.swap(c, p);
        inv.swap(c, p);
        let pivot = a[c][c];
        for k in 0..n {
            a[c][k] = a[c][k].checked_div(pivot)?;
            inv[c][k] = inv[c][k].checked_div(pivot)?;
        }
        for r in 0..n {
            if r != c && !a[r][c].is_zero() {
                let f = a[r][c];
                for k in 0..n {
                    a[r][k] = a[r][k].checked_sub(f.checked_mul(a[c][k])?)?;
                    inv[r][k] = inv[r][k].checked_sub(f.checked_mul(inv[c][k])?)?;
                }
            }
        }
    }
    Some(inv)
}

/// The generic rank of the Hessian: the maximum over a few random points, exact modulo a
/// prime when every entry is rational in the symbols, in floating point otherwise.
fn hessian_rank(pool: &Pool, hessian: &[Vec<Expr>]) -> usize {
    let n = hessian.len();
    let entries: Vec<Expr> = hessian.iter().flatten().copied().collect();
    let mut rng = Residues::new(SEED);
    let mut best = 0;
    for _ in 0..4 {
        let point = modular::random_point_mod(pool, &entries, &mut rng);
        let m: Option<Vec<Vec<u64>>> = hessian
            .iter()
            .map(|row| {
                row.iter()
                    .map(|&h| pool.eval_mod(h, &|e| point[&e]))
                    .collect()
            })
            .collect();
        let r = match m {
            Some(m) => modular::rank(m),
            None => {
                let point = modular::random_point_f64(pool, &entries, &mut rng);
                let m: Vec<Vec<f64>> = hessian
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|&h| pool.eval_f64(h, &|e| point[&e]))
                            .collect()
                    })
                    .collect();
                modular::rank_f64(m, 1e-10)
            }
        };
        best = best.max(r);
        if best == n {
            break;
        }
    }
    best
}
