//! Compiling the engine's straight-line programs (after its common-subexpression elimination,
//! [`ep_macros_internals::symbolic::cse`]) into a [`Tape`].
//!
//! The translation is the token emitter's, step for step ([`Lowering`]): the same nodes become
//! temporaries, the others are inlined with the same factor and term order, so a tape computes
//! what the generated code computes, bit for bit (`tests/tests/declare_tape_schedule.rs` checks
//! it for nine of ep-systems' declarations). Products used once are then fused into the sums
//! that read them, which changes the dispatch count and not the roundings.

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

    fn program(&mut self, program: &Program) -> Result<Vec<u32>, String> {
        let steps: Vec<Step<'_>> = program.steps().collect();
        let outputs = program.output_steps();
        let all: Vec<usize> = (0..outputs.len()).collect();
        let mut lowering = Lowering {
            b: self,
            steps: &steps,
            names: vec![None; steps.len()],
        };
        for (i, is_temp) in program.temp_mask(&all).into_iter().enumerate() {
            if is_temp {
                let r = lowering.inline(i as u32)?;
                lowering.names[i] = Some(r);
            }
        }
        outputs.iter().map(|&o| lowering.operand(o)).collect()
    }
}

/// The emitter's translation of a program (`ep_macros_internals::symbolic::tokens`), step for
/// step, into operations: the nodes it names (`temp_mask`) get a register, the others are
/// inlined where used, with the same factor order, the same sum order (positive terms, a
/// positive constant, then subtractions) and `x²`, `x³` as repeated factors. Rust evaluates
/// `a * b * c` as `(a * b) * c` and `a - b + c` left to right, which the operations follow, so
/// a tape computes what the generated code computes, bit for bit.
struct Lowering<'b, 'p, 's> {
    b: &'b mut TapeBuilder<'p>,
    steps: &'s [Step<'s>],
    names: Vec<Option<u32>>,
}

impl Lowering<'_, '_, '_> {
    fn operand(&mut self, i: u32) -> Result<u32, String> {
        match self.names[i as usize] {
            Some(r) => Ok(r),
            None => self.inline(i),
        }
    }

    fn inline(&mut self, i: u32) -> Result<u32, String> {
        Ok(match self.steps[i as usize] {
            Step::Num(r) => self.b.constant(r.to_f64()),
            Step::Sym(e) => match self.b.bound.get(&e) {
                Some(&r) => r,
                None => {
                    return Err(format!(
                        "internal error: the symbol `{}` has no value on the tape",
                        self.b.pool.symbol_name(e).unwrap_or("?")
                    ))
                }
            },
            Step::Add(k, terms) => self.sum(k, terms)?,
            Step::Mul(_) | Step::Recip(_) | Step::Pow(..) => self.product(Rational::ONE, i)?,
            Step::Func(f, a) => {
                let a = self.operand(a)?;
                self.b.push(|d| Op::Call(d, f, a))
            }
            Step::External(..) => {
                return Err(
                    "external functions are supplied by a struct at run time, which a run-time \
                     declaration does not have"
                        .to_string(),
                )
            }
        })
    }

    /// `|coef| · step i` as one product `n₁ · n₂ / (d₁ · d₂)`, factors left to right.
    fn product(&mut self, coef: Rational, i: u32) -> Result<u32, String> {
        let mut num = Vec::new();
        let mut den = Vec::new();
        if !coef.abs().is_one() {
            num.push(self.b.constant(coef.to_f64().abs()));
        }
        self.collect_node(i, &mut num, &mut den)?;
        let n = match self.multiply(&num) {
            Some(n) => n,
            None => self.b.constant(1.0),
        };
        Ok(match self.multiply(&den) {
            Some(d) => self.b.push(|r| Op::Div(r, n, d)),
            None => n,
        })
    }

    fn multiply(&mut self, factors: &[u32]) -> Option<u32> {
        let (&first, rest) = factors.split_first()?;
        Some(
            rest.iter()
                .fold(first, |acc, &f| self.b.push(|d| Op::Mul(d, acc, f))),
        )
    }

    fn collect_operand(
        &mut self,
        o: u32,
        num: &mut Vec<u32>,
        den: &mut Vec<u32>,
    ) -> Result<(), String> {
        match self.names[o as usize] {
            Some(r) => num.push(r),
            None => self.collect_node(o, num, den)?,
        }
        Ok(())
    }

    fn collect_node(
        &mut self,
        i: u32,
        num: &mut Vec<u32>,
        den: &mut Vec<u32>,
    ) -> Result<(), String> {
        match self.steps[i as usize] {
            Step::Mul(ops) => {
                for &o in ops {
                    self.collect_operand(o, num, den)?;
                }
            }
            Step::Recip(b) => self.push_power(b, 1, den)?,
            Step::Pow(b, k) => match self.steps[b as usize] {
                Step::Recip(x) if self.names[b as usize].is_none() => self.push_power(x, k, den)?,
                _ => self.push_power(b, k, num)?,
            },
            _ => {
                let f = self.operand(i)?;
                num.push(f);
            }
        }
        Ok(())
    }

    /// `b^k` into a factor list: `b` repeated for k ≤ 3, else `b.powi(k)`.
    fn push_power(&mut self, b: u32, k: u32, list: &mut Vec<u32>) -> Result<(), String> {
        let base = self.operand(b)?;
        if k <= 3 {
            list.extend(std::iter::repeat_n(base, k as usize));
        } else {
            let k = i32::try_from(k)
                .map_err(|_| format!("internal error: the power {k} exceeds i32"))?;
            list.push(self.b.push(|d| Op::Powi(d, base, k)));
        }
        Ok(())
    }

    /// `|c| · operand o` as a term.
    fn term(&mut self, c: Rational, o: u32) -> Result<u32, String> {
        if c.abs().is_one() {
            return self.operand(o);
        }
        let inline_product = self.names[o as usize].is_none()
            && matches!(
                self.steps[o as usize],
                Step::Mul(_) | Step::Recip(_) | Step::Pow(..)
            );
        if inline_product {
            return self.product(c, o);
        }
        let l = self.b.constant(c.to_f64().abs());
        let f = self.operand(o)?;
        Ok(self.b.push(|d| Op::Mul(d, l, f)))
    }

    /// `k + Σ cᵢ·xᵢ`: the positive terms, a positive constant, then the negative terms and a
    /// negative constant subtracted, left to right.
    fn sum(&mut self, k: Rational, terms: &[(Rational, u32)]) -> Result<u32, String> {
        let mut pieces: Vec<(bool, u32)> = Vec::with_capacity(terms.len() + 1);
        for &(c, o) in terms.iter().filter(|t| !t.0.is_negative()) {
            pieces.push((false, self.term(c, o)?));
        }
        let kv = k.to_f64();
        if !k.is_zero() && !k.is_negative() {
            pieces.push((false, self.b.constant(kv)));
        }
        for &(c, o) in terms.iter().filter(|t| t.0.is_negative()) {
            pieces.push((true, self.term(c, o)?));
        }
        if k.is_negative() {
            pieces.push((true, self.b.constant(-kv)));
        }
        let mut it = pieces.into_iter();
        let Some((negative, first)) = it.next() else {
            return Ok(self.b.constant(0.0));
        };
        let mut acc = if negative {
            self.b.push(|d| Op::Neg(d, first))
        } else {
            first
        };
        for (negative, t) in it {
            acc = if negative {
                self.b.push(|d| Op::Sub(d, acc, t))
            } else {
                self.b.push(|d| Op::Add(d, acc, t))
            };
        }
        Ok(acc)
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
