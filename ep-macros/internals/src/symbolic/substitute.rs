//! Substitution of symbols by expressions (e.g. xi = xi(mu, a) into the right-hand side).
//! Subtrees that mention none of the substituted symbols are returned as they are (one bitset
//! test), and each shared node is rebuilt once per call.

use std::collections::BTreeMap;

use super::fxhash::FxHashMap;
use super::node::{Expr, Node, SymbolicError};
use super::pool::Pool;

impl Pool {
    /// `e` with every symbol `s` in `map` replaced by `map[s]`, simultaneously (a replacement is
    /// not substituted again). Keys that are not symbols are ignored. Substituting 0 into a
    /// negative power leaves `0^-k` unfolded (its value is infinite); use [`Pool::try_substitute`]
    /// to have that reported as an error.
    pub fn substitute(&mut self, e: Expr, map: &BTreeMap<Expr, Expr>) -> Expr {
        let keys: Vec<Expr> = map.keys().copied().collect();
        let mask = self.mask(&keys);
        let mut memo = FxHashMap::default();
        self.subst_rec(e, map, &mask, &mut memo)
    }

    /// As [`Pool::substitute`], but an error if the substitution divides by an exact zero.
    pub fn try_substitute(
        &mut self,
        e: Expr,
        map: &BTreeMap<Expr, Expr>,
    ) -> Result<Expr, SymbolicError> {
        let before = self.zero_divisions;
        let r = self.substitute(e, map);
        if self.zero_divisions != before {
            return Err(SymbolicError("the substitution divides by zero".into()));
        }
        Ok(r)
    }

    fn subst_rec(
        &mut self,
        e: Expr,
        map: &BTreeMap<Expr, Expr>,
        mask: &[u64],
        memo: &mut FxHashMap<Expr, Expr>,
    ) -> Expr {
        if !self.intersects(e, mask) {
            return e;
        }
        if let Some(&r) = memo.get(&e) {
            return r;
        }
        let r = match self.node(e).clone() {
            Node::Num(_) => e,
            Node::Sym(_) => map.get(&e).copied().unwrap_or(e),
            Node::Add(terms) => {
                let mut items = Vec::with_capacity(terms.len());
                for (c, t) in terms {
                    let s = self.subst_rec(t, map, mask, memo);
                    items.push((c, s));
                }
                self.lincomb(crate::rational::Rational::ZERO, &items)
            }
            Node::Mul(fs) => {
                let mut items = Vec::with_capacity(fs.len());
                for (b, k) in fs {
                    let s = self.subst_rec(b, map, mask, memo);
                    items.push((s, k));
                }
                self.product_pow(crate::rational::Rational::ONE, &items)
            }
            Node::Func(f, a) => {
                let s = self.subst_rec(a, map, mask, memo);
                self.func(f, s)
            }
            Node::External {
                function,
                name,
                orders,
                args,
            } => {
                let args: Vec<Expr> = args
                    .into_iter()
                    .map(|a| self.subst_rec(a, map, mask, memo))
                    .collect();
                self.external(function, &name, orders, args)
            }
        };
        memo.insert(e, r);
        r
    }
}
