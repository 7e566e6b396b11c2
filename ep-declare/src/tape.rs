//! The register tape: a straight-line program over `f64` registers and its interpreter.
//!
//! Registers are laid out as `[inputs | parameters | constants | temporaries]`; an evaluation
//! copies the caller's inputs and the parameter values in, the constants from the tape, then
//! runs each operation once, in order (every register is written at most once: the tape is in
//! SSA form, so an operation may read any earlier register). The interpreter runs them in the
//! order of a schedule (`schedule.rs`): runs of one kind, one dispatch per run. The scratch
//! registers live in a thread-local buffer, so an evaluation allocates nothing once the buffer
//! has grown.

use std::cell::RefCell;
use std::sync::Arc;

use crate::native::{NativeProgram, Source};
pub use crate::op::Op;
use crate::schedule::Schedule;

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
    /// The same in runs, with `u8` registers when there are at most 256.
    program: Program,
    /// The total number of registers.
    pub(crate) registers: usize,
    /// Where each output is read.
    pub(crate) outputs: Vec<Output>,
    /// The same program as native code, run instead of the interpreter when present (see
    /// `native/`); never carried over to a transformed tape ([`Tape::specialize`]).
    pub(crate) native: Option<Arc<NativeProgram>>,
}

/// An output: register `reg` times `sign` (±1, exact).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Output {
    pub(crate) reg: u32,
    pub(crate) sign: f64,
}

impl Output {
    /// Register `reg` as it is.
    pub(crate) fn of(reg: u32) -> Output {
        Output { reg, sign: 1.0 }
    }
}

/// The scheduled operations, in the register width that fits.
#[derive(Clone, Debug)]
enum Program {
    Small(Schedule<u8>),
    Large(Schedule<u32>),
}

/// Registers of a small tape.
const SMALL: usize = 256;

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static SMALL_SCRATCH: RefCell<[f64; SMALL]> = const { RefCell::new([0.0; SMALL]) };
}

impl Tape {
    /// The tape of `ops` (SSA, over `registers` registers laid out as the module says) with
    /// `outputs`. Each negation read only by outputs is folded into their signs; the rest is
    /// scheduled.
    pub(crate) fn assemble(
        inputs: usize,
        params: usize,
        constants: Vec<f64>,
        ops: Vec<Op>,
        outputs: Vec<Output>,
        registers: usize,
    ) -> Tape {
        let (ops, outputs) = fold_output_negations(ops, outputs, registers);
        let program = if registers <= SMALL {
            let narrow: Vec<Op<u8>> = ops.iter().map(|op| op.map(|r| r as u8)).collect();
            Program::Small(Schedule::new(&narrow, registers))
        } else {
            Program::Large(Schedule::new(&ops, registers))
        };
        Tape {
            inputs,
            params,
            constants,
            ops,
            program,
            registers,
            outputs,
            native: None,
        }
    }

    /// The program as native code compiles it.
    pub(crate) fn source(&self) -> Source<'_> {
        Source {
            inputs: self.inputs,
            params: self.params,
            constants: &self.constants,
            ops: &self.ops,
            outputs: self.outputs.iter().map(|o| (o.reg, o.sign)).collect(),
            registers: self.registers,
        }
    }

    /// Whether this tape runs as native code.
    pub fn is_native(&self) -> bool {
        self.native.is_some()
    }

    /// Run the native code, if any, handing each output to `sink(index, value)`; `false` when
    /// there is none or the slices do not fit it (then the interpreter runs).
    fn native_each(
        &self,
        inputs: &[f64],
        params: &[f64],
        mut sink: impl FnMut(usize, f64),
    ) -> bool {
        let Some(native) = &self.native else {
            return false;
        };
        let mut buffer = vec![0.0; native.out_len()];
        if !native.run(inputs, params, &mut buffer) {
            return false;
        }
        match native.layout() {
            Some(layout) => layout
                .iter()
                .enumerate()
                .for_each(|(k, &s)| sink(k, buffer[s])),
            None => buffer.into_iter().enumerate().for_each(|(k, v)| sink(k, v)),
        }
        true
    }

    /// How many outputs the tape computes.
    pub fn output_len(&self) -> usize {
        self.outputs.len()
    }

    /// How many operations it runs per evaluation.
    pub fn op_count(&self) -> usize {
        self.ops.len()
    }

    /// How many runs of one kind (interpreter dispatches) those operations make.
    pub fn run_count(&self) -> usize {
        match &self.program {
            Program::Small(s) => s.run_count(),
            Program::Large(s) => s.run_count(),
        }
    }

    /// Evaluate at `inputs` (exactly as many values as the tape has inputs) with parameter
    /// values `params`, handing each output to `sink(index, value)` in order.
    pub fn eval_each(&self, inputs: &[f64], params: &[f64], mut sink: impl FnMut(usize, f64)) {
        if self.native_each(inputs, params, &mut sink) {
            return;
        }
        self.with_registers(inputs, params, |r| {
            for (k, o) in self.outputs.iter().enumerate() {
                sink(k, r[o.reg as usize] * o.sign);
            }
        })
    }

    /// Evaluate, writing output `k` to `out[slots[k]]` (a Jacobian's nonzero entries into
    /// its matrix). `slots` has one entry per output, each less than `out.len()`.
    pub fn eval_scatter(&self, inputs: &[f64], params: &[f64], out: &mut [f64], slots: &[usize]) {
        debug_assert_eq!(slots.len(), self.outputs.len());
        if let Some(native) = &self.native {
            // Compiled for this very layout (the Jacobian's): straight into `out`.
            let same = native
                .layout()
                .is_some_and(|l| std::ptr::eq(l.as_ptr(), slots.as_ptr()) || **l == *slots);
            if same && native.run(inputs, params, out) {
                return;
            }
            if self.native_each(inputs, params, |k, v| out[slots[k]] = v) {
                return;
            }
        }
        self.with_registers(inputs, params, |r| {
            for (o, &slot) in self.outputs.iter().zip(slots) {
                out[slot] = r[o.reg as usize] * o.sign;
            }
        })
    }

    /// Load the registers, run the program, and hand the register file to `read`.
    #[inline]
    fn with_registers<T>(
        &self,
        inputs: &[f64],
        params: &[f64],
        read: impl FnOnce(&[f64]) -> T,
    ) -> T {
        debug_assert_eq!(inputs.len(), self.inputs);
        debug_assert_eq!(params.len(), self.params);
        let mut read = Some(read);
        if let Program::Small(small) = &self.program {
            let ran = SMALL_SCRATCH.with(|cell| {
                let mut regs = cell.try_borrow_mut().ok()?;
                self.load(&mut regs[..], inputs, params);
                small.execute(&mut *regs);
                read.take().map(|read| read(&regs[..]))
            });
            if let Some(value) = ran {
                return value;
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
            match &self.program {
                Program::Large(large) => large.execute(&mut regs[..]),
                Program::Small(small) => small.execute(&mut regs[..]),
            }
            match read.take() {
                Some(read) => read(&regs[..]),
                None => unreachable!("the small path returns only after reading"),
            }
        })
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
                regs[d] = op.value(&regs);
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
        for o in &self.outputs {
            fix(o.reg, &mut rename, &mut constants);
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
        let outputs = self
            .outputs
            .iter()
            .map(|o| Output {
                reg: rename[o.reg as usize],
                sign: o.sign,
            })
            .collect();
        Tape::assemble(ni, 0, constants, ops, outputs, next as usize)
    }

    /// Evaluate into `out` (one value per output).
    pub fn eval(&self, inputs: &[f64], params: &[f64], out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.outputs.len());
        if let Some(native) = &self.native {
            if native.layout().is_none() && native.run(inputs, params, out) {
                return;
            }
            if self.native_each(inputs, params, |k, v| out[k] = v) {
                return;
            }
        }
        self.with_registers(inputs, params, |r| {
            let value = |o: &Output| r[o.reg as usize] * o.sign;
            // In pairs: a caller reading the result with 16-byte loads (nalgebra's vector
            // arithmetic) then reads whole stores, which the CPU forwards without a stall.
            let mut pairs = out.chunks_exact_mut(2);
            let mut outputs = self.outputs.chunks_exact(2);
            for (pair, o) in (&mut pairs).zip(&mut outputs) {
                pair.copy_from_slice(&[value(&o[0]), value(&o[1])]);
            }
            for (last, o) in pairs.into_remainder().iter_mut().zip(outputs.remainder()) {
                *last = value(o);
            }
        })
    }

    /// Evaluate into a new vector.
    pub fn eval_vec(&self, inputs: &[f64], params: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        self.eval(inputs, params, &mut out);
        out
    }
}

/// Drop each negation `d = -a` whose result only outputs read, reading `a` with the opposite
/// sign there instead (the operations after the last, in reverse, so a chain of negations
/// folds whole).
fn fold_output_negations(
    mut ops: Vec<Op>,
    mut outputs: Vec<Output>,
    registers: usize,
) -> (Vec<Op>, Vec<Output>) {
    let mut read_by_ops = vec![0u32; registers];
    for op in &ops {
        for r in op.sources() {
            read_by_ops[r as usize] += 1;
        }
    }
    let mut folded = vec![false; ops.len()];
    for k in (0..ops.len()).rev() {
        let Op::Neg(d, a) = ops[k] else { continue };
        if read_by_ops[d as usize] != 0 {
            continue;
        }
        for o in outputs.iter_mut().filter(|o| o.reg == d) {
            *o = Output {
                reg: a,
                sign: -o.sign,
            };
        }
        read_by_ops[a as usize] -= 1;
        folded[k] = true;
    }
    let mut k = 0;
    ops.retain(|_| {
        k += 1;
        !folded[k - 1]
    });
    (ops, outputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `out0 = -(x0·x1)`, `out1 = -(-(x0))`, `out2 = x0·x1 - (-x1)`: the negations read only by
    /// outputs fold into signs, the one an operation reads stays, and the values are the
    /// direct arithmetic's.
    #[test]
    fn negations_read_only_by_outputs_become_signs() {
        let ops = vec![
            Op::Mul(2, 0, 1),
            Op::Neg(3, 2),
            Op::Neg(4, 0),
            Op::Neg(5, 4),
            Op::Neg(6, 1),
            Op::Sub(7, 2, 6),
        ];
        let outputs = [3, 5, 7].map(Output::of).to_vec();
        let tape = Tape::assemble(2, 0, Vec::new(), ops, outputs, 8);
        assert_eq!(tape.op_count(), 3, "{:?}", tape.ops);
        let (x0, x1) = (0.7, -1.3);
        let got = tape.eval_vec(&[x0, x1], &[]);
        assert_eq!(got, vec![-(x0 * x1), x0, x0 * x1 - (-x1)]);
    }
}
