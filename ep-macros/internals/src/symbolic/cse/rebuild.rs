//! Pass 3: hash-cons the optimized form again (identical nodes merge, trivial ones vanish).

use super::ir::Ir;
use crate::symbolic::fxhash::FxHashMap;
use crate::symbolic::Rational;

/// Hash-cons the optimized form again from the roots, dropping trivial nodes; children come
/// before parents in the result.
pub(super) fn rebuild(old: &[Ir], roots: &[u32]) -> (Vec<Ir>, Vec<u32>) {
    struct R<'a> {
        old: &'a [Ir],
        memo: Vec<Option<u32>>,
        new: Vec<Ir>,
        intern: FxHashMap<Ir, u32>,
    }
    impl R<'_> {
        fn put(&mut self, node: Ir) -> u32 {
            if let Some(&i) = self.intern.get(&node) {
                return i;
            }
            let i = self.new.len() as u32;
            self.new.push(node.clone());
            self.intern.insert(node, i);
            i
        }
        fn visit(&mut self, i: u32) -> u32 {
            if let Some(n) = self.memo[i as usize] {
                return n;
            }
            let n = match self.old[i as usize].clone() {
                Ir::Num(r) => self.put(Ir::Num(r)),
                Ir::Sym(e) => self.put(Ir::Sym(e)),
                Ir::Add(k, ts) => {
                    let mut k = k;
                    let mut terms: Vec<(u32, Rational)> = Vec::new();
                    for (c, t) in ts {
                        let x = self.visit(t);
                        match &self.new[x as usize] {
                            Ir::Num(v) => match c.checked_mul(*v).and_then(|p| k.checked_add(p)) {
                                Some(s) => k = s,
                                None => terms.push((x, c)),
                            },
                            _ => terms.push((x, c)),
                        }
                    }
                    terms.sort_by_key(|t| t.0);
                    let mut merged: Vec<(Rational, u32)> = Vec::new();
                    for (x, c) in terms {
                        match merged.last_mut() {
                            Some(last) if last.1 == x => match last.0.checked_add(c) {
                                Some(s) => last.0 = s,
                                None => merged.push((c, x)),
                            },
                            _ => merged.push((c, x)),
                        }
                    }
                    merged.retain(|t| !t.0.is_zero());
                    if merged.is_empty() {
                        self.put(Ir::Num(k))
                    } else if k.is_zero() && merged.len() == 1 && merged[0].0.is_one() {
                        merged[0].1
                    } else {
                        self.put(Ir::Add(k, merged))
                    }
                }
                Ir::Mul(ops) => {
                    let mut v: Vec<u32> = ops.into_iter().map(|o| self.visit(o)).collect();
                    v.sort_unstable();
                    match v.len() {
                        0 => self.put(Ir::Num(Rational::ONE)),
                        1 => v[0],
                        _ => self.put(Ir::Mul(v)),
                    }
                }
                Ir::Pow(b, k) => {
                    let x = self.visit(b);
                    self.put(Ir::Pow(x, k))
                }
                Ir::Recip(b) => {
                    let x = self.visit(b);
                    self.put(Ir::Recip(x))
                }
                Ir::Func(f, b) => {
                    let x = self.visit(b);
                    self.put(Ir::Func(f, x))
                }
                Ir::External(e, args) => {
                    let ops: Vec<u32> = args.into_iter().map(|a| self.visit(a)).collect();
                    self.put(Ir::External(e, ops))
                }
            };
            self.memo[i as usize] = Some(n);
            n
        }
    }
    let mut r = R {
        old,
        memo: vec![None; old.len()],
        new: Vec::new(),
        intern: FxHashMap::default(),
    };
    let outs: Vec<u32> = roots.iter().map(|&o| r.visit(o)).collect();
    (r.new, outs)
}
