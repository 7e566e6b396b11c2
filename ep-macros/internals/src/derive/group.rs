//! The explicit group dependence of the seed's general Euler–Poincaré equation: the torque
//! `T_e^*L_g(dl/dg)` added to the momentum equation and the reconstruction `dg/dt = g rho(xi)`
//! that makes g part of the state.
//!
//! Left trivialization (`xi = g^-1 dg/dt`): moving g to `g exp(t e_i)` changes it by
//! `g rho(e_i)`, so `<T_e^*L_g(dl/dg), e_i> = sum_ab (dl/dg_ab) (g rho(e_i))_ab`. An affine g's
//! constant last row `(0, .., 0, 1)` is not a symbol: `l` does not depend on it and its rate is
//! zero, so both sums run over the named rows only.

use super::symbols::Symbols;
use crate::checked::Group;
use crate::symbolic::{Expr, Pool};

/// `(g rho(e_i))_ab` for every basis element `i` and named entry `(a, b)`, row-major in `(a, b)`.
fn g_times_generators(pool: &mut Pool, syms: &Symbols, group: &Group) -> Vec<Vec<Expr>> {
    group
        .generators
        .iter()
        .map(|rho| {
            let mut entries = Vec::with_capacity(group.names.len());
            for a in 0..group.rows {
                for b in 0..group.size {
                    let mut terms = Vec::new();
                    for (c, rho_row) in rho.iter().enumerate() {
                        let v = rho_row[b];
                        if !v.is_zero() {
                            let g_ac = syms.group[group.index(a, c)];
                            terms.push(pool.scale(v, g_ac));
                        }
                    }
                    entries.push(pool.sum(&terms));
                }
            }
            entries
        })
        .collect()
}

/// What the group dependence adds to the equations.
pub struct GroupTerms {
    /// `<T_e^*L_g(dl/dg), e_i>`, one per basis element.
    pub torque: Vec<Expr>,
    /// `(g rho(xi))_ab` for the named entries, in their listed order.
    pub motion: Vec<Expr>,
}

/// The torque of `l`'s dependence on g and the rate of g, velocity kept as symbols.
pub fn group_terms(pool: &mut Pool, syms: &Symbols, group: &Group, l: Expr) -> GroupTerms {
    let g_rho = g_times_generators(pool, syms, group);
    let dl_dg: Vec<Expr> = syms.group.iter().map(|&g| pool.diff(l, g)).collect();
    let torque = g_rho
        .iter()
        .map(|entries| {
            let terms: Vec<Expr> = dl_dg
                .iter()
                .zip(entries)
                .map(|(&d, &e)| pool.mul(d, e))
                .collect();
            pool.sum(&terms)
        })
        .collect();
    let motion = (0..group.names.len())
        .map(|k| {
            let terms: Vec<Expr> = syms
                .velocity
                .iter()
                .zip(&g_rho)
                .map(|(&xi, entries)| pool.mul(xi, entries[k]))
                .collect();
            pool.sum(&terms)
        })
        .collect();
    GroupTerms { torque, motion }
}
