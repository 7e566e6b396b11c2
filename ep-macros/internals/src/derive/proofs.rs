//! Compile-time proofs that the declared invariants are conserved: `dI/dt = ∇I · F` must be
//! identically zero along the derived flow.
//!
//! With a closed-form velocity the derivative is a symbolic expression in `(mu, a)` and the
//! engine's zero test decides it (exact normal form for polynomials, randomized evaluation
//! modulo 2^61 - 1 for rational functions, randomized floating point with functions). When the
//! velocity is solved at run time it has no formula; instead the momentum is written through
//! the velocity, `mu = dl/dxi(xi, a)`, with xi free symbols, and the same zero test decides the
//! resulting identity in `(xi, a)`: no inverse is evaluated, so it works where Newton from any
//! particular start would fail.

// Index loops mirror the tensor formulas (c_ij^k, rho(e_i)_rs, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

use super::legendre::{Inverse, Legendre};
use super::on_group;
use super::symbols::Symbols;
use crate::checked::CheckedSystem;
use crate::limits::MAX_PROOF_TERMS;
use crate::symbolic::{print, Expr, Node, Pool, ZeroMethod, ZeroTest};
use std::collections::BTreeMap;

/// `∇q · F`, velocity kept as symbols.
fn time_derivative(pool: &mut Pool, syms: &Symbols, q: Expr, rhs: &[Expr]) -> Expr {
    let terms: Vec<Expr> = syms
        .state()
        .iter()
        .zip(rhs)
        .map(|(&s, &f)| {
            let g = pool.diff(q, s);
            pool.mul(g, f)
        })
        .collect();
    pool.sum(&terms)
}

/// The energy `h` and the power `<f, xi>` of the force, which must balance: `dh/dt = <f, xi>`.
pub struct EnergyBalance {
    /// `h = <mu, xi> - l`.
    pub energy: Expr,
    /// `<f, xi>` (zero without a force).
    pub power: Expr,
}

pub fn prove_all(
    pool: &mut Pool,
    syms: &Symbols,
    decl: &CheckedSystem,
    legendre: &Legendre,
    rhs: &[Expr],
    balance: EnergyBalance,
    invariants: &[Expr],
) -> syn::Result<Vec<ZeroMethod>> {
    let EnergyBalance { energy, power } = balance;
    // Every EP system balances its energy, dh/dt = <f, xi> (conserved without a force): a
    // failure here is a bug in ep, not the user's, and stops the expansion rather than emitting
    // wrong equations.
    {
        let d = match &legendre.inverse {
            Inverse::Explicit(xi) => {
                let dh = time_derivative_closed(pool, syms, legendre, energy, rhs);
                let map: BTreeMap<Expr, Expr> = syms
                    .velocity
                    .iter()
                    .copied()
                    .zip(xi.iter().copied())
                    .collect();
                let power = pool.substitute(power, &map);
                pool.sub(dh, power)
            }
            Inverse::Solve { .. } => {
                let dh = time_derivative(pool, syms, energy, rhs);
                let d = pool.sub(dh, power);
                through_the_velocity(pool, syms, legendre, d)
            }
        };
        if let ZeroTest::NonZero { simplified } = pool.zero_test(d) {
            let shown = print::unicode(pool, simplified, &|s: &str| s.to_string());
            return Err(syn::Error::new(
                decl.attr_span,
                format!("internal error in ep: the derived energy does not balance the power of the force (dh/dt - <f, xi> = {shown}); please report this declaration"),
            ));
        }
    }
    let along = if decl.force.is_empty() {
        "the flow"
    } else {
        "the forced flow (with the declared `force`)"
    };
    let mut proofs = Vec::with_capacity(invariants.len());
    for (inv, &q) in decl.conserved.iter().zip(invariants) {
        let d = match &legendre.inverse {
            Inverse::Explicit(_) => time_derivative_closed(pool, syms, legendre, q, rhs),
            Inverse::Solve { .. } => {
                let d = time_derivative(pool, syms, q, rhs);
                through_the_velocity(pool, syms, legendre, d)
            }
        };
        let expanded = pool.expand(d);
        let terms = match pool.node(expanded) {
            Node::Add(terms) => terms.len(),
            _ => 1,
        };
        if terms > MAX_PROOF_TERMS {
            return Err(syn::Error::new(
                inv.name.span(),
                format!(
                    "the proof that `{}` is conserved needs {terms} terms, more than \
                     MAX_PROOF_TERMS = {MAX_PROOF_TERMS}, the bound on the work of one proof",
                    inv.name
                ),
            ));
        }
        match pool.zero_test(d) {
            ZeroTest::Zero { how } => proofs.push(how),
            ZeroTest::NonZero { simplified } => {
                // Not an identity in the entries of g: it may still hold on the group.
                let on_group = decl
                    .group
                    .as_ref()
                    .and_then(|group| on_group::vanishes_on_group(pool, syms, group, d));
                if let Some(how) = on_group {
                    proofs.push(how);
                    continue;
                }
                let shown = print::unicode(pool, simplified, &|s: &str| s.to_string());
                let group_note = if decl.group.is_some() {
                    ", nor zero for g on the group (g^T eta g = eta)"
                } else {
                    ""
                };
                let external_note = if decl.externals.is_empty() {
                    ""
                } else {
                    " for every choice of the external functions (each partial-derivative call \
                     counts as an independent quantity)"
                };
                return Err(syn::Error::new(
                    inv.name.span(),
                    format!(
                        "the declared invariant `{}` is not conserved by the derived equations: \
                         along {along} d/dt {} = {}, which is not identically zero{external_note}{group_note}",
                        inv.name, inv.name, shown
                    ),
                ));
            }
        }
    }
    Ok(proofs)
}

/// `d/dt q(x, xi(x))` with the closed-form velocity substituted.
fn time_derivative_closed(
    pool: &mut Pool,
    syms: &Symbols,
    legendre: &Legendre,
    q: Expr,
    rhs: &[Expr],
) -> Expr {
    let Inverse::Explicit(xi) = &legendre.inverse else {
        unreachable!("only called for closed-form velocities")
    };
    let map: BTreeMap<Expr, Expr> = syms
        .velocity
        .iter()
        .copied()
        .zip(xi.iter().copied())
        .collect();
    let q = pool.substitute(q, &map);
    let rhs: Vec<Expr> = rhs.iter().map(|&f| pool.substitute(f, &map)).collect();
    time_derivative(pool, syms, q, &rhs)
}

/// `d(mu, a, xi)` with the momentum written through the velocity, `mu = dl/dxi(xi, a)`: on
/// the image of the Legendre map (a local diffeomorphism where `l` is regular) an identity in
/// the state is an identity in `(xi, a)` with xi free, so the zero test decides it without
/// evaluating the inverse.
fn through_the_velocity(pool: &mut Pool, syms: &Symbols, legendre: &Legendre, d: Expr) -> Expr {
    let map: BTreeMap<Expr, Expr> = syms
        .momentum
        .iter()
        .copied()
        .zip(legendre.momentum_map.iter().copied())
        .collect();
    pool.substitute(d, &map)
}
