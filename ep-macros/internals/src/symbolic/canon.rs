//! Canonical construction: sums, products and function applications (see the module docs of
//! `symbolic` for the canonical form). Every constructor collects its operands in one pass,
//! sorts and merges them, and hands the finished node to `Pool::intern`.

use super::node::{Expr, Func, Node, SymbolicError};
use super::pool::{Pool, F_INEXACT};
use crate::rational::Rational;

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
        let mut inexact = false;
        let mut terms: Vec<(Expr, Rational)> = Vec::with_capacity(items.len() + 2);
        for &(c, e) in items {
            if c.is_zero() {
                continue;
            }
            match &self.nodes[e.index()] {
                Node::Num(v) => match c.checked_mul(*v).and_then(|x| k.checked_add(x)) {
                    Some(s) => k = s,
                    None => {
                        terms.push((e, c));
                        inexact = true;
                    }
                },
                Node::Add(ts) => {
                    let scaled: Option<Vec<(Expr, Rational)>> = ts
                        .iter()
                        .map(|&(ci, ti)| c.checked_mul(ci).map(|x| (ti, x)))
                        .collect();
                    match scaled {
                        // The constant comes along as the term `1` and is merged below.
                        Some(s) => terms.extend(s),
                        None => {
                            terms.push((e, c));
                            inexact = true;
                        }
                    }
                }
                _ => terms.push((e, c)),
            }
        }
        self.finish_sum(k, terms, inexact)
    }

    fn finish_sum(
        &mut self,
        k: Rational,
        mut terms: Vec<(Expr, Rational)>,
        mut inexact: bool,
    ) -> Expr {
        if !k.is_zero() {
            terms.push((self.one, k));
        }
        terms.sort_by_key(|t| t.0);
        let mut out: Vec<(Rational, Expr)> = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            match out.last_mut() {
                Some(last) if last.1 == e => match last.0.checked_add(c) {
                    Some(s) => last.0 = s,
                    None => {
                        out.push((c, e));
                        inexact = true;
                    }
                },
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
        self.intern(Node::Add(out), if inexact { F_INEXACT } else { 0 })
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
            match self.primitive_part(s) {
                Some((g, prim)) => match g.checked_powi(k).and_then(|p| st.coef.checked_mul(p)) {
                    Some(c) => {
                        st.coef = c;
                        st.factors.push((prim, k));
                    }
                    None => {
                        st.factors.push((s, k));
                        st.inexact = true;
                    }
                },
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
                match v.checked_powi(k).and_then(|p| st.coef.checked_mul(p)) {
                    Some(c) => st.coef = c,
                    None => {
                        st.factors.push((e, k));
                        st.inexact = true;
                    }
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
                match c.checked_powi(k).and_then(|p| st.coef.checked_mul(p)) {
                    Some(cc) => {
                        st.coef = cc;
                        work.push((t, k));
                    }
                    None => {
                        st.factors.push((e, k));
                        st.inexact = true;
                    }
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
        let mut nums: i128 = 0;
        let mut dens: i128 = 1;
        for c in terms.iter().map(|t| t.0) {
            nums = gcd_i128(nums, c.numer());
            let g = gcd_i128(dens, c.denom());
            dens = (dens / g.max(1)).checked_mul(c.denom())?;
        }
        let g = Rational::new(nums, dens)?;
        if g.is_one() || g.is_zero() {
            return None;
        }
        let inv = g.checked_recip()?;
        let terms = terms.clone();
        let items: Option<Vec<(Rational, Expr)>> = terms
            .iter()
            .map(|&(c, t)| c.checked_mul(inv).map(|x| (x, t)))
            .collect();
        let prim = self.lincomb(Rational::ZERO, &items?);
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
                Func::Sqrt if !v.is_negative() => match (isqrt(v.numer()), isqrt(v.denom())) {
                    (Some(n), Some(d)) => Rational::new(n, d),
                    _ => None,
                },
                _ => None,
            };
            if let Some(r) = folded {
                return self.num(r);
            }
        }
        self.intern(Node::Func(f, a), 0)
    }
}

fn gcd_i128(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    i128::try_from(a).unwrap_or(1)
}

/// Exact integer square root of a nonnegative `n`, if `n` is a perfect square.
fn isqrt(n: i128) -> Option<i128> {
    if n < 0 {
        return None;
    }
    let n = n as u128;
    let mut x = (n as f64).sqrt() as u128;
    // Correct the floating-point estimate by a few steps either way.
    while x.checked_mul(x).is_none_or(|sq| sq > n) {
        x -= 1;
    }
    while (x + 1).checked_mul(x + 1).is_some_and(|sq| sq <= n) {
        x += 1;
    }
    (x * x == n).then_some(x as i128)
}
