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
//! Coefficients are exact rationals of any size ([`Rational`]: an `i128` fast path with a
//! big-integer fallback), so constant folding never overflows. Only an `i32` exponent overflow
//! (which the checks' exponent bound rules out) would leave a product unfolded and flagged, so
//! that the zero test never trusts a normal form that may not be unique. Nothing panics on user
//! input.
//!
//! Submodules: `pool` (nodes, hash-consing, queries), `canon` (canonical construction), `diff`,
//! `substitute`, `expand`, `eval` (f64 and mod p), `zero` (the zero test), [`cse`] (common
//! subexpressions → straight-line program), [`lowering`] (that program to the operations of a
//! back end), [`tokens`] (the Rust back end), [`c`] (the C back end of exported files),
//! [`print`](mod@print) (LaTeX, Unicode).

mod canon;
mod diff;
mod eval;
mod expand;
mod external;
mod fxhash;
mod node;
mod order;
mod pool;
mod substitute;
mod zero;

pub mod c;
pub mod cse;
pub mod lowering;
pub mod print;
pub mod tokens;

#[cfg(test)]
mod tests;

pub use crate::rational::Rational;
pub use node::{Expr, Func, Node, SymbolicError};
pub use pool::Pool;
pub use zero::{ZeroMethod, ZeroTest, FLOAT_TOLERANCE, FLOAT_TRIALS, MOD_PRIME, MOD_TRIALS};
