//! Calls of the run-time functions declared in `external(..)`: construction, the chain rule,
//! and what the evaluators need to treat a call as an independent atom.
//!
//! A call is the node [`Node::External`]: a partial derivative `∂^orders f_function(args)`.
//! The engine never looks inside `f`; it knows only
//!
//! - the chain rule: `∂/∂x ∂^α f(a) = Σ_j ∂^(α + e_j) f(a) · ∂a_j/∂x`, so each derivative
//!   raises one order of the multi-index (the right-hand side of a Lagrangian with an external
//!   term needs first partials, its Jacobian second partials; a force or invariant one order
//!   less);
//! - that two calls are equal when their function, orders and (canonical) arguments are: the
//!   multi-index says how often each argument is differentiated, not in which order, so mixed
//!   partials commute by construction (the functions are assumed smooth enough, C² for the
//!   Jacobian of a Lagrangian term);
//! - for numbers: nothing. Evaluators ask their environment for a call's value as they do for a
//!   symbol; the zero test gives every distinct call an independent random value (sound for
//!   "identically zero for every function", see `zero`).

use std::collections::BTreeSet;

use super::node::{Expr, Node};
use super::pool::Pool;
use crate::rational::Rational;

impl Pool {
    /// The call `∂^orders f(args)` of external function number `function`, called `name`.
    pub fn external(
        &mut self,
        function: u32,
        name: &str,
        orders: Vec<u8>,
        args: Vec<Expr>,
    ) -> Expr {
        self.intern(
            Node::External {
                function,
                name: name.to_string(),
                orders,
                args,
            },
            0,
        )
    }

    /// `∂e/∂x` for a call `e` (symbol `x` with index `idx`), by the chain rule.
    pub(super) fn diff_external(&mut self, e: Expr, x: Expr, idx: u32) -> Expr {
        let Node::External {
            function,
            name,
            orders,
            args,
        } = self.node(e).clone()
        else {
            return self.zero_const();
        };
        let mut items = Vec::new();
        for (j, &a) in args.iter().enumerate() {
            if !self.depends_on_idx(a, idx) {
                continue;
            }
            let da = self.diff_rec(a, x, idx);
            let mut raised = orders.clone();
            raised[j] = raised[j].saturating_add(1);
            let partial = self.external(function, &name, raised, args.clone());
            let term = self.product_pow(Rational::ONE, &[(partial, 1), (da, 1)]);
            items.push((Rational::ONE, term));
        }
        self.lincomb(Rational::ZERO, &items)
    }

    /// The key an evaluator's random environment is drawn from: a symbol's name, or for a call
    /// a text naming its function, orders and node (so distinct calls get independent values).
    pub fn atom_key(&self, e: Expr) -> String {
        match self.node(e) {
            Node::Sym(name) => name.clone(),
            Node::External {
                function, orders, ..
            } => format!("\u{0}external {function} {orders:?} #{}", e.index()),
            _ => String::new(),
        }
    }

    /// The atoms of `roots`, in handle order: their free symbols and every external call in
    /// them (the values an evaluator's environment must supply).
    pub fn atoms(&self, roots: &[Expr]) -> BTreeSet<Expr> {
        let mut out: BTreeSet<Expr> = roots.iter().flat_map(|&e| self.free_symbols(e)).collect();
        let mut seen = vec![false; self.len()];
        let mut stack: Vec<Expr> = roots.to_vec();
        while let Some(e) = stack.pop() {
            if std::mem::replace(&mut seen[e.index()], true) {
                continue;
            }
            match self.node(e) {
                Node::Num(_) | Node::Sym(_) => {}
                Node::Add(terms) => stack.extend(terms.iter().map(|t| t.1)),
                Node::Mul(fs) => stack.extend(fs.iter().map(|f| f.0)),
                Node::Func(_, a) => stack.push(*a),
                Node::External { args, .. } => {
                    out.insert(e);
                    stack.extend(args.iter().copied());
                }
            }
        }
        out
    }
}
