//! Pass 1: shared sub-products (greedy pair extraction; see the module docs of `cse`).

use std::cmp::Reverse;
use std::collections::BTreeSet;

use super::builder::Builder;
use super::ir::Ir;
use crate::symbolic::fxhash::FxHashMap;

impl Builder<'_> {
    pub(super) fn extract_pairs(&mut self, roots: &[u32]) {
        let reach = self.reachable(roots);
        let mut lists: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
        let mut index: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
        let mut pairs = PairCounts::default();
        for &m in &reach {
            if let Ir::Mul(ops) = &self.ir[m as usize] {
                let ops = ops.clone();
                pairs.add_all(&ops, 1);
                for &o in &ops {
                    index.entry(o).or_default().push(m);
                }
                lists.insert(m, ops);
            }
        }
        while let Some((a, b)) = pairs.best() {
            let p = self.mk(Ir::Mul(vec![a, b]));
            if let std::collections::hash_map::Entry::Vacant(v) = lists.entry(p) {
                v.insert(vec![a, b]);
                pairs.add_all(&[a, b], 1);
                index.entry(a).or_default().push(p);
                index.entry(b).or_default().push(p);
            }
            let mut candidates: Vec<u32> = index.get(&a).cloned().unwrap_or_default();
            candidates.sort_unstable();
            candidates.dedup();
            for m in candidates {
                if m == p {
                    continue;
                }
                let Some(ops) = lists.get(&m) else { continue };
                let Some(rest) = remove_pair(ops, a, b) else {
                    continue;
                };
                let old = ops.clone();
                let mut new = rest;
                new.push(p);
                new.sort_unstable();
                pairs.add_all(&old, -1);
                pairs.add_all(&new, 1);
                index.entry(p).or_default().push(m);
                lists.insert(m, new);
            }
        }
        let mut changed: Vec<(u32, Vec<u32>)> = lists.into_iter().collect();
        changed.sort_unstable_by_key(|c| c.0);
        for (m, ops) in changed {
            self.ir[m as usize] = Ir::Mul(ops);
        }
    }
}

/// `ops` without one `a` and one `b`, if it contains both.
fn remove_pair(ops: &[u32], a: u32, b: u32) -> Option<Vec<u32>> {
    let mut v = ops.to_vec();
    let i = v.iter().position(|&o| o == a)?;
    v.remove(i);
    let j = v.iter().position(|&o| o == b)?;
    v.remove(j);
    Some(v)
}

/// Counts of operand pairs over all products, with a priority queue of the most frequent.
#[derive(Default)]
struct PairCounts {
    count: FxHashMap<(u32, u32), u32>,
    queue: BTreeSet<(Reverse<u32>, u32, u32)>,
}

impl PairCounts {
    fn add_all(&mut self, ops: &[u32], delta: i32) {
        for i in 0..ops.len() {
            for j in i + 1..ops.len() {
                let (a, b) = (ops[i].min(ops[j]), ops[i].max(ops[j]));
                let c = self.count.entry((a, b)).or_default();
                if *c > 0 {
                    self.queue.remove(&(Reverse(*c), a, b));
                }
                *c = c.saturating_add_signed(delta);
                if *c > 0 {
                    self.queue.insert((Reverse(*c), a, b));
                }
            }
        }
    }

    /// The most frequent pair if it occurs at least twice (ties: smallest operands).
    fn best(&self) -> Option<(u32, u32)> {
        let &(Reverse(c), a, b) = self.queue.first()?;
        (c >= 2).then_some((a, b))
    }
}
