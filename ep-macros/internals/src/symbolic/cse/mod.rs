//! Common-subexpression elimination across all outputs of one impl (right-hand side, Jacobian
//! entries, energy, ...), producing a straight-line program that [`super::lowering`] turns into
//! code (Rust tokens, a run-time tape).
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

mod builder;
mod factor;
pub(in crate::symbolic) mod ir;
mod pairs;
mod rebuild;

use crate::rational::Rational;
use crate::symbolic::fxhash::FxHashMap;
use crate::symbolic::node::Expr;
use crate::symbolic::pool::Pool;
use builder::Builder;
use ir::Ir;
use rebuild::rebuild;

pub use ir::Program;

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
            // Its arguments are canonical nodes, rebuilt unchanged: the call itself.
            Ir::External(e, _) => *e,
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
pub(in crate::symbolic) fn build(pool: &Pool, outputs: &[Expr]) -> (Vec<Ir>, Vec<u32>) {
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
