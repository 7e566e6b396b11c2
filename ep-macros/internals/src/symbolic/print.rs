//! Printing for people: LaTeX (for `equations_latex()` and docs) and readable Unicode (for
//! compile-error messages and the CLI). Both print terms and factors in the name-based order of
//! `order`, put a negative leading coefficient as a leading minus and later ones as
//! subtractions, and parenthesize a sum only where it is a factor or a base.
//!
//! Printing walks the expression as a tree: it is meant for formulas a person reads, not for
//! huge shared DAGs.

use super::node::{Expr, Func, Node};
use super::order::{factors_in_order, terms_in_order};
use super::pool::Pool;
use crate::rational::Rational;

// ==================================================================== Unicode

/// Readable Unicode, e.g. `g1·p1 + g2·p2 − 2·i1⁻¹·p3²`. `symbol` maps a symbol's name to how it
/// is shown.
pub fn unicode(pool: &Pool, e: Expr, symbol: &dyn Fn(&str) -> String) -> String {
    let mut out = String::new();
    u_expr(pool, e, symbol, &mut out);
    out
}

const MINUS: &str = "−";

fn u_expr(pool: &Pool, e: Expr, sym: &dyn Fn(&str) -> String, out: &mut String) {
    match pool.node(e) {
        Node::Num(r) => {
            if r.is_negative() {
                out.push_str(MINUS);
            }
            out.push_str(&rational_abs_text(*r));
        }
        Node::Add(terms) => {
            let (k, rest) = pool.split_constant(terms);
            u_sum(pool, k, rest, sym, out)
        }
        _ => u_term(pool, Rational::ONE, e, sym, out),
    }
}

fn u_sum(
    pool: &Pool,
    constant: Rational,
    terms: &[(Rational, Expr)],
    sym: &dyn Fn(&str) -> String,
    out: &mut String,
) {
    let mut first = true;
    for (c, t) in terms_in_order(pool, terms) {
        push_sign(c.is_negative(), first, out);
        first = false;
        u_term(pool, c, t, sym, out);
    }
    if !constant.is_zero() {
        push_sign(constant.is_negative(), first, out);
        out.push_str(&rational_abs_text(constant));
    }
}

fn push_sign(negative: bool, first: bool, out: &mut String) {
    match (first, negative) {
        (true, true) => out.push_str(MINUS),
        (true, false) => {}
        (false, true) => {
            out.push(' ');
            out.push_str(MINUS);
            out.push(' ');
        }
        (false, false) => out.push_str(" + "),
    }
}

/// `|c|·t` (the sign is printed by the caller).
fn u_term(pool: &Pool, c: Rational, t: Expr, sym: &dyn Fn(&str) -> String, out: &mut String) {
    let mag_is_one = c.abs().is_one();
    if !mag_is_one {
        if c.is_integer() {
            out.push_str(&rational_abs_text(c));
        } else {
            out.push('(');
            out.push_str(&rational_abs_text(c));
            out.push(')');
        }
        out.push('·');
    }
    match pool.node(t) {
        Node::Mul(fs) => {
            for (i, (b, k)) in factors_in_order(pool, fs).into_iter().enumerate() {
                if i > 0 {
                    out.push('·');
                }
                u_base(pool, b, sym, out);
                if k != 1 {
                    out.push_str(&superscript(k));
                }
            }
        }
        _ => u_base(pool, t, sym, out),
    }
}

fn u_base(pool: &Pool, b: Expr, sym: &dyn Fn(&str) -> String, out: &mut String) {
    match pool.node(b) {
        Node::Sym(s) => out.push_str(&sym(s)),
        Node::Func(f, a) => {
            out.push_str(match f {
                Func::Sin => "sin",
                Func::Cos => "cos",
                Func::Exp => "exp",
                Func::Ln => "ln",
                Func::Sqrt => "√",
            });
            out.push('(');
            u_expr(pool, *a, sym, out);
            out.push(')');
        }
        Node::External {
            name, orders, args, ..
        } => {
            // `∂₁∂₃²bx(a, b, c)`: ∂ⱼ differentiates in argument j (from 1).
            for (j, &o) in orders.iter().enumerate() {
                if o > 0 {
                    out.push('∂');
                    out.push_str(&subscript(j + 1));
                    if o > 1 {
                        out.push_str(&superscript(i32::from(o)));
                    }
                }
            }
            out.push_str(name);
            out.push('(');
            for (i, &a) in args.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                u_expr(pool, a, sym, out);
            }
            out.push(')');
        }
        _ => {
            out.push('(');
            u_expr(pool, b, sym, out);
            out.push(')');
        }
    }
}

/// `j` in subscript digits (argument numbers of a partial derivative).
fn subscript(j: usize) -> String {
    j.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or('₀'))
        .collect()
}

fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// `|r|` as `n` or `n/d`.
fn rational_abs_text(r: Rational) -> String {
    let n = r.numer().magnitude().clone();
    if r.is_integer() {
        n.to_string()
    } else {
        format!("{n}/{}", r.denom())
    }
}

// ==================================================================== LaTeX

/// LaTeX (math mode, no delimiters), e.g. `\frac{\Pi_2 \Pi_3}{I_3} - \frac{\Pi_2 \Pi_3}{I_2}`.
/// `symbol` maps a symbol's name to its LaTeX (e.g. `"p1"` → `"\\Pi_1"`).
pub fn latex(pool: &Pool, e: Expr, symbol: &dyn Fn(&str) -> String) -> String {
    let mut out = String::new();
    l_expr(pool, e, symbol, &mut out);
    out
}

fn l_expr(pool: &Pool, e: Expr, sym: &dyn Fn(&str) -> String, out: &mut String) {
    match pool.node(e) {
        Node::Num(r) => {
            if r.is_negative() {
                out.push('-');
            }
            out.push_str(&latex_rational_abs(*r));
        }
        Node::Add(terms) => {
            let (constant, terms) = pool.split_constant(terms);
            let mut first = true;
            for (c, t) in terms_in_order(pool, terms) {
                l_sign(c.is_negative(), first, out);
                first = false;
                l_term(pool, c, t, sym, out);
            }
            if !constant.is_zero() {
                l_sign(constant.is_negative(), first, out);
                out.push_str(&latex_rational_abs(constant));
            }
        }
        _ => l_term(pool, Rational::ONE, e, sym, out),
    }
}

fn l_sign(negative: bool, first: bool, out: &mut String) {
    match (first, negative) {
        (true, true) => out.push('-'),
        (true, false) => {}
        (false, true) => out.push_str(" - "),
        (false, false) => out.push_str(" + "),
    }
}

fn latex_rational_abs(r: Rational) -> String {
    let n = r.numer().magnitude().clone();
    if r.is_integer() {
        n.to_string()
    } else {
        format!("\\frac{{{n}}}{{{}}}", r.denom())
    }
}

/// `|c|·t` as one fraction: numerator factors (and |numer c|) over denominator factors (and
/// denom c).
fn l_term(pool: &Pool, c: Rational, t: Expr, sym: &dyn Fn(&str) -> String, out: &mut String) {
    let factors: Vec<(Expr, i32)> = match pool.node(t) {
        Node::Mul(fs) => factors_in_order(pool, fs),
        _ => vec![(t, 1)],
    };
    // Each entry also remembers its form without parentheses (a sum to the first power), used
    // when it stands alone in a numerator or denominator.
    let mut num: Vec<(String, Option<String>)> = Vec::new();
    let mut den: Vec<(String, Option<String>)> = Vec::new();
    let (cn, cd) = (c.numer().magnitude().clone(), c.denom());
    if cn != num_bigint::BigUint::from(1u8) {
        num.push((cn.to_string(), None));
    }
    if cd != num_bigint::BigInt::from(1) {
        den.push((cd.to_string(), None));
    }
    for (b, k) in factors {
        let s = l_power(pool, b, k.unsigned_abs(), sym);
        let bare = (k.unsigned_abs() == 1 && matches!(pool.node(b), Node::Add(_)))
            .then(|| latex(pool, b, sym));
        if k > 0 {
            num.push((s, bare));
        } else {
            den.push((s, bare));
        }
    }
    let join = |v: &[(String, Option<String>)]| {
        if let [(_, Some(bare))] = v {
            return bare.clone();
        }
        let mut s = String::new();
        for (i, (p, _)) in v.iter().enumerate() {
            if i > 0 {
                // Two adjacent numbers need an explicit product sign.
                let digit = p.starts_with(|ch: char| ch.is_ascii_digit());
                s.push_str(if digit { " \\cdot " } else { " " });
            }
            s.push_str(p);
        }
        s
    };
    if num.is_empty() {
        num.push(("1".into(), None));
    }
    if den.is_empty() {
        out.push_str(&join(&num));
    } else {
        out.push_str(&format!("\\frac{{{}}}{{{}}}", join(&num), join(&den)));
    }
}

/// `b^k` for `k ≥ 1`.
fn l_power(pool: &Pool, b: Expr, k: u32, sym: &dyn Fn(&str) -> String) -> String {
    let pow = |s: String| if k == 1 { s } else { format!("{s}^{{{k}}}") };
    match pool.node(b) {
        Node::Sym(s) => {
            let t = sym(s);
            if k != 1 && t.contains('^') {
                pow(format!("{{{t}}}"))
            } else {
                pow(t)
            }
        }
        Node::Func(f, a) => {
            let arg = latex(pool, *a, sym);
            match f {
                Func::Sin | Func::Cos | Func::Ln => {
                    let name = match f {
                        Func::Sin => "\\sin",
                        Func::Cos => "\\cos",
                        _ => "\\ln",
                    };
                    let sup = if k == 1 {
                        String::new()
                    } else {
                        format!("^{{{k}}}")
                    };
                    format!("{name}{sup}\\left({arg}\\right)")
                }
                Func::Exp if k == 1 => format!("e^{{{arg}}}"),
                Func::Sqrt if k == 1 => format!("\\sqrt{{{arg}}}"),
                Func::Exp => format!("\\left(e^{{{arg}}}\\right)^{{{k}}}"),
                Func::Sqrt => format!("\\left(\\sqrt{{{arg}}}\\right)^{{{k}}}"),
            }
        }
        Node::External {
            name, orders, args, ..
        } => {
            let mut d = String::new();
            for (j, &o) in orders.iter().enumerate() {
                match o {
                    0 => {}
                    1 => d.push_str(&format!("\\partial_{{{}}}", j + 1)),
                    _ => d.push_str(&format!("\\partial_{{{}}}^{{{o}}}", j + 1)),
                }
            }
            let args: Vec<String> = args.iter().map(|&a| latex(pool, a, sym)).collect();
            let call = format!("{d}\\mathrm{{{name}}}\\left({}\\right)", args.join(", "));
            if k == 1 {
                call
            } else {
                format!("\\left({call}\\right)^{{{k}}}")
            }
        }
        _ => pow(format!("\\left({}\\right)", latex(pool, b, sym))),
    }
}
