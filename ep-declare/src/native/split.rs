//! Splitting a tape into functions of bounded size: Cranelift's compile time grows faster
//! than linearly with the size of one function (register allocation over long live ranges),
//! so a long program becomes a sequence of functions of at most [`MAX_FUNCTION_OPS`]
//! operations each, run one after the other. A value computed in one function and read in a
//! later one passes through a spill buffer (one slot per register), everything else stays in
//! machine registers.

use super::source::Source;

/// The most tape operations in one native function.
pub(crate) const MAX_FUNCTION_OPS: usize = 1500;

/// The functions of one tape: the operations each runs, the outputs each writes, and the
/// registers each must store for a later one.
pub(super) struct Split {
    /// The range of operations of each function.
    pub ranges: Vec<std::ops::Range<usize>>,
    /// For each output, the function that writes it (the one computing its register; the
    /// first for an input, parameter or constant).
    pub output_function: Vec<usize>,
    /// Whether each register is read by a later function than the one computing it.
    pub spilled: Vec<bool>,
}

impl Split {
    /// The split of `tape` into functions of at most `max_ops` operations.
    pub fn new(tape: &Source, max_ops: usize) -> Split {
        let n = tape.ops.len();
        let max_ops = max_ops.max(1);
        let ranges: Vec<_> = if n == 0 {
            std::iter::once(0..0).collect()
        } else {
            (0..n)
                .step_by(max_ops)
                .map(|a| a..(a + max_ops).min(n))
                .collect()
        };
        // The function computing each register (inputs, parameters and constants: none).
        let mut defined_in = vec![usize::MAX; tape.registers];
        for (f, range) in ranges.iter().enumerate() {
            for op in &tape.ops[range.clone()] {
                defined_in[op.dest() as usize] = f;
            }
        }
        let mut spilled = vec![false; tape.registers];
        if ranges.len() > 1 {
            for (f, range) in ranges.iter().enumerate() {
                for op in &tape.ops[range.clone()] {
                    for r in op.sources() {
                        let d = defined_in[r as usize];
                        if d != usize::MAX && d < f {
                            spilled[r as usize] = true;
                        }
                    }
                }
            }
        }
        let output_function = tape
            .outputs
            .iter()
            .map(|&(reg, _)| match defined_in[reg as usize] {
                usize::MAX => 0,
                f => f,
            })
            .collect();
        Split {
            ranges,
            output_function,
            spilled,
        }
    }

    /// Whether any value passes between functions (then the spill buffer is needed).
    pub fn spills(&self) -> bool {
        self.spilled.iter().any(|&s| s)
    }
}
