//! Building a [`Tape`] from the engine's straight-line programs (after its
//! common-subexpression elimination, [`ep_macros_internals::symbolic::cse`]): [`TapeBuilder`]
//! binds symbols to registers and appends each program through the engine's one lowering
//! ([`ep_macros_internals::symbolic::lowering`]), whose register back end is here. The lowering
//! decides every operation and its order, as it does for the generated Rust, so a tape
//! computes what the generated code computes, bit for bit. Products used once are then fused
//! into the sums that read them, which changes the dispatch count and not the roundings.

use std::collections::HashMap;

use ep_macros_internals::symbolic::cse;
use ep_macros_internals::symbolic::lowering::{lower_all, Backend};
use ep_macros_internals::symbolic::{Expr, Func, Pool};

use crate::op::Op;
use crate::tape::{Output, Tape};

/// Temporaries and constants are numbered in their own ranges while building and placed
/// after the inputs and parameters by [`TapeBuilder::finish`].
const TEMP: u32 = 1 << 30;
const CONST: u32 = 1 << 31;

/// A tape under construction: symbols bound to registers, operations appended by
/// [`TapeBuilder::compute`].
pub struct TapeBuilder<'p> {
    pool: &'p mut Pool,
    fixed: usize,
    params: usize,
    registers: Registers,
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
            fixed: inputs.len(),
            params: params.len(),
            registers: Registers {
                bound,
                constants: Vec::new(),
                constant_slots: HashMap::new(),
                ops: Vec::new(),
                temps: 0,
            },
        }
    }

    /// Bind symbol `sym` to register `reg` (a value computed earlier on this tape).
    pub fn define(&mut self, sym: Expr, reg: u32) {
        self.registers.bound.insert(sym, reg);
    }

    /// Append the computation of `outputs` (after CSE); one register per output. A symbol
    /// neither an input nor defined is an error naming it (a bug of this crate, never of the
    /// declaration: every name was resolved by the checks).
    pub fn compute(&mut self, outputs: &[Expr]) -> Result<Vec<u32>, String> {
        let program = cse::cse(self.pool, outputs);
        lower_all(self.pool, &program, &mut self.registers)
    }

    /// The finished tape with `outputs`.
    pub fn finish(self, outputs: &[u32]) -> Tape {
        let Registers {
            constants,
            ops,
            temps,
            ..
        } = self.registers;
        let base_const = (self.fixed + self.params) as u32;
        let base_temp = base_const + constants.len() as u32;
        let place = |r: u32| {
            if r >= CONST {
                base_const + (r - CONST)
            } else if r >= TEMP {
                base_temp + (r - TEMP)
            } else {
                r
            }
        };
        let ops = fuse(&ops, outputs);
        let ops: Vec<Op> = ops.iter().map(|op| op.map(place)).collect();
        let registers = (base_temp + temps) as usize;
        let outputs = outputs.iter().map(|&r| Output::of(place(r))).collect();
        Tape::assemble(self.fixed, self.params, constants, ops, outputs, registers)
    }
}

/// The tape back end of the engine's lowering: each operation one or more register
/// operations, in the order the trait's contract gives (`a * b * c` as `(a * b) * c`, sums
/// left to right), so a tape computes what the generated Rust computes, bit for bit.
struct Registers {
    /// The register of each input, parameter and defined symbol.
    bound: HashMap<Expr, u32>,
    constants: Vec<f64>,
    /// The register of each constant, by its bits (each value is stored once).
    constant_slots: HashMap<u64, u32>,
    ops: Vec<Op>,
    temps: u32,
}

impl Registers {
    fn push(&mut self, make: impl FnOnce(u32) -> Op) -> u32 {
        let d = TEMP + self.temps;
        self.temps += 1;
        self.ops.push(make(d));
        d
    }

    /// `factors` multiplied left to right.
    fn multiply(&mut self, factors: &[u32]) -> Option<u32> {
        let (&first, rest) = factors.split_first()?;
        Some(
            rest.iter()
                .fold(first, |acc, &f| self.push(|d| Op::Mul(d, acc, f))),
        )
    }
}

impl Backend for Registers {
    type Value = u32;
    type Error = String;

    fn constant(&mut self, v: f64) -> u32 {
        if let Some(&r) = self.constant_slots.get(&v.to_bits()) {
            return r;
        }
        let r = CONST + self.constants.len() as u32;
        self.constants.push(v);
        self.constant_slots.insert(v.to_bits(), r);
        r
    }

    fn symbol(&mut self, e: Expr, name: &str) -> Result<u32, String> {
        self.bound
            .get(&e)
            .copied()
            .ok_or_else(|| format!("internal error: the symbol `{name}` has no value on the tape"))
    }

    fn product(&mut self, num: Vec<u32>, den: Vec<u32>) -> u32 {
        let n = match self.multiply(&num) {
            Some(n) => n,
            None => self.constant(1.0),
        };
        match self.multiply(&den) {
            Some(d) => self.push(|r| Op::Div(r, n, d)),
            None => n,
        }
    }

    fn sum(&mut self, terms: Vec<(bool, u32)>) -> u32 {
        let mut it = terms.into_iter();
        let Some((negative, first)) = it.next() else {
            return self.constant(0.0);
        };
        let mut acc = if negative {
            self.push(|d| Op::Neg(d, first))
        } else {
            first
        };
        for (negative, t) in it {
            acc = if negative {
                self.push(|d| Op::Sub(d, acc, t))
            } else {
                self.push(|d| Op::Add(d, acc, t))
            };
        }
        acc
    }

    fn powi(&mut self, base: u32, k: u32) -> Result<u32, String> {
        let k =
            i32::try_from(k).map_err(|_| format!("internal error: the power {k} exceeds i32"))?;
        Ok(self.push(|d| Op::Powi(d, base, k)))
    }

    fn call(&mut self, f: Func, a: u32) -> u32 {
        self.push(|d| Op::Call(d, f, a))
    }

    fn external(&mut self, _: usize, _: &[u8], _: Vec<u32>) -> Result<u32, String> {
        Err(
            "external functions are supplied by a struct at run time, which a run-time \
             declaration does not have"
                .to_string(),
        )
    }

    /// A register is computed once and read by every use already.
    fn temporary(&mut self, value: u32) -> u32 {
        value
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
