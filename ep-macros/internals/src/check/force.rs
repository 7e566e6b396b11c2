//! `force = [EXPR, ..]`: one body-frame force component per momentum component, lowered like
//! every other expression; a list of the wrong length is one error at the list.

use super::expr::{Context, Lowerer};
use crate::checked::Ast;
use crate::ctxt::{list, Ctxt};
use crate::syntax::RawForce;

/// The lowered force (empty without `force = ..`), or `None` after reporting its errors.
pub fn lower(
    cx: &Ctxt,
    lowerer: &Lowerer<'_>,
    raw: Option<&RawForce>,
    momentum: &[syn::Ident],
) -> Option<Vec<Ast>> {
    let Some(raw) = raw else {
        return Some(Vec::new());
    };
    if raw.components.len() != momentum.len() {
        cx.error_at(
            raw.span,
            format!(
                "`force` lists {} expressions, but there are {} momentum components ({}): \
                 give one force component per momentum component, in the same order (0 for none)",
                raw.components.len(),
                momentum.len(),
                list(&momentum.iter().map(ToString::to_string).collect::<Vec<_>>())
            ),
        );
        return None;
    }
    let lowered: Vec<Option<Ast>> = raw
        .components
        .iter()
        .map(|e| lowerer.lower(e, Context::Force))
        .collect();
    lowered.into_iter().collect()
}
