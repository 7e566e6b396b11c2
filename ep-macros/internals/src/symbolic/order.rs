//! The display order of terms and factors. The canonical order inside the pool is creation
//! order, which depends on how an expression was built; printed formulas should not, so the
//! printers sort by symbol *names* (naturally: `p2` before `p10`), powers before lower powers
//! of the same base, symbols before functions before parenthesized sums.

use std::cmp::Ordering;

use super::node::{Expr, Node};
use super::pool::Pool;
use crate::rational::Rational;

/// Natural comparison: runs of digits compare by value, everything else by character.
pub(super) fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut x, mut y) = (a.chars().peekable(), b.chars().peekable());
    loop {
        match (x.peek().copied(), y.peek().copied()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(c), Some(d)) if c.is_ascii_digit() && d.is_ascii_digit() => {
                let mut u = String::new();
                while let Some(c) = x.peek().copied().filter(char::is_ascii_digit) {
                    u.push(c);
                    x.next();
                }
                let mut v = String::new();
                while let Some(d) = y.peek().copied().filter(char::is_ascii_digit) {
                    v.push(d);
                    y.next();
                }
                let (u0, v0) = (u.trim_start_matches('0'), v.trim_start_matches('0'));
                let o = u0
                    .len()
                    .cmp(&v0.len())
                    .then_with(|| u0.cmp(v0))
                    .then_with(|| u.len().cmp(&v.len()));
                if o != Ordering::Equal {
                    return o;
                }
            }
            (Some(c), Some(d)) => {
                if c != d {
                    return c.cmp(&d);
                }
                x.next();
                y.next();
            }
        }
    }
}

/// Sort key of a factor base: class (symbol < function < sum < other) and its plain text.
#[derive(PartialEq, Eq)]
struct BaseKey {
    class: u8,
    text: String,
}

impl Ord for BaseKey {
    fn cmp(&self, o: &Self) -> Ordering {
        self.class
            .cmp(&o.class)
            .then_with(|| natural_cmp(&self.text, &o.text))
            .then_with(|| self.text.cmp(&o.text))
    }
}

impl PartialOrd for BaseKey {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

fn base_key(pool: &Pool, b: Expr) -> BaseKey {
    let class = match pool.node(b) {
        Node::Sym(_) => 0,
        Node::Func(..) | Node::External { .. } => 1,
        Node::Add(_) => 2,
        _ => 3,
    };
    let mut text = String::new();
    sort_text(pool, b, &mut text);
    BaseKey { class, text }
}

/// A plain text of `e` for sorting, written here rather than by a printer so that the display
/// order (and with it every printed formula) does not change when a printer's notation does:
/// symbols by name, numbers as written by `Rational`, `f(x)`, products `a^k*b` and sums `(c*t + ...)` with their
/// parts in display order.
fn sort_text(pool: &Pool, e: Expr, out: &mut String) {
    match pool.node(e) {
        Node::Sym(s) => out.push_str(s),
        Node::Num(r) => out.push_str(&r.to_string()),
        Node::Func(f, a) => {
            out.push_str(f.name());
            out.push('(');
            sort_text(pool, *a, out);
            out.push(')');
        }
        Node::External {
            name, orders, args, ..
        } => {
            out.push_str(name);
            for o in orders {
                out.push_str(&format!("_{o}"));
            }
            out.push('(');
            for (i, &a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                sort_text(pool, a, out);
            }
            out.push(')');
        }
        Node::Mul(fs) => {
            for (i, (b, k)) in factors_in_order(pool, fs).into_iter().enumerate() {
                if i > 0 {
                    out.push('*');
                }
                sort_text(pool, b, out);
                if k != 1 {
                    out.push_str(&format!("^{k}"));
                }
            }
        }
        Node::Add(terms) => {
            out.push('(');
            for (i, (c, t)) in terms_in_order(pool, terms).into_iter().enumerate() {
                if i > 0 {
                    out.push_str(" + ");
                }
                out.push_str(&format!("{c}*"));
                sort_text(pool, t, out);
            }
            out.push(')');
        }
    }
}

/// A term's factors with their keys.
type KeyedFactors = Vec<(BaseKey, i32, Expr)>;

/// A term's factors with their keys, in display order.
fn keyed_factors(pool: &Pool, t: Expr) -> KeyedFactors {
    let mut v: KeyedFactors = match pool.node(t) {
        Node::Mul(fs) => fs.iter().map(|&(b, k)| (base_key(pool, b), k, b)).collect(),
        _ => vec![(base_key(pool, t), 1, t)],
    };
    // Higher powers first among equal bases (only possible in overflowed forms).
    v.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
    v
}

/// The factors of a product in display order.
pub(super) fn factors_in_order(pool: &Pool, fs: &[(Expr, i32)]) -> Vec<(Expr, i32)> {
    let mut v: Vec<(BaseKey, i32, Expr)> =
        fs.iter().map(|&(b, k)| (base_key(pool, b), k, b)).collect();
    v.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
    v.into_iter().map(|(_, k, b)| (b, k)).collect()
}

/// The terms of a sum in display order: lexicographic in the factor lists (each factor by base
/// key, then higher power first), so `a² + 2·a·b + b²` and `g1·p1 + g2·p2 + g3·p3`.
pub(super) fn terms_in_order(pool: &Pool, terms: &[(Rational, Expr)]) -> Vec<(Rational, Expr)> {
    let mut keyed: Vec<(KeyedFactors, Rational, Expr)> = terms
        .iter()
        .map(|&(c, t)| (keyed_factors(pool, t), c, t))
        .collect();
    keyed.sort_by(|a, b| {
        for (x, y) in a.0.iter().zip(b.0.iter()) {
            let o = x.0.cmp(&y.0).then(y.1.cmp(&x.1));
            if o != Ordering::Equal {
                return o;
            }
        }
        a.0.len().cmp(&b.0.len())
    });
    keyed.into_iter().map(|(_, c, t)| (c, t)).collect()
}
