//! Pass 2: factoring sums, `a·b + a·c → a·(b + c)` (see the module docs of `cse`).

use std::cmp::Reverse;

use super::builder::Builder;
use super::ir::Ir;
use crate::symbolic::fxhash::FxHashMap;
use crate::symbolic::Rational;

impl Builder<'_> {
    pub(super) fn factor_sums(&mut self, roots: &[u32]) {
        let reach = self.reachable(roots);
        let mut uses = vec![0u32; self.ir.len()];
        for &i in &reach {
            for c in self.ir[i as usize].children() {
                uses[c as usize] += 1;
            }
        }
        for &r in roots {
            uses[r as usize] += 1;
        }
        for &s in &reach {
            if let Ir::Add(k, ts) = &self.ir[s as usize] {
                let (k, ts) = (*k, ts.clone());
                let new = self.factor_terms(ts, &uses);
                self.ir[s as usize] = Ir::Add(k, new);
            }
        }
    }

    fn factor_terms(
        &mut self,
        mut terms: Vec<(Rational, u32)>,
        uses: &[u32],
    ) -> Vec<(Rational, u32)> {
        loop {
            // Operands of the terms that are products computed only for this sum.
            let factorable = |b: &Builder, t: u32| -> Option<Vec<u32>> {
                let once = uses.get(t as usize).is_none_or(|&u| u <= 1);
                match &b.ir[t as usize] {
                    Ir::Mul(ops) if once => Some(ops.clone()),
                    _ => None,
                }
            };
            let lists: Vec<Option<Vec<u32>>> =
                terms.iter().map(|&(_, t)| factorable(self, t)).collect();
            let mut count: FxHashMap<u32, u32> = FxHashMap::default();
            for l in lists.iter().flatten() {
                let mut seen: Vec<u32> = l.clone();
                seen.dedup();
                for o in seen {
                    *count.entry(o).or_default() += 1;
                }
            }
            let best = count
                .iter()
                .filter(|&(_, &c)| c >= 2)
                .max_by_key(|&(&o, &c)| (c, Reverse(o)))
                .map(|(&o, _)| o);
            let Some(f) = best else { return terms };
            let mut group: Vec<(Rational, u32)> = Vec::new();
            let mut rest: Vec<(Rational, u32)> = Vec::new();
            for (i, &(c, t)) in terms.iter().enumerate() {
                match &lists[i] {
                    Some(l) if l.contains(&f) => {
                        let mut rem = l.clone();
                        if let Some(pos) = rem.iter().position(|&o| o == f) {
                            rem.remove(pos);
                        }
                        let r = self.mk(Ir::Mul(rem));
                        group.push((c, r));
                    }
                    _ => rest.push((c, t)),
                }
            }
            let c0 = group[0].0;
            let same_mag = group.iter().all(|g| g.0.abs() == c0.abs());
            let outer = if same_mag { c0 } else { Rational::ONE };
            let inner: Vec<(Rational, u32)> = group
                .into_iter()
                .map(|(c, r)| {
                    (
                        if same_mag {
                            c.checked_div(c0).unwrap_or(c)
                        } else {
                            c
                        },
                        r,
                    )
                })
                .collect();
            let inner = self.factor_terms(inner, uses);
            let s = self.mk(Ir::Add(Rational::ZERO, inner));
            let prod = self.mk(Ir::Mul(vec![f, s]));
            rest.push((outer, prod));
            terms = rest;
        }
    }
}
