//! The exact zero test behind the compile-time conservation proofs.
//!
//! Three methods, tried in this order on the expanded form `x` of the expression:
//!
//! 1. **Exact normal form.** If `x` is the number 0 the expression is identically zero. If `x`
//!    is a Laurent polynomial (no functions, no negative powers of sums, no overflowed
//!    arithmetic, not cut short by the expansion limits) its expanded form is its unique normal
//!    form, so `x ≠ 0` proves it nonzero.
//!    (Function applications are treated as opaque atoms here, which is sound for "zero".)
//! 2. **Randomized evaluation modulo the prime p = 2⁶¹ − 1** for rational functions (division by
//!    sums). Evaluating at a point whose coordinates are independent and uniform in Z/p never
//!    errs on an identity (a rational identity over Q stays one mod p wherever the denominators
//!    are invertible) and errs on a non-identity N/D only if the point is a root of the
//!    numerator N: by Schwartz–Zippel with probability ≤ d/p per trial for total degree
//!    d = deg N (see [`Pool::numerator_degree_bound`]); points where a denominator vanishes
//!    are redrawn, which changes the bound by a factor ≤ 1/(1 − deg D/p). With
//!    [`MOD_TRIALS`] independent trials the error probability is ≤ (d/p)^4; for d ≤ 10⁶ that is
//!    below 10⁻⁴⁹. A nonzero value at any trial is a proof of non-identity.
//! 3. **Randomized floating-point evaluation** when `sin`, `cos`, `exp`, `ln` or `sqrt` occur.
//!    At each of [`FLOAT_TRIALS`] points the value v and a rounding-error scale S (the magnitude
//!    the rounding errors are proportional to, see `eval_scaled`) are computed; the point
//!    passes if |v| ≤ [`FLOAT_TOLERANCE`]·S, i.e. v is zero up to ~10⁶ ulps of cancellation.
//!    All points must pass for "zero". Symbols are sampled with random sign and magnitude in
//!    [0.5, 2]; points where something is not finite (ln or √ of a negative number, a pole) are
//!    redrawn, after 8 such draws only positive values are used. If no finite point is found the
//!    answer is `NonZero` (nothing could be proved). This test can in principle accept an
//!    expression that is nonzero but below 10⁻¹⁰ of its own scale at all sampled points.
//!
//! **External functions** (`external(..)`): each distinct call node (function, derivative
//! orders, arguments) is given an independent random value, as if it were a symbol of its own.
//! That is sound for "zero": an expression that vanishes for independent values of its calls
//! vanishes for every choice of the functions. It is not complete (an identity that needs a
//! relation between calls, such as the symmetry of mixed partials written in two orders, which
//! the node's multi-index already identifies, or `f(x) - f(y)` with `x = y` only after
//! simplification, is not found), and a `NonZero` verdict then means "not provably zero for
//! every function". Calls count as functions for method 1, so method 3 decides.
//!
//! All random points are derived deterministically from the symbols' *names* and the trial
//! number (SplitMix64), so the verdict (and the macro's output) is reproducible and does not
//! depend on the order in which the pool's nodes were created.

use super::node::{Expr, Node};
use super::pool::{Pool, F_EXPANDED, F_FUNC, F_INEXACT, F_NEG_SUM};

/// The prime of the modular test: the Mersenne prime 2⁶¹ − 1.
pub const MOD_PRIME: u64 = crate::modp::PRIME;
/// Independent trials of the modular test.
pub const MOD_TRIALS: u32 = 4;
/// Points of the floating-point test.
pub const FLOAT_TRIALS: u32 = 8;
/// Relative tolerance of the floating-point test (relative to the rounding-error scale).
pub const FLOAT_TOLERANCE: f64 = 1e-10;
/// Draws per trial before giving up on finding a regular point.
const ATTEMPTS: u32 = 16;

/// The verdict of [`Pool::zero_test`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZeroTest {
    /// Identically zero; `how` says by which method.
    Zero { how: ZeroMethod },
    /// Not identically zero (or, for the floating-point method, not provably so); `simplified`
    /// is the expanded form, to print in the error message.
    NonZero { simplified: Expr },
}

impl ZeroTest {
    /// Whether the verdict is "identically zero".
    pub fn is_zero(&self) -> bool {
        matches!(self, ZeroTest::Zero { .. })
    }
}

/// How an expression was shown to be zero (see the module docs for the error bounds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZeroMethod {
    /// The expanded normal form is 0: a proof.
    ExactNormalForm,
    /// Zero at `trials` random points modulo `prime`: error probability ≤ (d/prime)^trials for
    /// a numerator of total degree d.
    ModularRandomized { trials: u32, prime: u64 },
    /// Zero up to rounding at `trials` random floating-point points.
    FloatRandomized { trials: u32 },
}

impl std::fmt::Display for ZeroMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ZeroMethod::ExactNormalForm => write!(f, "exact normal form"),
            ZeroMethod::ModularRandomized { trials, prime } => write!(
                f,
                "randomized evaluation modulo the prime {prime} at {trials} points \
                 (error probability at most (d/{prime})^{trials} for numerator degree d)"
            ),
            ZeroMethod::FloatRandomized { trials } => write!(
                f,
                "randomized floating-point evaluation at {trials} points \
                 (relative tolerance {FLOAT_TOLERANCE:e})"
            ),
        }
    }
}

impl Pool {
    /// Decide whether `e` is identically zero (see the module docs of `zero` for the methods and
    /// their error bounds).
    pub fn zero_test(&mut self, e: Expr) -> ZeroTest {
        let x = self.expand(e);
        if self.is_zero_node(x) {
            return ZeroTest::Zero {
                how: ZeroMethod::ExactNormalForm,
            };
        }
        let flags = self.flags(x);
        if flags & F_FUNC == 0 {
            if flags & (F_NEG_SUM | F_INEXACT) == 0 && flags & F_EXPANDED != 0 {
                return ZeroTest::NonZero { simplified: x };
            }
            match self.modular_test(x) {
                Some(true) => {
                    return ZeroTest::Zero {
                        how: ZeroMethod::ModularRandomized {
                            trials: MOD_TRIALS,
                            prime: MOD_PRIME,
                        },
                    }
                }
                Some(false) => return ZeroTest::NonZero { simplified: x },
                // A constant's denominator is divisible by p, or denominators vanish everywhere
                // we looked: let the floating-point test decide.
                None => {}
            }
        }
        if self.float_test(x) {
            ZeroTest::Zero {
                how: ZeroMethod::FloatRandomized {
                    trials: FLOAT_TRIALS,
                },
            }
        } else {
            ZeroTest::NonZero { simplified: x }
        }
    }

    /// `Some(true)` if zero at all trials, `Some(false)` if nonzero at one (a proof), `None` if
    /// no regular point was found.
    fn modular_test(&self, x: Expr) -> Option<bool> {
        for trial in 0..MOD_TRIALS {
            let mut passed = false;
            for attempt in 0..ATTEMPTS {
                let env = |s: Expr| draw(&self.atom_key(s), 0x6d6f64, trial, attempt) % MOD_PRIME;
                match self.eval_mod(x, &env) {
                    None => continue,
                    Some(0) => {
                        passed = true;
                        break;
                    }
                    Some(_) => return Some(false),
                }
            }
            if !passed {
                return None;
            }
        }
        Some(true)
    }

    fn float_test(&self, x: Expr) -> bool {
        for trial in 0..FLOAT_TRIALS {
            let mut passed = false;
            for attempt in 0..ATTEMPTS {
                let signed = attempt < ATTEMPTS / 2;
                let env = |s: Expr| {
                    let r = draw(&self.atom_key(s), 0x666c74, trial, attempt);
                    let u = (r >> 11) as f64 / (1u64 << 53) as f64;
                    let mag = 0.5 + 1.5 * u;
                    if signed && r & 1 == 1 {
                        -mag
                    } else {
                        mag
                    }
                };
                match self.eval_scaled(x, &env) {
                    None => continue,
                    Some((v, scale)) => {
                        if v.abs() <= FLOAT_TOLERANCE * scale {
                            passed = true;
                            break;
                        }
                        return false;
                    }
                }
            }
            if !passed {
                return false;
            }
        }
        true
    }

    /// An upper bound on the total degree of the numerator of `e` written as one fraction N/D of
    /// polynomials in its symbols (the d of the modular test's error bound); `None` if `e`
    /// contains a function. Saturates at `u64::MAX`.
    pub fn numerator_degree_bound(&self, e: Expr) -> Option<u64> {
        let mut memo = super::fxhash::FxHashMap::default();
        self.frac_degrees(e, &mut memo).map(|(n, _)| n)
    }

    /// (deg N, deg D) bounds for e = N/D.
    fn frac_degrees(
        &self,
        e: Expr,
        memo: &mut super::fxhash::FxHashMap<Expr, Option<(u64, u64)>>,
    ) -> Option<(u64, u64)> {
        if let Some(&r) = memo.get(&e) {
            return r;
        }
        let r = (|| match self.node(e) {
            Node::Num(_) => Some((0, 0)),
            Node::Sym(_) => Some((1, 0)),
            Node::Add(terms) => {
                // Σ Nᵢ/Dᵢ = (Σ Nᵢ Π_{j≠i} Dⱼ) / Π Dⱼ.
                let parts: Option<Vec<(u64, u64)>> = terms
                    .iter()
                    .map(|&(_, t)| self.frac_degrees(t, memo))
                    .collect();
                let parts = parts?;
                let den: u64 = parts.iter().fold(0u64, |a, p| a.saturating_add(p.1));
                let num = parts
                    .iter()
                    .map(|p| p.0.saturating_add(den - p.1))
                    .max()
                    .unwrap_or(0);
                Some((num, den))
            }
            Node::Mul(fs) => {
                let (mut n, mut d) = (0u64, 0u64);
                for &(b, k) in fs {
                    let (nb, db) = self.frac_degrees(b, memo)?;
                    let a = k.unsigned_abs() as u64;
                    let (nb, db) = if k > 0 { (nb, db) } else { (db, nb) };
                    n = n.saturating_add(nb.saturating_mul(a));
                    d = d.saturating_add(db.saturating_mul(a));
                }
                Some((n, d))
            }
            // An independent atom, like a symbol (the callers' environments treat it so).
            Node::External { .. } => Some((1, 0)),
            Node::Func(..) => None,
        })();
        memo.insert(e, r);
        r
    }
}

/// FNV-1a of a name.
fn name_hash(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The pseudo-random value of symbol `name` at (`trial`, `attempt`) of the test `salt`.
fn draw(name: &str, salt: u64, trial: u32, attempt: u32) -> u64 {
    splitmix(splitmix(name_hash(name) ^ salt) ^ ((trial as u64) << 32 | attempt as u64))
}
