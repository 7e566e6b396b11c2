//! The exact parameter Jacobian `d rhs / d p` for the struct's `f64` fields, by the chain rule
//! through the velocity: `dF/dp = ∂F/∂p + ∂F/∂xi · dxi/dp`.
//!
//! With a closed-form velocity `xi(mu, a, p)` (e.g. `mu / I`, which depends on the inertia)
//! `dxi/dp` is differentiated symbolically and the velocity substituted, as for the state
//! Jacobian. With a velocity solved at run time the entries keep the velocity symbols and the
//! symbols `d xi^i / d p_k`, which the generated code binds from the implicit-function theorem
//! on `dl/dxi(xi, a, p) = mu`: `dxi/dp = -H^-1 ∂(dl/dxi)/∂p`.

use std::collections::BTreeMap;

use super::legendre::{Inverse, Legendre};
use super::symbols::Symbols;
use crate::symbolic::{Expr, Pool};

/// The parameter Jacobian's nonzero entries and what the generated code must bind for them.
pub struct ParamJacobian {
    /// `(row, field, dF_row/dp_field)`, row-major, zero entries left out.
    pub entries: Vec<(usize, usize, Expr)>,
    /// For a velocity solved at run time: `∂(dl/dxi_i)/∂p_k` (in xi, a, p), `n × P`, and the
    /// symbols `d xi^i / d p_k` the entries read; `None` for a closed-form velocity.
    pub implicit: Option<ImplicitVelocity>,
}

/// What the implicit-function theorem needs at run time.
pub struct ImplicitVelocity {
    /// `∂(dl/dxi_i)/∂p_k`.
    pub dmomentum_dp: Vec<Vec<Expr>>,
    /// The symbols `d xi^i / d p_k`.
    pub dxi_dp: Vec<Vec<Expr>>,
}

/// `dF/dp` for `rhs = F(mu, a, xi; p)` in state order, columns in field order.
pub fn param_jacobian(
    pool: &mut Pool,
    syms: &Symbols,
    legendre: &Legendre,
    rhs: &[Expr],
) -> ParamJacobian {
    let (dxi_dp, substitution, implicit) = match &legendre.inverse {
        Inverse::Explicit(xi) => {
            let dxi_dp: Vec<Vec<Expr>> = xi
                .iter()
                .map(|&x| syms.fields.iter().map(|&p| pool.diff(x, p)).collect())
                .collect();
            let map: BTreeMap<Expr, Expr> = syms
                .velocity
                .iter()
                .copied()
                .zip(xi.iter().copied())
                .collect();
            (dxi_dp, Some(map), None)
        }
        Inverse::Solve { .. } => {
            let dxi_dp: Vec<Vec<Expr>> = (0..syms.velocity.len())
                .map(|i| {
                    (0..syms.fields.len())
                        .map(|k| pool.symbol(&format!("__ep_dxip_{i}_{k}")))
                        .collect()
                })
                .collect();
            let dmomentum_dp = legendre
                .momentum_map
                .iter()
                .map(|&m| syms.fields.iter().map(|&p| pool.diff(m, p)).collect())
                .collect();
            let implicit = ImplicitVelocity {
                dmomentum_dp,
                dxi_dp: dxi_dp.clone(),
            };
            (dxi_dp, None, Some(implicit))
        }
    };
    let mut entries = Vec::new();
    for (row, &f) in rhs.iter().enumerate() {
        let df_dxi: Vec<Expr> = syms.velocity.iter().map(|&v| pool.diff(f, v)).collect();
        for (k, &p) in syms.fields.iter().enumerate() {
            let mut terms = vec![pool.diff(f, p)];
            for (i, &d) in df_dxi.iter().enumerate() {
                terms.push(pool.mul(d, dxi_dp[i][k]));
            }
            let mut entry = pool.sum(&terms);
            if let Some(map) = &substitution {
                entry = pool.substitute(entry, map);
            }
            if !pool.is_zero_node(entry) {
                entries.push((row, k, entry));
            }
        }
    }
    ParamJacobian { entries, implicit }
}
