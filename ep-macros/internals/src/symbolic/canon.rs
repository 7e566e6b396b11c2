//! Canonical construction: sums, products and function applications (see the module docs of
//! `symbolic` for the canonical form). Every constructor collects its operands in one pass,
//! sorts and merges them, and hands the finished node to `Pool::intern`.

use super::node::{Expr, Func, Node, SymbolicError};
use super::pool::{Pool, F_INEXACT};
use crate::rational::Rational;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Zero};

/// Accumulator of one product under construction.
struct ProdState {
    coef: Rational,
    factors: Vec<(Expr, i32)>,
    /// General sum bases, whose rational content is moved into `coef` afterwards.
    sums: Vec<(Expr, i32)>,
    zero: bool,
    inexact: bool,
    zero_divisions: u64,
}

impl Pool {
    // ---------------------------------------------------------------- sums

    /// `a + b`.
    pub fn add(&mut self, a: Expr, b: Expr) -> Expr {
        self.lincomb(Rational::ZERO, &[(Rational::ONE, a), (Rational::ONE, b)])
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Expr, b: Expr) -> Expr {
        self.lincomb(Rational::ZERO, &[(Rational::ONE, a), (-Rational::ONE, b)])
    }

    /// `−a`.
    pub fn neg(&mut self, a: Expr) -> Expr {
        self.lincomb(Rational::ZERO, &[(-Rational::ONE, a)])
    }

    /// `c·a` (distributed over a sum).
    pub fn scale(&mut self, c: Rational, a: Expr) -> Expr {
        self.lincomb(Rational::ZERO, &[(c, a)])
    }

    /// `Σ terms`, built in one pass (use this rather than repeated `add` for long sums).
    pub fn sum(&mut self, terms: &[Expr]) -> Expr {
        let items: Vec<(Rational, Expr)> = terms.iter().map(|&t| (Rational::ONE, t)).collect();
        self.lincomb(Rational::ZERO, &items)
    }

    /// `constant + Σ cᵢ·eᵢ`, canonical. The general sum constructor.
    pub fn lincomb(&mut self, constant: Rational, items: &[(Rational, Expr)]) -> Expr {
        let mut k = constant;
        let mut terms: Vec<(Expr, Rational)> = Vec::with_capacity(items.len() + 2);
        for &(c, e) in items {
            if c.is_zero() {
                continue;
            }
            match &self.nodes[e.index()] {
                Node::Num(v) => k = k + c * *v,
                // The constant comes along as the term `1` and is merged below.
                Node::Add(ts) => terms.extend(ts.iter().map(|&(ci, ti)| (ti, c * ci))),
                _ => terms.push((e, c)),
            }
        }
        self.finish_sum(k, terms)
    }

    fn finish_sum(&mut self, k: Rational, mut terms: Vec<(Expr, Rational)>) -> Expr {
        if !k.is_zero() {
            terms.push((self.one, k));
        }
        terms.sort_by_key(|t| t.0);
        let mut out: Vec<(Rational, Expr)> = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            match out.last_mut() {
                Some(last) if last.1 == e => last.0 = last.0 + c,
                _ => out.push((c, e)),
            }
        }
        out.retain(|t| !t.0.is_zero());
        match out.as_slice() {
            [] => return self.zero,
            [(c, t)] if *t == self.one => return self.num(*c),
            [(c, t)] if c.is_one() => return *t,
            _ => {}
        }
        self.intern(Node::Add(out), 0)
    }

    /// The constant of a sum's terms (the coefficient of the term `1`) and the other terms.
    pub fn split_constant<'a>(
        &self,
        terms: &'a [(Rational, Expr)],
    ) -> (Rational, &'a [(Rational, Expr)]) {
        match terms.first() {
            Some(&(c, t)) if t == self.one => (c, &terms[1..]),
            _ => (Rational::ZERO, terms),
        }
    }

    // ---------------------------------------------------------------- products

    /// `a·b`.
    pub fn mul(&mut self, a: Expr, b: Expr) -> Expr {
        self.product_pow(Rational::ONE, &[(a, 1), (b, 1)])
    }

    /// `Π factors`, built in one pass.
    pub fn product(&mut self, factors: &[Expr]) -> Expr {
        let items: Vec<(Expr, i32)> = factors.iter().map(|&f| (f, 1)).collect();
        self.product_pow(Rational::ONE, &items)
    }

    /// `a / b`; an error if `b` is exactly 0.
    pub fn div(&mut self, a: Expr, b: Expr) -> Result<Expr, SymbolicError> {
        if b == self.zero {
            return Err(SymbolicError("division by zero".into()));
        }
        Ok(self.product_pow(Rational::ONE, &[(a, 1), (b, -1)]))
    }

    /// `a^n`; an error for `0^n` with `n < 0`. `a^0 = 1` (also for `a = 0`).
    pub fn powi(&mut self, a: Expr, n: i32) -> Result<Expr, SymbolicError> {
        if n < 0 && a == self.zero {
            return Err(SymbolicError(format!("0 raised to the negative power {n}")));
        }
        if n == 0 {
            return Ok(self.one);
        }
        if let Node::Mul(fs) = self.node(a) {
            if fs.iter().any(|&(_, k)| k.checked_mul(n).is_none()) {
                return Err(SymbolicError(format!("exponent overflow in a power ^{n}")));
            }
        }
        Ok(self.product_pow(Rational::ONE, &[(a, n)]))
    }

    /// `coef · Π bᵢ^kᵢ`, canonical. The general product constructor; never fails (a `0^-k` is
    /// kept unfolded and counted in `zero_divisions`).
    pub fn product_pow(&mut self, coef: Rational, items: &[(Expr, i32)]) -> Expr {
        let mut st = ProdState {
            coef,
            factors: Vec::with_capacity(items.len() + 2),
            sums: Vec::new(),
            zero: coef.is_zero(),
            inexact: false,
            zero_divisions: 0,
        };
        let mut work: Vec<(Expr, i32)> = items.iter().rev().copied().collect();
        while let Some((e, k)) = work.pop() {
            self.push_factor(e, k, &mut st, &mut work);
        }
        self.zero_divisions += st.zero_divisions;
        if st.zero {
            return self.zero;
        }
        // Move the rational content of sum bases into the coefficient: (2x + 2y)^k = 2^k (x + y)^k.
        let sums = std::mem::take(&mut st.sums);
        for (s, k) in sums {
            match self
                .primitive_part(s)
                .and_then(|(g, prim)| Some((g.checked_powi(k)?, prim)))
            {
                Some((power, prim)) => {
                    st.coef = st.coef * power;
                    st.factors.push((prim, k));
                }
                None => st.factors.push((s, k)),
            }
        }
        self.finish_product(st)
    }

    fn push_factor(&self, e: Expr, k: i32, st: &mut ProdState, work: &mut Vec<(Expr, i32)>) {
        if k == 0 {
            return;
        }
        match &self.nodes[e.index()] {
            Node::Num(v) => {
                if v.is_zero() {
                    if k > 0 {
                        st.zero = true;
                    } else {
                        st.factors.push((e, k));
                        st.zero_divisions += 1;
                    }
                    return;
                }
                // Nonzero, so the power exists.
                match v.checked_powi(k) {
                    Some(p) => st.coef = st.coef * p,
                    None => st.factors.push((e, k)),
                }
            }
            Node::Mul(fs) => {
                let scaled: Option<Vec<(Expr, i32)>> = fs
                    .iter()
                    .map(|&(b, j)| j.checked_mul(k).map(|x| (b, x)))
                    .collect();
                match scaled {
                    Some(s) => work.extend(s),
                    None => {
                        st.factors.push((e, k));
                        st.inexact = true;
                    }
                }
            }
            Node::Add(terms) if terms.len() == 1 => {
                let (c, t) = terms[0];
                // A sum's coefficients are nonzero, so the power exists.
                match c.checked_powi(k) {
                    Some(p) => {
                        st.coef = st.coef * p;
                        work.push((t, k));
                    }
                    None => st.factors.push((e, k)),
                }
            }
            Node::Add(_) => st.sums.push((e, k)),
            Node::Func(Func::Sqrt, a) if k.unsigned_abs() >= 2 => {
                // √a^k = a^q · √a^r with k = 2q + r, r ∈ {-1, 0, 1} (valid wherever √a is real).
                let (q, r) = (k / 2, k % 2);
                if r != 0 {
                    st.factors.push((e, r));
                }
                work.push((*a, q));
            }
            _ => st.factors.push((e, k)),
        }
    }

    /// `s = g · prim` with `g > 0` rational and `prim` having coprime integer coefficients;
    /// `None` if `s` already is primitive or the content overflows.
    fn primitive_part(&mut self, s: Expr) -> Option<(Rational, Expr)> {
        let Node::Add(terms) = self.node(s) else {
            return None;
        };
        // g = gcd of the numerators / lcm of the denominators.
        let (mut nums, mut dens) = (BigInt::zero(), BigInt::one());
        for c in terms.iter().map(|t| t.0) {
            let (n, d) = c.to_big();
            nums = nums.gcd(&n);
            dens = dens.lcm(&d);
        }
        if nums.is_zero() {
            return None;
        }
        let g = Rational::from_big(nums, dens);
        if g.is_one() {
            return None;
        }
        let inv = g.checked_recip()?;
        let terms = terms.clone();
        let items: Vec<(Rational, Expr)> = terms.iter().map(|&(c, t)| (c * inv, t)).collect();
        let prim = self.lincomb(Rational::ZERO, &items);
        Some((g, prim))
    }

    fn finish_product(&mut self, mut st: ProdState) -> Expr {
        if st.coef.is_zero() {
            return self.zero;
        }
        st.factors.sort_by_key(|f| f.0);
        let mut out: Vec<(Expr, i32)> = Vec::with_capacity(st.factors.len());
        for &(b, k) in &st.factors {
            match out.last_mut() {
                Some(last) if last.0 == b => match last.1.checked_add(k) {
                    Some(s) => last.1 = s,
                    None => {
                        out.push((b, k));
                        st.inexact = true;
                    }
                },
                _ => out.push((b, k)),
            }
        }
        out.retain(|f| f.1 != 0);
        // √a·√a may have met only now: fold again.
        if out.iter().any(|&(b, k)| {
            k.unsigned_abs() >= 2 && matches!(self.node(b), Node::Func(Func::Sqrt, _))
        }) {
            let e = self.product_pow(st.coef, &out);
            if st.inexact {
                self.info[e.index()].flags |= F_INEXACT;
            }
            return e;
        }
        let term = if out.is_empty() {
            return self.num(st.coef);
        } else if out.len() == 1 && out[0].1 == 1 {
            out[0].0
        } else {
            self.intern(Node::Mul(out), if st.inexact { F_INEXACT } else { 0 })
        };
        if st.coef.is_one() {
            term
        } else {
            self.lincomb(Rational::ZERO, &[(st.coef, term)])
        }
    }

    // ---------------------------------------------------------------- functions

    /// `f(a)`, folded where the value is an exact rational (sin 0, cos 0, exp 0, ln 1, √(p²/q²)).
    pub fn func(&mut self, f: Func, a: Expr) -> Expr {
        if let Node::Num(v) = *self.node(a) {
            let folded = match f {
                Func::Sin if v.is_zero() => Some(Rational::ZERO),
                Func::Cos | Func::Exp if v.is_zero() => Some(Rational::ONE),
                Func::Ln if v.is_one() => Some(Rational::ZERO),
                Func::Sqrt => v.sqrt_exact(),
                _ => None,
            };
            if let Some(r) = folded {
                return self.num(r);
            }
        }
        self.intern(Node::Func(f, a), 0)
    }
}
