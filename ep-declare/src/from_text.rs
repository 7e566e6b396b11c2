//! [`declare`]: the attribute text through the macro's own pipeline (limits, parse, checks,
//! derivation), then the tapes.

use std::collections::BTreeMap;
use std::str::FromStr;
use std::sync::Arc;

use ep_macros_internals::checked::{display_name, CheckedSystem};
use ep_macros_internals::ctxt::{did_you_mean, list, Ctxt};
use ep_macros_internals::derive::{self, Derivation, FirstOrderDerived};
use ep_macros_internals::{check, idents, limits, parse};
use proc_macro2::{Span, TokenStream};

use crate::backend::Backend;
use crate::cache;
use crate::compile::compile;
use crate::declaration::{Body, Declaration, FirstOrderBody};
use crate::error::DeclareError;
use crate::first_order::compile_first_order;
use crate::info::Meta;
use crate::interned::interned;
use crate::parameters::{parameter_idents, synthetic_item};
use crate::velocity::MAX_NEWTON_DIM;

/// Parse, check and derive `text` (the inside of `#[euler_poincare(...)]`) with the parameter
/// values `params`, and compile its equations into tapes.
///
/// Names the expressions use that the attribute does not declare are the parameters (the
/// macro's struct fields); each needs a finite value in `params`, and `params` may name no
/// others. Every error is the check's message at its position in `text`.
///
/// ```
/// use std::collections::BTreeMap;
/// let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
///             lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3),
///             conserved(casimir = p1 * p1 + p2 * p2 + p3 * p3)";
/// let params = BTreeMap::from([("i1".to_string(), 1.0), ("i2".to_string(), 2.0), ("i3".to_string(), 3.0)]);
/// let body = ep_declare::declare(text, &params)?;
/// assert_eq!(body.parameter_names(), ["i1", "i2", "i3"]);
/// // dp/dt = p × w with w = (p1/i1, p2/i2, p3/i3): at p = (1, 1, 1), dp1/dt = 1/3 - 1/2.
/// let rate = body.rhs(&[1.0, 1.0, 1.0])?;
/// assert!((rate[0] - (1.0 / 3.0 - 0.5)).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn declare(text: &str, params: &BTreeMap<String, f64>) -> Result<Declaration, DeclareError> {
    declare_with(text, params, Backend::from_env())
}

/// [`declare`] evaluated by `backend` (native code when it can be made here, else the tape:
/// see [`Declaration::backend`]), whatever `EP_JIT` says.
pub fn declare_with(
    text: &str,
    params: &BTreeMap<String, f64>,
    backend: Backend,
) -> Result<Declaration, DeclareError> {
    if let Some(d) = cache::lookup(text, params, backend) {
        return Ok(d);
    }
    let d = declare_uncached(text, params, backend)?;
    cache::insert(text, backend, &d);
    Ok(d)
}

/// [`declare_with`] without the cache.
fn declare_uncached(
    text: &str,
    params: &BTreeMap<String, f64>,
    backend: Backend,
) -> Result<Declaration, DeclareError> {
    let tokens = bounded_tokens(text)?;
    let cx = Ctxt::new();
    let raw = parse::parse_attr(&cx, tokens);
    let idents = parameter_idents(&raw);
    let item = match synthetic_item(&idents) {
        Ok(item) => item,
        Err(e) => {
            // Report the parse errors first, if any: they explain the odd names.
            cx.finish().map_err(DeclareError::from_syn)?;
            return Err(DeclareError::from_syn(e));
        }
    };
    let decl = check::build(&cx, raw, &item);
    cx.finish().map_err(DeclareError::from_syn)?;
    let Some(mut decl) = decl else {
        return Err(DeclareError::at(
            Span::call_site(),
            "internal error: the checks returned no declaration and no error",
        ));
    };
    decl.declaration = text.to_string();
    // A missing value first: it is most often a misspelt symbol, which explains what the
    // derivation would report next.
    let values = parameter_values(&idents, params, &decl)?;
    let derivation = derive::derive(&decl).map_err(DeclareError::from_syn)?;
    // What the macro accepts but the run-time path cannot evaluate, refused once the
    // declaration has passed every check and proof (so its own errors come first, as in the
    // macro).
    if let Some(f) = decl.externals.first() {
        return Err(DeclareError::at(
            f.name.span(),
            "`external(..)` functions are supplied at run time by the struct of a \
             #[euler_poincare] declaration (ep_core::ExternalFunctions), which a run-time \
             declaration does not have; give the function as an expression instead",
        ));
    }
    if decl.is_controlled() {
        return Err(DeclareError::at(
            decl.force_span,
            "this force reads control inputs or the time `t`, which makes the system an \
             ep_core::ControlSystem closed by a control law; the run-time path evaluates \
             autonomous systems only, so declare it with #[euler_poincare] on a struct",
        ));
    }
    let mut d = match derivation {
        Derivation::Regular(d) => d,
        Derivation::FirstOrder(d) => return first_order(&decl, d, values, backend),
    };
    if let (Some(ep_core::LegendreInversion::Newton), true) =
        (newton_kind(&d), decl.algebra.dim() > MAX_NEWTON_DIM)
    {
        return Err(DeclareError::at(
            decl.lagrangian_span,
            format!(
                "this Lagrangian's velocity is solved by Newton's method at run time, which the \
                 run-time path supports for algebras of dimension up to {MAX_NEWTON_DIM}; this \
                 one has dimension {}",
                decl.algebra.dim()
            ),
        ));
    }
    let meta = Meta::new(&decl, &d);
    let compiled = compile(&decl, &mut d).map_err(|m| DeclareError::at(decl.lagrangian_span, m))?;
    let specialized = compiled.specialize(&values);
    // Native code for the generic tapes, which read the parameter values at run time: one
    // compilation serves every value of the parameters.
    let (generic, backend) = match backend {
        Backend::Native => match compiled.with_native() {
            Ok(native) => (native, Backend::Native),
            Err(_) => (compiled, Backend::Tape),
        },
        Backend::Tape => (compiled, Backend::Tape),
    };
    Ok(Declaration {
        body: Body::Regular {
            compiled: Arc::new(specialized),
            generic: Arc::new(generic),
        },
        meta: Arc::new(meta),
        params: values,
        backend,
    })
}

/// The declaration of a first-order Lagrangian: its tapes, and its flow at its run-time sizes
/// (see `FirstOrderBody::flow`).
fn first_order(
    decl: &CheckedSystem,
    mut d: FirstOrderDerived,
    values: Vec<f64>,
    backend: Backend,
) -> Result<Declaration, DeclareError> {
    // The flow carries the group matrix unless the Lagrangian depends on g, which is then in
    // the configuration (ep_core::FirstOrderFlow's G = 0).
    let flow_group = if decl.group_names().is_empty() {
        decl.algebra
            .matrices
            .as_ref()
            .and_then(|ms| ms.first())
            .map_or(0, Vec::len)
    } else {
        0
    };
    let meta = Arc::new(Meta::first_order(decl, &mut d, flow_group));
    let compiled =
        compile_first_order(&mut d).map_err(|m| DeclareError::at(decl.lagrangian_span, m))?;
    let gauge: Vec<(usize, f64)> = decl
        .gauge
        .iter()
        .map(|g| (g.index, g.value.to_f64()))
        .collect();
    let body = FirstOrderBody::new(
        Arc::new(compiled),
        meta.clone(),
        interned(format!("{gauge:?}"), || gauge.clone()).as_slice(),
        flow_group,
        &values,
        backend,
    );
    Ok(Declaration {
        backend: body.backend,
        body: Body::FirstOrder(body),
        meta,
        params: values,
    })
}

/// The parameters `text` needs values for, in order of first use (the names its expressions
/// use that it does not declare); an error only if the text does not parse.
///
/// ```
/// let text = "algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
///             lagrangian = 0.5 * (a * w1 * w1 + b * w2 * w2 + a * w3 * w3)";
/// assert_eq!(ep_declare::parameters(text)?, ["a", "b"]);
/// # Ok::<(), ep_declare::DeclareError>(())
/// ```
pub fn parameters(text: &str) -> Result<Vec<String>, DeclareError> {
    let tokens = bounded_tokens(text)?;
    let cx = Ctxt::new();
    let raw = parse::parse_attr(&cx, tokens);
    cx.finish().map_err(DeclareError::from_syn)?;
    Ok(parameter_idents(&raw).iter().map(display_name).collect())
}

/// The longest declaration text [`declare`] reads, in bytes. The macro's bounds start at the
/// tokens (`ep_macros_internals::limits`); text arrives before there are tokens, and a text of
/// comments or white space alone would make the lexer's work unbounded. A megabyte holds the
/// largest declaration the token bound allows, with long names and comments.
pub const MAX_TEXT_BYTES: usize = 1 << 20;

/// The tokens of `text` within the macro's size limits, raw identifiers normalized (as the
/// macro's `expand` does before parsing).
pub(crate) fn bounded_tokens(text: &str) -> Result<TokenStream, DeclareError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(DeclareError {
            message: format!(
                "the declaration is {} bytes long; at most MAX_TEXT_BYTES = {MAX_TEXT_BYTES} \
                 bytes are read (ep_declare::MAX_TEXT_BYTES)",
                text.len()
            ),
            line: 1,
            column: 1,
            more: Vec::new(),
        });
    }
    let tokens = TokenStream::from_str(text).map_err(|e| {
        DeclareError::at(
            e.span(),
            format!("the declaration is not valid Rust tokens: {e}"),
        )
    })?;
    limits::check_tokens(&tokens).map_err(DeclareError::from_syn)?;
    Ok(idents::unraw_tokens(tokens))
}

fn newton_kind(d: &derive::Derived) -> Option<ep_core::LegendreInversion> {
    match d.legendre.inverse {
        derive::Inverse::Solve { quadratic: false } => Some(ep_core::LegendreInversion::Newton),
        _ => None,
    }
}

/// The values of the parameters `idents` from `params`: each present and finite, and no
/// value for a name that is not a parameter.
fn parameter_values(
    idents: &[syn::Ident],
    params: &BTreeMap<String, f64>,
    decl: &CheckedSystem,
) -> Result<Vec<f64>, DeclareError> {
    let names: Vec<String> = idents.iter().map(display_name).collect();
    let mut symbols = decl.state_names();
    symbols.extend(decl.velocity.iter().map(display_name));
    for (name, &value) in params {
        if !names.contains(name) {
            return Err(DeclareError::at(
                Span::call_site(),
                format!(
                    "`params` gives a value for `{name}`, which the declaration does not use; \
                     its parameters are {}{}",
                    list(&names),
                    did_you_mean(name, names.iter().map(String::as_str))
                ),
            ));
        }
        if !value.is_finite() {
            return Err(DeclareError::at(
                Span::call_site(),
                format!("the parameter `{name}` = {value} must be finite"),
            ));
        }
    }
    idents
        .iter()
        .zip(&names)
        .map(|(id, name)| {
            params.get(name).copied().ok_or_else(|| {
                DeclareError::at(
                    id.span(),
                    format!(
                        "`{name}` is not a declared velocity, momentum, advected or group name, so \
                         it is a parameter, and `params` gives it no value (the parameters are {}){}",
                        list(&names),
                        did_you_mean(name, symbols.iter().map(String::as_str))
                    ),
                )
            })
        })
        .collect()
}
