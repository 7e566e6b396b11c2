//! The node store: hash-consing and cheap structural queries (construction is in `canon`).
//!
//! Every constructor ends in [`Pool::intern`], which looks the finished canonical node up in a
//! hash table, so equal expressions share one handle and construction is O(size of the new
//! node) amortized. Per node the pool also keeps the set of symbols it depends on (as an
//! interned bitset, so `depends_on` is one bit test) and a few flags the zero test and
//! `expand` use to skip work.

use std::collections::BTreeSet;

use super::fxhash::FxHashMap;
use super::node::{Expr, Node};
use crate::rational::Rational;

/// Contains a `sin`/`cos`/`exp`/`ln`/`sqrt`.
pub(super) const F_FUNC: u8 = 1;
/// Already expanded: no product anywhere inside has a sum base with a positive exponent.
pub(super) const F_EXPANDED: u8 = 2;
/// Some product inside has a sum base with a negative exponent (a rational, not Laurent, form).
pub(super) const F_NEG_SUM: u8 = 4;
/// Some exponent inside would overflow `i32` and its product was left unfolded, so this form
/// may not be the unique canonical one (the checks bound exponents far below that, see
/// `crate::limits::MAX_EXPONENT`; coefficients are exact of any size and never unfold).
pub(super) const F_INEXACT: u8 = 8;

#[derive(Clone, Copy)]
pub(super) struct Info {
    /// Interned symbol set (index into `Pool::symsets`); 0 is the empty set.
    pub syms: u32,
    pub flags: u8,
}

/// Owner of all nodes; see the module docs of `symbolic` for the canonical form.
pub struct Pool {
    pub(super) nodes: Vec<Node>,
    pub(super) info: Vec<Info>,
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
    pub(super) zero: Expr,
    pub(super) one: Expr,
}

impl Default for Pool {
    fn default() -> Self {
        Pool::new()
    }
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

    pub(super) fn intern(&mut self, node: Node, extra_flags: u8) -> Expr {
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
            Node::External { args, .. } => {
                let mut flags = F_EXPANDED | F_FUNC;
                for &a in args {
                    let f = self.flags(a);
                    flags |= f & INHERIT;
                    if f & F_EXPANDED == 0 {
                        flags &= !F_EXPANDED;
                    }
                }
                let ids: Vec<u32> = args.iter().map(|&a| self.info(a).syms).collect();
                Info {
                    syms: self.union_sets(&ids),
                    flags,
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

    // ---------------------------------------------------------------- queries

    /// `Some(r)` if `e` is the number `r`.
    pub fn as_rational(&self, e: Expr) -> Option<Rational> {
        match self.node(e) {
            Node::Num(r) => Some(*r),
            _ => None,
        }
    }

    /// A constant inside `roots` that is not a finite `f64` (a coefficient beyond 1.8e308, or a
    /// function of a constant such as `ln 0` or `√-1`), in the printed form of the node holding
    /// it; `None` if every constant is finite. Iterative, each node visited once.
    pub fn non_finite_constant(&self, roots: &[Expr]) -> Option<Rational> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Expr> = roots.to_vec();
        while let Some(e) = stack.pop() {
            if std::mem::replace(&mut seen[e.index()], true) {
                continue;
            }
            match self.node(e) {
                Node::Num(r) if !r.to_f64().is_finite() => return Some(*r),
                Node::Num(_) | Node::Sym(_) => {}
                Node::Add(terms) => {
                    if let Some(&(c, _)) = terms.iter().find(|(c, _)| !c.to_f64().is_finite()) {
                        return Some(c);
                    }
                    stack.extend(terms.iter().map(|t| t.1));
                }
                Node::Mul(fs) => stack.extend(fs.iter().map(|f| f.0)),
                Node::Func(_, a) => stack.push(*a),
                Node::External { args, .. } => stack.extend(args.iter().copied()),
            }
        }
        None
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
            Node::Func(..) | Node::External { .. } => None,
        };
        memo.insert(e, d);
        d
    }
}
