//! The exact input Jacobian `dF/du` of a system with `input = [..]`: the inputs enter only
//! through the force, and the velocity `xi(mu, a)` does not depend on them, so it is the plain
//! partial derivative at fixed `xi` (with a closed-form velocity substituted afterwards, as in
//! the state Jacobian, so one CSE sees every use of a parameter reciprocal).

use std::collections::BTreeMap;

use super::jacobian::Jacobian;
use super::legendre::{Inverse, Legendre};
use super::symbols::Symbols;
use crate::symbolic::{Expr, Pool};

/// `dF/du` for `rhs = F(mu, a, xi, t, u)` in state order, columns in input order.
pub fn input_jacobian(
    pool: &mut Pool,
    syms: &Symbols,
    legendre: &Legendre,
    rhs: &[Expr],
) -> Jacobian {
    let substitution: Option<BTreeMap<Expr, Expr>> = match &legendre.inverse {
        Inverse::Explicit(xi) => Some(
            syms.velocity
                .iter()
                .copied()
                .zip(xi.iter().copied())
                .collect(),
        ),
        Inverse::Solve { .. } => None,
    };
    let mut entries = Vec::new();
    for (row, &f) in rhs.iter().enumerate() {
        for (k, &u) in syms.input.iter().enumerate() {
            let mut entry = pool.diff(f, u);
            if let Some(map) = &substitution {
                entry = pool.substitute(entry, map);
            }
            if !pool.is_zero_node(entry) {
                entries.push((row, k, entry));
            }
        }
    }
    Jacobian {
        entries,
        reads_velocity: substitution.is_none(),
    }
}
