//! [`Op`]: one operation of a register tape, with the registers it reads and writes and the
//! value it computes. A leaf: the tape (`tape.rs`), its builder and its schedule
//! (`schedule.rs`) all read it.

use ep_macros_internals::symbolic::Func;

/// One operation; the first field is the register written. `R` is the register index: `u32`,
/// or `u8` for a tape of at most 256 registers (whose interpreter then needs no bounds checks:
/// every `u8` indexes a 256-register file).
///
/// There is no operation for an output's sign: an output that is the negation of a register
/// is read negated (the tape's outputs carry a sign), which saves the operation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op<R = u32> {
    /// `d = a + b`.
    Add(R, R, R),
    /// `d = a - b`.
    Sub(R, R, R),
    /// `d = a * b`.
    Mul(R, R, R),
    /// `d = a / b`.
    Div(R, R, R),
    /// `d = a + b * c` (two roundings, as the generated code's `a + b * c`).
    MulAdd(R, R, R, R),
    /// `d = a - b * c`.
    MulSub(R, R, R, R),
    /// `d = a * b + c * e`.
    Dot(R, R, R, R, R),
    /// `d = a * b - c * e`.
    DotSub(R, R, R, R, R),
    /// `d = -a`.
    Neg(R, R),
    /// `d = a.powi(k)`.
    Powi(R, R, i32),
    /// `d = f(a)`.
    Call(R, Func, R),
}

impl<R: Copy> Op<R> {
    /// The same operation with every register renamed by `f`.
    pub(crate) fn map<S>(self, f: impl Fn(R) -> S) -> Op<S> {
        match self {
            Op::Add(d, a, b) => Op::Add(f(d), f(a), f(b)),
            Op::Sub(d, a, b) => Op::Sub(f(d), f(a), f(b)),
            Op::Mul(d, a, b) => Op::Mul(f(d), f(a), f(b)),
            Op::Div(d, a, b) => Op::Div(f(d), f(a), f(b)),
            Op::MulAdd(d, a, b, c) => Op::MulAdd(f(d), f(a), f(b), f(c)),
            Op::MulSub(d, a, b, c) => Op::MulSub(f(d), f(a), f(b), f(c)),
            Op::Dot(d, a, b, c, e) => Op::Dot(f(d), f(a), f(b), f(c), f(e)),
            Op::DotSub(d, a, b, c, e) => Op::DotSub(f(d), f(a), f(b), f(c), f(e)),
            Op::Neg(d, a) => Op::Neg(f(d), f(a)),
            Op::Powi(d, a, k) => Op::Powi(f(d), f(a), k),
            Op::Call(d, func, a) => Op::Call(f(d), func, f(a)),
        }
    }
}

impl Op {
    /// The register written.
    pub(crate) fn dest(&self) -> u32 {
        match *self {
            Op::Add(d, ..)
            | Op::Sub(d, ..)
            | Op::Mul(d, ..)
            | Op::Div(d, ..)
            | Op::MulAdd(d, ..)
            | Op::MulSub(d, ..)
            | Op::Dot(d, ..)
            | Op::DotSub(d, ..)
            | Op::Neg(d, ..)
            | Op::Powi(d, ..)
            | Op::Call(d, ..) => d,
        }
    }

    /// The registers read.
    pub(crate) fn sources(&self) -> Vec<u32> {
        match *self {
            Op::Add(_, a, b) | Op::Sub(_, a, b) | Op::Mul(_, a, b) | Op::Div(_, a, b) => {
                vec![a, b]
            }
            Op::MulAdd(_, a, b, c) | Op::MulSub(_, a, b, c) => vec![a, b, c],
            Op::Dot(_, a, b, c, e) | Op::DotSub(_, a, b, c, e) => vec![a, b, c, e],
            Op::Neg(_, a) | Op::Powi(_, a, _) | Op::Call(_, _, a) => vec![a],
        }
    }

    pub(crate) fn reads_only(&self, fixed: impl Fn(u32) -> bool) -> bool {
        self.sources().into_iter().all(fixed)
    }

    /// The value this operation writes, reading the register file `r`.
    pub(crate) fn value(&self, r: &[f64]) -> f64 {
        let at = |k: u32| r[k as usize];
        match *self {
            Op::Add(_, a, b) => at(a) + at(b),
            Op::Sub(_, a, b) => at(a) - at(b),
            Op::Mul(_, a, b) => at(a) * at(b),
            Op::Div(_, a, b) => at(a) / at(b),
            Op::MulAdd(_, a, b, c) => at(a) + at(b) * at(c),
            Op::MulSub(_, a, b, c) => at(a) - at(b) * at(c),
            Op::Dot(_, a, b, c, e) => at(a) * at(b) + at(c) * at(e),
            Op::DotSub(_, a, b, c, e) => at(a) * at(b) - at(c) * at(e),
            Op::Neg(_, a) => -at(a),
            Op::Powi(_, a, k) => at(a).powi(k),
            Op::Call(_, f, a) => f.apply(at(a)),
        }
    }
}
