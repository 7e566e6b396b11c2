//! The exact Jacobian of the Lie–Poisson right-hand side, by the chain rule through the
//! velocity: `dF/dx = ∂F/∂x + ∂F/∂xi · dxi/dx`.
//!
//! With a closed-form velocity `dxi/dx` is differentiated symbolically and the velocity is
//! substituted into every entry, so one CSE over the entries sees every use of each parameter
//! reciprocal (`1/i1`, ...) and computes it once instead of dividing again in a velocity
//! prologue (divisions dominate the cost of these small Jacobians). With a velocity solved at
//! run time the entries keep the velocity symbols and the symbols `d xi^i / d x_l`, which the
//! generated code binds from the implicit-function theorem (`dxi/dmu = H^-1`,
//! `dxi/da = -H^-1 ∂mu/∂a`).

use std::collections::BTreeMap;

use super::legendre::{Inverse, Legendre};
use super::symbols::Symbols;
use crate::symbolic::{Expr, Pool};

/// The Jacobian's nonzero entries.
pub struct Jacobian {
    /// `(row, column, dF_row/dx_column)`, row-major, zero entries left out.
    pub entries: Vec<(usize, usize, Expr)>,
    /// Whether the entries read the velocity and `d xi / d x` symbols (a run-time solve), so the
    /// generated code must bind them first.
    pub reads_velocity: bool,
}

/// `dF/dx` for `rhs = F(mu, a, xi)` in state order.
pub fn jacobian(pool: &mut Pool, syms: &Symbols, legendre: &Legendre, rhs: &[Expr]) -> Jacobian {
    let state = syms.state();
    let (dxi_dx, substitution): (Vec<Vec<Expr>>, Option<BTreeMap<Expr, Expr>>) =
        match &legendre.inverse {
            Inverse::Explicit(xi) => {
                let dxi_dx = xi
                    .iter()
                    .map(|&x| state.iter().map(|&s| pool.diff(x, s)).collect())
                    .collect();
                let map = syms.velocity.iter().copied().zip(xi.iter().copied());
                (dxi_dx, Some(map.collect()))
            }
            Inverse::Solve { .. } => (syms.dxi_dx.clone(), None),
        };
    let mut entries = Vec::new();
    for (k, &f) in rhs.iter().enumerate() {
        let df_dxi: Vec<Expr> = syms.velocity.iter().map(|&v| pool.diff(f, v)).collect();
        for (l, &s) in state.iter().enumerate() {
            let mut terms = vec![pool.diff(f, s)];
            for (i, &d) in df_dxi.iter().enumerate() {
                terms.push(pool.mul(d, dxi_dx[i][l]));
            }
            let mut entry = pool.sum(&terms);
            if let Some(map) = &substitution {
                entry = pool.substitute(entry, map);
            }
            if !pool.is_zero_node(entry) {
                entries.push((k, l, entry));
            }
        }
    }
    Jacobian {
        entries,
        reads_velocity: substitution.is_none(),
    }
}
