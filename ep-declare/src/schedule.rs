//! A tape's operations regrouped into runs of one kind, so the interpreter dispatches once per
//! run instead of once per operation.
//!
//! An interpreter that matches on every operation spends most of its time in that match: the
//! arithmetic of a Jacobian entry (`c·x`) is one cycle, the dispatch several. The operations of
//! a derived system come in wide layers of the same kind (the heavy top's Jacobian is twelve
//! products of a constant and a state component, then six sums), so the schedule sorts them
//! by depth in the dependency graph and, within a depth, by kind, and merges neighbouring
//! operations of one kind into a run. A run is a tight loop over operand triples, with no
//! branch but the loop's own.
//!
//! The order changes, the arithmetic does not: every operation still computes the same value
//! from the same operands (runs execute in sequence, and an operation is placed after
//! everything it reads), so a scheduled tape gives bit-for-bit the results of the unscheduled
//! one.

use std::ops::IndexMut;

use ep_macros_internals::symbolic::Func;

use crate::op::Op;

/// A register index: `u32`, or `u8` for a tape of at most 256 registers (indexing a
/// 256-register file with it needs no bounds check).
pub(crate) trait Register: Copy {
    /// The index.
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

/// The kind of a run, and where its operands are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Add,
    Sub,
    Mul,
    Div,
    MulAdd,
    MulSub,
    Dot,
    DotSub,
    Neg,
    Powi,
    Call,
}

impl Kind {
    fn of<R>(op: &Op<R>) -> Kind {
        match op {
            Op::Add(..) => Kind::Add,
            Op::Sub(..) => Kind::Sub,
            Op::Mul(..) => Kind::Mul,
            Op::Div(..) => Kind::Div,
            Op::MulAdd(..) => Kind::MulAdd,
            Op::MulSub(..) => Kind::MulSub,
            Op::Dot(..) => Kind::Dot,
            Op::DotSub(..) => Kind::DotSub,
            Op::Neg(..) => Kind::Neg,
            Op::Powi(..) => Kind::Powi,
            Op::Call(..) => Kind::Call,
        }
    }
}

/// One run: `kind` over the operands `start..end` of that kind's array.
#[derive(Clone, Copy, Debug)]
struct Run {
    kind: Kind,
    start: u32,
    end: u32,
}

/// The operations in runs, the operands of each kind in their own array (in run order).
#[derive(Clone, Debug, Default)]
pub(crate) struct Schedule<R> {
    runs: Vec<Run>,
    /// `Add`, `Sub`, `Mul`, `Div`: `[d, a, b]`.
    binary: Vec<[R; 3]>,
    /// `MulAdd`, `MulSub`: `[d, a, b, c]`.
    fused: Vec<[R; 4]>,
    /// `Dot`, `DotSub`: `[d, a, b, c, e]`.
    dot: Vec<[R; 5]>,
    /// `Neg`: `[d, a]`.
    unary: Vec<[R; 2]>,
    powi: Vec<(R, R, i32)>,
    call: Vec<(R, Func, R)>,
}

impl<R: Register> Schedule<R> {
    /// The schedule of `ops` (in SSA order over `registers` registers, each written once).
    pub(crate) fn new(ops: &[Op<R>], registers: usize) -> Self {
        // Depth: 0 for an operation reading only registers no operation writes.
        let mut depth_of = vec![0u32; registers];
        let mut keyed: Vec<(u32, Kind, usize)> = Vec::with_capacity(ops.len());
        for (k, op) in ops.iter().enumerate() {
            let (d, sources) = parts(op);
            let depth = sources.iter().map(|s| depth_of[s.at()]).max().unwrap_or(0);
            depth_of[d.at()] = depth + 1;
            keyed.push((depth, Kind::of(op), k));
        }
        keyed.sort_by_key(|&(depth, kind, k)| (depth, kind, k));
        // Within a depth, the kind the previous depth ended with goes first, so the two runs
        // merge.
        let mut ordered: Vec<(Kind, usize)> = Vec::with_capacity(ops.len());
        let mut i = 0;
        while i < keyed.len() {
            let depth = keyed[i].0;
            let mut j = i;
            while j < keyed.len() && keyed[j].0 == depth {
                j += 1;
            }
            let layer = &keyed[i..j];
            let last = ordered.last().map(|&(kind, _)| kind);
            let first = layer.iter().filter(|e| Some(e.1) == last);
            let rest = layer.iter().filter(|e| Some(e.1) != last);
            ordered.extend(first.chain(rest).map(|&(_, kind, k)| (kind, k)));
            i = j;
        }
        let mut s = Schedule {
            runs: Vec::new(),
            binary: Vec::new(),
            fused: Vec::new(),
            dot: Vec::new(),
            unary: Vec::new(),
            powi: Vec::new(),
            call: Vec::new(),
        };
        for (kind, k) in ordered {
            let at = s.push(ops[k]) as u32;
            match s.runs.last_mut() {
                Some(run) if run.kind == kind => run.end = at + 1,
                _ => s.runs.push(Run {
                    kind,
                    start: at,
                    end: at + 1,
                }),
            }
        }
        s
    }

    /// Append the operands of `op` to its kind's array; their index there.
    fn push(&mut self, op: Op<R>) -> usize {
        fn put<T>(v: &mut Vec<T>, x: T) -> usize {
            v.push(x);
            v.len() - 1
        }
        match op {
            Op::Add(d, a, b) | Op::Sub(d, a, b) | Op::Mul(d, a, b) | Op::Div(d, a, b) => {
                put(&mut self.binary, [d, a, b])
            }
            Op::MulAdd(d, a, b, c) | Op::MulSub(d, a, b, c) => put(&mut self.fused, [d, a, b, c]),
            Op::Dot(d, a, b, c, e) | Op::DotSub(d, a, b, c, e) => {
                put(&mut self.dot, [d, a, b, c, e])
            }
            Op::Neg(d, a) => put(&mut self.unary, [d, a]),
            Op::Powi(d, a, k) => put(&mut self.powi, (d, a, k)),
            Op::Call(d, f, a) => put(&mut self.call, (d, f, a)),
        }
    }

    /// How many runs (dispatches) one evaluation makes.
    pub(crate) fn run_count(&self) -> usize {
        self.runs.len()
    }

    /// Execute on the register file `r`.
    #[inline]
    pub(crate) fn execute<B: IndexMut<usize, Output = f64> + ?Sized>(&self, r: &mut B) {
        for run in &self.runs {
            let range = run.start as usize..run.end as usize;
            match run.kind {
                Kind::Add => {
                    for &[d, a, b] in &self.binary[range] {
                        r[d.at()] = r[a.at()] + r[b.at()];
                    }
                }
                Kind::Sub => {
                    for &[d, a, b] in &self.binary[range] {
                        r[d.at()] = r[a.at()] - r[b.at()];
                    }
                }
                Kind::Mul => {
                    for &[d, a, b] in &self.binary[range] {
                        r[d.at()] = r[a.at()] * r[b.at()];
                    }
                }
                Kind::Div => {
                    for &[d, a, b] in &self.binary[range] {
                        r[d.at()] = r[a.at()] / r[b.at()];
                    }
                }
                Kind::MulAdd => {
                    for &[d, a, b, c] in &self.fused[range] {
                        r[d.at()] = r[a.at()] + r[b.at()] * r[c.at()];
                    }
                }
                Kind::MulSub => {
                    for &[d, a, b, c] in &self.fused[range] {
                        r[d.at()] = r[a.at()] - r[b.at()] * r[c.at()];
                    }
                }
                Kind::Dot => {
                    for &[d, a, b, c, e] in &self.dot[range] {
                        r[d.at()] = r[a.at()] * r[b.at()] + r[c.at()] * r[e.at()];
                    }
                }
                Kind::DotSub => {
                    for &[d, a, b, c, e] in &self.dot[range] {
                        r[d.at()] = r[a.at()] * r[b.at()] - r[c.at()] * r[e.at()];
                    }
                }
                Kind::Neg => {
                    for &[d, a] in &self.unary[range] {
                        r[d.at()] = -r[a.at()];
                    }
                }
                Kind::Powi => {
                    for &(d, a, k) in &self.powi[range] {
                        r[d.at()] = r[a.at()].powi(k);
                    }
                }
                Kind::Call => {
                    for &(d, f, a) in &self.call[range] {
                        r[d.at()] = f.apply(r[a.at()]);
                    }
                }
            }
        }
    }
}

/// The register written and the registers read.
fn parts<R: Copy>(op: &Op<R>) -> (R, Vec<R>) {
    match *op {
        Op::Add(d, a, b) | Op::Sub(d, a, b) | Op::Mul(d, a, b) | Op::Div(d, a, b) => {
            (d, vec![a, b])
        }
        Op::MulAdd(d, a, b, c) | Op::MulSub(d, a, b, c) => (d, vec![a, b, c]),
        Op::Dot(d, a, b, c, e) | Op::DotSub(d, a, b, c, e) => (d, vec![a, b, c, e]),
        Op::Neg(d, a) | Op::Powi(d, a, _) | Op::Call(d, _, a) => (d, vec![a]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run `ops` one at a time, in order: the reference the schedule must reproduce.
    fn in_order(ops: &[Op<u32>], r: &mut [f64]) {
        for op in ops {
            r[op.dest() as usize] = op.value(r);
        }
    }

    /// A chain interleaving kinds and depths, every kind present: the schedule reorders it
    /// and must give the in-order values bit for bit, in fewer dispatches than operations.
    #[test]
    fn reproduces_in_order_execution_in_fewer_runs() {
        let ops = vec![
            Op::Mul(3, 0, 1),
            Op::Add(4, 0, 2),
            Op::Mul(5, 1, 2),
            Op::Sub(6, 3, 4),
            Op::Mul(7, 0, 0),
            Op::Div(8, 6, 5),
            Op::MulAdd(9, 8, 3, 4),
            Op::MulSub(10, 9, 7, 1),
            Op::Dot(11, 10, 2, 3, 5),
            Op::DotSub(12, 11, 0, 7, 8),
            Op::Neg(13, 12),
            Op::Powi(14, 13, 5),
            Op::Call(15, Func::Sin, 14),
            Op::Mul(16, 1, 1),
            Op::Add(17, 15, 16),
        ];
        let mut expected = vec![0.0; 18];
        expected[..3].copy_from_slice(&[0.3, -1.7, 2.9]);
        let mut got = expected.clone();
        in_order(&ops, &mut expected);
        let s = Schedule::new(&ops, 18);
        s.execute(&mut got[..]);
        for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert_eq!(g.to_bits(), e.to_bits(), "register {k}: {g} against {e}");
        }
        // The four products of the inputs are one run at depth 0, after their one sum.
        assert!(s.run_count() < ops.len(), "{} runs", s.run_count());
        assert_eq!(s.runs[0].kind, Kind::Add);
        assert_eq!(s.runs[1].kind, Kind::Mul);
        assert_eq!(s.runs[1].end - s.runs[1].start, 4);
    }
}
