//! The code of one native function: a range of a tape's operations as Cranelift
//! instructions, one instruction per rounding of the tape (and so of the generated Rust),
//! in the tape's order. Nothing is fused or reassociated: `a + b * c` is a multiplication
//! then an addition (Cranelift emits a fused multiply-add only for its `fma` instruction,
//! which is never used), `powi` and the transcendental functions call the Rust functions of
//! [`super::shims`], `sqrt` is the correctly rounded instruction Rust's `f64::sqrt` is too.
//!
//! The function's arguments are four pointers: the inputs, the parameters, the output buffer
//! and the spill buffer (see [`super::split`]). Inputs, parameters and spilled values are
//! loaded once, where first read; constants are immediates.

use std::collections::HashMap;

use cranelift_codegen::ir::{
    self, types, AbiParam, InstBuilder, MemFlagsData, SigRef, Signature, Value,
};
use cranelift_codegen::isa::{CallConv, TargetFrontendConfig};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};

use super::shims;
use super::source::Source;
use super::split::Split;
use crate::op::Op;

/// The signature every native function has: `(inputs, params, out, spill)`, four pointers.
pub(super) fn entry_signature(pointer: types::Type, call_conv: CallConv) -> Signature {
    let mut sig = Signature::new(call_conv);
    sig.params
        .extend(std::iter::repeat_n(AbiParam::new(pointer), 4));
    sig
}

/// What one function computes: function `index` of `split` of `tape`, writing output `k` to
/// `out[slots[k]]` (`out[k]` without `slots`).
pub(super) struct Piece<'a> {
    pub tape: &'a Source<'a>,
    pub split: &'a Split,
    pub index: usize,
    pub slots: Option<&'a [usize]>,
}

/// Fill `func` (its signature set to [`entry_signature`]) with the code of `piece`.
pub(super) fn emit(
    func: &mut ir::Function,
    context: &mut FunctionBuilderContext,
    piece: &Piece,
    pointer: types::Type,
    call_conv: CallConv,
    frontend: TargetFrontendConfig,
) {
    let mut b = FunctionBuilder::new(func, context);
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    b.seal_block(block);
    let args = b.block_params(block).to_vec();
    // Aligned, and never trapping: the caller checks every slice's length.
    let flags = MemFlagsData::trusted();
    let mut e = Emitter {
        flags,
        b,
        tape: piece.tape,
        inputs: args[0],
        params: args[1],
        spill: args[3],
        values: HashMap::new(),
        pointer,
        call_conv,
        unary: None,
        powi: None,
    };
    let out = args[2];
    let tape = piece.tape;
    for op in &tape.ops[piece.split.ranges[piece.index].clone()] {
        let d = op.dest();
        let v = e.op(op);
        e.values.insert(d, v);
        if piece.split.spilled[d as usize] {
            e.b.ins().store(e.flags, v, e.spill, offset(d as usize));
        }
    }
    for (k, &(reg, sign)) in tape.outputs.iter().enumerate() {
        if piece.split.output_function[k] != piece.index {
            continue;
        }
        let v = e.get(reg);
        // The tape reads an output as `register * sign`; so does this.
        let v = if sign == 1.0 {
            v
        } else {
            let s = e.b.ins().f64const(sign);
            e.b.ins().fmul(v, s)
        };
        let slot = piece.slots.map_or(k, |s| s[k]);
        e.b.ins().store(e.flags, v, out, offset(slot));
    }
    e.b.ins().return_(&[]);
    e.b.finalize(frontend);
}

/// The byte offset of `f64` number `k` (below 2^28: the native compiler's bound on a
/// program keeps it so).
fn offset(k: usize) -> i32 {
    (k * 8) as i32
}

struct Emitter<'a, 'f> {
    b: FunctionBuilder<'f>,
    /// The flags of every load and store.
    flags: MemFlagsData,
    tape: &'a Source<'a>,
    inputs: Value,
    params: Value,
    spill: Value,
    /// The value of each register read or computed in this function so far.
    values: HashMap<u32, Value>,
    pointer: types::Type,
    call_conv: CallConv,
    /// `fn(f64) -> f64`, imported on first use.
    unary: Option<SigRef>,
    /// `fn(f64, i32) -> f64`, likewise.
    powi: Option<SigRef>,
}

impl Emitter<'_, '_> {
    /// Register `r`: computed here, or loaded (input, parameter, spilled value), or a constant.
    fn get(&mut self, r: u32) -> Value {
        if let Some(&v) = self.values.get(&r) {
            return v;
        }
        let (ni, np) = (self.tape.inputs, self.tape.params);
        let nc = ni + np + self.tape.constants.len();
        let k = r as usize;
        let flags = self.flags;
        let v = if k < ni {
            self.b.ins().load(types::F64, flags, self.inputs, offset(k))
        } else if k < ni + np {
            self.b
                .ins()
                .load(types::F64, flags, self.params, offset(k - ni))
        } else if k < nc {
            self.b.ins().f64const(self.tape.constants[k - ni - np])
        } else {
            self.b.ins().load(types::F64, flags, self.spill, offset(k))
        };
        self.values.insert(r, v);
        v
    }

    fn op(&mut self, op: &Op) -> Value {
        match *op {
            Op::Add(_, a, b) => {
                let (a, b) = (self.get(a), self.get(b));
                self.b.ins().fadd(a, b)
            }
            Op::Sub(_, a, b) => {
                let (a, b) = (self.get(a), self.get(b));
                self.b.ins().fsub(a, b)
            }
            Op::Mul(_, a, b) => self.mul(a, b),
            Op::Div(_, a, b) => {
                let (a, b) = (self.get(a), self.get(b));
                self.b.ins().fdiv(a, b)
            }
            Op::MulAdd(_, a, b, c) => {
                let a = self.get(a);
                let p = self.mul(b, c);
                self.b.ins().fadd(a, p)
            }
            Op::MulSub(_, a, b, c) => {
                let a = self.get(a);
                let p = self.mul(b, c);
                self.b.ins().fsub(a, p)
            }
            Op::Dot(_, a, b, c, e) => {
                let p = self.mul(a, b);
                let q = self.mul(c, e);
                self.b.ins().fadd(p, q)
            }
            Op::DotSub(_, a, b, c, e) => {
                let p = self.mul(a, b);
                let q = self.mul(c, e);
                self.b.ins().fsub(p, q)
            }
            Op::Neg(_, a) => {
                let a = self.get(a);
                self.b.ins().fneg(a)
            }
            Op::Powi(_, a, k) => {
                let a = self.get(a);
                let sig = *self.powi.get_or_insert_with(|| {
                    let mut s = Signature::new(self.call_conv);
                    s.params.push(AbiParam::new(types::F64));
                    s.params.push(AbiParam::new(types::I32));
                    s.returns.push(AbiParam::new(types::F64));
                    self.b.import_signature(s)
                });
                let f = shims::powi as extern "C" fn(f64, i32) -> f64;
                let callee = self.b.ins().iconst(self.pointer, f as usize as i64);
                let k = self.b.ins().iconst(types::I32, i64::from(k));
                let call = self.b.ins().call_indirect(sig, callee, &[a, k]);
                self.b.inst_results(call)[0]
            }
            Op::Call(_, f, a) => {
                let a = self.get(a);
                let Some(shim) = shims::call(f) else {
                    return self.b.ins().sqrt(a);
                };
                let sig = *self.unary.get_or_insert_with(|| {
                    let mut s = Signature::new(self.call_conv);
                    s.params.push(AbiParam::new(types::F64));
                    s.returns.push(AbiParam::new(types::F64));
                    self.b.import_signature(s)
                });
                let callee = self.b.ins().iconst(self.pointer, shim as usize as i64);
                let call = self.b.ins().call_indirect(sig, callee, &[a]);
                self.b.inst_results(call)[0]
            }
        }
    }

    fn mul(&mut self, a: u32, b: u32) -> Value {
        let (a, b) = (self.get(a), self.get(b));
        self.b.ins().fmul(a, b)
    }
}
