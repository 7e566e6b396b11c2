//! Hash-consed expression DAG over exact rationals.
//!
//! Everything the derivation does with formulas goes through a [`Pool`]: it owns the nodes,
//! hands out cheap [`Expr`] handles and builds every expression in a canonical form, so that
//! structurally equal expressions are the *same* handle. The canonical form is:
//!
//! - a sum is `Σ cᵢ·tᵢ` with nonzero rational `cᵢ`, terms sorted by handle, like terms collected,
//!   no term a sum (sums are flattened) and no term a number except the constant, which is the
//!   coefficient of the term `1` (always first: `1` is the second node of every pool); a numeric
//!   factor of a term is moved into its coefficient (so `2·x·y` and `3·y·x` are like terms `x·y`);
//! - a product is `Π bᵢ^kᵢ` with nonzero integer `kᵢ`, bases sorted and collected (`x·x = x²`,
//!   `xᵃ·xᵇ = xᵃ⁺ᵇ`), no base a number or a product, a sum base in lowest terms (its rational
//!   content moved out), and `√a·√a = a`;
//! - a sum of one term with coefficient 1 is that term, a product of one factor `b¹` is `b`, a
//!   number times a sum is distributed (`2·(x + y) = 2x + 2y`).
//!
//! Rational arithmetic is checked; when a coefficient would overflow `i128` the operation is left
//! unfolded (the result stays correct, only less simplified) and the node is flagged, so the zero
//! test never trusts a normal form that may not be unique. Nothing panics on user input.
//!
//! Submodules: `pool` (nodes, hash-consing, queries), `canon` (canonical construction), `diff`,
//! `substitute`, `expand`, `eval` (f64 and mod p), `zero` (the zero test), [`cse`] (common
//! subexpressions → straight-line program), [`tokens`] (Rust code), [`print`](mod@print) (LaTeX, Unicode).

mod canon;
mod diff;
mod eval;
mod expand;
mod fxhash;
mod order;
mod pool;
mod substitute;
mod zero;

pub mod cse;
pub mod print;
pub mod tokens;

#[cfg(test)]
mod tests;

use std::fmt;

pub use crate::rational::Rational;
pub use pool::Pool;
pub use zero::{ZeroMethod, ZeroTest, FLOAT_TOLERANCE, FLOAT_TRIALS, MOD_PRIME, MOD_TRIALS};

/// Handle to a hash-consed node in a [`Pool`]. Cheap to copy; within one pool, equal handles
/// ⇔ structurally equal canonical expressions. `Ord` (creation order) is the canonical order of
/// terms inside sums and factors inside products; printing uses its own name-based order.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Expr(u32);

impl Expr {
    /// The node's index in its pool (stable for the pool's lifetime).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The elementary functions the attribute language knows.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    Sin,
    Cos,
    Exp,
    Ln,
    Sqrt,
}

impl Func {
    /// The Rust method name (`sin`, `cos`, `exp`, `ln`, `sqrt`).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
        }
    }

    /// The f64 value.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sqrt => x.sqrt(),
        }
    }
}

/// What a node is (read-only view for emitters and printers).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Rational),
    /// A symbol, by name.
    Sym(String),
    /// `Σ coeff·term`: flattened, terms sorted by handle, like terms collected, coefficients
    /// nonzero; at least two terms, or one term (not `1`) with a coefficient ≠ 1. The constant
    /// is the coefficient of the term `1` (the node `Num(1)`), which then comes first; use
    /// [`Pool::split_constant`] to get it apart.
    Add(Vec<(Rational, Expr)>),
    /// `Π base^exponent` with nonzero integer exponents, flattened, sorted by base, collected;
    /// at least two factors or one factor with exponent ≠ 1.
    Mul(Vec<(Expr, i32)>),
    /// An elementary function of an argument.
    Func(Func, Expr),
}

/// An error of the symbolic engine (division by an exact zero, exponent overflow, ...).
#[derive(Debug, Clone, PartialEq)]
pub struct SymbolicError(pub String);

impl fmt::Display for SymbolicError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SymbolicError {}
