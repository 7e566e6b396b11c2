//! The node store: hash-consing, canonical construction, cheap structural queries.
//!
//! Every constructor ends in [`Pool::intern`], which looks the finished canonical node up in a
//! hash table, so equal expressions share one handle and construction is O(size of the new
//! node) amortized. Per node the pool also keeps the set of symbols it depends on (as an
//! interned bitset, so `depends_on` is one bit test) and a few flags the zero test and
//! `expand` use to skip work.

use std::collections::BTreeSet;

use super::fxhash::FxHashMap;
use super::{Expr, Func, Node, Rational, SymbolicError};

/// Contains a `sin`/`cos`/`exp`/`ln`/`sqrt`.
pub(super) const F_FUNC: u8 = 1;
/// Already expanded: no product anywhere inside has a sum base with a positive exponent.
pub(super) const F_EXPANDED: u8 = 2;
/// Some product inside has a sum base with a negative exponent (a rational, not Laurent, form).
pub(super) const F_NEG_SUM: u8 = 4;
/// Some arithmetic inside overflowed `i128` and was left unfolded, so this form may not be the
/// unique canonical one.
pub(super) const F_INEXACT: u8 = 8;

#[derive(Clone, Copy)]
pub(super) struct Info {
    /// Interned symbol set (index into `Pool::symsets`); 0 is the empty set.
    pub syms: u32,
    pub flags: u8,
}

/// Owner of all nodes; see the module docs of `symbolic` for the canonical form.
pub struct Pool {
    nodes: Vec<Node>,
    info: Vec<Info>,
    intern: FxHashMap<Node, Expr>,
    symsets: Vec<Box<[u64]>>,
    symset_ids: FxHashMap<Box<[u64]>, u32>,
    /// Symbol index → its node.
    symbols: Vec<Expr>,
    /// Symbol node → its index.
    sym_index: FxHashMap<Expr, u32>,
    pub(super) diff_memo: FxHashMap<(Expr, u32), Expr>,
    pub(super) expand_memo: FxHashMap<Expr, Expr>,
    /// How many times a `0^-k` was left unfolded (e.g. by substituting 0 into `1/x`).
    pub(super) zero_divisions: u64,
    /// Programs built so far by `cse` (numbers their temporaries apart).
    programs: u32,
    zero: Expr,
    one: Expr,
}

impl Default for Pool {
    fn default() -> Self {
        Pool::new()
    }
}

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
    /// An empty pool (holding just 0 and 1).
    pub fn new() -> Pool {
        let mut symset_ids = FxHashMap::default();
        symset_ids.insert(Vec::new().into_boxed_slice(), 0);
        let mut pool = Pool {
            nodes: Vec::new(),
            info: Vec::new(),
            intern: FxHashMap::default(),
            symsets: vec![Vec::new().into_boxed_slice()],
            symset_ids,
            symbols: Vec::new(),
            sym_index: FxHashMap::default(),
            diff_memo: FxHashMap::default(),
            expand_memo: FxHashMap::default(),
            zero_divisions: 0,
            programs: 0,
            zero: Expr(0),
            one: Expr(0),
        };
        pool.zero = pool.intern(Node::Num(Rational::ZERO), 0);
        pool.one = pool.intern(Node::Num(Rational::ONE), 0);
        pool
    }

    /// Number of nodes stored.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Never true: a pool always holds 0 and 1.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// What `e` is.
    pub fn node(&self, e: Expr) -> &Node {
        &self.nodes[e.index()]
    }

    pub(super) fn info(&self, e: Expr) -> Info {
        self.info[e.index()]
    }

    pub(super) fn flags(&self, e: Expr) -> u8 {
        self.info[e.index()].flags
    }

    // ---------------------------------------------------------------- interning

    fn intern(&mut self, node: Node, extra_flags: u8) -> Expr {
        if let Some(&e) = self.intern.get(&node) {
            self.info[e.index()].flags |= extra_flags;
            return e;
        }
        let mut info = self.compute_info(&node);
        info.flags |= extra_flags;
        let e = Expr(u32::try_from(self.nodes.len()).expect("more than 2^32 symbolic nodes"));
        self.nodes.push(node.clone());
        self.info.push(info);
        self.intern.insert(node, e);
        e
    }

    fn compute_info(&mut self, node: &Node) -> Info {
        const INHERIT: u8 = F_FUNC | F_NEG_SUM | F_INEXACT;
        match node {
            Node::Num(_) | Node::Sym(_) => Info {
                syms: 0,
                flags: F_EXPANDED,
            },
            Node::Add(terms) => {
                let mut flags = F_EXPANDED;
                for &(_, t) in terms {
                    let f = self.flags(t);
                    flags |= f & INHERIT;
                    if f & F_EXPANDED == 0 {
                        flags &= !F_EXPANDED;
                    }
                }
                let ids: Vec<u32> = terms.iter().map(|&(_, t)| self.info(t).syms).collect();
                Info {
                    syms: self.union_sets(&ids),
                    flags,
                }
            }
            Node::Mul(fs) => {
                let mut flags = F_EXPANDED;
                for &(b, k) in fs {
                    let f = self.flags(b);
                    flags |= f & INHERIT;
                    let is_sum = matches!(self.node(b), Node::Add(_));
                    if f & F_EXPANDED == 0 || (is_sum && k > 0) {
                        flags &= !F_EXPANDED;
                    }
                    if is_sum && k < 0 {
                        flags |= F_NEG_SUM;
                    }
                }
                let ids: Vec<u32> = fs.iter().map(|&(b, _)| self.info(b).syms).collect();
                Info {
                    syms: self.union_sets(&ids),
                    flags,
                }
            }
            Node::Func(_, a) => {
                let i = self.info(*a);
                Info {
                    syms: i.syms,
                    flags: (i.flags & (INHERIT | F_EXPANDED)) | F_FUNC,
                }
            }
        }
    }

    fn union_sets(&mut self, ids: &[u32]) -> u32 {
        let mut first = 0u32;
        let mut several = false;
        for &id in ids {
            if id == 0 || id == first {
                continue;
            }
            if first == 0 {
                first = id;
            } else {
                several = true;
            }
        }
        if !several {
            return first;
        }
        let width = ids
            .iter()
            .map(|&i| self.symsets[i as usize].len())
            .max()
            .unwrap_or(0);
        let mut words = vec![0u64; width];
        for &id in ids {
            for (w, x) in words.iter_mut().zip(self.symsets[id as usize].iter()) {
                *w |= x;
            }
        }
        self.intern_set(words)
    }

    fn intern_set(&mut self, mut words: Vec<u64>) -> u32 {
        while words.last() == Some(&0) {
            words.pop();
        }
        let key = words.into_boxed_slice();
        if let Some(&id) = self.symset_ids.get(&key) {
            return id;
        }
        let id = self.symsets.len() as u32;
        self.symsets.push(key.clone());
        self.symset_ids.insert(key, id);
        id
    }

    // ---------------------------------------------------------------- leaves

    /// The symbol `name` (same name → same handle).
    pub fn symbol(&mut self, name: &str) -> Expr {
        let node = Node::Sym(name.to_string());
        if let Some(&e) = self.intern.get(&node) {
            return e;
        }
        let e = self.intern(node, 0);
        let idx = self.symbols.len();
        self.symbols.push(e);
        self.sym_index.insert(e, idx as u32);
        let mut words = vec![0u64; idx / 64 + 1];
        words[idx / 64] |= 1u64 << (idx % 64);
        let set = self.intern_set(words);
        self.info[e.index()].syms = set;
        e
    }

    /// The name of a symbol node, `None` for anything else.
    pub fn symbol_name(&self, e: Expr) -> Option<&str> {
        match self.node(e) {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    pub(super) fn sym_idx(&self, e: Expr) -> Option<u32> {
        self.sym_index.get(&e).copied()
    }

    /// The rational `r`.
    pub fn num(&mut self, r: Rational) -> Expr {
        self.intern(Node::Num(r), 0)
    }

    /// The integer `n`.
    pub fn int(&mut self, n: i64) -> Expr {
        self.num(Rational::from(n))
    }

    /// 0.
    pub fn zero(&mut self) -> Expr {
        self.zero
    }

    /// 1.
    pub fn one(&mut self) -> Expr {
        self.one
    }

    /// A fresh number for a program's temporaries.
    pub(super) fn next_program_id(&mut self) -> u32 {
        self.programs = self.programs.wrapping_add(1);
        self.programs
    }

    pub(super) fn zero_const(&self) -> Expr {
        self.zero
    }

    pub(super) fn one_const(&self) -> Expr {
        self.one
    }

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

    // ---------------------------------------------------------------- queries

    /// `Some(r)` if `e` is the number `r`.
    pub fn as_rational(&self, e: Expr) -> Option<Rational> {
        match self.node(e) {
            Node::Num(r) => Some(*r),
            _ => None,
        }
    }

    /// Whether `e` is structurally 0 (cheap; see `zero_test` for the real question).
    pub fn is_zero_node(&self, e: Expr) -> bool {
        e == self.zero
    }

    /// The symbols `e` depends on, in handle order.
    pub fn free_symbols(&self, e: Expr) -> BTreeSet<Expr> {
        let set = &self.symsets[self.info(e).syms as usize];
        let mut out = BTreeSet::new();
        for (w, &bits) in set.iter().enumerate() {
            let mut b = bits;
            while b != 0 {
                let i = b.trailing_zeros() as usize;
                out.insert(self.symbols[w * 64 + i]);
                b &= b - 1;
            }
        }
        out
    }

    pub(super) fn depends_on_idx(&self, e: Expr, idx: u32) -> bool {
        let set = &self.symsets[self.info(e).syms as usize];
        set.get(idx as usize / 64)
            .is_some_and(|w| w & (1u64 << (idx % 64)) != 0)
    }

    /// Whether `e` depends on the symbol `sym` (one bit test). `false` if `sym` is no symbol.
    pub fn depends_on(&self, e: Expr, sym: Expr) -> bool {
        self.sym_idx(sym).is_some_and(|i| self.depends_on_idx(e, i))
    }

    /// A bitset mask of the given symbols (non-symbols ignored), for `intersects`.
    pub(super) fn mask(&self, syms: &[Expr]) -> Vec<u64> {
        let mut m = Vec::new();
        for &s in syms {
            if let Some(i) = self.sym_idx(s) {
                let w = i as usize / 64;
                if m.len() <= w {
                    m.resize(w + 1, 0);
                }
                m[w] |= 1u64 << (i % 64);
            }
        }
        m
    }

    /// Whether `e` depends on any symbol in `mask`.
    pub(super) fn intersects(&self, e: Expr, mask: &[u64]) -> bool {
        let set = &self.symsets[self.info(e).syms as usize];
        set.iter().zip(mask).any(|(a, b)| a & b != 0)
    }

    /// Whether `e` is a polynomial in `syms` (coefficients may be any expressions free of them).
    pub fn is_polynomial_in(&self, e: Expr, syms: &[Expr]) -> bool {
        self.degree_in(e, syms).is_some()
    }

    /// Total degree in `syms` if `e` is a polynomial in them, else `None`.
    pub fn degree_in(&self, e: Expr, syms: &[Expr]) -> Option<u32> {
        let mask = self.mask(syms);
        let mut memo = FxHashMap::default();
        self.degree_rec(e, &mask, &mut memo)
    }

    fn degree_rec(
        &self,
        e: Expr,
        mask: &[u64],
        memo: &mut FxHashMap<Expr, Option<u32>>,
    ) -> Option<u32> {
        if !self.intersects(e, mask) {
            return Some(0);
        }
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        let d = match self.node(e) {
            Node::Num(_) => Some(0),
            Node::Sym(_) => Some(1),
            Node::Add(terms) => {
                let mut m = 0u32;
                let mut ok = true;
                for &(_, t) in terms {
                    match self.degree_rec(t, mask, memo) {
                        Some(d) => m = m.max(d),
                        None => ok = false,
                    }
                }
                ok.then_some(m)
            }
            Node::Mul(fs) => {
                let mut s = 0u32;
                let mut ok = true;
                for &(b, k) in fs {
                    if !self.intersects(b, mask) {
                        continue;
                    }
                    match (k > 0, self.degree_rec(b, mask, memo)) {
                        (true, Some(d)) => {
                            match d.checked_mul(k as u32).and_then(|x| s.checked_add(x)) {
                                Some(v) => s = v,
                                None => ok = false,
                            }
                        }
                        _ => ok = false,
                    }
                }
                ok.then_some(s)
            }
            Node::Func(..) => None,
        };
        memo.insert(e, d);
        d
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
