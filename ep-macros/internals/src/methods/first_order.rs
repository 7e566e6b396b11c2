//! The methods of a first-order Lagrangian (linear in the velocity): `FirstOrder<A, D>`'s
//! `constraint`, `momentum`, `advection` and `partial_derivatives`, over the configuration
//! `a` (advected components, then group entries) and the velocity; and the declared `l` and
//! `ad*`, which the generated trait has no method for but a run-time declaration answers.

use super::method::{Method, Prologue, Slice};
use crate::derive::FirstOrderDerived;
use crate::symbolic::Expr;

/// Which matrix of `ep_core::first_order::FirstOrderPartials` a partial derivative goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartialTarget {
    /// `∂R/∂a`, `D × A` (`constraint_a`).
    ConstraintA,
    /// `∂(-xi.a)/∂a`, `A × A` (`advection_a`).
    AdvectionA,
    /// `∂(-xi.a)/∂xi`, `A × D` (`advection_xi`).
    AdvectionXi,
}

impl PartialTarget {
    /// The field of `FirstOrderPartials` it is.
    pub fn field(self) -> &'static str {
        match self {
            PartialTarget::ConstraintA => "constraint_a",
            PartialTarget::AdvectionA => "advection_a",
            PartialTarget::AdvectionXi => "advection_xi",
        }
    }
}

/// The methods of a first-order declaration.
#[derive(Clone, Debug)]
pub struct FirstOrderMethods {
    /// `constraint(a)`: `K(a)` row-major (`D * D`), then `b(a)` (`D`).
    pub constraint: Method,
    /// `momentum(a)`: `mu(a)`.
    pub momentum: Method,
    /// `advection(a, xi)`: `-xi.a` (and `g rho(xi)` with `group = [..]`).
    pub advection: Method,
    /// `partial_derivatives(a, xi)`: the nonzero entries of the three matrices, in the order
    /// constraint, advection in `a`, advection in `xi`, each row-major (deterministic), placed
    /// at [`FirstOrderMethods::partials_at`].
    pub partials: Method,
    /// Where each partial derivative goes: matrix, row, column.
    pub partials_at: Vec<(PartialTarget, usize, usize)>,
    /// `l(xi, a)` as declared.
    pub lagrangian: Method,
    /// `ad*_xi mu`.
    pub ad_star: Method,
}

/// The methods of the first-order derivation `d`.
pub fn first_order(d: &FirstOrderDerived) -> FirstOrderMethods {
    let configuration = d.syms.configuration();
    let velocity = d.syms.velocity.clone();
    let method = |slices: &[(&'static str, &[Expr])], outputs: Vec<Expr>| Method {
        inputs: slices
            .iter()
            .map(|&(name, symbols)| Slice {
                name,
                symbols: symbols.to_vec(),
            })
            .collect(),
        prologue: Prologue::None,
        outputs,
    };
    let a: &[(&'static str, &[Expr])] = &[("a", &configuration)];
    let a_xi: &[(&'static str, &[Expr])] = &[("a", &configuration), ("xi", &velocity)];

    let mut k_and_b: Vec<Expr> = d.forms.constraint.iter().flatten().copied().collect();
    k_and_b.extend(d.forms.offset.iter().copied());

    let blocks = [
        (PartialTarget::ConstraintA, &d.forms.residual_da),
        (PartialTarget::AdvectionA, &d.forms.advection_da),
        (PartialTarget::AdvectionXi, &d.forms.advection_dxi),
    ];
    let mut partials_at = Vec::new();
    let mut partials = Vec::new();
    for (target, matrix) in blocks {
        for (r, row) in matrix.iter().enumerate() {
            for (c, &e) in row.iter().enumerate() {
                if !d.pool.is_zero_node(e) {
                    partials_at.push((target, r, c));
                    partials.push(e);
                }
            }
        }
    }
    FirstOrderMethods {
        constraint: method(a, k_and_b),
        momentum: method(a, d.forms.momentum.clone()),
        advection: method(a_xi, d.forms.advection.clone()),
        partials: method(a_xi, partials),
        partials_at,
        lagrangian: method(
            &[("xi", &velocity), ("a", &configuration)],
            vec![d.lagrangian],
        ),
        ad_star: method(
            &[("xi", &velocity), ("mu", &d.syms.momentum)],
            d.ad_star.clone(),
        ),
    }
}
