//! Exporting a declaration's equations as C source ([`export`]): the text through the macro's
//! own pipeline (parse, checks, proofs, derivation, the one description of each generated
//! method), then each method through the engine's one lowering to its C back end
//! ([`ep_macros_internals::symbolic::c`]), so the C performs the generated Rust's operations in
//! the generated Rust's order.
//!
//! Two layouts of the same functions: plain C ([`Language::C`], `c_file.rs`) and CasADi's
//! external-function interface ([`Language::Casadi`], `casadi.rs`); `bodies.rs` writes the
//! function bodies both share.
//!
//! A compiled system exports from the text its macro recorded (`SystemInfo::declaration`),
//! with its struct's fields as the parameters in their order, so the C's `p` is laid out as
//! the struct and `ParamJacobian`'s columns are.

mod bodies;
mod c_file;
mod casadi;

use ep_macros_internals::checked::CheckedSystem;
use ep_macros_internals::ctxt::Ctxt;
use ep_macros_internals::derive::{self, Derivation, Derived, Inverse};
use ep_macros_internals::{check, parse};
use proc_macro2::Span;

use crate::error::DeclareError;
use crate::from_text::bounded_tokens;
use crate::parameters::{parameter_idents, synthetic_item};

/// Which interface the exported C has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Language {
    /// Plain C99: `NAME_rhs(x, p, dx)`, `NAME_jacobian`, ... (see [`export`]).
    C,
    /// CasADi's external-function interface: `NAME_rhs` as a CasADi `Function` of `(x, p)`
    /// (`(x, u, p)` with inputs) with its Jacobian `jac_NAME_rhs`, and `NAME_energy`,
    /// `NAME_conserved`.
    Casadi,
}

/// The files of an export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Exported {
    /// The C prefix of every name (`NAME_rhs`, ...).
    pub name: String,
    /// `NAME.h`.
    pub header: String,
    /// `NAME.c`.
    pub source: String,
    /// The state's size N.
    pub state_len: usize,
    /// The parameters, in the order of `p`.
    pub parameters: Vec<String>,
    /// The control inputs, in the order of `u` (empty for an autonomous system).
    pub inputs: Vec<String>,
}

/// The declaration `text` (the inside of `#[euler_poincare(...)]`) as C99 source whose names
/// all start with `name` (a C identifier). `parameters` fixes the order of `p` (a compiled
/// system's struct fields); `None` takes the text's parameters in order of first use, as
/// [`crate::declare`] does.
///
/// Plain C ([`Language::C`]), with `u` (the control inputs) after `x` where the declaration
/// has `input = [..]`:
///
/// - `#define NAME_N`, `NAME_P` (and `NAME_U`, `NAME_C`: inputs, invariants), the arrays
///   `NAME_state_names`, `NAME_param_names` (`NAME_input_names`, `NAME_conserved_names`);
/// - `void NAME_rhs(const double *x, const double *p, double *dx)`;
/// - `void NAME_jacobian(const double *x, const double *p, double *J)`, `N × N` row-major;
/// - `void NAME_param_jacobian(.., double *Jp)`, `N × P` row-major, and for a controlled
///   system `void NAME_input_jacobian(const double *x, const double *u, const double *p,
///   double *B)`, `N × U`;
/// - `double NAME_energy(const double *x, const double *p)`,
///   `void NAME_conserved(const double *x, const double *p, double *out)`.
///
/// Refused, with the reason: a velocity solved at run time (the C has no linear or Newton
/// solve), a first-order Lagrangian (its flow needs the gauge's linear solve), `external(..)`
/// functions and a force that reads the time.
pub fn export(
    text: &str,
    name: &str,
    parameters: Option<&[&str]>,
    language: Language,
) -> Result<Exported, DeclareError> {
    check_c_name(name)?;
    let (decl, mut d) = front_end(text, parameters)?;
    let (header, source) = match language {
        Language::C => c_file::write(name, &decl, &mut d)?,
        Language::Casadi => casadi::write(name, &decl, &mut d)?,
    };
    let names = |ids: &[syn::Ident]| -> Vec<String> {
        ids.iter()
            .map(ep_macros_internals::checked::display_name)
            .collect()
    };
    Ok(Exported {
        name: name.to_string(),
        header,
        source,
        state_len: d.syms.state().len(),
        parameters: names(&decl.fields),
        inputs: names(&decl.inputs),
    })
}

/// The C name of a system called `name` (a file stem or a system's name): `-` and every other
/// character a C identifier cannot hold become `_`, and a leading digit gets a `_` before it.
pub fn c_name(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

fn check_c_name(name: &str) -> Result<(), DeclareError> {
    let ok = !name.is_empty()
        && !name.starts_with(|c: char| c.is_ascii_digit())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(DeclareError::at(
            Span::call_site(),
            format!("`{name}` is not a C identifier (letters, digits and `_`, not first a digit)"),
        ))
    }
}

/// The text parsed, checked and derived as the macro does, with the parameters `parameters`
/// (or the text's own) as the struct's fields; what C cannot evaluate refused.
fn front_end(
    text: &str,
    parameters: Option<&[&str]>,
) -> Result<(CheckedSystem, Derived), DeclareError> {
    let tokens = bounded_tokens(text)?;
    let cx = Ctxt::new();
    let raw = parse::parse_attr(&cx, tokens);
    let idents = match parameters {
        None => parameter_idents(&raw),
        Some(names) => {
            let mut idents = Vec::new();
            for n in names {
                check_c_name(n)?;
                idents.push(syn::Ident::new(n, Span::call_site()));
            }
            idents
        }
    };
    let item = match synthetic_item(&idents) {
        Ok(item) => item,
        Err(e) => {
            cx.finish().map_err(DeclareError::from_syn)?;
            return Err(DeclareError::from_syn(e));
        }
    };
    let decl = check::build(&cx, raw, &item);
    cx.finish().map_err(DeclareError::from_syn)?;
    let Some(decl) = decl else {
        return Err(DeclareError::at(
            Span::call_site(),
            "internal error: the checks returned no declaration and no error",
        ));
    };
    let derivation = derive::derive(&decl).map_err(DeclareError::from_syn)?;
    if let Some(f) = decl.externals.first() {
        return Err(DeclareError::at(
            f.name.span(),
            "`external(..)` functions are Rust code supplied by the struct, which exported C \
             cannot call; give the function as an expression instead",
        ));
    }
    if decl.uses_time {
        return Err(DeclareError::at(
            decl.force_span,
            "this force reads the time `t`, and the exported functions have no time argument; \
             make the time-dependent part a control input (`input = [..]`)",
        ));
    }
    let d = match derivation {
        Derivation::Regular(d) => d,
        Derivation::FirstOrder(_) => {
            return Err(DeclareError::at(
                decl.lagrangian_span,
                "this Lagrangian is first order (linear in the velocity): its flow solves the \
                 constraint K(a) xi = b(a) with the gauge at run time (a linear solve), which \
                 the exported C does not write out; only regular Lagrangians with a \
                 closed-form velocity export",
            ))
        }
    };
    if let Inverse::Solve { quadratic } = d.legendre.inverse {
        let how = if quadratic {
            "a linear solve (the Hessian in the velocity is not diagonal)"
        } else {
            "Newton's method (the Lagrangian is not quadratic in the velocity)"
        };
        return Err(DeclareError::at(
            decl.lagrangian_span,
            format!(
                "this Lagrangian's velocity is solved from mu = dl/dxi at run time by {how}, \
                 which the exported C does not write out; only closed-form velocities export"
            ),
        ));
    }
    Ok((decl, d))
}
