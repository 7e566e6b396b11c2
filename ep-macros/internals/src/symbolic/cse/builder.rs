//! The CSE builder: imports canonical expressions into the program form, interning identical
//! operations. The passes (`pairs`, `factor`) extend it with their own `impl` blocks.

use super::ir::Ir;
use crate::rational::Rational;
use crate::symbolic::fxhash::FxHashMap;
use crate::symbolic::node::{Expr, Node};
use crate::symbolic::pool::Pool;

pub(super) struct Builder<'a> {
    pub(super) pool: &'a Pool,
    pub(super) ir: Vec<Ir>,
    pub(super) intern: FxHashMap<Ir, u32>,
    pub(super) memo: FxHashMap<Expr, u32>,
}

impl Builder<'_> {
    pub(super) fn mk(&mut self, node: Ir) -> u32 {
        let node = match node {
            Ir::Mul(mut ops) => {
                ops.sort_unstable();
                match ops.len() {
                    0 => Ir::Num(Rational::ONE),
                    1 => return ops[0],
                    _ => Ir::Mul(ops),
                }
            }
            Ir::Add(k, ts) if ts.is_empty() => Ir::Num(k),
            Ir::Add(k, ts) if k.is_zero() && ts.len() == 1 && ts[0].0.is_one() => return ts[0].1,
            other => other,
        };
        if let Some(&i) = self.intern.get(&node) {
            return i;
        }
        let i = self.ir.len() as u32;
        self.ir.push(node.clone());
        self.intern.insert(node, i);
        i
    }

    pub(super) fn import(&mut self, e: Expr) -> u32 {
        if let Some(&i) = self.memo.get(&e) {
            return i;
        }
        let i = match self.pool.node(e) {
            Node::Num(r) => self.mk(Ir::Num(*r)),
            Node::Sym(_) => self.mk(Ir::Sym(e)),
            Node::Add(terms) => {
                let (k, rest) = self.pool.split_constant(terms);
                let (k, terms) = (k, rest.to_vec());
                let ts: Vec<(Rational, u32)> =
                    terms.iter().map(|&(c, t)| (c, self.import(t))).collect();
                self.mk(Ir::Add(k, ts))
            }
            Node::Mul(fs) => {
                let fs = fs.clone();
                let ops: Vec<u32> = fs
                    .iter()
                    .map(|&(b, k)| {
                        let x = self.import(b);
                        self.power(x, k)
                    })
                    .collect();
                self.mk(Ir::Mul(ops))
            }
            Node::Func(f, a) => {
                let (f, a) = (*f, *a);
                let x = self.import(a);
                self.mk(Ir::Func(f, x))
            }
            Node::External { args, .. } => {
                let args = args.clone();
                let ops: Vec<u32> = args.iter().map(|&a| self.import(a)).collect();
                self.mk(Ir::External(e, ops))
            }
        };
        self.memo.insert(e, i);
        i
    }

    /// `x^k` as an operand: `x`, `1/x`, `x^|k|` or `(1/x)^|k|`.
    pub(super) fn power(&mut self, x: u32, k: i32) -> u32 {
        let base = if k < 0 { self.mk(Ir::Recip(x)) } else { x };
        match k.unsigned_abs() {
            0 => self.mk(Ir::Num(Rational::ONE)),
            1 => base,
            a => self.mk(Ir::Pow(base, a)),
        }
    }

    /// Nodes reachable from `roots`, in first-visit order (deterministic).
    pub(super) fn reachable(&self, roots: &[u32]) -> Vec<u32> {
        let mut seen = vec![false; self.ir.len()];
        let mut order = Vec::new();
        let mut stack: Vec<u32> = roots.iter().rev().copied().collect();
        while let Some(i) = stack.pop() {
            if std::mem::replace(&mut seen[i as usize], true) {
                continue;
            }
            order.push(i);
            let ch = self.ir[i as usize].children();
            stack.extend(ch.into_iter().rev());
        }
        order
    }
}
