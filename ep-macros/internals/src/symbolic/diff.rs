//! Symbolic differentiation, memoized per (node, symbol) for the pool's lifetime, so the
//! Jacobian of a right-hand side (n² derivatives sharing subterms) costs about as much as the
//! distinct subterms, not the tree size.

use super::node::{Expr, Func, Node};
use super::pool::Pool;
use crate::rational::Rational;

impl Pool {
    /// `∂e/∂wrt`. `wrt` must be a symbol; for anything else the result is 0 (nothing depends on
    /// a non-symbol in the sense of this engine).
    pub fn diff(&mut self, e: Expr, wrt: Expr) -> Expr {
        match self.sym_idx(wrt) {
            Some(idx) => self.diff_rec(e, wrt, idx),
            None => self.zero_const(),
        }
    }

    pub(super) fn diff_rec(&mut self, e: Expr, x: Expr, idx: u32) -> Expr {
        if !self.depends_on_idx(e, idx) {
            return self.zero_const();
        }
        if e == x {
            return self.one_const();
        }
        if let Some(&d) = self.diff_memo.get(&(e, idx)) {
            return d;
        }
        let d = match self.node(e).clone() {
            Node::External { .. } => self.diff_external(e, x, idx),
            // A number or another symbol does not depend on x (handled above).
            Node::Num(_) | Node::Sym(_) => self.zero_const(),
            Node::Add(terms) => {
                let mut items = Vec::with_capacity(terms.len());
                for (c, t) in terms {
                    let dt = self.diff_rec(t, x, idx);
                    items.push((c, dt));
                }
                self.lincomb(Rational::ZERO, &items)
            }
            Node::Mul(fs) => {
                // Product rule: Σᵢ kᵢ · bᵢ^(kᵢ−1) · ∂bᵢ · Π_{j≠i} bⱼ^kⱼ.
                let mut items = Vec::new();
                for i in 0..fs.len() {
                    let (b, k) = fs[i];
                    if !self.depends_on_idx(b, idx) {
                        continue;
                    }
                    let db = self.diff_rec(b, x, idx);
                    let mut factors = fs.clone();
                    match k.checked_sub(1) {
                        Some(k1) => factors[i].1 = k1,
                        // k = i32::MIN: keep b^k · b^-1 apart (product_pow flags it inexact).
                        None => factors.push((b, -1)),
                    }
                    factors.push((db, 1));
                    let term = self.product_pow(Rational::from(k as i64), &factors);
                    items.push((Rational::ONE, term));
                }
                self.lincomb(Rational::ZERO, &items)
            }
            Node::Func(f, a) => {
                let da = self.diff_rec(a, x, idx);
                match f {
                    Func::Sin => {
                        let c = self.func(Func::Cos, a);
                        self.product_pow(Rational::ONE, &[(c, 1), (da, 1)])
                    }
                    Func::Cos => {
                        let s = self.func(Func::Sin, a);
                        self.product_pow(-Rational::ONE, &[(s, 1), (da, 1)])
                    }
                    Func::Exp => self.product_pow(Rational::ONE, &[(e, 1), (da, 1)]),
                    Func::Ln => self.product_pow(Rational::ONE, &[(a, -1), (da, 1)]),
                    Func::Sqrt => {
                        let half = Rational::new(1, 2).unwrap_or(Rational::ONE);
                        self.product_pow(half, &[(e, -1), (da, 1)])
                    }
                }
            }
        };
        self.diff_memo.insert((e, idx), d);
        d
    }
}
