//! A tiny interpreter for the Rust subset `tokens` emits (float literals, identifiers, field
//! reads, `+ - * /`, unary minus, parentheses, blocks with `let`, and the methods sin, cos, exp,
//! ln, sqrt, powi), so tests can check what the emitted code *computes*, parenthesization
//! included, without compiling it.

use std::collections::HashMap;

use proc_macro2::TokenStream;
use quote::quote;
use syn::{BinOp, Expr, Lit, Member, Stmt, UnOp};

/// Evaluate `{ lets; [outs...] }` with `input(name)` giving each symbol (also `self.name`).
pub fn run(
    lets: &TokenStream,
    outs: &[TokenStream],
    input: &dyn Fn(&str) -> Option<f64>,
) -> Result<Vec<f64>, String> {
    let block: syn::Block =
        syn::parse2(quote!({ #lets [#(#outs),*] })).map_err(|e| e.to_string())?;
    let mut vars = HashMap::new();
    match block_value(&block, &mut vars, input)? {
        Value::Array(v) => Ok(v),
        Value::Num(x) => Ok(vec![x]),
    }
}

/// Evaluate one expression (e.g. from `emit_expr`).
pub fn run_expr(e: &TokenStream, input: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
    let expr: Expr = syn::parse2(e.clone()).map_err(|e| e.to_string())?;
    let mut vars = HashMap::new();
    match value(&expr, &mut vars, input)? {
        Value::Num(x) => Ok(x),
        Value::Array(_) => Err("array".into()),
    }
}

enum Value {
    Num(f64),
    Array(Vec<f64>),
}

fn block_value(
    b: &syn::Block,
    vars: &mut HashMap<String, f64>,
    input: &dyn Fn(&str) -> Option<f64>,
) -> Result<Value, String> {
    let mut scope = vars.clone();
    let mut last = None;
    for s in &b.stmts {
        match s {
            Stmt::Local(l) => {
                let name = match &l.pat {
                    syn::Pat::Type(t) => match &*t.pat {
                        syn::Pat::Ident(i) => i.ident.to_string(),
                        _ => return Err("pattern".into()),
                    },
                    syn::Pat::Ident(i) => i.ident.to_string(),
                    _ => return Err("pattern".into()),
                };
                let init = l.init.as_ref().ok_or("let without value")?;
                let v = num(value(&init.expr, &mut scope, input)?)?;
                scope.insert(name, v);
            }
            Stmt::Expr(e, None) => last = Some(value(e, &mut scope, input)?),
            _ => return Err("statement".into()),
        }
    }
    last.ok_or_else(|| "block without value".into())
}

fn numv(
    e: &Expr,
    vars: &mut HashMap<String, f64>,
    input: &dyn Fn(&str) -> Option<f64>,
) -> Result<f64, String> {
    num(value(e, vars, input)?)
}

fn num(v: Value) -> Result<f64, String> {
    match v {
        Value::Num(x) => Ok(x),
        Value::Array(_) => Err("array where a number was expected".into()),
    }
}

fn value(
    e: &Expr,
    vars: &mut HashMap<String, f64>,
    input: &dyn Fn(&str) -> Option<f64>,
) -> Result<Value, String> {
    Ok(Value::Num(match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Float(f) => f.base10_parse::<f64>().map_err(|e| e.to_string())?,
            Lit::Int(i) => i.base10_parse::<f64>().map_err(|e| e.to_string())?,
            _ => return Err("literal".into()),
        },
        Expr::Path(p) => {
            let name = p.path.get_ident().ok_or("path")?.to_string();
            match vars.get(&name) {
                Some(v) => *v,
                None => input(&name).ok_or(format!("unknown {name}"))?,
            }
        }
        Expr::Field(f) => match &f.member {
            Member::Named(i) => input(&i.to_string()).ok_or("unknown field")?,
            _ => return Err("field".into()),
        },
        Expr::Paren(p) => numv(&p.expr, vars, input)?,
        Expr::Unary(u) => match u.op {
            UnOp::Neg(_) => -numv(&u.expr, vars, input)?,
            _ => return Err("unary".into()),
        },
        Expr::Binary(b) => {
            let (l, r) = (numv(&b.left, vars, input)?, numv(&b.right, vars, input)?);
            match b.op {
                BinOp::Add(_) => l + r,
                BinOp::Sub(_) => l - r,
                BinOp::Mul(_) => l * r,
                BinOp::Div(_) => l / r,
                _ => return Err("binary".into()),
            }
        }
        Expr::MethodCall(m) => {
            let x = numv(&m.receiver, vars, input)?;
            match m.method.to_string().as_str() {
                "sin" => x.sin(),
                "cos" => x.cos(),
                "exp" => x.exp(),
                "ln" => x.ln(),
                "sqrt" => x.sqrt(),
                "powi" => {
                    let k = m.args.first().ok_or("powi without argument")?;
                    x.powi(numv(k, vars, input)? as i32)
                }
                other => return Err(format!("method {other}")),
            }
        }
        Expr::Block(b) => return block_value(&b.block, vars, input),
        Expr::Array(a) => {
            let mut v = Vec::new();
            for x in &a.elems {
                v.push(numv(x, vars, input)?);
            }
            return Ok(Value::Array(v));
        }
        _ => return Err(format!("unsupported expression {}", quote!(#e))),
    }))
}
