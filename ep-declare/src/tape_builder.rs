//! Compiling the engine's straight-line programs (after its common-subexpression elimination,
//! [`ep_macros_internals::symbolic::cse`]) into a [`Tape`].
//!
//! The translation follows the token emitter's choices, so the tape does the arithmetic the
//! generated code does: a sum's coefficients ±1 are additions and subtractions, others a
//! multiply-add; `x²` and `x³` are products, higher powers `powi`; a reciprocal used by a single
//! product is a division there. Each operation the program shares is computed once.

use std::collections::HashMap;

use ep_macros_internals::symbolic::cse::{self, Program, Step};
use ep_macros_internals::symbolic::{Expr, Pool, Rational};

use crate::tape::{Op, Output, Tape};

/// Temporaries and constants are numbered in their own ranges while building and placed
/// after the inputs and parameters by [`TapeBuilder::finish`].
const TEMP: u32 = 1 << 30;
const CONST: u32 = 1 << 31;

/// A tape under construction: symbols bound to registers, operations appended by
/// [`TapeBuilder::compute`].
pub struct TapeBuilder<'p> {
    pool: &'p mut Pool,
    bound: HashMap<Expr, u32>,
    fixed: usize,
    params: usize,
    constants: Vec<f64>,
    constant_slots: HashMap<u64, u32>,
    ops: Vec<Op>,
    temps: u32,
}

impl<'p> TapeBuilder<'p> {
    /// A tape whose inputs are `inputs` (registers `0..inputs.len()`, filled by the caller)
    /// then `params` (the parameter registers, filled from the declaration's values).
    pub fn new(pool: &'p mut Pool, inputs: &[Expr], params: &[Expr]) -> Self {
        let bound = inputs
            .iter()
            .chain(params)
            .enumerate()
            .map(|(k, &e)| (e, k as u32))
            .collect();
        TapeBuilder {
            pool,
            bound,
            fixed: inputs.len(),
            params: params.len(),
            constants: Vec::new(),
            constant_slots: HashMap::new(),
            ops: Vec::new(),
            temps: 0,
        }
    }

    /// Bind symbol `sym` to register `reg` (a value computed earlier on this tape).
    pub fn define(&mut self, sym: Expr, reg: u32) {
        self.bound.insert(sym, reg);
    }

    /// Append the computation of `outputs` (after CSE); one register per output. A symbol
    /// neither an input nor defined is an error naming it (a bug of this crate, never of the
    /// declaration: every name was resolved by the checks).
    pub fn compute(&mut self, outputs: &[Expr]) -> Result<Vec<u32>, String> {
        let program = cse::cse(self.pool, outputs);
        self.program(&program)
    }

    /// The finished tape with `outputs`.
    pub fn finish(self, outputs: &[u32]) -> Tape {
        let base_const = (self.fixed + self.params) as u32;
        let base_temp = base_const + self.constants.len() as u32;
        let place = |r: u32| {
            if r >= CONST {
                base_const + (r - CONST)
            } else if r >= TEMP {
                base_temp + (r - TEMP)
            } else {
                r
            }
        };
        let ops = fuse(&self.ops, outputs);
        let ops: Vec<Op> = ops.iter().map(|op| op.map(place)).collect();
        let registers = (base_temp + self.temps) as usize;
        let outputs = outputs.iter().map(|&r| Output::of(place(r))).collect();
        Tape::assemble(
            self.fixed,
            self.params,
            self.constants,
            ops,
            outputs,
            registers,
        )
    }

    fn constant(&mut self, v: f64) -> u32 {
        if let Some(&r) = self.constant_slots.get(&v.to_bits()) {
            return r;
        }
        let r = CONST + self.constants.len() as u32;
        self.constants.push(v);
        self.constant_slots.insert(v.to_bits(), r);
        r
    }

    fn temp(&mut self) -> u32 {
        let r = TEMP + self.temps;
        self.temps += 1;
        r
    }

    fn push(&mut self, make: impl FnOnce(u32) -> Op) -> u32 {
        let d = self.temp();
        self.ops.push(make(d));
        d
    }

    fn product(&mut self, regs: &[u32]) -> Option<u32> {
        let (&first, rest) = regs.split_first()?;
        Some(
            rest.iter()
                .fold(first, |acc, &r| self.push(|d| Op::Mul(d, acc, r))),
        )
    }

    fn program(&mut self, program: &Program) -> Result<Vec<u32>, String> {
        let steps: Vec<Step<'_>> = program.steps().collect();
        let outputs = program.output_steps();
        let n = steps.len();
        let mut live = vec![false; n];
        let mut uses = vec![0u32; n];
        for &o in outputs {
            live[o as usize] = true;
            uses[o as usize] += 1;
        }
        for i in (0..n).rev() {
            if live[i] {
                for c in children(&steps[i]) {
                    live[c as usize] = true;
                    uses[c as usize] += 1;
                }
            }
        }
        // A reciprocal whose only use is one product is a division in that product.
        let mut divides = vec![false; n];
        for i in 0..n {
            if let (true, Step::Mul(ops)) = (live[i], steps[i]) {
                for &c in ops {
                    let c = c as usize;
                    if matches!(steps[c], Step::Recip(_)) && uses[c] == 1 {
                        divides[c] = true;
                    }
                }
            }
        }
        let mut reg = vec![u32::MAX; n];
        for i in 0..n {
            if !live[i] || divides[i] {
                continue;
            }
            reg[i] = match steps[i] {
                Step::Num(r) => self.constant(r.to_f64()),
                Step::Sym(e) => match self.bound.get(&e) {
                    Some(&r) => r,
                    None => {
                        return Err(format!(
                            "internal error: the symbol `{}` has no value on the tape",
                            self.pool.symbol_name(e).unwrap_or("?")
                        ))
                    }
                },
                Step::Add(k, terms) => self.sum(k, terms, &reg),
                Step::Mul(ops) => {
                    let mut numerator = Vec::new();
                    let mut denominator = Vec::new();
                    for &c in ops {
                        match steps[c as usize] {
                            Step::Recip(b) if divides[c as usize] => {
                                denominator.push(reg[b as usize])
                            }
                            _ => numerator.push(reg[c as usize]),
                        }
                    }
                    let top = match self.product(&numerator) {
                        Some(t) => t,
                        None => self.constant(1.0),
                    };
                    match self.product(&denominator) {
                        Some(bottom) => self.push(|d| Op::Div(d, top, bottom)),
                        None => top,
                    }
                }
                Step::Pow(b, k) => {
                    let b = reg[b as usize];
                    match k {
                        2 => self.push(|d| Op::Mul(d, b, b)),
                        3 => {
                            let sq = self.push(|d| Op::Mul(d, b, b));
                            self.push(|d| Op::Mul(d, sq, b))
                        }
                        _ => {
                            let k = i32::try_from(k).map_err(|_| {
                                format!("internal error: the power {k} exceeds i32")
                            })?;
                            self.push(|d| Op::Powi(d, b, k))
                        }
                    }
                }
                Step::Recip(b) => {
                    let (one, b) = (self.constant(1.0), reg[b as usize]);
                    self.push(|d| Op::Div(d, one, b))
                }
                Step::Func(f, b) => {
                    let b = reg[b as usize];
                    self.push(|d| Op::Call(d, f, b))
                }
                Step::External(..) => {
                    return Err(
                        "external functions are supplied by a struct at run time, which a \
                                run-time declaration does not have"
                            .to_string(),
                    )
                }
            };
        }
        Ok(outputs.iter().map(|&o| reg[o as usize]).collect())
    }

    /// `k + Σ cᵢ·xᵢ`, positive terms first (as the generated code writes it).
    fn sum(&mut self, k: Rational, terms: &[(Rational, u32)], reg: &[u32]) -> u32 {
        let mut ordered: Vec<(f64, u32)> = terms
            .iter()
            .map(|&(c, x)| (c.to_f64(), reg[x as usize]))
            .collect();
        ordered.sort_by_key(|&(c, _)| c < 0.0);
        let mut acc = if k.is_zero() {
            None
        } else {
            Some(self.constant(k.to_f64()))
        };
        for (c, x) in ordered {
            acc = Some(match acc {
                None if c == 1.0 => x,
                None if c == -1.0 => self.push(|d| Op::Neg(d, x)),
                None => {
                    let c = self.constant(c);
                    self.push(|d| Op::Mul(d, c, x))
                }
                Some(a) if c == 1.0 => self.push(|d| Op::Add(d, a, x)),
                Some(a) if c == -1.0 => self.push(|d| Op::Sub(d, a, x)),
                Some(a) if c < 0.0 => {
                    let c = self.constant(-c);
                    let t = self.push(|d| Op::Mul(d, c, x));
                    self.push(|d| Op::Sub(d, a, t))
                }
                Some(a) => {
                    let c = self.constant(c);
                    self.push(|d| Op::MulAdd(d, a, c, x))
                }
            });
        }
        match acc {
            Some(a) => a,
            None => self.constant(0.0),
        }
    }
}

/// Fuse each product used once into the sum that uses it (`a + b·c`, `a·b ± c·e`): fewer
/// operations to dispatch, the same roundings (each product is still rounded before the sum,
/// as in the generated code without FMA).
fn fuse(ops: &[Op], outputs: &[u32]) -> Vec<Op> {
    let mut uses: HashMap<u32, u32> = HashMap::new();
    for r in ops
        .iter()
        .flat_map(Op::sources)
        .chain(outputs.iter().copied())
    {
        *uses.entry(r).or_default() += 1;
    }
    let products: HashMap<u32, (u32, u32)> = ops
        .iter()
        .filter_map(|op| match *op {
            Op::Mul(d, a, b) if uses.get(&d) == Some(&1) => Some((d, (a, b))),
            _ => None,
        })
        .collect();
    let mut fused_away = std::collections::HashSet::new();
    let mut out: Vec<Op> = Vec::with_capacity(ops.len());
    for op in ops {
        let op = match *op {
            Op::Add(d, x, y) => match (products.get(&x), products.get(&y)) {
                (Some(&(a, b)), Some(&(c, e))) => {
                    fused_away.extend([x, y]);
                    Op::Dot(d, a, b, c, e)
                }
                (_, Some(&(c, e))) => {
                    fused_away.insert(y);
                    Op::MulAdd(d, x, c, e)
                }
                (Some(&(a, b)), None) => {
                    fused_away.insert(x);
                    Op::MulAdd(d, y, a, b)
                }
                (None, None) => *op,
            },
            Op::Sub(d, x, y) => match (products.get(&x), products.get(&y)) {
                (Some(&(a, b)), Some(&(c, e))) => {
                    fused_away.extend([x, y]);
                    Op::DotSub(d, a, b, c, e)
                }
                (_, Some(&(c, e))) => {
                    fused_away.insert(y);
                    Op::MulSub(d, x, c, e)
                }
                _ => *op,
            },
            other => other,
        };
        out.push(op);
    }
    out.retain(|op| !matches!(op, Op::Mul(d, _, _) if fused_away.contains(d)));
    out
}

fn children(step: &Step<'_>) -> Vec<u32> {
    match step {
        Step::Num(_) | Step::Sym(_) => Vec::new(),
        Step::Add(_, ts) => ts.iter().map(|t| t.1).collect(),
        Step::Mul(ops) => ops.to_vec(),
        Step::Pow(b, _) | Step::Recip(b) | Step::Func(_, b) => vec![*b],
        Step::External(_, args) => args.to_vec(),
    }
}
