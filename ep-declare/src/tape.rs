//! The register tape: a straight-line program over `f64` registers and its interpreter.
//!
//! Registers are laid out as `[inputs | parameters | constants | temporaries]`; an evaluation
//! copies the caller's inputs and the parameter values in, the constants from the tape, then
//! runs each operation once, in order (every register is written at most once: the tape is in
//! SSA form, so an operation may read any earlier register). The scratch registers live in a
//! thread-local buffer, so an evaluation allocates nothing once the buffer has grown.

use std::cell::RefCell;

use ep_macros_internals::symbolic::Func;

/// One operation; the first field is the register written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// `d = a + b`.
    Add(u32, u32, u32),
    /// `d = a - b`.
    Sub(u32, u32, u32),
    /// `d = a * b`.
    Mul(u32, u32, u32),
    /// `d = a / b`.
    Div(u32, u32, u32),
    /// `d = a + b * c` (two roundings, as the generated code's `a + b * c`).
    MulAdd(u32, u32, u32, u32),
    /// `d = -a`.
    Neg(u32, u32),
    /// `d = a.powi(k)`.
    Powi(u32, u32, i32),
    /// `d = f(a)`.
    Call(u32, Func, u32),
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
    /// The total number of registers.
    pub(crate) registers: usize,
    /// The register of each output.
    pub(crate) outputs: Vec<u32>,
}

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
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

    /// Evaluate at `inputs` (exactly [`Tape::inputs`] values) with parameter values `params`,
    /// handing each output to `sink(index, value)` in order.
    pub fn eval_each(&self, inputs: &[f64], params: &[f64], mut sink: impl FnMut(usize, f64)) {
        debug_assert_eq!(inputs.len(), self.inputs);
        debug_assert_eq!(params.len(), self.params);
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
            let (ni, np) = (self.inputs, self.params);
            regs[..ni].copy_from_slice(inputs);
            regs[ni..ni + np].copy_from_slice(params);
            let nc = ni + np + self.constants.len();
            regs[ni + np..nc].copy_from_slice(&self.constants);
            run(&self.ops, regs);
            for (k, &o) in self.outputs.iter().enumerate() {
                sink(k, regs[o as usize]);
            }
        });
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

/// The interpreter loop.
#[inline]
fn run(ops: &[Op], r: &mut [f64]) {
    for op in ops {
        match *op {
            Op::Add(d, a, b) => r[d as usize] = r[a as usize] + r[b as usize],
            Op::Sub(d, a, b) => r[d as usize] = r[a as usize] - r[b as usize],
            Op::Mul(d, a, b) => r[d as usize] = r[a as usize] * r[b as usize],
            Op::Div(d, a, b) => r[d as usize] = r[a as usize] / r[b as usize],
            Op::MulAdd(d, a, b, c) => r[d as usize] = r[a as usize] + r[b as usize] * r[c as usize],
            Op::Neg(d, a) => r[d as usize] = -r[a as usize],
            Op::Powi(d, a, k) => r[d as usize] = r[a as usize].powi(k),
            Op::Call(d, f, a) => r[d as usize] = f.apply(r[a as usize]),
        }
    }
}
