//! Advected quantities: the representation by name (`vector`, `adjoint`) or by explicit
//! matrices, its size against the number of components, and the representation property
//! rho([e_i, e_j]) = [rho(e_i), rho(e_j)].

use std::collections::HashMap;

use super::algebra::{format_combination, rep_failure, Built, Overflow};
use crate::builtins;
use crate::checked::{Advected, Matrix, Representation};
use crate::ctxt::{did_you_mean, list, Ctxt};
use crate::linalg::{self, format_matrix};
use crate::syntax::{RawAdvected, RawMatrix, RawRep};

const REPS: &[&str] = &["vector", "adjoint"];

/// Check one advected quantity and build its representation; `None` after reporting.
pub fn build(cx: &Ctxt, raw: &RawAdvected, built: &Built) -> Option<Advected> {
    let alg = &built.algebra;
    let name = &raw.name;
    let d = raw.components.names.len();
    if d == 0 {
        cx.error_at(
            raw.components.span,
            format!("the advected quantity `{name}` has no components; list them, e.g. `{name} = [a1, a2, a3]`"),
        );
        return None;
    }
    let alg_name = alg.kind.describe();
    let (representation, rep) = match &raw.rep {
        RawRep::Named(rep) => {
            let text = rep.to_string();
            let (kind, rho, space) = match text.as_str() {
                "vector" => match built.builtin {
                    Some(b) => (
                        Representation::Vector,
                        b.vector(),
                        b.vector_space.to_string(),
                    ),
                    None => {
                        cx.error_at(
                            rep.span(),
                            "`rep = vector` is defined for the built-in algebras only; for a declared \
                             algebra use `rep = adjoint` or give the matrices: `rep(e1 = [[..], ..], ..)`",
                        );
                        return None;
                    }
                },
                "adjoint" => (
                    Representation::Adjoint,
                    builtins::adjoint_rep(&alg.structure),
                    "the algebra itself".to_string(),
                ),
                _ => {
                    cx.error_at(
                        rep.span(),
                        format!(
                            "unknown representation `{text}`; use `rep = vector`, `rep = adjoint` or explicit \
                             matrices `rep(e1 = [[..], ..], ..)`{}",
                            did_you_mean(&text, REPS.iter().copied())
                        ),
                    );
                    return None;
                }
            };
            let dim = rho.first().map_or(0, Vec::len);
            if dim != d {
                cx.error_at(
                    raw.components.span,
                    format!(
                        "`rep = {text}` of {alg_name} acts on {space}, of dimension {dim}, so `{name}` needs \
                         {dim} components; found {d}"
                    ),
                );
                return None;
            }
            (kind, rho)
        }
        RawRep::Explicit { tokens, matrices } => {
            let rho = explicit(cx, raw, matrices, built)?;
            if built.structure_ok {
                match rep_failure(&alg.structure, &rho) {
                    Ok(None) => {}
                    Ok(Some(f)) => {
                        let names: Vec<String> = alg.basis.iter().map(|b| b.to_string()).collect();
                        let (a, b) = (&names[f.i], &names[f.j]);
                        cx.error_spanned_by(
                            tokens,
                            format!(
                                "these matrices are not a representation of {alg_name}: \
                                 rho([{a}, {b}]) - [rho({a}), rho({b})] = {}, but it must be zero, since \
                                 rho([e_i, e_j]) = rho(e_i) rho(e_j) - rho(e_j) rho(e_i) for every pair \
                                 (here [{a}, {b}] = {})",
                                format_matrix(&f.difference),
                                format_combination(&alg.structure[f.i][f.j], &names)
                            ),
                        );
                        return None;
                    }
                    Err(Overflow) => {
                        cx.error_spanned_by(
                            tokens,
                            "these matrix entries are too large for exact checking",
                        );
                        return None;
                    }
                }
            }
            (Representation::Explicit, rho)
        }
    };
    Some(Advected {
        name: name.clone(),
        components: raw.components.names.clone(),
        representation,
        rep,
    })
}

/// rho(e_i) for every basis element from `rep(e1 = .., ..)`, unlisted ones zero.
fn explicit(
    cx: &Ctxt,
    raw: &RawAdvected,
    matrices: &[RawMatrix],
    built: &Built,
) -> Option<Vec<Matrix>> {
    let alg = &built.algebra;
    let name = &raw.name;
    let d = raw.components.names.len();
    let names: Vec<String> = alg.basis.iter().map(|b| b.to_string()).collect();
    let index: HashMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    let mut rho = vec![linalg::zeros(d, d); alg.dim()];
    let mut given: Vec<Option<&RawMatrix>> = vec![None; alg.dim()];
    let mut ok = true;
    for m in matrices {
        let el = m.element.to_string();
        let Some(&i) = index.get(el.as_str()) else {
            cx.error_at(
                m.element.span(),
                format!(
                    "`{el}` is not a basis element of {}; the basis is {}{}",
                    alg.kind.describe(),
                    list(&names),
                    did_you_mean(&el, names.iter().map(String::as_str))
                ),
            );
            ok = false;
            continue;
        };
        if given[i].is_some() {
            cx.error_at(m.element.span(), format!("rho({el}) is given twice"));
            ok = false;
            continue;
        }
        given[i] = Some(m);
    }
    if !ok {
        return None;
    }
    let listed: Vec<&RawMatrix> = given.iter().flatten().copied().collect();
    // One consistent wrong size across several matrices is one mistake: say so once, at the
    // component list, rather than at every matrix.
    let square_size = |m: &RawMatrix| {
        let rows = m.rows.len();
        m.rows
            .iter()
            .all(|r| r.entries.len() == rows)
            .then_some(rows)
    };
    if listed.len() >= 2 {
        if let Some(s) = square_size(listed[0]) {
            if s != d && listed.iter().all(|m| square_size(m) == Some(s)) {
                cx.error_at(
                    raw.components.span,
                    format!(
                        "the matrices of `rep(..)` are {s}×{s}, so `{name}` needs {s} components; found {d}"
                    ),
                );
                return None;
            }
        }
    }
    for (i, m) in given.iter().enumerate() {
        let Some(m) = m else { continue };
        if m.rows.len() != d {
            cx.error_at(
                m.span,
                format!(
                    "expected a {d}×{d} matrix for rho({}), since `{name}` has {d} components; found {} row{}",
                    names[i],
                    m.rows.len(),
                    if m.rows.len() == 1 { "" } else { "s" }
                ),
            );
            ok = false;
            continue;
        }
        for (r, row) in m.rows.iter().enumerate() {
            if row.entries.len() != d {
                cx.error_at(
                    row.span,
                    format!(
                        "expected {d} entries in this row of rho({}), a {d}×{d} matrix since `{name}` has {d} \
                         components; found {}",
                        names[i],
                        row.entries.len()
                    ),
                );
                ok = false;
                break;
            }
            rho[i][r].clone_from(&row.entries);
        }
    }
    ok.then_some(rho)
}
