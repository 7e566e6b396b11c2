//! Expansion: distribute products over sums and multiply out positive integer powers of sums,
//! recursively (also inside function arguments). Negative powers of sums stay as factors, so the
//! result of a Laurent polynomial is its unique normal form `c₀ + Σ cᵢ·monomialᵢ`, and that of a
//! rational function is a sum of monomials times powers of (expanded) denominators.
//!
//! Only used when asked (the zero test, printing normal forms): construction never expands, so
//! derivatives stay compact DAGs. Memoized for the pool's lifetime.
//!
//! Two limits keep a pathological input from exhausting the compiler: a power of a sum above
//! [`MAX_EXPANDED_POWER`] and a product of sums with more than [`MAX_PRODUCT_TERMS`] pairwise
//! products stay unexpanded. The result is then not flagged as expanded, and the zero test
//! does not treat it as a normal form (it falls back to randomized evaluation).

/// Largest power of a sum that is multiplied out.
pub const MAX_EXPANDED_POWER: i32 = 64;
/// Largest number of pairwise term products in one distribution step.
pub const MAX_PRODUCT_TERMS: usize = 250_000;

use super::node::{Expr, Node};
use super::pool::{Pool, F_EXPANDED};
use crate::rational::Rational;

impl Pool {
    /// The expanded form of `e` (see the module docs).
    pub fn expand(&mut self, e: Expr) -> Expr {
        if self.flags(e) & F_EXPANDED != 0 {
            return e;
        }
        if let Some(&r) = self.expand_memo.get(&e) {
            return r;
        }
        // A request for `e` while `e` is being expanded (a product left unexpanded by the
        // limits, met again inside a distribution) gets `e` itself: correct, just not expanded.
        self.expand_memo.insert(e, e);
        let r = match self.node(e).clone() {
            Node::Num(_) | Node::Sym(_) => e,
            Node::Func(f, a) => {
                let x = self.expand(a);
                self.func(f, x)
            }
            Node::External {
                function,
                name,
                orders,
                args,
            } => {
                let args: Vec<Expr> = args.into_iter().map(|a| self.expand(a)).collect();
                self.external(function, &name, orders, args)
            }
            Node::Add(terms) => {
                let mut items = Vec::with_capacity(terms.len());
                for (c, t) in terms {
                    let x = self.expand(t);
                    items.push((c, x));
                }
                self.lincomb(Rational::ZERO, &items)
            }
            Node::Mul(fs) => {
                let mut acc = self.one_const();
                for (b, k) in fs {
                    let x = self.expand(b);
                    if k > MAX_EXPANDED_POWER && matches!(self.node(x), Node::Add(_)) {
                        let p = self.product_pow(Rational::ONE, &[(x, k)]);
                        acc = self.mul_expanded(acc, p);
                    } else if k > 0 && matches!(self.node(x), Node::Add(_)) {
                        for _ in 0..k {
                            acc = self.mul_expanded(acc, x);
                        }
                    } else {
                        let mut p = self.product_pow(Rational::ONE, &[(x, k)]);
                        if self.flags(p) & F_EXPANDED == 0 {
                            p = self.expand(p);
                        }
                        acc = self.mul_expanded(acc, p);
                    }
                }
                acc
            }
        };
        self.expand_memo.insert(e, r);
        r
    }

    /// Product of two expanded expressions, distributed.
    fn mul_expanded(&mut self, a: Expr, b: Expr) -> Expr {
        let (ka, ta) = self.as_linear(a);
        let (kb, tb) = self.as_linear(b);
        if ta.len().saturating_mul(tb.len()) > MAX_PRODUCT_TERMS {
            return self.mul(a, b);
        }
        let mut items: Vec<(Rational, Expr)> = Vec::with_capacity((ta.len() + 1) * (tb.len() + 1));
        let constant = ka * kb;
        for (k, ts) in [(kb, &ta), (ka, &tb)] {
            if k.is_zero() {
                continue;
            }
            items.extend(ts.iter().map(|&(c, t)| (c * k, t)));
        }
        for &(c1, t1) in &ta {
            for &(c2, t2) in &tb {
                let mut p = self.product_pow(Rational::ONE, &[(t1, 1), (t2, 1)]);
                if self.flags(p) & F_EXPANDED == 0 {
                    // Only √s·√s = s with s a sum can get here.
                    p = self.expand(p);
                }
                items.push((c1 * c2, p));
            }
        }
        self.lincomb(constant, &items)
    }

    /// `e` as `constant + Σ cᵢ tᵢ`.
    pub(super) fn as_linear(&self, e: Expr) -> (Rational, Vec<(Rational, Expr)>) {
        match self.node(e) {
            Node::Num(v) => (*v, Vec::new()),
            Node::Add(terms) => {
                let (k, rest) = self.split_constant(terms);
                (k, rest.to_vec())
            }
            _ => (Rational::ZERO, vec![(Rational::ONE, e)]),
        }
    }
}
