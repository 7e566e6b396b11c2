//! The node types of the expression DAG: [`Expr`] handles, the [`Node`] they point at, the
//! elementary functions [`Func`] (the one table of the functions the attribute language knows)
//! and [`SymbolicError`]. A leaf module: everything else in `symbolic` builds on it.

use std::fmt;

use crate::rational::Rational;

/// Handle to a hash-consed node in a [`Pool`](super::Pool). Cheap to copy; within one pool, equal handles
/// ⇔ structurally equal canonical expressions. `Ord` (creation order) is the canonical order of
/// terms inside sums and factors inside products; printing uses its own name-based order.
#[derive(Copy, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Expr(pub(super) u32);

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

    /// The function called `name` (the method name in the attribute language), if allowed.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Every function, in the order the error messages list them.
    pub const ALL: [Func; 5] = [Func::Sqrt, Func::Sin, Func::Cos, Func::Exp, Func::Ln];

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
    /// [`Pool::split_constant`](super::Pool::split_constant) to get it apart.
    Add(Vec<(Rational, Expr)>),
    /// `Π base^exponent` with nonzero integer exponents, flattened, sorted by base, collected;
    /// at least two factors or one factor with exponent ≠ 1.
    Mul(Vec<(Expr, i32)>),
    /// An elementary function of an argument.
    Func(Func, Expr),
    /// A partial derivative of a run-time function declared in `external(..)` (see
    /// `symbolic::external`): `function` is its index in declaration order, `orders[j]` how
    /// many times it is differentiated in argument j (all zero: the value itself), `args` the
    /// argument expressions, one per declared argument; `name` the declared name, for printing.
    /// Opaque to the engine except for the chain rule; emitted as
    /// `::ep_core::ExternalFunctions::external(self, function, &orders, &args)`.
    External {
        function: u32,
        name: String,
        orders: Vec<u8>,
        args: Vec<Expr>,
    },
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
