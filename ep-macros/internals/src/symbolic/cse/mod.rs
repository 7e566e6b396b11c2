//! Common-subexpression elimination across all outputs of one impl (right-hand side, Jacobian
//! entries, energy, ...), producing a straight-line program for [`super::tokens`].
//!
//! The outputs are imported into a small intermediate form in which every operation is
//! explicit: n-ary sums with rational coefficients, n-ary products of operands, `x^k` for
//! `k ≥ 2`, reciprocals `1/x`, and function calls. Negative powers become reciprocals, so the
//! reciprocal of a symbol used in many places (`1/i1`) is computed once. Then:
//!
//! 1. **Shared sub-products.** Greedily, the pair of operands occurring together in the most
//!    products is made a product of its own and replaced everywhere (so `p3·(1/i3)`, i.e. ω₃,
//!    appearing in `p2·p3/i3`, `g2·p3/i3`, … is computed once; `m·g` likewise). Each extraction
//!    that occurs in c products saves c − 1 multiplications; ties break by operand order, so the
//!    result is deterministic.
//! 2. **Factoring sums.** In a sum, an operand shared by several (otherwise unshared) product
//!    terms is factored out: `a·b + a·c → a·(b + c)`, recursively, pulling a common coefficient
//!    magnitude out with it.
//! 3. **Rebuild.** The form is hash-consed again (identical nodes merge), and every operation
//!    used more than once becomes a temporary; everything else is inlined into its single use.
//!
//! The order of temporaries is a depth-first post-order from the outputs in the order given, so
//! it is deterministic and each temporary follows the ones it uses.

mod factor;
mod pairs;
mod rebuild;

use super::fxhash::FxHashMap;
use super::pool::Pool;
use super::{Expr, Func, Node, Rational};
use rebuild::rebuild;

/// One operation of the intermediate form; operands are indices of earlier nodes.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(super) enum Ir {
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
}

impl Ir {
    pub(super) fn children(&self) -> Vec<u32> {
        match self {
            Ir::Num(_) | Ir::Sym(_) => Vec::new(),
            Ir::Add(_, ts) => ts.iter().map(|t| t.1).collect(),
            Ir::Mul(ops) => ops.clone(),
            Ir::Pow(b, _) | Ir::Recip(b) | Ir::Func(_, b) => vec![*b],
        }
    }

    pub(super) fn is_leaf(&self) -> bool {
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
    pub(super) ir: Vec<Ir>,
    /// The node computing each output.
    pub(super) output_nodes: Vec<u32>,
    /// Distinguishes this program's temporaries from those of other programs of the same pool
    /// (`__t{id}_{k}`), so the outputs of two programs emitted into one function body cannot
    /// refer to each other's (shadowed) temporaries. 0 for `emit_expr`'s local blocks.
    pub(super) id: u32,
}

/// Operation counts of a program (for benchmarks and reports).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCount {
    pub adds: usize,
    pub muls: usize,
    pub divs: usize,
    pub funcs: usize,
    pub temps: usize,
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
            };
        }
        self.output_nodes.iter().map(|&o| v[o as usize]).collect()
    }

    /// Which nodes are temporaries when emitting the outputs `which` (indices into `outputs`):
    /// the operations used more than once by those outputs, and the bases of powers (which the
    /// emitted `x*x` reads twice). Indexed by node; children come before parents.
    pub(super) fn temp_mask(&self, which: &[usize]) -> Vec<bool> {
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

    /// Operation counts of the code [`super::tokens::emit`] produces for all outputs (counted
    /// on the emitted tokens: `+`/`-` as adds, `*` as muls, `/` as divisions, method calls as
    /// functions).
    pub fn op_count(&self, pool: &Pool) -> OpCount {
        let name = |_: &str| quote::quote!(s);
        let (lets, outs) = super::tokens::emit(pool, self, &name);
        let mut c = OpCount {
            temps: self
                .temp_mask(&(0..self.output_nodes.len()).collect::<Vec<_>>())
                .iter()
                .filter(|&&t| t)
                .count(),
            ..OpCount::default()
        };
        fn walk(ts: proc_macro2::TokenStream, c: &mut OpCount) {
            for t in ts {
                match t {
                    proc_macro2::TokenTree::Punct(p) => match p.as_char() {
                        '+' | '-' => c.adds += 1,
                        '*' => c.muls += 1,
                        '/' => c.divs += 1,
                        '.' => c.funcs += 1,
                        _ => {}
                    },
                    proc_macro2::TokenTree::Group(g) => walk(g.stream(), c),
                    _ => {}
                }
            }
        }
        walk(lets, &mut c);
        for o in outs {
            walk(o, &mut c);
        }
        c
    }
}

/// Build the straight-line program for `outputs` (see the module docs).
pub fn cse(pool: &mut Pool, outputs: &[Expr]) -> Program {
    let (ir, output_nodes) = build(pool, outputs);
    let mut program = Program {
        temps: Vec::new(),
        outputs: outputs.to_vec(),
        ir,
        output_nodes,
        id: pool.next_program_id(),
    };
    // The value of every node as a canonical expression, for `temps`.
    let mut value: Vec<Expr> = Vec::with_capacity(program.ir.len());
    for node in &program.ir {
        let v = match node {
            Ir::Num(r) => pool.num(*r),
            Ir::Sym(e) => *e,
            Ir::Add(k, ts) => {
                let items: Vec<(Rational, Expr)> =
                    ts.iter().map(|&(c, x)| (c, value[x as usize])).collect();
                pool.lincomb(*k, &items)
            }
            Ir::Mul(ops) => {
                let items: Vec<(Expr, i32)> = ops.iter().map(|&x| (value[x as usize], 1)).collect();
                pool.product_pow(Rational::ONE, &items)
            }
            Ir::Pow(b, k) => pool.product_pow(Rational::ONE, &[(value[*b as usize], *k as i32)]),
            Ir::Recip(b) => pool.product_pow(Rational::ONE, &[(value[*b as usize], -1)]),
            Ir::Func(f, b) => pool.func(*f, value[*b as usize]),
        };
        value.push(v);
    }
    let all: Vec<usize> = (0..outputs.len()).collect();
    let mask = program.temp_mask(&all);
    program.temps = (0..program.ir.len())
        .filter(|&i| mask[i])
        .map(|i| value[i])
        .collect();
    program
}

/// Import, optimize and rebuild; returns the final nodes (children first) and output nodes.
pub(super) fn build(pool: &Pool, outputs: &[Expr]) -> (Vec<Ir>, Vec<u32>) {
    let mut b = Builder {
        pool,
        ir: Vec::new(),
        intern: FxHashMap::default(),
        memo: FxHashMap::default(),
    };
    let roots: Vec<u32> = outputs.iter().map(|&e| b.import(e)).collect();
    b.extract_pairs(&roots);
    b.factor_sums(&roots);
    rebuild(&b.ir, &roots)
}

struct Builder<'a> {
    pool: &'a Pool,
    ir: Vec<Ir>,
    intern: FxHashMap<Ir, u32>,
    memo: FxHashMap<Expr, u32>,
}

impl Builder<'_> {
    fn mk(&mut self, node: Ir) -> u32 {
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

    fn import(&mut self, e: Expr) -> u32 {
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
        };
        self.memo.insert(e, i);
        i
    }

    /// `x^k` as an operand: `x`, `1/x`, `x^|k|` or `(1/x)^|k|`.
    fn power(&mut self, x: u32, k: i32) -> u32 {
        let base = if k < 0 { self.mk(Ir::Recip(x)) } else { x };
        match k.unsigned_abs() {
            0 => self.mk(Ir::Num(Rational::ONE)),
            1 => base,
            a => self.mk(Ir::Pow(base, a)),
        }
    }

    /// Nodes reachable from `roots`, in first-visit order (deterministic).
    fn reachable(&self, roots: &[u32]) -> Vec<u32> {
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
