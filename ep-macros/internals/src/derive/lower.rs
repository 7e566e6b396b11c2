//! Lowering the checked IR ([`Ast`], names already resolved by `check`) into the pool. The walk
//! is iterative (an explicit stack), so the depth of the user's expression is bounded by memory,
//! not by the macro's call stack.

use proc_macro2::Span;

use super::symbols::Symbols;
use crate::checked::{Ast, Func};
use crate::symbolic::{Expr, Pool};

/// An operation of one operand.
enum Unary {
    Neg,
    Powi(i32, Span),
    Call(Func, Span),
}

/// An operation of several operands: an external call.
struct Call {
    function: usize,
    arity: usize,
}

/// An operation of two operands.
enum Binary {
    Add,
    Sub,
    Mul,
    Div(Span),
}

/// One step of the post-order walk.
enum Step<'a> {
    /// Lower a node: push its value, or its operation and then its operands.
    Visit(&'a Ast),
    /// Apply an operation to the value its operand left on the value stack.
    Unary(Unary),
    /// Apply an operation to the two values its operands left on the value stack.
    Binary(Binary),
    /// Call an external function with the values its arguments left on the value stack.
    External(Call),
}

/// Lower `ast` into `pool`; the only failures left after `check` are those that show after
/// simplification (a divisor or a power base that is identically zero), at the user's tokens.
pub fn lower(pool: &mut Pool, syms: &Symbols, ast: &Ast) -> syn::Result<Expr> {
    let mut steps = vec![Step::Visit(ast)];
    let mut values: Vec<Expr> = Vec::new();
    while let Some(step) = steps.pop() {
        match step {
            Step::Visit(node) => match node {
                Ast::Num(r) => values.push(pool.num(*r)),
                Ast::Sym(s) => values.push(syms.of(*s)),
                Ast::Neg(a) => steps.extend([Step::Unary(Unary::Neg), Step::Visit(a)]),
                Ast::Powi(a, n, span) => {
                    steps.extend([Step::Unary(Unary::Powi(*n, *span)), Step::Visit(a)])
                }
                Ast::Call(f, a, span) => {
                    steps.extend([Step::Unary(Unary::Call(*f, *span)), Step::Visit(a)])
                }
                Ast::Add(a, b) => visit_binary(&mut steps, Binary::Add, a, b),
                Ast::Sub(a, b) => visit_binary(&mut steps, Binary::Sub, a, b),
                Ast::Mul(a, b) => visit_binary(&mut steps, Binary::Mul, a, b),
                Ast::Div(a, b, span) => visit_binary(&mut steps, Binary::Div(*span), a, b),
                Ast::External(function, args, _) => {
                    steps.push(Step::External(Call {
                        function: *function,
                        arity: args.len(),
                    }));
                    steps.extend(args.iter().rev().map(Step::Visit));
                }
            },
            Step::External(call) => {
                let args = values.split_off(values.len() - call.arity);
                let name = syms
                    .externals
                    .get(call.function)
                    .map_or("external", String::as_str);
                let orders = vec![0; call.arity];
                values.push(pool.external(call.function as u32, name, orders, args));
            }
            Step::Unary(op) => {
                let a = pop(&mut values);
                let value = match op {
                    Unary::Neg => pool.neg(a),
                    Unary::Powi(n, span) => pool
                        .powi(a, n)
                        .map_err(|err| syn::Error::new(span, err.to_string()))?,
                    Unary::Call(f, span) => {
                        if let Some(c) = pool.as_rational(a) {
                            let value = f.apply(c.to_f64());
                            if !value.is_finite() {
                                return Err(syn::Error::new(
                                    span,
                                    format!(
                                        "`.{}()` of the constant {c} is {value}: a constant must be a \
                                         finite number",
                                        f.name()
                                    ),
                                ));
                            }
                        }
                        pool.func(f, a)
                    }
                };
                values.push(value);
            }
            Step::Binary(op) => {
                let b = pop(&mut values);
                let a = pop(&mut values);
                let value = match op {
                    Binary::Add => pool.add(a, b),
                    Binary::Sub => pool.sub(a, b),
                    Binary::Mul => pool.mul(a, b),
                    Binary::Div(span) => pool.div(a, b).map_err(|err| {
                        syn::Error::new(span, format!("{err}: the divisor is identically zero"))
                    })?,
                };
                values.push(value);
            }
        }
    }
    Ok(pop(&mut values))
}

/// Schedule `op(a, b)`: `a` is lowered first, so its value lies below `b`'s.
fn visit_binary<'a>(steps: &mut Vec<Step<'a>>, op: Binary, a: &'a Ast, b: &'a Ast) {
    steps.extend([Step::Binary(op), Step::Visit(b), Step::Visit(a)]);
}

/// The value the walk pushed last: every visited node leaves exactly one value, and an
/// operation is applied only after its operands were visited.
fn pop(values: &mut Vec<Expr>) -> Expr {
    values
        .pop()
        .expect("post-order: operands precede their operation")
}
