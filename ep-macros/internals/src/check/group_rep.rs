//! `group(names = [..], rep(e1 = [[..]], ..))` on a declared algebra: the matrices in which g is
//! written. They must give every basis element one square matrix of one size, be a
//! representation (rho([e_i, e_j]) = [rho(e_i), rho(e_j)], the check of an advected `rep(..)`)
//! and be faithful (linearly independent: otherwise g rho(xi) loses a direction of xi and the
//! group term T_e^*L_g (dL/dg) cannot see it).

use std::collections::HashMap;

use super::algebra::{format_combination, rep_failure, Built, Overflow};
use crate::checked::Matrix;
use crate::ctxt::{did_you_mean, list, Ctxt};
use crate::linalg::{self, format_matrix, Solve};
use crate::syntax::{RawGroupRep, RawMatrix};

/// rho(e_i) for every basis element, checked; `None` after reporting at the user's tokens.
pub fn build(cx: &Ctxt, raw: &RawGroupRep, built: &Built) -> Option<Vec<Matrix>> {
    let alg = &built.algebra;
    let names: Vec<String> = alg.basis.iter().map(|b| b.to_string()).collect();
    let given = assign(cx, raw, &names)?;
    let size = given[0].rows.len();
    let mut ok = true;
    for (m, name) in given.iter().zip(&names) {
        if m.rows.len() != size {
            cx.error_at(
                m.span,
                format!(
                    "rho({name}) has {} rows, but rho({}) has {size}: the matrices of a group \
                     representation are all {size}×{size}",
                    m.rows.len(),
                    names[0]
                ),
            );
            ok = false;
            continue;
        }
        if let Some(row) = m.rows.iter().find(|r| r.entries.len() != size) {
            cx.error_at(
                row.span,
                format!(
                    "expected {size} entries in this row of rho({name}), a {size}×{size} matrix; found {}",
                    row.entries.len()
                ),
            );
            ok = false;
        }
    }
    if !ok {
        return None;
    }
    let rho: Vec<Matrix> = given
        .iter()
        .map(|m| m.rows.iter().map(|r| r.entries.clone()).collect())
        .collect();
    if built.structure_ok && !is_representation(cx, raw, built, &rho, &names) {
        return None;
    }
    is_faithful(cx, raw, &rho, &names).then_some(rho)
}

/// The listed matrices in basis order; every basis element exactly once.
fn assign<'a>(cx: &Ctxt, raw: &'a RawGroupRep, names: &[String]) -> Option<Vec<&'a RawMatrix>> {
    let index: HashMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    let mut given: Vec<Option<&RawMatrix>> = vec![None; names.len()];
    let mut ok = true;
    for m in &raw.matrices {
        let el = m.element.to_string();
        match index.get(el.as_str()) {
            None => {
                cx.error_at(
                    m.element.span(),
                    format!(
                        "`{el}` is not a basis element of the declared algebra; the basis is {}{}",
                        list(names),
                        did_you_mean(&el, names.iter().map(String::as_str))
                    ),
                );
                ok = false;
            }
            Some(&i) if given[i].is_some() => {
                cx.error_at(m.element.span(), format!("rho({el}) is given twice"));
                ok = false;
            }
            Some(&i) => given[i] = Some(m),
        }
    }
    let missing: Vec<&str> = names
        .iter()
        .zip(&given)
        .filter(|(_, g)| g.is_none())
        .map(|(n, _)| n.as_str())
        .collect();
    if ok && !missing.is_empty() {
        cx.error_spanned_by(
            &raw.tokens,
            format!(
                "the group's representation must give every basis element a matrix (it must be \
                 faithful, so none is zero); missing: {}",
                list(&missing)
            ),
        );
        ok = false;
    }
    if !ok {
        return None;
    }
    given.into_iter().collect()
}

/// rho([e_i, e_j]) = [rho(e_i), rho(e_j)], reported at `rep(..)` when it fails.
fn is_representation(
    cx: &Ctxt,
    raw: &RawGroupRep,
    built: &Built,
    rho: &[Matrix],
    names: &[String],
) -> bool {
    let structure = &built.algebra.structure;
    match rep_failure(structure, rho) {
        Ok(None) => true,
        Ok(Some(f)) => {
            let (a, b) = (&names[f.i], &names[f.j]);
            cx.error_spanned_by(
                &raw.tokens,
                format!(
                    "these matrices are not a representation of the declared algebra: \
                     rho([{a}, {b}]) - [rho({a}), rho({b})] = {}, but it must be zero (here [{a}, {b}] = {})",
                    format_matrix(&f.difference),
                    format_combination(&structure[f.i][f.j], names)
                ),
            );
            false
        }
        Err(Overflow) => {
            cx.error_spanned_by(
                &raw.tokens,
                "these matrix entries are too large for exact checking",
            );
            false
        }
    }
}

/// The matrices are linearly independent; otherwise reports the first one that is a
/// combination of those before it.
fn is_faithful(cx: &Ctxt, raw: &RawGroupRep, rho: &[Matrix], names: &[String]) -> bool {
    for k in 0..rho.len() {
        let dependent = if linalg::is_zero(&rho[k]) {
            Some(format!("rho({}) = 0", names[k]))
        } else {
            match linalg::express_in_basis(&rho[..k], &rho[k]) {
                Solve::Solution(x) => Some(format!(
                    "rho({}) = rho({})",
                    names[k],
                    format_combination(&x, &names[..k])
                )),
                Solve::NotInSpan => None,
                Solve::Overflow => {
                    cx.error_spanned_by(
                        &raw.tokens,
                        "these matrix entries are too large for exact checking",
                    );
                    return false;
                }
            }
        };
        if let Some(relation) = dependent {
            cx.error_spanned_by(
                &raw.tokens,
                format!(
                    "the group's representation is not faithful: {relation}, so the matrices are \
                     linearly dependent and g rho(xi) cannot tell every velocity apart; give \
                     linearly independent matrices"
                ),
            );
            return false;
        }
    }
    true
}
