//! Native code for a declaration's tapes: each tape compiled to machine code with Cranelift
//! at run time, computing what the tape computes, bit for bit (see `codegen.rs`), at the
//! speed of compiled code.
//!
//! - `jit.rs`: the host's instruction set and the module whose memory holds the code;
//! - `split.rs`: a long tape as several functions of bounded size;
//! - `codegen.rs`: the instructions of one function;
//! - `shims.rs`: the Rust functions the code calls (`powi`, `sin`, ...).
//!
//! [`compile`] compiles a set of tapes (those of one declaration) into one module and gives a
//! [`NativeProgram`] for each; a tape holding one runs it instead of its interpreter. A tape
//! of more than [`MAX_NATIVE_OPS`] operations is not compiled and stays interpreted (the
//! compile time of native code is about linear in the operations; beyond the bound it would
//! take longer than the tape's slower evaluation is likely to cost).

mod codegen;
mod jit;
mod shims;
mod source;
mod split;

use std::cell::RefCell;
use std::sync::Arc;

use cranelift_frontend::FunctionBuilderContext;
use cranelift_module::Module;

use codegen::Piece;
use jit::CodeMemory;
use split::Split;

pub(crate) use source::Source;
pub(crate) use split::MAX_FUNCTION_OPS;

/// The most operations a tape may have to be compiled to native code.
pub const MAX_NATIVE_OPS: usize = 1 << 22;

/// One native function: `(inputs, params, out, spill)`.
type Entry = unsafe extern "C" fn(*const f64, *const f64, *mut f64, *mut f64);

/// A tape as native code: its functions, run in order.
pub(crate) struct NativeProgram {
    functions: Vec<Entry>,
    inputs: usize,
    params: usize,
    /// Where output `k` is written: `layout[k]`, or `k` without a layout.
    layout: Option<Arc<[usize]>>,
    /// The length of the buffer the code writes into.
    out_len: usize,
    /// The spill buffer's length (0: none needed).
    spill: usize,
    /// The module the functions live in (freed with the last program holding it).
    _code: Arc<CodeMemory>,
}

impl std::fmt::Debug for NativeProgram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NativeProgram")
            .field("functions", &self.functions.len())
            .field("layout", &self.layout.is_some())
            .finish()
    }
}

thread_local! {
    static SPILL: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

impl NativeProgram {
    /// The layout the code writes its outputs in (`None`: output `k` at `k`).
    pub fn layout(&self) -> Option<&Arc<[usize]>> {
        self.layout.as_ref()
    }

    /// The length of the buffer [`NativeProgram::run`] writes into.
    pub fn out_len(&self) -> usize {
        self.out_len
    }

    /// Run on `inputs` and `params`, writing the outputs into `out` (by the layout). `false`,
    /// writing nothing, when a slice is shorter than the code reads or writes.
    pub fn run(&self, inputs: &[f64], params: &[f64], out: &mut [f64]) -> bool {
        if inputs.len() < self.inputs || params.len() < self.params || out.len() < self.out_len {
            return false;
        }
        let (i, p, o) = (inputs.as_ptr(), params.as_ptr(), out.as_mut_ptr());
        if self.spill == 0 {
            for f in &self.functions {
                // SAFETY: the code reads `self.inputs` values at `i`, `self.params` at `p`,
                // writes within `self.out_len` at `o` (all checked above) and touches no
                // spill buffer (none was needed); the module is alive (`_code`).
                unsafe { f(i, p, o, std::ptr::null_mut()) }
            }
            return true;
        }
        let run = |spill: &mut Vec<f64>| {
            if spill.len() < self.spill {
                spill.resize(self.spill, 0.0);
            }
            for f in &self.functions {
                // SAFETY: as above, and the spill buffer has `self.spill` slots, one per
                // register of the tape.
                unsafe { f(i, p, o, spill.as_mut_ptr()) }
            }
        };
        SPILL.with(|cell| match cell.try_borrow_mut() {
            Ok(mut spill) => run(&mut spill),
            Err(_) => run(&mut Vec::new()),
        });
        true
    }
}

/// What to compile: a program, and where its outputs go (`None`: output `k` at `k`).
pub(crate) struct Request<'a> {
    pub tape: Source<'a>,
    pub layout: Option<Arc<[usize]>>,
}

/// Compile `requests` into one module: one program for each, `None` for a tape beyond
/// [`MAX_NATIVE_OPS`]. An error when native code cannot be made at all (an unsupported host,
/// executable memory that cannot be mapped); the caller keeps the tapes then.
pub(crate) fn compile(requests: &[Request]) -> Result<Vec<Option<NativeProgram>>, String> {
    compile_split(requests, MAX_FUNCTION_OPS)
}

/// [`compile`] with functions of at most `max_ops` operations.
pub(crate) fn compile_split(
    requests: &[Request],
    max_ops: usize,
) -> Result<Vec<Option<NativeProgram>>, String> {
    let mut module = jit::module()?;
    let pointer = module.target_config().pointer_type();
    let call_conv = module.isa().default_call_conv();
    let frontend = module.target_config();
    let signature = codegen::entry_signature(pointer, call_conv);
    let mut context = module.make_context();
    let mut builder_context = FunctionBuilderContext::new();
    let mut planned = Vec::with_capacity(requests.len());
    for request in requests {
        let tape = &request.tape;
        if tape.ops.len() > MAX_NATIVE_OPS || tape.registers >= 1 << 28 {
            planned.push(None);
            continue;
        }
        let split = Split::new(tape, max_ops);
        let mut ids = Vec::with_capacity(split.ranges.len());
        for index in 0..split.ranges.len() {
            context.func.signature = signature.clone();
            let piece = Piece {
                tape,
                split: &split,
                index,
                slots: request.layout.as_deref(),
            };
            codegen::emit(
                &mut context.func,
                &mut builder_context,
                &piece,
                pointer,
                call_conv,
                frontend,
            );
            let id = module
                .declare_anonymous_function(&signature)
                .map_err(|e| format!("native code: {e}"))?;
            module
                .define_function(id, &mut context)
                .map_err(|e| format!("native code: {e:?}"))?;
            module.clear_context(&mut context);
            ids.push(id);
        }
        planned.push(Some((ids, split.spills())));
    }
    module
        .finalize_definitions()
        .map_err(|e| format!("native code: {e}"))?;
    let functions: Vec<Option<(Vec<Entry>, bool)>> = planned
        .into_iter()
        .map(|p| {
            p.map(|(ids, spills)| {
                let entries = ids
                    .into_iter()
                    .map(|id| {
                        let address = module.get_finalized_function(id);
                        // SAFETY: the function was defined with `entry_signature`, the
                        // four-pointer C signature `Entry` has.
                        unsafe { std::mem::transmute::<*const u8, Entry>(address) }
                    })
                    .collect();
                (entries, spills)
            })
        })
        .collect();
    let code = Arc::new(CodeMemory::new(module));
    Ok(requests
        .iter()
        .zip(functions)
        .map(|(request, f)| {
            let (functions, spills) = f?;
            let tape = &request.tape;
            let out_len = match &request.layout {
                Some(l) => l.iter().map(|&s| s + 1).max().unwrap_or(0),
                None => tape.outputs.len(),
            };
            Some(NativeProgram {
                functions,
                inputs: tape.inputs,
                params: tape.params,
                layout: request.layout.clone(),
                out_len,
                spill: if spills { tape.registers } else { 0 },
                _code: code.clone(),
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::op::Op;
    use crate::tape::{Output, Tape};
    use ep_macros_internals::symbolic::Func;

    /// A tape over inputs `x0, x1`, parameter `p` and constants `0.1, 3`, with every kind of
    /// operation, chains long enough to cross function boundaries, and outputs of every
    /// register kind (input, parameter, constant, temporary, negated).
    fn tape() -> Tape {
        let (x0, x1, p, c1, c3) = (0, 1, 2, 3, 4);
        let mut ops = vec![
            Op::Add(5, x0, x1),
            Op::Sub(6, 5, p),
            Op::Mul(7, 6, c1),
            Op::Div(8, 7, x1),
            Op::MulAdd(9, 8, x0, c3),
            Op::MulSub(10, 9, 5, p),
            Op::Dot(11, 10, 6, 7, 8),
            Op::DotSub(12, 11, x0, 9, x1),
            Op::Neg(13, 12),
            Op::Powi(14, 13, 5),
            Op::Powi(15, 8, -3),
            Op::Call(16, Func::Sin, 14),
            Op::Call(17, Func::Cos, 15),
            Op::Call(18, Func::Exp, 8),
            Op::Call(19, Func::Ln, 5),
            Op::Call(20, Func::Sqrt, 6),
        ];
        // A long chain reading early registers late (spilled across functions).
        let mut last = 20;
        for k in 0..40u32 {
            let d = 21 + k;
            ops.push(Op::MulAdd(d, last, 5 + k % 16, c1));
            last = d;
        }
        let registers = last as usize + 1;
        let outputs = [0, 2, 3, 13, 16, 17, 18, 19, 20, last, 7]
            .map(Output::of)
            .into_iter()
            .chain([Output {
                reg: 11,
                sign: -1.0,
            }])
            .collect();
        Tape::assemble(2, 1, vec![0.1, 3.0], ops, outputs, registers)
    }

    fn same_bits(a: &[f64], b: &[f64], what: &str) {
        assert_eq!(a.len(), b.len());
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                "{what}: output {k}: native {x:e}, tape {y:e}"
            );
        }
    }

    /// Native code gives the interpreter's bits, in one function or split into functions of
    /// 1, 2, 7 operations (values passing through the spill buffer), at ordinary and edge
    /// inputs; a scattered layout writes the same values where it says.
    #[test]
    fn native_code_computes_the_tapes_bits_whole_and_split() {
        let t = tape();
        let points = [
            [0.7, -1.3, 0.25],
            [2.0, 0.5, -3.0],
            [f64::NAN, 1.0, 1.0],
            [f64::INFINITY, -0.0, 2.0],
            [-0.0, f64::NEG_INFINITY, 0.0],
            [1e300, 1e-300, 1e300],
        ];
        for max_ops in [1, 2, 7, MAX_FUNCTION_OPS] {
            let programs = compile_split(
                &[Request {
                    tape: t.source(),
                    layout: None,
                }],
                max_ops,
            )
            .expect("native code on the test host");
            let program = programs[0].as_ref().expect("a small tape compiles");
            assert_eq!(
                program.functions.len(),
                t.ops.len().div_ceil(max_ops.min(t.ops.len()))
            );
            for x in points {
                let expected = t.eval_vec(&x[..2], &x[2..]);
                let mut out = vec![0.0; t.output_len()];
                assert!(program.run(&x[..2], &x[2..], &mut out));
                same_bits(&out, &expected, &format!("max_ops {max_ops} at {x:?}"));
            }
        }
        let layout: Arc<[usize]> = (0..t.output_len()).map(|k| 3 * k + 1).collect();
        let programs = compile_split(
            &[Request {
                tape: t.source(),
                layout: Some(layout.clone()),
            }],
            5,
        )
        .expect("native code on the test host");
        let program = programs[0].as_ref().expect("a small tape compiles");
        let x = points[0];
        let mut out = vec![0.0; program.out_len()];
        assert!(program.run(&x[..2], &x[2..], &mut out));
        let gathered: Vec<f64> = layout.iter().map(|&s| out[s]).collect();
        same_bits(&gathered, &t.eval_vec(&x[..2], &x[2..]), "scattered");
    }

    /// Slices shorter than the code reads or writes are refused, not read past their end.
    #[test]
    fn short_slices_are_refused() {
        let t = tape();
        let programs = compile(&[Request {
            tape: t.source(),
            layout: None,
        }])
        .expect("native code on the test host");
        let program = programs[0].as_ref().expect("a small tape compiles");
        let mut out = vec![0.0; t.output_len()];
        assert!(!program.run(&[1.0], &[1.0], &mut out));
        assert!(!program.run(&[1.0, 2.0], &[], &mut out));
        assert!(!program.run(&[1.0, 2.0], &[1.0], &mut out[1..]));
        assert!(out.iter().all(|&v| v == 0.0));
    }
}
