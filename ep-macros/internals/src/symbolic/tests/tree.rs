//! Random expression trees for property tests, with evaluation that does not go through the
//! engine: plain `f64` recursion and exact rational arithmetic. The grammar keeps every value in
//! a safe domain when the symbols lie in [0.5, 2]: divisions are by 1 + b², logarithms of
//! 1 + a², square roots of 2 + a² or of a symbol, exponentials of sin a or of a symbol.

use proptest::prelude::*;

use crate::symbolic::{Expr, Func, Pool, Rational};

pub const NAMES: [&str; 3] = ["x", "y", "z"];

#[derive(Debug, Clone)]
pub enum T {
    Sym(usize),
    /// n / d
    Const(i32, i32),
    Add(Box<T>, Box<T>),
    Sub(Box<T>, Box<T>),
    Mul(Box<T>, Box<T>),
    /// a / (1 + b²)
    Div(Box<T>, Box<T>),
    /// a^n, n ∈ 0..=4
    Pow(Box<T>, i32),
    /// symbol^n, n ∈ −3..=3
    SymPow(usize, i32),
    Neg(Box<T>),
    Sin(Box<T>),
    Cos(Box<T>),
    /// exp(sin a)
    ExpSin(Box<T>),
    /// exp(symbol)
    ExpSym(usize),
    /// ln(1 + a²)
    Ln1p(Box<T>),
    /// √(2 + a²)
    Sqrt2p(Box<T>),
    /// √symbol
    SqrtSym(usize),
}

fn leaf(with_funcs: bool) -> BoxedStrategy<T> {
    let base = prop_oneof![
        3 => (0..3usize).prop_map(T::Sym),
        2 => (-5..=5i32, 1..=4i32).prop_map(|(n, d)| T::Const(n, d)),
        2 => (0..3usize, -3..=3i32).prop_map(|(s, n)| T::SymPow(s, n)),
    ];
    if with_funcs {
        prop_oneof![
            6 => base,
            1 => (0..3usize).prop_map(T::ExpSym),
            1 => (0..3usize).prop_map(T::SqrtSym),
        ]
        .boxed()
    } else {
        base.boxed()
    }
}

/// Trees over the whole grammar.
pub fn tree() -> impl Strategy<Value = T> {
    leaf(true).prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Add(a.into(), b.into())),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Sub(a.into(), b.into())),
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Mul(a.into(), b.into())),
            1 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Div(a.into(), b.into())),
            1 => (inner.clone(), 0..=4i32).prop_map(|(a, n)| T::Pow(a.into(), n)),
            1 => inner.clone().prop_map(|a| T::Neg(a.into())),
            1 => inner.clone().prop_map(|a| T::Sin(a.into())),
            1 => inner.clone().prop_map(|a| T::Cos(a.into())),
            1 => inner.clone().prop_map(|a| T::ExpSin(a.into())),
            1 => inner.clone().prop_map(|a| T::Ln1p(a.into())),
            1 => inner.prop_map(|a| T::Sqrt2p(a.into())),
        ]
    })
}

/// Trees of rational functions only (no sin/cos/exp/ln/sqrt).
pub fn rational_tree() -> impl Strategy<Value = T> {
    leaf(false).prop_recursive(4, 20, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Add(a.into(), b.into())),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Sub(a.into(), b.into())),
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Mul(a.into(), b.into())),
            1 => (inner.clone(), inner.clone()).prop_map(|(a, b)| T::Div(a.into(), b.into())),
            1 => (inner.clone(), 0..=3i32).prop_map(|(a, n)| T::Pow(a.into(), n)),
            1 => inner.prop_map(|a| T::Neg(a.into())),
        ]
    })
}

impl T {
    /// Plain f64 value at `v` = (x, y, z).
    pub fn eval(&self, v: &[f64; 3]) -> f64 {
        match self {
            T::Sym(i) => v[*i],
            T::Const(n, d) => *n as f64 / *d as f64,
            T::Add(a, b) => a.eval(v) + b.eval(v),
            T::Sub(a, b) => a.eval(v) - b.eval(v),
            T::Mul(a, b) => a.eval(v) * b.eval(v),
            T::Div(a, b) => {
                let b = b.eval(v);
                a.eval(v) / (1.0 + b * b)
            }
            T::Pow(a, n) => a.eval(v).powi(*n),
            T::SymPow(i, n) => v[*i].powi(*n),
            T::Neg(a) => -a.eval(v),
            T::Sin(a) => a.eval(v).sin(),
            T::Cos(a) => a.eval(v).cos(),
            T::ExpSin(a) => a.eval(v).sin().exp(),
            T::ExpSym(i) => v[*i].exp(),
            T::Ln1p(a) => {
                let a = a.eval(v);
                (1.0 + a * a).ln()
            }
            T::Sqrt2p(a) => {
                let a = a.eval(v);
                (2.0 + a * a).sqrt()
            }
            T::SqrtSym(i) => v[*i].sqrt(),
        }
    }

    /// Exact value at rational `v` (`None` on overflow or for functions).
    pub fn eval_exact(&self, v: &[Rational; 3]) -> Option<Rational> {
        let one = Rational::ONE;
        Some(match self {
            T::Sym(i) => v[*i],
            T::Const(n, d) => Rational::new(*n as i128, *d as i128)?,
            T::Add(a, b) => a.eval_exact(v)?.checked_add(b.eval_exact(v)?)?,
            T::Sub(a, b) => a.eval_exact(v)?.checked_sub(b.eval_exact(v)?)?,
            T::Mul(a, b) => a.eval_exact(v)?.checked_mul(b.eval_exact(v)?)?,
            T::Div(a, b) => {
                let b = b.eval_exact(v)?;
                a.eval_exact(v)?
                    .checked_div(one.checked_add(b.checked_mul(b)?)?)?
            }
            T::Pow(a, n) => a.eval_exact(v)?.checked_powi(*n)?,
            T::SymPow(i, n) => v[*i].checked_powi(*n)?,
            T::Neg(a) => a.eval_exact(v)?.checked_neg()?,
            _ => return None,
        })
    }

    /// The same formula built in `pool` with the public constructors.
    pub fn build(&self, pool: &mut Pool) -> Expr {
        match self {
            T::Sym(i) => pool.symbol(NAMES[*i]),
            T::Const(n, d) => pool.num(Rational::new(*n as i128, *d as i128).expect("d ≠ 0")),
            T::Add(a, b) => {
                let (a, b) = (a.build(pool), b.build(pool));
                pool.add(a, b)
            }
            T::Sub(a, b) => {
                let (a, b) = (a.build(pool), b.build(pool));
                pool.sub(a, b)
            }
            T::Mul(a, b) => {
                let (a, b) = (a.build(pool), b.build(pool));
                pool.mul(a, b)
            }
            T::Div(a, b) => {
                let (a, b) = (a.build(pool), b.build(pool));
                let one = pool.one();
                let b2 = pool.mul(b, b);
                let den = pool.add(one, b2);
                pool.div(a, den).expect("1 + b² is not the number 0")
            }
            T::Pow(a, n) => {
                let a = a.build(pool);
                pool.powi(a, *n).expect("nonnegative power")
            }
            T::SymPow(i, n) => {
                let s = pool.symbol(NAMES[*i]);
                pool.powi(s, *n).expect("a symbol is not the number 0")
            }
            T::Neg(a) => {
                let a = a.build(pool);
                pool.neg(a)
            }
            T::Sin(a) => {
                let a = a.build(pool);
                pool.func(Func::Sin, a)
            }
            T::Cos(a) => {
                let a = a.build(pool);
                pool.func(Func::Cos, a)
            }
            T::ExpSin(a) => {
                let a = a.build(pool);
                let s = pool.func(Func::Sin, a);
                pool.func(Func::Exp, s)
            }
            T::ExpSym(i) => {
                let s = pool.symbol(NAMES[*i]);
                pool.func(Func::Exp, s)
            }
            T::Ln1p(a) => {
                let a = a.build(pool);
                let one = pool.one();
                let a2 = pool.mul(a, a);
                let s = pool.add(one, a2);
                pool.func(Func::Ln, s)
            }
            T::Sqrt2p(a) => {
                let a = a.build(pool);
                let two = pool.int(2);
                let a2 = pool.mul(a, a);
                let s = pool.add(two, a2);
                pool.func(Func::Sqrt, s)
            }
            T::SqrtSym(i) => {
                let s = pool.symbol(NAMES[*i]);
                pool.func(Func::Sqrt, s)
            }
        }
    }
}

/// An environment giving symbol `NAMES[i]` the value `v[i]` (others: NaN, so a stray symbol
/// shows up).
pub fn env<'a>(pool: &'a Pool, v: &'a [f64; 3]) -> impl Fn(Expr) -> f64 + 'a {
    move |s| match pool.symbol_name(s) {
        Some(n) => NAMES
            .iter()
            .position(|m| *m == n)
            .map_or(f64::NAN, |i| v[i]),
        None => f64::NAN,
    }
}

/// A point with coordinates in [0.5, 2].
pub fn point() -> impl Strategy<Value = [f64; 3]> {
    [0.5..2.0f64, 0.5..2.0f64, 0.5..2.0f64]
}

/// The rounding-error scale of evaluating `e` at `v` (see `Pool::eval_scaled`): values that
/// should agree may differ by about ε times this (e.g. sin of a huge argument).
pub fn rounding_scale(pool: &Pool, e: Expr, v: &[f64; 3]) -> f64 {
    pool.eval_scaled(e, &env(pool, v))
        .map_or(f64::INFINITY, |(_, s)| s)
}
