//! The register tape: a straight-line program over `f64` registers and its interpreter.
//!
//! Registers are laid out as `[inputs | parameters | constants | temporaries]`; an evaluation
//! copies the caller's inputs and the parameter values in, the constants from the tape, then
//! runs each operation once, in order (every register is written at most once: the tape is in
//! SSA form, so an operation may read any earlier register). The scratch registers live in a
//! thread-local buffer, so an evaluation allocates nothing once the buffer has grown.

use std::cell::RefCell;
use std::ops::IndexMut;

use ep_macros_internals::symbolic::Func;

/// One operation; the first field is the register written. `R` is the register index: `u32`,
/// or `u8` for a tape of at most 256 registers (whose interpreter then needs no bounds checks:
/// every `u8` indexes a 256-register file).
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

/// A compiled straight-line program with its register layout.
#[derive(Clone, Debug)]
pub struct Tape {
    /// How many registers the caller fills.
    pub(crate) inputs: usize,
    /// How many parameter registers follow them.
    pub(crate) params: usize,
    /// The constants' values, in the registers after the parameters.
    pub(crate) constants: Vec<f64>,
    /// The operations, in order.
    pub(crate) ops: Vec<Op>,
    /// The same with `u8` registers, when there are at most 256.
    pub(crate) small: Option<Vec<Op<u8>>>,
    /// The total number of registers.
    pub(crate) registers: usize,
    /// The register of each output.
    pub(crate) outputs: Vec<u32>,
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

    fn reads_only(&self, fixed: impl Fn(u32) -> bool) -> bool {
        self.sources().into_iter().all(fixed)
    }
}

/// Registers of a small tape.
const SMALL: usize = 256;

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static SMALL_SCRATCH: RefCell<[f64; SMALL]> = const { RefCell::new([0.0; SMALL]) };
}

/// `ops` with `u8` registers, if every register fits.
pub(crate) fn narrow(ops: &[Op], registers: usize) -> Option<Vec<Op<u8>>> {
    if registers > SMALL {
        return None;
    }
    Some(ops.iter().map(|op| op.map(|r| r as u8)).collect())
}

impl Tape {
    /// How many outputs the tape computes.
    pub fn output_len(&self) -> usize {
        self.outputs.len()
    }

    /// How many operations it runs per evaluation.
    pub fn op_count(&self) -> usize {
        self.ops.len()
    }

    /// Evaluate at `inputs` (exactly as many values as the tape has inputs) with parameter values `params`,
    /// handing each output to `sink(index, value)` in order.
    pub fn eval_each(&self, inputs: &[f64], params: &[f64], mut sink: impl FnMut(usize, f64)) {
        debug_assert_eq!(inputs.len(), self.inputs);
        debug_assert_eq!(params.len(), self.params);
        if let Some(small) = &self.small {
            let ran = SMALL_SCRATCH.with(|cell| {
                let Ok(mut regs) = cell.try_borrow_mut() else {
                    return false;
                };
                self.load(&mut regs[..], inputs, params);
                run(small, &mut *regs);
                for (k, &o) in self.outputs.iter().enumerate() {
                    sink(k, regs[o as usize]);
                }
                true
            });
            if ran {
                return;
            }
        }
        SCRATCH.with(|cell| {
            // A tape evaluated while another is running on this thread (never done in this
            // crate) would get its own buffer instead of failing.
            let mut own = Vec::new();
            let mut guard = cell.try_borrow_mut();
            let regs: &mut Vec<f64> = match guard.as_deref_mut() {
                Ok(shared) => shared,
                Err(_) => &mut own,
            };
            if regs.len() < self.registers {
                regs.resize(self.registers, 0.0);
            }
            self.load(regs, inputs, params);
            run(&self.ops, &mut regs[..]);
            for (k, &o) in self.outputs.iter().enumerate() {
                sink(k, regs[o as usize]);
            }
        });
    }

    /// Copy the inputs, parameters and constants into their registers.
    fn load(&self, regs: &mut [f64], inputs: &[f64], params: &[f64]) {
        let (ni, np) = (self.inputs, self.params);
        regs[..ni].copy_from_slice(inputs);
        regs[ni..ni + np].copy_from_slice(params);
        let nc = ni + np + self.constants.len();
        regs[ni + np..nc].copy_from_slice(&self.constants);
    }

    /// The tape with the parameters fixed at `params`: every operation that reads only
    /// parameters and constants (`m·g`, `1/i3`, a Jacobian entry `m·g·chi1`) is evaluated now
    /// and becomes a constant, so an evaluation runs only what depends on the inputs. The
    /// result has no parameter registers (evaluate it with `&[]`).
    pub fn specialize(&self, params: &[f64]) -> Tape {
        let (ni, np) = (self.inputs, self.params);
        let mut regs = vec![0.0; self.registers];
        self.load(&mut regs, &vec![0.0; ni], params);
        let mut fixed = vec![false; self.registers];
        fixed[ni..ni + np + self.constants.len()].fill(true);
        let mut kept = Vec::new();
        for op in &self.ops {
            let d = op.dest() as usize;
            if op.reads_only(|r| fixed[r as usize]) {
                run(std::slice::from_ref(op), &mut regs[..]);
                fixed[d] = true;
            } else {
                kept.push(*op);
            }
        }
        // New layout: inputs, then the fixed registers still read, then the computed ones.
        let mut rename = vec![u32::MAX; self.registers];
        for (r, slot) in rename.iter_mut().enumerate().take(ni) {
            *slot = r as u32;
        }
        let mut constants = Vec::new();
        let mut next = ni as u32;
        let mut fix = |r: u32, rename: &mut Vec<u32>, constants: &mut Vec<f64>| {
            let r = r as usize;
            if rename[r] == u32::MAX && fixed[r] {
                rename[r] = next;
                constants.push(regs[r]);
                next += 1;
            }
        };
        for op in &kept {
            for r in op.sources() {
                fix(r, &mut rename, &mut constants);
            }
        }
        for &o in &self.outputs {
            fix(o, &mut rename, &mut constants);
        }
        for op in &kept {
            let d = op.dest() as usize;
            rename[d] = next;
            next += 1;
        }
        let ops: Vec<Op> = kept
            .iter()
            .map(|op| op.map(|r| rename[r as usize]))
            .collect();
        let registers = next as usize;
        Tape {
            inputs: ni,
            params: 0,
            constants,
            small: narrow(&ops, registers),
            ops,
            registers,
            outputs: self.outputs.iter().map(|&o| rename[o as usize]).collect(),
        }
    }

    /// Evaluate into `out` (one value per output).
    pub fn eval(&self, inputs: &[f64], params: &[f64], out: &mut [f64]) {
        self.eval_each(inputs, params, |k, v| out[k] = v);
    }

    /// Evaluate into a new vector.
    pub fn eval_vec(&self, inputs: &[f64], params: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        self.eval(inputs, params, &mut out);
        out
    }
}

/// A register index.
trait Register: Copy {
    fn at(self) -> usize;
}

impl Register for u32 {
    #[inline(always)]
    fn at(self) -> usize {
        self as usize
    }
}

impl Register for u8 {
    #[inline(always)]
    fn at(self) -> usize {
        usize::from(self)
    }
}

/// The interpreter loop.
#[inline]
fn run<R: Register, B: IndexMut<usize, Output = f64> + ?Sized>(ops: &[Op<R>], r: &mut B) {
    for op in ops {
        match *op {
            Op::Add(d, a, b) => r[d.at()] = r[a.at()] + r[b.at()],
            Op::Sub(d, a, b) => r[d.at()] = r[a.at()] - r[b.at()],
            Op::Mul(d, a, b) => r[d.at()] = r[a.at()] * r[b.at()],
            Op::Div(d, a, b) => r[d.at()] = r[a.at()] / r[b.at()],
            Op::MulAdd(d, a, b, c) => r[d.at()] = r[a.at()] + r[b.at()] * r[c.at()],
            Op::MulSub(d, a, b, c) => r[d.at()] = r[a.at()] - r[b.at()] * r[c.at()],
            Op::Dot(d, a, b, c, e) => r[d.at()] = r[a.at()] * r[b.at()] + r[c.at()] * r[e.at()],
            Op::DotSub(d, a, b, c, e) => r[d.at()] = r[a.at()] * r[b.at()] - r[c.at()] * r[e.at()],
            Op::Neg(d, a) => r[d.at()] = -r[a.at()],
            Op::Powi(d, a, k) => r[d.at()] = r[a.at()].powi(k),
            Op::Call(d, f, a) => r[d.at()] = f.apply(r[a.at()]),
        }
    }
}
