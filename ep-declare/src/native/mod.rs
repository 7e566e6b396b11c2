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
mod split;

use std::cell::RefCell;
use std::sync::Arc;

use cranelift_module::Module;
use cranelift_frontend::FunctionBuilderContext;

use crate::tape::Tape;
use codegen::Piece;
use jit::CodeMemory;
use split::Split;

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
        if inputs.len() < self.inputs || params.len() < self.params || out.len() < self.out_len
        {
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

/// What to compile: a tape, and where its outputs go (`None`: output `k` at `k`).
pub(crate) struct Request<'a> {
    pub tape: &'a Tape,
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
        let tape = request.tape;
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
            let tape = request.tape;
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
