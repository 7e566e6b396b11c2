//! Lowering the user's Rust expressions (`syn::Expr`) into the symbolic engine.
//!
//! `check.rs` has already rejected unknown symbols, functions and syntax with spans on the
//! user's tokens; the errors here are a second line of defence and carry spans too.

use crate::rational::Rational;
use crate::symbolic::{Expr, Func, Pool};
use std::collections::BTreeMap;
use syn::spanned::Spanned;

/// Names visible in an expression, mapped to their symbols.
pub type Scope = BTreeMap<String, Expr>;

/// Lower `e` into `pool`, resolving identifiers in `scope`.
pub fn lower(pool: &mut Pool, scope: &Scope, e: &syn::Expr) -> syn::Result<Expr> {
    match e {
        syn::Expr::Binary(b) => {
            let l = lower(pool, scope, &b.left)?;
            let r = lower(pool, scope, &b.right)?;
            match b.op {
                syn::BinOp::Add(_) => Ok(pool.add(l, r)),
                syn::BinOp::Sub(_) => Ok(pool.sub(l, r)),
                syn::BinOp::Mul(_) => Ok(pool.mul(l, r)),
                syn::BinOp::Div(_) => pool
                    .div(l, r)
                    .map_err(|err| syn::Error::new(b.right.span(), format!("{err}: the divisor is identically zero"))),
                _ => Err(syn::Error::new(b.op.span(), "only `+ - * /` are allowed here")),
            }
        }
        syn::Expr::Unary(u) => match u.op {
            syn::UnOp::Neg(_) => {
                let a = lower(pool, scope, &u.expr)?;
                Ok(pool.neg(a))
            }
            _ => Err(syn::Error::new(u.op.span(), "only unary minus is allowed here")),
        },
        syn::Expr::Paren(p) => lower(pool, scope, &p.expr),
        syn::Expr::Group(g) => lower(pool, scope, &g.expr),
        syn::Expr::Lit(l) => Ok(pool.num(literal(&l.lit)?)),
        syn::Expr::Path(p) => {
            let ident = p
                .path
                .get_ident()
                .ok_or_else(|| syn::Error::new(p.span(), "expected a declared symbol or a field"))?;
            scope
                .get(&ident.to_string())
                .copied()
                .ok_or_else(|| syn::Error::new(ident.span(), format!("unknown symbol `{ident}`")))
        }
        syn::Expr::MethodCall(m) => {
            let receiver = lower(pool, scope, &m.receiver)?;
            let name = m.method.to_string();
            let func = match name.as_str() {
                "sqrt" => Some(Func::Sqrt),
                "sin" => Some(Func::Sin),
                "cos" => Some(Func::Cos),
                "exp" => Some(Func::Exp),
                "ln" => Some(Func::Ln),
                _ => None,
            };
            if let Some(f) = func {
                if !m.args.is_empty() {
                    return Err(syn::Error::new(m.args.span(), format!("`.{name}()` takes no arguments")));
                }
                return Ok(pool.func(f, receiver));
            }
            if name == "powi" {
                let n = match m.args.iter().collect::<Vec<_>>().as_slice() {
                    [arg] => integer_literal(arg)?,
                    _ => return Err(syn::Error::new(m.method.span(), "`.powi(n)` takes one integer literal")),
                };
                return pool
                    .powi(receiver, n)
                    .map_err(|err| syn::Error::new(m.span(), format!("{err}")));
            }
            Err(syn::Error::new(
                m.method.span(),
                format!("unknown function `.{name}()`; allowed: .powi(n), .sqrt(), .sin(), .cos(), .exp(), .ln()"),
            ))
        }
        other => Err(syn::Error::new(
            other.span(),
            "unsupported expression: use declared symbols, f64 fields, numeric literals, + - * /, unary minus and .powi(n) .sqrt() .sin() .cos() .exp() .ln()",
        )),
    }
}

/// A numeric literal read exactly: `0.5` is 1/2.
pub fn literal(lit: &syn::Lit) -> syn::Result<Rational> {
    let digits = match lit {
        syn::Lit::Int(i) => i.base10_digits().to_string(),
        syn::Lit::Float(f) => f.base10_digits().to_string(),
        other => return Err(syn::Error::new(other.span(), "expected a numeric literal")),
    };
    Rational::parse_decimal(&digits).ok_or_else(|| {
        syn::Error::new(
            lit.span(),
            "this literal does not fit an exact rational (i128 / i128)",
        )
    })
}

fn integer_literal(e: &syn::Expr) -> syn::Result<i32> {
    match e {
        syn::Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i
            .base10_parse::<i32>()
            .map_err(|_| syn::Error::new(i.span(), "exponent out of range")),
        syn::Expr::Unary(syn::ExprUnary {
            op: syn::UnOp::Neg(_),
            expr,
            ..
        }) => Ok(-integer_literal(expr)?),
        syn::Expr::Paren(p) => integer_literal(&p.expr),
        syn::Expr::Group(g) => integer_literal(&g.expr),
        other => Err(syn::Error::new(
            other.span(),
            "`.powi(n)` needs an integer literal exponent",
        )),
    }
}
