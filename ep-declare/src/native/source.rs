//! [`Source`]: what native code is compiled from, the tape's layout of a program (a leaf, so
//! that the code generator and the splitter need not read the tape).

use crate::op::Op;

/// A straight-line program as the tape lays it out (see `tape.rs`): registers
/// `[inputs | parameters | constants | temporaries]`, SSA operations in order, and each
/// output a register read times a sign (±1).
pub(crate) struct Source<'a> {
    pub inputs: usize,
    pub params: usize,
    pub constants: &'a [f64],
    pub ops: &'a [Op],
    pub outputs: Vec<(u32, f64)>,
    pub registers: usize,
}
