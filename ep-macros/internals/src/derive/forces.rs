//! Lagrange–d'Alembert: the declared force `f` (body frame, in g*) added to the momentum
//! equation, `d/dt dl/dxi = ad*_xi dl/dxi + dl/da ◇ a + f`, and the power `<f, xi>` it puts
//! into the energy (`dh/dt = <f, xi>`, which [`proofs`](super::proofs) checks). The force may
//! read the velocity, so the Jacobian's chain rule through `xi(mu, a)` covers it unchanged.

use super::lower::lower;
use super::symbols::Symbols;
use crate::checked::CheckedSystem;
use crate::symbolic::{Expr, Pool};

/// `rhs` with the force added to its momentum rows, and the power `<f, xi>` (zero unforced).
pub fn add_force(
    pool: &mut Pool,
    syms: &Symbols,
    decl: &CheckedSystem,
    rhs: &mut [Expr],
) -> syn::Result<Expr> {
    let mut power_terms = Vec::with_capacity(decl.force.len());
    for (i, component) in decl.force.iter().enumerate() {
        let f = lower(pool, syms, component)?;
        rhs[i] = pool.add(rhs[i], f);
        power_terms.push(pool.mul(f, syms.velocity[i]));
    }
    Ok(pool.sum(&power_terms))
}
