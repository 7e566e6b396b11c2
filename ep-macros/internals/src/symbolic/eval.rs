//! Numerical evaluation: in `f64`, in the integers modulo a prime (for the randomized exact zero
//! test), and in `f64` with a rounding-error scale (for the floating-point zero test). Each call
//! memoizes per node, so a shared DAG costs its number of distinct nodes.

use super::fxhash::FxHashMap;
use super::pool::Pool;
use super::{Expr, Func, Node, Rational};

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
        };
        memo.insert(e, v);
        v
    }

    /// The value of `e` modulo the prime `p` (`p < 2^63`) when each symbol `s` has the value
    /// `env(s) mod p`. `None` if `e` contains a function, a division by 0 mod p occurs (also a
    /// rational constant whose denominator is divisible by p), or `p < 2`.
    pub fn eval_mod(&self, e: Expr, env: &dyn Fn(Expr) -> u64, p: u64) -> Option<u64> {
        if !(2..1 << 63).contains(&p) {
            return None;
        }
        let mut memo = FxHashMap::default();
        self.eval_mod_rec(e, env, p, &mut memo)
    }

    fn eval_mod_rec(
        &self,
        e: Expr,
        env: &dyn Fn(Expr) -> u64,
        p: u64,
        memo: &mut FxHashMap<Expr, Option<u64>>,
    ) -> Option<u64> {
        if let Some(&v) = memo.get(&e) {
            return v;
        }
        let v = (|| match self.node(e) {
            Node::Num(v) => rational_mod(*v, p),
            Node::Sym(_) => Some(env(e) % p),
            Node::Add(terms) => {
                let mut s = 0u64;
                for &(c, t) in terms {
                    let term = mul_mod(rational_mod(c, p)?, self.eval_mod_rec(t, env, p, memo)?, p);
                    s = add_mod(s, term, p);
                }
                Some(s)
            }
            Node::Mul(fs) => {
                let mut acc = 1u64;
                for &(b, k) in fs {
                    let mut v = self.eval_mod_rec(b, env, p, memo)?;
                    if k < 0 {
                        v = inv_mod(v, p)?;
                    }
                    acc = mul_mod(acc, pow_mod(v, k.unsigned_abs() as u64, p), p);
                }
                Some(acc)
            }
            Node::Func(..) => None,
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
                Node::Sym(_) => {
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

pub(super) fn add_mod(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 + b as u128) % p as u128) as u64
}

pub(super) fn mul_mod(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 * b as u128) % p as u128) as u64
}

pub(super) fn pow_mod(mut a: u64, mut n: u64, p: u64) -> u64 {
    let mut r = 1 % p;
    a %= p;
    while n > 0 {
        if n & 1 == 1 {
            r = mul_mod(r, a, p);
        }
        a = mul_mod(a, a, p);
        n >>= 1;
    }
    r
}

/// Inverse modulo the prime `p` (Fermat); `None` for 0.
pub(super) fn inv_mod(a: u64, p: u64) -> Option<u64> {
    let a = a % p;
    (a != 0).then(|| pow_mod(a, p - 2, p))
}

/// `r mod p`; `None` if p divides the denominator.
pub(super) fn rational_mod(r: Rational, p: u64) -> Option<u64> {
    let pi = p as i128;
    let n = r.numer().rem_euclid(pi) as u64;
    let d = r.denom().rem_euclid(pi) as u64;
    Some(mul_mod(n, inv_mod(d, p)?, p))
}
