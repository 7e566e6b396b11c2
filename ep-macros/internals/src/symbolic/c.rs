//! The C back end of the lowering ([`super::lowering`]): a straight-line [`Program`] as C99
//! `double` arithmetic, for exported source files. The lowering decides the operations and
//! their order; this module only writes each one, so the C computes what the generated Rust
//! computes, operation for operation:
//!
//! - C, like Rust, evaluates `a * b * c` as `(a * b) * c` and `a - b + c` left to right, and a
//!   unary minus binds tighter than `*`, so each operation is written as the Rust back end
//!   writes it ([`super::tokens`]), parenthesized exactly where C's precedence needs it;
//! - `x.powi(k)` is `ep_powi(x, k)`, a helper the exported file defines
//!   ([`POWI_HELPER`]): the square-and-multiply loop of the `powi` Rust calls (LLVM's
//!   expansion for a constant exponent and compiler-rt's `__powidf2` multiply in this order),
//!   so its value is the same bit for bit;
//! - `sin`, `cos`, `exp`, `ln`, `sqrt` are `<math.h>`'s `sin`, `cos`, `exp`, `log`, `sqrt`: the
//!   same C library functions Rust's `f64` methods call on the same platform (`sqrt` is
//!   correctly rounded everywhere; the others equal Rust's where both link the same libm);
//! - numbers are the shortest decimal that reads back as the same `double`.
//!
//! The bits also need the C compiler not to fuse a multiply and an add into one rounding:
//! ISO C modes (`-std=c99`) do not contract across statements, and x86-64 without `-mfma` has
//! no fused instruction; elsewhere pass `-ffp-contract=off`.
//!
//! [`CBody`] builds one function body: each temporary a `const double` statement, each input
//! symbol read where the caller says (`x[3]`, `p[0]`), no name of the declaration used, so
//! nothing a user names can clash with C keywords or the function's arguments.

use std::collections::HashMap;

use super::cse::{self, ir::Program};
use super::lowering::{lower_all, Backend};
use super::node::{Expr, Func};
use super::pool::Pool;

/// The helper `ep_powi` that [`CBody`] calls for `powi`: `static`, so that each exported file
/// carries its own; include it only where [`CBody::uses_powi`] says so (an unused static
/// function is a warning under `-Wall`).
pub const POWI_HELPER: &str = "\
/* x^k by squaring and multiplying, in the order of the powi Rust calls (compiler-rt's
   __powidf2 and LLVM's expansion for a constant k), so the value is the same bit for bit. */
static double ep_powi(double x, int k)
{
    double r = 1.0;
    for (;;) {
        if (k & 1) {
            r *= x;
        }
        k /= 2;
        if (k == 0) {
            break;
        }
        x *= x;
    }
    return r;
}
";

/// A C function body under construction: statements, and where each symbol is read.
pub struct CBody {
    statements: Vec<String>,
    sources: HashMap<Expr, String>,
    temps: usize,
    uses_powi: bool,
}

impl CBody {
    /// A body whose input symbols are read as `sources` says (`Expr` → a C primary
    /// expression such as `x[3]`).
    pub fn new(sources: HashMap<Expr, String>) -> Self {
        CBody {
            statements: Vec::new(),
            sources,
            temps: 0,
            uses_powi: false,
        }
    }

    /// Append the computation of `outputs` (after CSE): the temporaries as statements, one C
    /// expression per output. An error names a symbol without a source or an operation C
    /// cannot make (an `external(..)` function).
    pub fn compute(&mut self, pool: &mut Pool, outputs: &[Expr]) -> Result<Vec<String>, String> {
        let program: Program = cse::cse(pool, outputs);
        let mut c = C { body: self };
        let outs = lower_all(pool, &program, &mut c)?;
        Ok(outs.into_iter().map(|(s, _)| s).collect())
    }

    /// Bind `sym` to `value` (a C expression) as a new `const double`, read by later
    /// computations.
    pub fn define(&mut self, sym: Expr, value: &str) {
        let name = format!("v{}", self.temps);
        self.temps += 1;
        self.statements
            .push(format!("const double {name} = {value};"));
        self.sources.insert(sym, name);
    }

    /// Append a raw statement.
    pub fn push(&mut self, statement: String) {
        self.statements.push(statement);
    }

    /// Whether a computation called `ep_powi` ([`POWI_HELPER`]).
    pub fn uses_powi(&self) -> bool {
        self.uses_powi
    }

    /// The statements, one per line.
    pub fn statements(&self) -> &[String] {
        &self.statements
    }
}

/// Binding strength of a written expression.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Prec {
    Sum,
    Product,
    Unary,
    Atom,
}

type Val = (String, Prec);

struct C<'a> {
    body: &'a mut CBody,
}

fn paren_below(t: Val, p: Prec) -> String {
    if t.1 < p {
        format!("({})", t.0)
    } else {
        t.0
    }
}

/// As an operand of `*` or `/`.
fn factor(t: Val) -> String {
    paren_below(t, Prec::Unary)
}

/// The C literal of `|v|` (finite): the shortest decimal that reads back as `v`, always with
/// a `.` or an exponent so that it is a `double` constant.
pub fn literal(v: f64) -> String {
    if !v.is_finite() {
        return "NAN".to_string();
    }
    let s = format!("{:?}", v.abs());
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

impl Backend for C<'_> {
    type Value = Val;
    type Error = String;

    fn constant(&mut self, v: f64) -> Val {
        if v.is_nan() {
            ("NAN".to_string(), Prec::Atom)
        } else if v < 0.0 {
            (format!("-{}", literal(v)), Prec::Unary)
        } else {
            (literal(v), Prec::Atom)
        }
    }

    fn symbol(&mut self, e: Expr, name: &str) -> Result<Val, String> {
        match self.body.sources.get(&e) {
            Some(s) => Ok((s.clone(), Prec::Atom)),
            None => Err(format!(
                "internal error: the symbol `{name}` has no value in the exported C"
            )),
        }
    }

    fn product(&mut self, num: Vec<Val>, den: Vec<Val>) -> Val {
        let n = match num.len() {
            0 => ("1.0".to_string(), Prec::Atom),
            1 => {
                let t = num.into_iter().next().unwrap_or(("1.0".into(), Prec::Atom));
                let p = t.1.max(Prec::Unary);
                (factor(t), p)
            }
            _ => (
                num.into_iter().map(factor).collect::<Vec<_>>().join(" * "),
                Prec::Product,
            ),
        };
        if den.is_empty() {
            return n;
        }
        let d = if den.len() == 1 {
            den.into_iter().map(factor).collect::<String>()
        } else {
            format!(
                "({})",
                den.into_iter().map(factor).collect::<Vec<_>>().join(" * ")
            )
        };
        (format!("{} / {d}", n.0), Prec::Product)
    }

    fn sum(&mut self, pieces: Vec<(bool, Val)>) -> Val {
        let mut it = pieces.into_iter();
        let Some((neg, first)) = it.next() else {
            return ("0.0".to_string(), Prec::Atom);
        };
        let mut acc: Val = if neg {
            match first.1 {
                Prec::Atom => (format!("-{}", first.0), Prec::Unary),
                // `--a` would be C's decrement: parenthesize a value that is a negation.
                Prec::Unary => (format!("-({})", first.0), Prec::Unary),
                // `-a * b` is `(-a) * b`: the same value, negation being exact.
                Prec::Product if !first.0.starts_with('-') => {
                    (format!("-{}", first.0), Prec::Product)
                }
                Prec::Product | Prec::Sum => (format!("-({})", first.0), Prec::Unary),
            }
        } else {
            first
        };
        for (neg, t) in it {
            let t = paren_below(t, Prec::Product);
            let op = if neg { '-' } else { '+' };
            acc = (format!("{} {op} {t}", acc.0), Prec::Sum);
        }
        acc
    }

    fn powi(&mut self, base: Val, k: u32) -> Result<Val, String> {
        let k = i32::try_from(k).map_err(|_| format!("the power {k} exceeds a C int"))?;
        self.body.uses_powi = true;
        Ok((format!("ep_powi({}, {k})", base.0), Prec::Atom))
    }

    fn call(&mut self, f: Func, a: Val) -> Val {
        let name = match f {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Exp => "exp",
            Func::Ln => "log",
            Func::Sqrt => "sqrt",
        };
        (format!("{name}({})", a.0), Prec::Atom)
    }

    fn external(&mut self, _: usize, _: &[u8], _: Vec<Val>) -> Result<Val, String> {
        Err("`external(..)` functions are Rust code of the struct, which C cannot call".into())
    }

    fn temporary(&mut self, value: Val) -> Val {
        let name = format!("t{}", self.body.temps);
        self.body.temps += 1;
        self.body
            .statements
            .push(format!("const double {name} = {};", value.0));
        (name, Prec::Atom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_read_back_as_doubles() {
        for v in [0.5, 1.0, 2.0, 1.0 / 3.0, 1e-7, 1e21, 6.02214076e23] {
            let s = literal(v);
            assert!(s.contains(['.', 'e']), "{s}");
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
    }

    #[test]
    fn a_negated_negation_is_not_a_decrement() {
        let mut body = CBody::new(HashMap::new());
        let mut c = C { body: &mut body };
        let minus_one = c.constant(-1.0);
        let s = c.sum(vec![(true, minus_one)]);
        assert!(!s.0.contains("--"), "{}", s.0);
    }
}
