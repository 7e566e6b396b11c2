//! Numerical evaluation: in `f64`, in the integers modulo a prime (for the randomized exact zero
//! test), and in `f64` with a rounding-error scale (for the floating-point zero test). Each call
//! memoizes per node, so a shared DAG costs its number of distinct nodes.

use super::fxhash::FxHashMap;
use super::node::{Expr, Func, Node};
use super::pool::Pool;
use crate::modp;

impl Pool {
    /// The value of `e` when each symbol `s` has the value `env(s)`.
    pub fn eval_f64(&self, e: Expr, env: &dyn Fn(Expr) -> f64) -> f64 {
        let mut memo = FxHashMap::default();
        self.eval_f64_rec(e, env, &mut memo)
    }

    fn eval_f64_rec(
        &self,
        e: Expr,
        env: &dyn Fn(Expr) -> f64,
        memo: &mut FxHashMap<Expr, f64>,
    ) -> f64 {
        if let Some(&v) = memo.get(&e) {
            return v;
        }
        let v = match self.node(e) {
            Node::Num(v) => return v.to_f64(),
            Node::Sym(_) => return env(e),
            Node::Add(terms) => {
                let mut s = 0.0;
                for &(c, t) in terms {
                    s += c.to_f64() * self.eval_f64_rec(t, env, memo);
                }
                s
            }
            Node::Mul(fs) => {
                let mut p = 1.0;
                for &(b, k) in fs {
                    p *= self.eval_f64_rec(b, env, memo).powi(k);
                }
                p
            }
            Node::Func(f, a) => f.apply(self.eval_f64_rec(*a, env, memo)),
            // No value at compile time: the caller's stand-in, as for a symbol.
            Node::External { .. } => env(e),
        };
        memo.insert(e, v);
        v
    }

    /// The value of `e` modulo [`modp::PRIME`] when each symbol `s` has the value
    /// `env(s) mod p`. `None` if `e` contains a function or a division by 0 mod p occurs (also a
    /// rational constant whose denominator is divisible by p).
    pub fn eval_mod(&self, e: Expr, env: &dyn Fn(Expr) -> u64) -> Option<u64> {
        let mut memo = FxHashMap::default();
        self.eval_mod_rec(e, env, &mut memo)
    }

    fn eval_mod_rec(
        &self,
        e: Expr,
        env: &dyn Fn(Expr) -> u64,
        memo: &mut FxHashMap<Expr, Option<u64>>,
    ) -> Option<u64> {
        if let Some(&v) = memo.get(&e) {
            return v;
        }
        let v = (|| match self.node(e) {
            Node::Num(v) => modp::from_rational(*v),
            Node::Sym(_) => Some(env(e) % modp::PRIME),
            Node::Add(terms) => {
                let mut s = 0u64;
                for &(c, t) in terms {
                    let term = modp::mul(modp::from_rational(c)?, self.eval_mod_rec(t, env, memo)?);
                    s = modp::add(s, term);
                }
                Some(s)
            }
            Node::Mul(fs) => {
                let mut acc = 1u64;
                for &(b, k) in fs {
                    let mut v = self.eval_mod_rec(b, env, memo)?;
                    if k < 0 {
                        v = modp::inv(v)?;
                    }
                    acc = modp::mul(acc, modp::pow(v, k.unsigned_abs() as u64));
                }
                Some(acc)
            }
            Node::Func(..) => None,
            Node::External { .. } => Some(env(e) % modp::PRIME),
        })();
        memo.insert(e, v);
        v
    }

    /// The value of `e` together with a scale `S ≥ 0` of its rounding error: the computed value
    /// is within about `ε·S·(depth)` of the exact one (ε the f64 epsilon). `S` is obtained by
    /// propagating absolute errors: |c| for numbers and symbols, Σ|cᵢ|·Sᵢ for sums,
    /// |v|·(1 + Σ|kᵢ|·Sᵢ/|vᵢ|) for products, |f(v)| + |f'(v)|·S for functions. `None` if anything
    /// is not finite (a singular point: the caller picks another).
    pub(super) fn eval_scaled(&self, e: Expr, env: &dyn Fn(Expr) -> f64) -> Option<(f64, f64)> {
        let mut memo = FxHashMap::default();
        let r = self.eval_scaled_rec(e, env, &mut memo)?;
        (r.0.is_finite() && r.1.is_finite()).then_some(r)
    }

    fn eval_scaled_rec(
        &self,
        e: Expr,
        env: &dyn Fn(Expr) -> f64,
        memo: &mut FxHashMap<Expr, Option<(f64, f64)>>,
    ) -> Option<(f64, f64)> {
        if let Some(&v) = memo.get(&e) {
            return v;
        }
        let r = (|| {
            let (v, s) = match self.node(e) {
                Node::Num(c) => {
                    let v = c.to_f64();
                    (v, v.abs())
                }
                Node::Sym(_) | Node::External { .. } => {
                    let v = env(e);
                    (v, v.abs())
                }
                Node::Add(terms) => {
                    let mut v = 0.0;
                    let mut s = 0.0;
                    for &(c, t) in terms {
                        let (vt, st) = self.eval_scaled_rec(t, env, memo)?;
                        let c = c.to_f64();
                        v += c * vt;
                        s += c.abs() * st;
                    }
                    (v, s)
                }
                Node::Mul(fs) => {
                    let mut vals = Vec::with_capacity(fs.len());
                    for &(b, k) in fs {
                        let (vb, sb) = self.eval_scaled_rec(b, env, memo)?;
                        if vb == 0.0 && k < 0 {
                            return None;
                        }
                        vals.push((vb, sb, k));
                    }
                    let v: f64 = vals.iter().map(|&(vb, _, k)| vb.powi(k)).product();
                    // Σᵢ |kᵢ|·Sᵢ·|vᵢ|^(kᵢ−1)·Π_{j≠i}|vⱼ|^kⱼ, written so that a zero factor is exact.
                    let mut s = v.abs();
                    for i in 0..vals.len() {
                        let (vi, si, ki) = vals[i];
                        let mut d =
                            (ki.unsigned_abs() as f64) * si * vi.abs().powi(ki.saturating_sub(1));
                        for (j, &(vj, _, kj)) in vals.iter().enumerate() {
                            if j != i {
                                d *= vj.abs().powi(kj);
                            }
                        }
                        s += d;
                    }
                    (v, s)
                }
                Node::Func(f, a) => {
                    let (va, sa) = self.eval_scaled_rec(*a, env, memo)?;
                    let v = f.apply(va);
                    let dv = match f {
                        Func::Sin => va.cos(),
                        Func::Cos => -va.sin(),
                        Func::Exp => v,
                        Func::Ln => 1.0 / va,
                        Func::Sqrt => 0.5 / v,
                    };
                    (v, v.abs() + dv.abs() * sa)
                }
            };
            (v.is_finite() && s.is_finite()).then_some((v, s))
        })();
        memo.insert(e, r);
        r
    }
}
