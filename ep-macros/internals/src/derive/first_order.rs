//! First-order (presymplectic) Lagrangians: `l` linear in the velocity, `l = <mu(a), xi> + l0(a)`.
//!
//! [`first_order`] turns such an `l` into [`FirstOrderForms`]: the constraint `K(a) xi = b(a)`
//! that replaces the momentum equation (the gauge fixes its kernel), the momentum `mu(a)`, the
//! advection, and the partial derivatives of the residual and the advection that ep-core's
//! `FirstOrderFlow` builds its exact Jacobian from. With `group = [..]` the group entries are
//! part of the configuration `a` (advected components, then group entries), advected by
//! `g rho(xi)`. The derivation of the constraint, and why the compile-time rank test of the
//! gauge may sample off the group, are in docs/derivations.md, "First-order Lagrangians".

use super::modular::{self, Residues};
use super::symbols::Symbols;
use crate::checked::CheckedSystem;
use crate::symbolic::{Expr, Pool};
use std::collections::BTreeMap;

/// The first-order system: everything the emitter needs.
pub struct FirstOrderForms {
    /// `mu_i(a)`. Here and below `a` is the configuration: the advected components, then the
    /// group entries (with `group = [..]`).
    pub momentum: Vec<Expr>,
    /// `K(a)`, row-major `n × n`.
    pub constraint: Vec<Vec<Expr>>,
    /// `b(a)`.
    pub offset: Vec<Expr>,
    /// `-xi.a` and then `g rho(xi)`, linear in the velocity symbols.
    pub advection: Vec<Expr>,
    /// The kernel dimension of `K` at a generic point (mod-p rank).
    pub generic_kernel: usize,
    /// `∂R/∂a` at fixed xi, row-major `n × m` (m configuration components), with
    /// `R(xi, a) = K(a) xi - b(a)`: by the implicit-function theorem the velocity's derivative
    /// solves `K dxi/da_l = -∂R/∂a_l` (gauge components held fixed), which is what the exact
    /// Jacobian of the flow needs.
    pub residual_da: Vec<Vec<Expr>>,
    /// `∂(-xi.a)/∂a` at fixed xi, `m × m`.
    pub advection_da: Vec<Vec<Expr>>,
    /// `∂(-xi.a)/∂xi` at fixed a, `m × n`.
    pub advection_dxi: Vec<Vec<Expr>>,
}

const SEED: u64 = 0x6669_7273_745f_6f72;

/// Derive `K(a) xi = b(a)` from the momentum map and the right-hand side `F(mu, a, xi)` of the
/// regular derivation (whose first `n` components are `ad*_xi mu + dl/da ◇ a`, the rest
/// `-xi.a`); check that the gauge fixes xi generically.
pub fn first_order(
    pool: &mut Pool,
    syms: &Symbols,
    decl: &CheckedSystem,
    momentum: &[Expr],
    rhs: &[Expr],
) -> syn::Result<FirstOrderForms> {
    let n = syms.velocity.len();
    if decl.gauge.is_empty() {
        return Err(syn::Error::new(
            decl.lagrangian_span,
            format!(
                "the Lagrangian is linear in the velocity ({}): a first-order Lagrangian, whose EP equation is the \
                 constraint K(a) xi = b(a) with the gauge freedom in its kernel; declare which velocity components \
                 to fix, e.g. `gauge({} = 1)`",
                decl.velocity.iter().map(ToString::to_string).collect::<Vec<_>>().join(", "),
                decl.velocity[0]
            ),
        ));
    }
    // The configuration's rates: `-xi.a` for the advected components, `g rho(xi)` for the group.
    let configuration = syms.configuration();
    let advection: Vec<Expr> = rhs[n..].to_vec();
    // mu -> mu(a) in ad*_xi mu + dl/da ◇ a
    let to_a: BTreeMap<Expr, Expr> = syms
        .momentum
        .iter()
        .copied()
        .zip(momentum.iter().copied())
        .collect();
    let ep_rhs: Vec<Expr> = rhs[..n]
        .iter()
        .map(|&f| pool.substitute(f, &to_a))
        .collect();
    // d/dt mu(a, g) = Dmu_a (-xi.a) + Dmu_g (g rho(xi))
    let dmu_dt: Vec<Expr> = momentum
        .iter()
        .map(|&mu| {
            let terms: Vec<Expr> = configuration
                .iter()
                .zip(&advection)
                .map(|(&a, &da)| {
                    let d = pool.diff(mu, a);
                    pool.mul(d, da)
                })
                .collect();
            pool.sum(&terms)
        })
        .collect();
    let residual: Vec<Expr> = (0..n).map(|j| pool.sub(dmu_dt[j], ep_rhs[j])).collect();
    let constraint: Vec<Vec<Expr>> = residual
        .iter()
        .map(|&r| syms.velocity.iter().map(|&v| pool.diff(r, v)).collect())
        .collect();
    let at_rest: BTreeMap<Expr, Expr> = syms.velocity.iter().map(|&v| (v, pool.zero())).collect();
    let mut offset: Vec<Expr> = residual
        .iter()
        .map(|&r| {
            let r0 = pool.substitute(r, &at_rest);
            pool.neg(r0)
        })
        .collect();
    let mut constraint = constraint;
    if let Some(group) = &decl.group {
        zero_on_group(pool, syms, group, constraint.iter_mut().flatten());
        zero_on_group(pool, syms, group, offset.iter_mut());
    }

    // Generic ranks of K and of K with the gauge rows, modulo a prime.
    let entries: Vec<Expr> = constraint.iter().flatten().copied().collect();
    let mut rng = Residues::new(SEED);
    let mut kernel = n;
    let mut gauged_rank = 0;
    for _ in 0..4 {
        let point = modular::random_point_mod(pool, &entries, &mut rng);
        let k: Option<Vec<Vec<u64>>> = constraint
            .iter()
            .map(|row| {
                row.iter()
                    .map(|&e| pool.eval_mod(e, &|s| point[&s]))
                    .collect()
            })
            .collect();
        let Some(k) = k else {
            // Not rational in a: skip the compile-time rank test (the run-time solve still checks).
            kernel = usize::MAX;
            gauged_rank = n;
            break;
        };
        kernel = kernel.min(n - modular::rank(k.clone()));
        let mut stacked = k;
        for g in &decl.gauge {
            let mut row = vec![0u64; n];
            row[g.index] = 1;
            stacked.push(row);
        }
        gauged_rank = gauged_rank.max(modular::rank(stacked));
    }
    if gauged_rank < n {
        let fixed: Vec<String> = decl.gauge.iter().map(|g| g.component.to_string()).collect();
        return Err(syn::Error::new(
            decl.gauge[0].component.span(),
            format!(
                "the gauge does not fix the velocity: the constraint K(a) xi = b(a) has a kernel of dimension {kernel} \
                 at a generic state, and fixing ({}) leaves {} direction(s) free; fix one more component per \
                 free direction",
                fixed.join(", "),
                n - gauged_rank
            ),
        ));
    }
    let residual_da = jacobian(pool, &residual, &configuration);
    let advection_da = jacobian(pool, &advection, &configuration);
    let advection_dxi = jacobian(pool, &advection, &syms.velocity);
    Ok(FirstOrderForms {
        momentum: momentum.to_vec(),
        constraint,
        offset,
        advection,
        generic_kernel: kernel,
        residual_da,
        advection_da,
        advection_dxi,
    })
}

/// Replace the entries that vanish on the group (not identically in g's entries) by an exact
/// zero. A row of K that vanishes only on the group (for the seed particle the spin-phase row,
/// zero by the symmetry `g -> g exp(phi J3)`) would otherwise be evaluated as round-off, which
/// the run-time row equilibration scales up to a unit row of noise and the solve then finds
/// inconsistent; as an exact zero it is the gauge's kernel row it is on the group.
fn zero_on_group<'e>(
    pool: &mut Pool,
    syms: &Symbols,
    group: &crate::checked::Group,
    entries: impl Iterator<Item = &'e mut Expr>,
) {
    for e in entries {
        if !pool.is_zero_node(*e)
            && super::on_group::vanishes_on_group(pool, syms, group, *e).is_some()
        {
            *e = pool.zero();
        }
    }
}

/// `∂f_r/∂x_c`, row-major.
fn jacobian(pool: &mut Pool, f: &[Expr], wrt: &[Expr]) -> Vec<Vec<Expr>> {
    f.iter()
        .map(|&e| wrt.iter().map(|&x| pool.diff(e, x)).collect())
        .collect()
}
