//! The body of one exported C function from a generated method's description
//! ([`ep_macros_internals::methods::Method`]): the velocity prologue (the closed form, one
//! program), then the outputs (another), as the macro's emitter computes them, each output
//! stored where the layout says.

use std::collections::HashMap;

use ep_macros_internals::checked::CheckedSystem;
use ep_macros_internals::derive::Derived;
use ep_macros_internals::methods::{Method, Prologue, VelocityForm};
use ep_macros_internals::symbolic::c::CBody;

use crate::error::DeclareError;

/// The C arrays a function reads its inputs from: the state, the inputs (a controlled
/// system), the parameters.
pub struct Arrays<'a> {
    /// The state (`x`).
    pub x: &'a str,
    /// The control inputs (`u`), where the function has them.
    pub u: Option<&'a str>,
    /// The parameters (`p`).
    pub p: &'a str,
}

/// A written body: its statements, and whether it calls `ep_powi`.
pub struct Written {
    /// One C statement per entry.
    pub statements: Vec<String>,
    /// Whether the file needs the `ep_powi` helper.
    pub uses_powi: bool,
}

/// The statements computing `method` of `d` (velocity form `form`), reading its inputs from
/// `arrays`, output k stored by the statement `store(k, value)`.
pub fn write(
    decl: &CheckedSystem,
    d: &mut Derived,
    form: &VelocityForm,
    method: &Method,
    arrays: &Arrays,
    store: &dyn Fn(usize, &str) -> String,
) -> Result<Written, DeclareError> {
    let fail = |m: String| DeclareError::at(decl.lagrangian_span, m);
    let mut sources = HashMap::new();
    for (i, &s) in d.syms.state().iter().enumerate() {
        sources.insert(s, format!("{}[{i}]", arrays.x));
    }
    for (k, &s) in d.syms.fields.iter().enumerate() {
        sources.insert(s, format!("{}[{k}]", arrays.p));
    }
    if let Some(u) = arrays.u {
        for (k, &s) in d.syms.input.iter().enumerate() {
            sources.insert(s, format!("{u}[{k}]"));
        }
    }
    let mut body = CBody::new(sources);
    if method.prologue != Prologue::None {
        match form {
            VelocityForm::ClosedForm(xi) => {
                let outs = body.compute(&mut d.pool, xi).map_err(fail)?;
                for (&v, out) in d.syms.velocity.clone().iter().zip(outs) {
                    body.define(v, &out);
                }
            }
            VelocityForm::Solved { .. } => {
                return Err(fail(
                    "internal error: a solved velocity reached the C writer".to_string(),
                ))
            }
        }
    }
    let outs = body.compute(&mut d.pool, &method.outputs).map_err(fail)?;
    let mut statements = body.statements().to_vec();
    statements.extend(outs.iter().enumerate().map(|(k, v)| store(k, v)));
    Ok(Written {
        statements,
        uses_powi: body.uses_powi(),
    })
}

/// `statements` indented by `indent` spaces, one per line.
pub fn indented(statements: &[String], indent: usize) -> String {
    let pad = " ".repeat(indent);
    statements.iter().map(|s| format!("{pad}{s}\n")).collect()
}

/// `"a", "b"` for a C initializer of names.
pub fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}
