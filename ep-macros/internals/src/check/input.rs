//! `input = [u1, u2, ..]`: the control inputs a force may read, and the time `t`.
//!
//! An input is a name like any other (it clashes with fields, velocities and the rest); `t` is
//! the time, so it cannot be an input's name. An input the force never reads is a mistake
//! (it would be a column of zeros in `input_jacobian`), reported at the input.

use super::names::{Kind, Names};
use crate::checked::{Ast, Symbol};
use crate::ctxt::Ctxt;
use crate::syntax::NameList;

/// The name of the time in forces.
pub const TIME: &str = "t";

/// Declare the inputs (none without `input = [..]`); an input called `t` is reported.
pub fn declare(cx: &Ctxt, names: &mut Names, input: Option<NameList>) -> Vec<syn::Ident> {
    let Some(list) = input else {
        return Vec::new();
    };
    for (k, u) in list.names.iter().enumerate() {
        if u == TIME {
            cx.error_at(
                u.span(),
                "`t` is the time, which a force may read directly: give the input another name",
            );
            continue;
        }
        names.declare(cx, u, Kind::Input, Some(Symbol::Input(k)));
    }
    list.names
}

/// Every input must appear in the force; returns whether the force reads the time.
pub fn check_uses(cx: &Ctxt, force: &[Ast], inputs: &[syn::Ident]) -> bool {
    let mut used = vec![false; inputs.len()];
    let mut time = false;
    let mut stack: Vec<&Ast> = force.iter().collect();
    while let Some(ast) = stack.pop() {
        match ast {
            Ast::Num(_) => {}
            Ast::Sym(Symbol::Input(k)) => used[*k] = true,
            Ast::Sym(Symbol::Time) => time = true,
            Ast::Sym(_) => {}
            Ast::Neg(a) | Ast::Powi(a, _, _) | Ast::Call(_, a, _) => stack.push(a),
            Ast::Add(a, b) | Ast::Sub(a, b) | Ast::Mul(a, b) | Ast::Div(a, b, _) => {
                stack.push(a);
                stack.push(b);
            }
            Ast::External(_, args, _) => stack.extend(args),
        }
    }
    for (u, used) in inputs.iter().zip(used) {
        if !used {
            cx.error_at(
                u.span(),
                format!(
                    "the input `{u}` is never used: no component of `force = [..]` reads it; \
                     use it in the force or remove it from `input`"
                ),
            );
        }
    }
    time
}
