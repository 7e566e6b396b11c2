//! The one lowering of a straight-line [`Program`] to floating-point operations, driving a
//! [`Backend`]: the macro's Rust tokens ([`super::tokens`]) and the run-time register tape
//! (`ep-declare`) are its two implementations, and a third (native code) would be one more.
//!
//! Everything that decides the value a program computes, down to the last bit, is here: which
//! nodes become temporaries ([`Program::temp_mask`]), and for the others, inlined where used,
//! the order of factors and terms:
//!
//! - a product is `|c| · n₁ · n₂ ⋯ / (d₁ · d₂ ⋯)`: the coefficient first (unless ±1), the
//!   factors of nested inlined products flattened in order, reciprocals into the denominator,
//!   `x²`, `x³` as repeated factors and higher powers as one `powi`;
//! - a sum is its positive terms, a positive constant, then its negative terms and a negative
//!   constant subtracted (so a negative coefficient is a subtraction, never a multiplication
//!   by a negative number), a term `c · x` being the product `|c| · x`.
//!
//! A back end only says how to evaluate one operation ([`Backend::product`] left to right,
//! [`Backend::sum`] left to right, ...), so two back ends that follow the trait's contract
//! compute the same values bit for bit: they cannot drift apart, there is nothing to keep in
//! step.

use super::cse::ir::{Ir, Program};
use super::node::{Expr, Func, Node};
use super::pool::Pool;
use crate::rational::Rational;

/// One way to evaluate the operations of a [`Program`], as [`lower`] calls them. Every
/// operation rounds exactly as the Rust expression in its documentation (`f64`, no fused
/// multiply-add), operands in the order given.
pub trait Backend {
    /// A computed value: an expression's tokens, a register, ...
    type Value: Clone;
    /// Why a program cannot be evaluated here (a symbol without a value, a call the back end
    /// cannot make).
    type Error;

    /// The constant `v` (finite, or NaN for an output that does not exist). Negative only for
    /// a number of the program itself: coefficients and constants of sums are passed as
    /// magnitudes.
    fn constant(&mut self, v: f64) -> Self::Value;

    /// The input symbol `e` of the pool, named `name`.
    fn symbol(&mut self, e: Expr, name: &str) -> Result<Self::Value, Self::Error>;

    /// `n₁ * n₂ * … / (d₁ * d₂ * …)`: the numerator's factors multiplied left to right
    /// (`1.0` when there are none), the denominator's likewise, then one division (none
    /// without a denominator). Never both empty.
    fn product(
        &mut self,
        numerator: Vec<Self::Value>,
        denominator: Vec<Self::Value>,
    ) -> Self::Value;

    /// `t₁ ± t₂ ± …` left to right, each `(subtract, term)`: `true` subtracts the term (a
    /// first term with `true` is negated); `0.0` when there are no terms.
    fn sum(&mut self, terms: Vec<(bool, Self::Value)>) -> Self::Value;

    /// `base.powi(k)`, `k ≥ 4` (smaller powers come as repeated factors of a product).
    fn powi(&mut self, base: Self::Value, k: u32) -> Result<Self::Value, Self::Error>;

    /// `f(a)` (`a.sin()`, ...).
    fn call(&mut self, f: Func, a: Self::Value) -> Self::Value;

    /// The run-time function `function` of `external(..)`, differentiated `orders[j]` times
    /// in argument j, at `args`.
    fn external(
        &mut self,
        function: usize,
        orders: &[u8],
        args: Vec<Self::Value>,
    ) -> Result<Self::Value, Self::Error>;

    /// `value` kept as a temporary: computed once, here, and read by every later use (a
    /// `let` in Rust; a register is one already).
    fn temporary(&mut self, value: Self::Value) -> Self::Value;
}

/// Lower the outputs `which` (indices into [`Program::outputs`]) of `program` to `backend`:
/// the temporaries those outputs need, in dependency order, then one value per output (NaN
/// for an index out of range).
pub fn lower<B: Backend>(
    pool: &Pool,
    program: &Program,
    which: &[usize],
    backend: &mut B,
) -> Result<Vec<B::Value>, B::Error> {
    let mask = program.temp_mask(which);
    let mut lowering = Lowering {
        pool,
        ir: &program.ir,
        names: vec![None; program.ir.len()],
        backend,
    };
    for (i, &is_temp) in mask.iter().enumerate() {
        if is_temp {
            let value = lowering.inline(i as u32)?;
            lowering.names[i] = Some(lowering.backend.temporary(value));
        }
    }
    which
        .iter()
        .map(|&w| match program.output_nodes.get(w) {
            Some(&o) => lowering.operand(o),
            None => Ok(lowering.backend.constant(f64::NAN)),
        })
        .collect()
}

/// Lower every output of `program` (see [`lower`]).
pub fn lower_all<B: Backend>(
    pool: &Pool,
    program: &Program,
    backend: &mut B,
) -> Result<Vec<B::Value>, B::Error> {
    let all: Vec<usize> = (0..program.output_nodes.len()).collect();
    lower(pool, program, &all, backend)
}

struct Lowering<'a, B: Backend> {
    pool: &'a Pool,
    ir: &'a [Ir],
    /// The temporary of each node that is one.
    names: Vec<Option<B::Value>>,
    backend: &'a mut B,
}

impl<B: Backend> Lowering<'_, B> {
    /// Node `i` where it is used: its temporary, or its operations inlined.
    fn operand(&mut self, i: u32) -> Result<B::Value, B::Error> {
        match &self.names[i as usize] {
            Some(v) => Ok(v.clone()),
            None => self.inline(i),
        }
    }

    fn is_named(&self, i: u32) -> bool {
        self.names[i as usize].is_some()
    }

    fn inline(&mut self, i: u32) -> Result<B::Value, B::Error> {
        let ir = self.ir;
        match &ir[i as usize] {
            Ir::Num(r) => Ok(self.backend.constant(r.to_f64())),
            Ir::Sym(e) => {
                let name = self.pool.symbol_name(*e).unwrap_or("");
                self.backend.symbol(*e, name)
            }
            Ir::Add(k, terms) => self.sum(*k, terms),
            Ir::Mul(_) | Ir::Recip(_) | Ir::Pow(..) => self.product(Rational::ONE, i),
            Ir::Func(f, a) => {
                let a = self.operand(*a)?;
                Ok(self.backend.call(*f, a))
            }
            Ir::External(call, args) => {
                let (function, orders) = match self.pool.node(*call) {
                    Node::External {
                        function, orders, ..
                    } => (*function as usize, orders.clone()),
                    _ => return Ok(self.backend.constant(f64::NAN)),
                };
                let args = args
                    .iter()
                    .map(|&a| self.operand(a))
                    .collect::<Result<Vec<_>, _>>()?;
                self.backend.external(function, &orders, args)
            }
        }
    }

    /// `|coef| · node i` as one product `n₁ · n₂ / (d₁ · d₂)`.
    fn product(&mut self, coef: Rational, i: u32) -> Result<B::Value, B::Error> {
        let mut num = Vec::new();
        let mut den = Vec::new();
        if !coef.abs().is_one() {
            num.push(self.backend.constant(coef.to_f64().abs()));
        }
        self.collect_node(i, &mut num, &mut den)?;
        Ok(self.backend.product(num, den))
    }

    fn collect_operand(
        &mut self,
        o: u32,
        num: &mut Vec<B::Value>,
        den: &mut Vec<B::Value>,
    ) -> Result<(), B::Error> {
        match &self.names[o as usize] {
            Some(v) => num.push(v.clone()),
            None => self.collect_node(o, num, den)?,
        }
        Ok(())
    }

    /// The factors of node `i` into the numerator and denominator: an inlined product's
    /// operands in order (nested inlined products flattened), a reciprocal's base into the
    /// denominator, a power's base repeated.
    fn collect_node(
        &mut self,
        i: u32,
        num: &mut Vec<B::Value>,
        den: &mut Vec<B::Value>,
    ) -> Result<(), B::Error> {
        let ir = self.ir;
        match &ir[i as usize] {
            Ir::Mul(ops) => {
                for &o in ops {
                    self.collect_operand(o, num, den)?;
                }
            }
            Ir::Recip(b) => self.push_power(*b, 1, den)?,
            Ir::Pow(b, k) => match &ir[*b as usize] {
                Ir::Recip(x) if !self.is_named(*b) => self.push_power(*x, *k, den)?,
                _ => self.push_power(*b, *k, num)?,
            },
            _ => {
                let f = self.operand(i)?;
                num.push(f);
            }
        }
        Ok(())
    }

    /// `b^k` into a factor list: `b` repeated for k ≤ 3, else `b.powi(k)`.
    fn push_power(&mut self, b: u32, k: u32, list: &mut Vec<B::Value>) -> Result<(), B::Error> {
        let base = self.operand(b)?;
        if k <= 3 {
            list.extend(std::iter::repeat_n(base, k as usize));
        } else {
            list.push(self.backend.powi(base, k)?);
        }
        Ok(())
    }

    /// `|c| · operand o` as a term.
    fn term(&mut self, c: Rational, o: u32) -> Result<B::Value, B::Error> {
        if c.abs().is_one() {
            return self.operand(o);
        }
        let inline_product = !self.is_named(o)
            && matches!(self.ir[o as usize], Ir::Mul(_) | Ir::Recip(_) | Ir::Pow(..));
        if inline_product {
            return self.product(c, o);
        }
        let l = self.backend.constant(c.to_f64().abs());
        let f = self.operand(o)?;
        Ok(self.backend.product(vec![l, f], Vec::new()))
    }

    /// `k + Σ cᵢ·xᵢ`: the positive terms, a positive constant, then the negative terms and a
    /// negative constant subtracted.
    fn sum(&mut self, k: Rational, terms: &[(Rational, u32)]) -> Result<B::Value, B::Error> {
        let mut pieces = Vec::with_capacity(terms.len() + 1);
        for &(c, o) in terms.iter().filter(|t| !t.0.is_negative()) {
            pieces.push((false, self.term(c, o)?));
        }
        let kv = k.to_f64();
        if !k.is_zero() && !k.is_negative() {
            pieces.push((false, self.backend.constant(kv)));
        }
        for &(c, o) in terms.iter().filter(|t| t.0.is_negative()) {
            pieces.push((true, self.term(c, o)?));
        }
        if k.is_negative() {
            pieces.push((true, self.backend.constant(-kv)));
        }
        Ok(self.backend.sum(pieces))
    }
}
