//! The program form of common-subexpression elimination: the operations [`Ir`] (every
//! operation explicit) and the straight-line [`Program`] built from them. A leaf of `cse`: the
//! builder and the passes write it, the lowering (`symbolic/lowering.rs`) reads it.

use crate::rational::Rational;
use crate::symbolic::node::{Expr, Func};

/// One operation of the intermediate form; operands are indices of earlier nodes.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(in crate::symbolic) enum Ir {
    Num(Rational),
    Sym(Expr),
    /// `constant + Σ cᵢ·xᵢ`.
    Add(Rational, Vec<(Rational, u32)>),
    /// `Π xᵢ` (at least two operands, sorted).
    Mul(Vec<u32>),
    /// `x^k`, `k ≥ 2`.
    Pow(u32, u32),
    /// `1/x`.
    Recip(u32),
    Func(Func, u32),
    /// An external call: the call node (function, name, orders) and its argument operands.
    External(Expr, Vec<u32>),
}

impl Ir {
    pub(in crate::symbolic) fn children(&self) -> Vec<u32> {
        match self {
            Ir::Num(_) | Ir::Sym(_) => Vec::new(),
            Ir::Add(_, ts) => ts.iter().map(|t| t.1).collect(),
            Ir::Mul(ops) => ops.clone(),
            Ir::Pow(b, _) | Ir::Recip(b) | Ir::Func(_, b) => vec![*b],
            Ir::External(_, args) => args.clone(),
        }
    }

    pub(in crate::symbolic) fn is_leaf(&self) -> bool {
        matches!(self, Ir::Num(_) | Ir::Sym(_))
    }
}

/// A straight-line program computing several outputs.
#[derive(Debug, Clone)]
pub struct Program {
    /// The value of each temporary, in dependency order (temporary k is computed from the
    /// inputs and temporaries < k; how exactly is kept in the program's internal form, since a
    /// temporary like `p2·ω₃` is not a canonical node of its own).
    pub temps: Vec<Expr>,
    /// The outputs, as given.
    pub outputs: Vec<Expr>,
    /// The operations, children before parents.
    pub(in crate::symbolic) ir: Vec<Ir>,
    /// The node computing each output.
    pub(in crate::symbolic) output_nodes: Vec<u32>,
    /// Distinguishes this program's temporaries from those of other programs of the same pool
    /// (`__t{id}_{k}`), so the outputs of two programs emitted into one function body cannot
    /// refer to each other's (shadowed) temporaries. 0 for `emit_expr`'s local blocks.
    pub(in crate::symbolic) id: u32,
}

impl Program {
    /// Interpret the program in `f64` (what the emitted code computes, up to the order of
    /// floating-point operations); one value per output.
    pub fn eval_f64(&self, env: &dyn Fn(Expr) -> f64) -> Vec<f64> {
        let mut v = vec![0.0f64; self.ir.len()];
        for (i, node) in self.ir.iter().enumerate() {
            v[i] = match node {
                Ir::Num(r) => r.to_f64(),
                Ir::Sym(e) => env(*e),
                Ir::Add(k, ts) => ts
                    .iter()
                    .fold(k.to_f64(), |s, &(c, x)| s + c.to_f64() * v[x as usize]),
                Ir::Mul(ops) => ops.iter().fold(1.0, |p, &x| p * v[x as usize]),
                Ir::Pow(b, k) => match i32::try_from(*k) {
                    Ok(k) => v[*b as usize].powi(k),
                    Err(_) => v[*b as usize].powf(*k as f64),
                },
                Ir::Recip(b) => 1.0 / v[*b as usize],
                Ir::Func(f, b) => f.apply(v[*b as usize]),
                Ir::External(e, _) => env(*e),
            };
        }
        self.output_nodes.iter().map(|&o| v[o as usize]).collect()
    }

    /// Which nodes are temporaries when emitting the outputs `which` (indices into `outputs`):
    /// the operations used more than once by those outputs, and the bases of powers (which the
    /// emitted `x*x` reads twice). Indexed by node; children come before parents. Every back end
    /// of the lowering names these nodes and inlines the others.
    pub fn temp_mask(&self, which: &[usize]) -> Vec<bool> {
        let n = self.ir.len();
        let mut uses = vec![0u32; n];
        let mut live = vec![false; n];
        for &w in which {
            if let Some(&o) = self.output_nodes.get(w) {
                uses[o as usize] += 1;
                live[o as usize] = true;
            }
        }
        let mut forced = vec![false; n];
        for i in (0..n).rev() {
            if !live[i] {
                continue;
            }
            for c in self.ir[i].children() {
                uses[c as usize] += 1;
                live[c as usize] = true;
            }
            if let Ir::Pow(b, _) = self.ir[i] {
                let base_inline_ok = match &self.ir[b as usize] {
                    Ir::Recip(x) => self.ir[*x as usize].is_leaf(),
                    other => other.is_leaf(),
                };
                if !base_inline_ok {
                    forced[b as usize] = true;
                }
            }
        }
        (0..n)
            .map(|i| live[i] && !self.ir[i].is_leaf() && (uses[i] >= 2 || forced[i]))
            .collect()
    }
}
