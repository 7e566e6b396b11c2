//! The algebra: built-in lookup, or a declared basis with brackets (linear right sides,
//! antisymmetry implied, conflicts rejected), then the Jacobi identity; and the representation
//! property, which needs only the structure constants.

use std::collections::HashMap;

use syn::spanned::Spanned;

use crate::builtins;
use crate::checked::{Algebra, AlgebraKind, Matrix};
use crate::ctxt::{did_you_mean, list, Ctxt};
use crate::linalg;
use crate::parse::literal_value;
use crate::rational::Rational;
use crate::syntax::{RawAlgebra, RawBracket};

/// Structure constants `c[i][j][k]`.
pub type Structure = Vec<Vec<Vec<Rational>>>;

/// An intermediate number left `i128` (only for absurd user coefficients).
#[derive(Debug, PartialEq, Eq)]
pub struct Overflow;

/// A failing Jacobi triple.
#[derive(Debug, PartialEq)]
pub struct JacobiFailure {
    /// The basis indices `(i, j, k)`, `i < j < k`.
    pub triple: (usize, usize, usize),
    /// `[e_i, [e_j, e_k]] + [e_j, [e_k, e_i]] + [e_k, [e_i, e_j]]` in the basis.
    pub result: Vec<Rational>,
}

/// A failing pair of the representation property.
#[derive(Debug, PartialEq)]
pub struct RepFailure {
    /// First basis index.
    pub i: usize,
    /// Second basis index.
    pub j: usize,
    /// `rho([e_i, e_j]) - [rho(e_i), rho(e_j)]`, nonzero.
    pub difference: Matrix,
}

/// The first triple violating the Jacobi identity, if any.
pub fn jacobi_failure(c: &[Vec<Vec<Rational>>]) -> Result<Option<JacobiFailure>, Overflow> {
    let n = c.len();
    // [e_a, [e_b, e_d]] = sum_l c_bd^l sum_m c_al^m e_m
    let nested = |a: usize, b: usize, d: usize| -> Result<Vec<Rational>, Overflow> {
        let mut out = vec![Rational::ZERO; n];
        for (l, &x) in c[b][d].iter().enumerate() {
            if x.is_zero() {
                continue;
            }
            for (m, o) in out.iter_mut().enumerate() {
                let t = x.checked_mul(c[a][l][m]).ok_or(Overflow)?;
                *o = o.checked_add(t).ok_or(Overflow)?;
            }
        }
        Ok(out)
    };
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let a = nested(i, j, k)?;
                let b = nested(j, k, i)?;
                let d = nested(k, i, j)?;
                let mut sum = Vec::with_capacity(n);
                for m in 0..n {
                    let s = a[m]
                        .checked_add(b[m])
                        .and_then(|s| s.checked_add(d[m]))
                        .ok_or(Overflow)?;
                    sum.push(s);
                }
                if sum.iter().any(|x| !x.is_zero()) {
                    return Ok(Some(JacobiFailure {
                        triple: (i, j, k),
                        result: sum,
                    }));
                }
            }
        }
    }
    Ok(None)
}

/// The first pair `(i, j)`, `i < j`, with `rho([e_i, e_j]) != [rho(e_i), rho(e_j)]`, if any.
/// `rho` has one square matrix per basis element, all of one size.
pub fn rep_failure(
    c: &[Vec<Vec<Rational>>],
    rho: &[Matrix],
) -> Result<Option<RepFailure>, Overflow> {
    let n = c.len();
    let d = rho.first().map_or(0, Vec::len);
    for i in 0..n {
        for j in i + 1..n {
            let lhs = linalg::combination(&c[i][j], rho, d).ok_or(Overflow)?;
            let rhs = linalg::commutator(&rho[i], &rho[j]).ok_or(Overflow)?;
            let difference = linalg::sub(&lhs, &rhs).ok_or(Overflow)?;
            if !linalg::is_zero(&difference) {
                return Ok(Some(RepFailure { i, j, difference }));
            }
        }
    }
    Ok(None)
}

/// `2 e1 - 1/2 e3`, or `0`.
pub fn format_combination(coeffs: &[Rational], names: &[String]) -> String {
    let mut out = String::new();
    for (c, name) in coeffs.iter().zip(names) {
        if c.is_zero() {
            continue;
        }
        let mag = c.abs();
        let term = if mag.is_one() {
            name.clone()
        } else {
            format!("{mag} {name}")
        };
        if out.is_empty() {
            if c.is_negative() {
                out.push('-');
            }
        } else {
            out.push_str(if c.is_negative() { " - " } else { " + " });
        }
        out.push_str(&term);
    }
    if out.is_empty() {
        "0".to_string()
    } else {
        out
    }
}

/// The algebra and whether its structure constants can be trusted by later checks (false after
/// a bracket or Jacobi error, so the representation check does not pile on).
pub struct Built {
    /// The algebra.
    pub algebra: Algebra,
    /// The built-in it came from.
    pub builtin: Option<&'static builtins::Builtin>,
    /// Whether the brackets were consistent and satisfy Jacobi.
    pub structure_ok: bool,
}

/// The built-in `b`, its algebra made at `span`.
fn from_builtin(
    cx: &Ctxt,
    b: &'static builtins::Builtin,
    span: proc_macro2::Span,
) -> Option<Built> {
    match b.algebra(span) {
        Ok(algebra) => Some(Built {
            algebra,
            builtin: Some(b),
            structure_ok: true,
        }),
        Err(msg) => {
            cx.error_at(span, msg);
            None
        }
    }
}

/// `; did you mean `so(4)`?` for `so4` (and `so`, `se12`, ..), which name a family member
/// without its parentheses.
fn family_hint(text: &str) -> Option<String> {
    let (family, digits) = text.split_at(text.len().min(2));
    if family != "so" && family != "se" {
        return None;
    }
    if digits.is_empty() {
        return Some(format!(
            "; `{family}` needs its size: `{family}(N)`, e.g. `{family}(4)`"
        ));
    }
    let n: u64 = digits.parse().ok()?;
    Some(format!("; did you mean `{family}({n})`?"))
}

/// Build and check the algebra; `None` if even its dimension is unknown (unknown built-in).
pub fn build(cx: &Ctxt, raw: &RawAlgebra) -> Option<Built> {
    match raw {
        RawAlgebra::Builtin(name) => {
            let text = name.to_string();
            let Some(b) = builtins::lookup(&text) else {
                let names = builtins::names();
                let hint = family_hint(&text)
                    .unwrap_or_else(|| did_you_mean(&text, names.iter().copied()));
                cx.error_at(
                    name.span(),
                    format!(
                        "unknown algebra `{text}`; the built-in algebras are {}, or declare one with \
                         `algebra(basis = [e1, e2, ..], brackets = [[e1, e2] = .., ..])`{hint}",
                        list(&names),
                    ),
                );
                return None;
            };
            from_builtin(cx, b, name.span())
        }
        RawAlgebra::Family { name, size } => {
            let text = name.to_string();
            let n = size.base10_parse::<u64>().ok();
            let found = match n {
                Some(n) => builtins::family(&text, n),
                None => Err(builtins::FamilyError::TooLarge),
            };
            match found {
                Ok(b) => from_builtin(cx, b, name.span()),
                Err(builtins::FamilyError::UnknownFamily) => {
                    cx.error_at(
                        name.span(),
                        format!(
                            "unknown family of algebras `{text}(..)`; the built-in families are {}, \
                             the fixed built-ins {}{}",
                            list(builtins::FAMILIES),
                            list(&builtins::BUILTINS.iter().map(|b| b.name).collect::<Vec<_>>()),
                            did_you_mean(&text, ["so", "se"]),
                        ),
                    );
                    None
                }
                Err(builtins::FamilyError::TooSmall) => {
                    cx.error_at(
                        size.span(),
                        format!(
                            "`{text}(N)` is built in for N ≥ 2 (so(1) is the zero algebra); found {size}"
                        ),
                    );
                    None
                }
                Err(builtins::FamilyError::TooLarge) => {
                    let max = crate::limits::MAX_BUILTIN_N;
                    cx.error_at(
                        size.span(),
                        format!(
                            "`{text}(N)` is built in for N ≤ MAX_BUILTIN_N = {max}, the bound on the \
                             size of a built-in family (its structure constants are held dense); \
                             found {size}"
                        ),
                    );
                    None
                }
            }
        }
        RawAlgebra::Declared {
            tokens,
            basis,
            brackets,
        } => {
            let span = tokens.span();
            if basis.names.is_empty() {
                cx.error_at(
                    basis.span,
                    "the algebra has an empty basis: a Lie algebra needs at least one basis element, \
                     e.g. `basis = [e1, e2, e3]`",
                );
                return None;
            }
            let mut index: HashMap<String, usize> = HashMap::new();
            let mut ok = true;
            for b in &basis.names {
                let s = b.to_string();
                if index.contains_key(&s) {
                    cx.error_at(
                        b.span(),
                        format!("the basis element `{s}` is listed twice; basis elements must be distinct"),
                    );
                    ok = false;
                } else {
                    let next = index.len();
                    index.insert(s, next);
                }
            }
            let n = index.len();
            let names: Vec<String> = basis
                .names
                .iter()
                .map(|b| b.to_string())
                .filter({
                    let mut seen = std::collections::HashSet::new();
                    move |s| seen.insert(s.clone())
                })
                .collect();
            let basis_idents: Vec<syn::Ident> = {
                let mut seen = std::collections::HashSet::new();
                basis
                    .names
                    .iter()
                    .filter(|b| seen.insert(b.to_string()))
                    .cloned()
                    .collect()
            };
            let mut c: Structure = vec![vec![vec![Rational::ZERO; n]; n]; n];
            // Where each (unordered) pair was declared, to report conflicts and Jacobi failures.
            let mut declared: HashMap<(usize, usize), usize> = HashMap::new();
            for (bi, br) in brackets.iter().enumerate() {
                let Some((i, j, value)) = bracket_value(cx, br, &index, &names) else {
                    ok = false;
                    continue;
                };
                if i == j {
                    if value.iter().any(|x| !x.is_zero()) {
                        cx.error_spanned_by(
                            &br.rhs,
                            format!(
                                "conflicting bracket: [{0}, {0}] = 0 by antisymmetry, but it is declared as {1}",
                                names[i],
                                format_combination(&value, &names)
                            ),
                        );
                        ok = false;
                    }
                    continue;
                }
                let key = (i.min(j), i.max(j));
                if let Some(&prev) = declared.get(&key) {
                    // Antisymmetry: the stored c[i][j] must equal the new value.
                    if c[i][j] != value {
                        let p = &brackets[prev];
                        cx.error_spanned_by(
                            &br.tokens,
                            format!(
                                "conflicting brackets: `{}` was declared before, so by antisymmetry \
                                 [{}, {}] = {}, not {}",
                                p.tokens,
                                names[i],
                                names[j],
                                format_combination(&c[i][j], &names),
                                format_combination(&value, &names)
                            ),
                        );
                        ok = false;
                    }
                    continue;
                }
                declared.insert(key, bi);
                let neg: Option<Vec<Rational>> = value.iter().map(|x| x.checked_neg()).collect();
                let Some(neg) = neg else {
                    cx.error_spanned_by(
                        &br.rhs,
                        "this coefficient is too large for exact checking",
                    );
                    ok = false;
                    continue;
                };
                c[i][j] = value;
                c[j][i] = neg;
            }
            let algebra = Algebra {
                kind: AlgebraKind::Declared,
                span,
                basis: basis_idents,
                structure: c,
                matrices: None,
            };
            if ok {
                match jacobi_failure(&algebra.structure) {
                    Ok(None) => {}
                    Ok(Some(f)) => {
                        let (i, j, k) = f.triple;
                        let (a, b, d) = (&names[i], &names[j], &names[k]);
                        let msg = format!(
                            "the brackets violate the Jacobi identity for ({a}, {b}, {d}): \
                             [{a}, [{b}, {d}]] + [{b}, [{d}, {a}]] + [{d}, [{a}, {b}]] = {}, but it must be 0",
                            format_combination(&f.result, &names)
                        );
                        // Point at the first declared bracket within the failing triple.
                        let within = |br: &RawBracket| {
                            let l = index.get(&br.left.to_string());
                            let r = index.get(&br.right.to_string());
                            matches!((l, r), (Some(l), Some(r)) if [i, j, k].contains(l) && [i, j, k].contains(r) && l != r)
                        };
                        match brackets.iter().find(|br| within(br)) {
                            Some(br) => cx.error_spanned_by(&br.tokens, msg),
                            None => cx.error_at(span, msg),
                        }
                        ok = false;
                    }
                    Err(Overflow) => {
                        cx.error_at(
                            span,
                            "the structure constants are too large for exact checking",
                        );
                        ok = false;
                    }
                }
            }
            Some(Built {
                algebra,
                builtin: None,
                structure_ok: ok,
            })
        }
    }
}

/// `(i, j, coefficients)` of a declared bracket, or `None` after reporting.
fn bracket_value(
    cx: &Ctxt,
    br: &RawBracket,
    index: &HashMap<String, usize>,
    names: &[String],
) -> Option<(usize, usize, Vec<Rational>)> {
    let lookup = |id: &syn::Ident| -> Option<usize> {
        let s = id.to_string();
        match index.get(&s) {
            Some(&i) => Some(i),
            None => {
                cx.error_at(
                    id.span(),
                    format!(
                        "unknown basis element `{s}` in a bracket; the basis is {}{}",
                        list(names),
                        did_you_mean(&s, names.iter().map(String::as_str))
                    ),
                );
                None
            }
        }
    };
    let i = lookup(&br.left);
    let j = lookup(&br.right);
    let (i, j) = (i?, j?);
    match linear(&br.rhs, index, names) {
        Ok(Linear { coeffs, constant }) => {
            if !constant.is_zero() {
                cx.error_spanned_by(
                    &br.rhs,
                    format!(
                        "a bracket's value is a linear combination of basis elements such as \
                         `2 * e3 - e1 / 2` (or `0`); it cannot have the constant term {constant}"
                    ),
                );
                return None;
            }
            Some((i, j, coeffs))
        }
        Err(e) => {
            cx.syn_error(e);
            None
        }
    }
}

/// A linear form in the basis plus a constant.
struct Linear {
    coeffs: Vec<Rational>,
    constant: Rational,
}

impl Linear {
    fn is_constant(&self) -> bool {
        self.coeffs.iter().all(|c| c.is_zero())
    }

    fn map(&self, f: impl Fn(Rational) -> Option<Rational>) -> Option<Linear> {
        Some(Linear {
            coeffs: self.coeffs.iter().map(|&c| f(c)).collect::<Option<_>>()?,
            constant: f(self.constant)?,
        })
    }

    fn zip(
        &self,
        o: &Linear,
        f: impl Fn(Rational, Rational) -> Option<Rational>,
    ) -> Option<Linear> {
        Some(Linear {
            coeffs: self
                .coeffs
                .iter()
                .zip(&o.coeffs)
                .map(|(&a, &b)| f(a, b))
                .collect::<Option<_>>()?,
            constant: f(self.constant, o.constant)?,
        })
    }
}

/// Evaluate a bracket's right side as a linear combination.
fn linear(e: &syn::Expr, index: &HashMap<String, usize>, names: &[String]) -> syn::Result<Linear> {
    let n = names.len();
    let overflow =
        || syn::Error::new_spanned(e, "this coefficient is too large for exact checking");
    let form = "a bracket's value is a linear combination of basis elements with rational \
                coefficients, such as `2 * e3 - e1 / 2`";
    match e {
        syn::Expr::Lit(l) => Ok(Linear {
            coeffs: vec![Rational::ZERO; n],
            constant: literal_value(&l.lit)?,
        }),
        syn::Expr::Path(p) => {
            let Some(id) = p.path.get_ident() else {
                return Err(syn::Error::new_spanned(
                    p,
                    format!("expected a basis element; {form}"),
                ));
            };
            let s = id.to_string();
            match index.get(&s) {
                Some(&i) => {
                    let mut coeffs = vec![Rational::ZERO; n];
                    coeffs[i] = Rational::ONE;
                    Ok(Linear {
                        coeffs,
                        constant: Rational::ZERO,
                    })
                }
                None => Err(syn::Error::new(
                    id.span(),
                    format!(
                        "unknown basis element `{s}`; the basis is {}{}",
                        list(names),
                        did_you_mean(&s, names.iter().map(String::as_str))
                    ),
                )),
            }
        }
        syn::Expr::Paren(p) => linear(&p.expr, index, names),
        syn::Expr::Group(g) => linear(&g.expr, index, names),
        syn::Expr::Unary(syn::ExprUnary {
            op: syn::UnOp::Neg(_),
            expr,
            ..
        }) => linear(expr, index, names)?
            .map(|x| x.checked_neg())
            .ok_or_else(overflow),
        syn::Expr::Binary(b) => {
            let l = linear(&b.left, index, names)?;
            let r = linear(&b.right, index, names)?;
            match b.op {
                syn::BinOp::Add(_) => l.zip(&r, |a, b| a.checked_add(b)).ok_or_else(overflow),
                syn::BinOp::Sub(_) => l.zip(&r, |a, b| a.checked_sub(b)).ok_or_else(overflow),
                syn::BinOp::Mul(_) => {
                    let (k, v) = if l.is_constant() {
                        (l.constant, r)
                    } else if r.is_constant() {
                        (r.constant, l)
                    } else {
                        return Err(syn::Error::new_spanned(
                            e,
                            format!("this multiplies two basis elements; {form}"),
                        ));
                    };
                    v.map(|x| x.checked_mul(k)).ok_or_else(overflow)
                }
                syn::BinOp::Div(_) => {
                    if !r.is_constant() {
                        return Err(syn::Error::new_spanned(
                            &b.right,
                            format!("cannot divide by a basis element; {form}"),
                        ));
                    }
                    if r.constant.is_zero() {
                        return Err(syn::Error::new_spanned(&b.right, "division by zero"));
                    }
                    l.map(|x| x.checked_div(r.constant)).ok_or_else(overflow)
                }
                _ => Err(syn::Error::new(
                    b.op.span(),
                    format!("unsupported operator; {form}"),
                )),
            }
        }
        other => Err(syn::Error::new_spanned(
            other,
            format!("unsupported syntax; {form}"),
        )),
    }
}

/// The name of basis element `i` (for messages).
pub fn basis_names(alg: &Algebra) -> Vec<String> {
    alg.basis.iter().map(|b| b.to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_attr;
    use proc_macro2::Span;
    use quote::quote;

    fn declared(tokens: proc_macro2::TokenStream) -> (Option<Built>, Vec<String>) {
        let cx = Ctxt::new();
        let raw = parse_attr(
            &cx,
            quote! { #tokens, velocity = [w], momentum = [p], lagrangian = w },
        );
        let built = raw.algebra.as_ref().and_then(|a| build(&cx, a));
        let errors = match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        };
        (built, errors)
    }

    fn r(n: i128) -> Rational {
        Rational::int(n)
    }

    #[test]
    fn declared_so3_equals_builtin() {
        let (built, errors) = declared(quote! {
            algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e3, [e2, e3] = e1, [e3, e1] = e2])
        });
        assert!(errors.is_empty(), "{errors:?}");
        let built = built.unwrap();
        assert!(built.structure_ok);
        let so3 = builtins::lookup("so3")
            .unwrap()
            .algebra(Span::call_site())
            .unwrap();
        assert_eq!(built.algebra.structure, so3.structure);
        assert_eq!(built.algebra.kind, AlgebraKind::Declared);
    }

    #[test]
    fn family_members_and_their_errors() {
        let (built, errors) = declared(quote! { algebra = so(4) });
        assert!(errors.is_empty(), "{errors:?}");
        let built = built.unwrap();
        assert_eq!(built.algebra.kind, AlgebraKind::Builtin("so(4)"));
        assert_eq!(built.algebra.dim(), 6);
        assert_eq!(built.builtin.unwrap().name, "so(4)");
        let (_, errors) = declared(quote! { algebra = se(1) });
        assert!(
            errors[0].contains("`se(N)` is built in for N ≥ 2"),
            "{errors:?}"
        );
        let (_, errors) = declared(quote! { algebra = so(99999999999999999999999) });
        assert!(errors[0].contains("MAX_BUILTIN_N"), "{errors:?}");
        let (_, errors) = declared(quote! { algebra = so5 });
        assert!(errors[0].ends_with("did you mean `so(5)`?"), "{errors:?}");
        let (_, errors) = declared(quote! { algebra = se });
        assert!(
            errors[0].contains("`se` needs its size: `se(N)`"),
            "{errors:?}"
        );
        let (_, errors) = declared(quote! { algebra = sp(4) });
        assert!(
            errors[0].contains("unknown family of algebras `sp(..)`"),
            "{errors:?}"
        );
        let cx = Ctxt::new();
        let _ = parse_attr(
            &cx,
            quote! { algebra = so(n), velocity = [w], momentum = [p], lagrangian = w },
        );
        let errors: Vec<String> = cx
            .finish()
            .unwrap_err()
            .into_iter()
            .map(|e| e.to_string())
            .collect();
        assert!(
            errors[0].contains("an integer literal such as `so(4)`"),
            "{errors:?}"
        );
    }

    #[test]
    fn linear_right_sides_and_antisymmetry() {
        // A solvable 2-dim algebra [a, b] = 2 b - 0 a, written with a redundant consistent pair.
        let (built, errors) = declared(quote! {
            algebra(basis = [a, b], brackets = [[a, b] = 2 * b + a * 0, [b, a] = -(4 * b) / 2])
        });
        assert!(errors.is_empty(), "{errors:?}");
        let c = built.unwrap().algebra.structure;
        assert_eq!(c[0][1], [r(0), r(2)]);
        assert_eq!(c[1][0], [r(0), r(-2)]);
        assert_eq!(c[0][0], [r(0), r(0)]);
    }

    #[test]
    fn abelian_without_brackets() {
        let (built, errors) = declared(quote! { algebra(basis = [x, y]) });
        assert!(errors.is_empty(), "{errors:?}");
        assert!(built
            .unwrap()
            .algebra
            .structure
            .iter()
            .flatten()
            .flatten()
            .all(|x| x.is_zero()));
    }

    #[test]
    fn jacobi_failure_is_reported_with_the_triple() {
        // [e1, e2] = e1, [e2, e3] = e2, [e3, e1] = e3: the Jacobi sum is e1 + e2 + e3, not 0.
        let (built, errors) = declared(quote! {
            algebra(basis = [e1, e2, e3], brackets = [[e1, e2] = e1, [e2, e3] = e2, [e3, e1] = e3])
        });
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].contains("Jacobi identity for (e1, e2, e3)"),
            "{}",
            errors[0]
        );
        assert!(!built.unwrap().structure_ok);
        // Direct: the rescaled so3 passes, and the failure names the nonzero result.
        let mut c = builtins::lookup("so3")
            .unwrap()
            .algebra(Span::call_site())
            .unwrap()
            .structure;
        assert_eq!(jacobi_failure(&c), Ok(None));
        c[0][1][2] = r(2);
        c[1][0][2] = r(-2);
        assert_eq!(
            jacobi_failure(&c),
            Ok(None),
            "[e1,e2] = 2 e3 is still a Lie algebra"
        );
        c[0][1] = vec![r(1), r(0), r(0)];
        c[1][0] = vec![r(-1), r(0), r(0)];
        let f = jacobi_failure(&c).unwrap().unwrap();
        assert_eq!(f.triple, (0, 1, 2));
        assert!(f.result.iter().any(|x| !x.is_zero()));
    }

    #[test]
    fn bracket_errors() {
        for (tokens, expect) in [
            (quote! { algebra(basis = []) }, "empty basis"),
            (quote! { algebra(basis = [a, a]) }, "listed twice"),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, c] = b]) },
                "unknown basis element `c`",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = c]) },
                "unknown basis element `c`",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, a] = b]) },
                "[a, a] = 0 by antisymmetry",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = b, [b, a] = b]) },
                "conflicting brackets",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = b, [a, b] = a]) },
                "conflicting brackets",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = a * b]) },
                "multiplies two basis elements",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = 1]) },
                "constant term 1",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = b / a]) },
                "divide by a basis element",
            ),
            (quote! { algebra = so4 }, "unknown algebra `so4`"),
        ] {
            let (_, errors) = declared(tokens.clone());
            assert_eq!(errors.len(), 1, "{tokens}: {errors:?}");
            assert!(
                errors[0].contains(expect),
                "{} does not contain {expect}",
                errors[0]
            );
        }
    }

    #[test]
    fn formats_combinations() {
        let names: Vec<String> = ["e1", "e2", "e3"].iter().map(|s| s.to_string()).collect();
        let half = Rational::new(1, 2).unwrap();
        assert_eq!(
            format_combination(&[r(2), r(0), -half], &names),
            "2 e1 - 1/2 e3"
        );
        assert_eq!(format_combination(&[r(0), r(-1), r(1)], &names), "-e2 + e3");
        assert_eq!(format_combination(&[r(0); 3], &names), "0");
    }
}
