//! `group = [..]`: the group element's entries in the algebra's defining representation, row by
//! row. Only an algebra with defining matrices (the built-ins) has a group element to name; the
//! number of names must be that of g's non-constant entries (all of a linear group's `size²`,
//! the top `size - 1` rows of an affine one).

use super::algebra::Built;
use crate::ctxt::Ctxt;
use crate::model::{Group, Matrix};
use crate::parse::NameList;

/// Whether every generator's last row is zero: then g's last row is the constant `(0, .., 0, 1)`
/// of an affine matrix and is not part of the state.
fn is_affine(generators: &[Matrix]) -> bool {
    generators
        .iter()
        .all(|m| m.last().is_some_and(|row| row.iter().all(|v| v.is_zero())))
}

/// Check `group = [..]` against the algebra; `None` after reporting at the user's tokens.
pub fn build(cx: &Ctxt, raw: &NameList, built: &Built) -> Option<Group> {
    let alg = &built.algebra;
    let Some(generators) = &alg.matrices else {
        cx.error_at(
            raw.span,
            format!(
                "`group = [..]` names the entries of g in the algebra's defining matrix representation, \
                 and {} has none: group dependence needs a built-in algebra (so3, se3, so31, poincare)",
                alg.kind.describe()
            ),
        );
        return None;
    };
    let size = generators.first().map_or(0, Vec::len);
    let rows = if is_affine(generators) { size - 1 } else { size };
    let expected = rows * size;
    let found = raw.names.len();
    if found != expected {
        let shape = if rows == size {
            format!("the {size}×{size} matrix g")
        } else {
            format!(
                "the top {rows} rows of the {size}×{size} affine matrix g (its last row is the constant 0 .. 0 1)"
            )
        };
        cx.error_at(
            raw.span,
            format!(
                "`group` lists {found} name{}, but {} has {expected} group entries: name {shape} row by row",
                if found == 1 { "" } else { "s" },
                alg.kind.describe(),
            ),
        );
        return None;
    }
    Some(Group {
        names: raw.names.clone(),
        rows,
        size,
        generators: generators.clone(),
    })
}
