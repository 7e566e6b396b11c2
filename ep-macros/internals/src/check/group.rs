//! `group = [..]`: the group element's entries in the algebra's defining representation, row by
//! row; on a declared algebra `group(names = [..], rep(e1 = [[..]], ..))` gives the matrices of
//! a faithful representation to write g in ([`super::group_rep`]). The number of names must be
//! that of g's non-constant entries (all of a linear group's `size²`, the top `size - 1` rows of
//! an affine one, recognized by every generator's last row being zero).

use super::algebra::Built;
use crate::checked::{Group, Matrix};
use crate::ctxt::Ctxt;
use crate::syntax::{NameList, RawGroupRep};

/// Whether every generator's last row is zero: then g's last row is the constant `(0, .., 0, 1)`
/// of an affine matrix and is not part of the state.
fn is_affine(generators: &[Matrix]) -> bool {
    generators
        .iter()
        .all(|m| m.last().is_some_and(|row| row.iter().all(|v| v.is_zero())))
}

/// Check `group = [..]` against the algebra; `None` after reporting at the user's tokens.
pub fn build(cx: &Ctxt, raw: &NameList, rep: Option<&RawGroupRep>, built: &Built) -> Option<Group> {
    let alg = &built.algebra;
    let generators = match (&alg.matrices, rep) {
        (Some(defining), None) => defining.clone(),
        (None, Some(rep)) => super::group_rep::build(cx, rep, built)?,
        (Some(_), Some(rep)) => {
            cx.error_spanned_by(
                &rep.tokens,
                format!(
                    "{} has its defining representation, in which g is written: drop `rep(..)` \
                     and write `group = [..]`",
                    alg.kind.describe()
                ),
            );
            return None;
        }
        (None, None) => {
            cx.error_at(
                raw.span,
                "a declared algebra has no defining matrices to write g in: give the matrices of \
                 a faithful representation, `group(names = [g11, g12, ..], rep(e1 = [[..], ..], ..))` \
                 (g is then a matrix of their size, named row by row)",
            );
            return None;
        }
    };
    let generators = &generators;
    let size = generators.first().map_or(0, Vec::len);
    let rows = if is_affine(generators) {
        size - 1
    } else {
        size
    };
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

#[cfg(test)]
mod tests {
    use crate::ctxt::Ctxt;
    use proc_macro2::TokenStream;
    use quote::quote;

    /// `(state names, errors)` of `attr` on a struct with the field `k`.
    fn run(attr: TokenStream) -> (Option<Vec<String>>, Vec<String>) {
        let cx = Ctxt::new();
        let item: syn::Item = syn::parse2(quote!(
            struct S {
                k: f64,
            }
        ))
        .unwrap();
        let raw = crate::parse::parse_attr(&cx, attr.clone());
        let hint = crate::check::state_len_hint(&raw);
        let decl = crate::check::build(&cx, raw, &item);
        let errors = match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        };
        let names = decl.map(|d| {
            assert_eq!(hint, Some(d.state_len()));
            d.state_names()
        });
        (names, errors)
    }

    #[test]
    fn group_entries_follow_the_momenta_and_advected_components() {
        let (names, errors) = run(quote! {
            algebra = so3,
            group = [r11, r12, r13, r21, r22, r23, r31, r32, r33],
            velocity = [w1, w2, w3],
            momentum = [p1, p2, p3],
            advected(b = [b1, b2, b3], rep = vector),
            lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3) - k * r33 * b1,
        });
        assert!(errors.is_empty(), "{errors:?}");
        let names = names.unwrap();
        assert_eq!(names.len(), 15);
        assert_eq!(&names[..7], ["p1", "p2", "p3", "b1", "b2", "b3", "r11"]);
        assert_eq!(names[14], "r33");
    }

    #[test]
    fn affine_groups_leave_out_the_constant_last_row() {
        let names: Vec<syn::Ident> = (0..12).map(|i| quote::format_ident!("g{i}")).collect();
        let (state, errors) = run(quote! {
            algebra = se3,
            group = [#(#names),*],
            velocity = [w1, w2, w3, v1, v2, v3],
            momentum = [p1, p2, p3, q1, q2, q3],
            lagrangian = 0.5 * (w1 * w1 + w2 * w2 + w3 * w3 + v1 * v1 + v2 * v2 + v3 * v3) - k * g11,
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(state.unwrap().len(), 18);
        let (_, errors) = run(quote! {
            algebra = poincare,
            group = [a, b],
            velocity = [x0, x1, x2, x3, x4, x5, x6, x7, x8, x9],
            momentum = [y0, y1, y2, y3, y4, y5, y6, y7, y8, y9],
            lagrangian = x0 * x0,
        });
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].contains("has 20 group entries") && errors[0].contains("top 4 rows"),
            "{errors:?}"
        );
        let (_, errors) = run(quote! {
            algebra = so31,
            group = [a, b],
            velocity = [x0, x1, x2, x3, x4, x5],
            momentum = [y0, y1, y2, y3, y4, y5],
            lagrangian = x0 * x0,
        });
        assert!(
            errors[0].contains("has 16 group entries") && errors[0].contains("4×4 matrix"),
            "{errors:?}"
        );
    }

    #[test]
    fn the_families_write_g_in_their_defining_matrices() {
        // so(4): all of the 4×4 matrix; se(2): the top 2 rows of the 3×3 affine matrix.
        let g: Vec<syn::Ident> = (0..16).map(|i| quote::format_ident!("g{i}")).collect();
        let (state, errors) = run(quote! {
            algebra = so(4),
            group = [#(#g),*],
            velocity = [x0, x1, x2, x3, x4, x5],
            momentum = [y0, y1, y2, y3, y4, y5],
            lagrangian = 0.5 * (x0 * x0 + x1 * x1 + x2 * x2 + x3 * x3 + x4 * x4 + x5 * x5) - k * g15,
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(state.unwrap().len(), 22);
        let (state, errors) = run(quote! {
            algebra = se(2),
            group = [c, ms, x, s, c2, y],
            velocity = [w, v1, v2],
            momentum = [p, q1, q2],
            lagrangian = 0.5 * (w * w + v1 * v1 + v2 * v2) - k * y,
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(state.unwrap().len(), 9);
        let (_, errors) = run(quote! {
            algebra = se(2),
            group = [a, b],
            velocity = [w, v1, v2],
            momentum = [p, q1, q2],
            lagrangian = w * w,
        });
        assert!(
            errors[0].contains("`se(2)` has 6 group entries") && errors[0].contains("top 2 rows"),
            "{errors:?}"
        );
    }
}
