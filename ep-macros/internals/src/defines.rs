//! `define(NAME = EXPR, ..)`: named subexpressions, substituted into the Lagrangian, the force
//! and the invariants before anything is checked or derived.
//!
//! A long Lagrangian (the seed's charged particle written out in the entries of `Lambda`) is
//! readable only with names for its parts: the lab velocity `zdot = Lambda v`, the potential
//! `A(z)`, the coupling `Phi`. A define is pure notation: every use of `NAME` is replaced by
//! `(EXPR)` as written (a syntactic substitution keeping the tokens' spans, so an error inside
//! a define points at the define), and the derivation sees only the expanded expression. A
//! define may use every declared name (fields, velocities, advected components, group entries)
//! and the defines before it; one used nowhere is an error (it is most likely a misspelt use).
//! Whether the expanded expression is allowed where it is used (no velocity in an invariant,
//! ..) is checked there, as for any expression.

use std::collections::HashMap;

use crate::ctxt::Ctxt;
use crate::syntax::RawAttr;

/// Replace every define by its (already expanded) body in the other defines, the Lagrangian,
/// the force and the invariants of `raw`, reporting unused defines into `cx`.
pub fn expand(cx: &Ctxt, raw: &mut RawAttr) {
    if raw.defines.is_empty() {
        return;
    }
    let mut bodies: HashMap<String, syn::Expr> = HashMap::new();
    let mut uses: HashMap<String, usize> = HashMap::new();
    for define in &mut raw.defines {
        substitute(&mut define.expr, &bodies, &mut uses);
        let name = define.name.to_string();
        if bodies.contains_key(&name) {
            cx.error_at(
                define.name.span(),
                format!("`{name}` is defined twice in `define(..)`"),
            );
        }
        bodies.insert(name, define.expr.clone());
    }
    if let Some(l) = &mut raw.lagrangian {
        substitute(l, &bodies, &mut uses);
    }
    if let Some(f) = &mut raw.force {
        for c in &mut f.components {
            substitute(c, &bodies, &mut uses);
        }
    }
    for inv in &mut raw.conserved {
        substitute(&mut inv.expr, &bodies, &mut uses);
    }
    for define in &raw.defines {
        let name = define.name.to_string();
        if !uses.contains_key(&name) {
            cx.error_at(
                define.name.span(),
                format!(
                    "`{name}` is defined but used nowhere (neither in the Lagrangian, the force, \
                     the invariants nor a later define)"
                ),
            );
        }
    }
}

/// Replace each path `NAME` with a body in `bodies` by `(body)`, counting the uses.
fn substitute(
    e: &mut syn::Expr,
    bodies: &HashMap<String, syn::Expr>,
    uses: &mut HashMap<String, usize>,
) {
    match e {
        syn::Expr::Path(p) if p.qself.is_none() => {
            if let Some(ident) = p.path.get_ident() {
                let name = ident.to_string();
                if let Some(body) = bodies.get(&name) {
                    *uses.entry(name).or_default() += 1;
                    *e = syn::Expr::Paren(syn::ExprParen {
                        attrs: Vec::new(),
                        paren_token: Default::default(),
                        expr: Box::new(body.clone()),
                    });
                }
            }
        }
        syn::Expr::Paren(p) => substitute(&mut p.expr, bodies, uses),
        syn::Expr::Group(g) => substitute(&mut g.expr, bodies, uses),
        syn::Expr::Unary(u) => substitute(&mut u.expr, bodies, uses),
        syn::Expr::Binary(b) => {
            substitute(&mut b.left, bodies, uses);
            substitute(&mut b.right, bodies, uses);
        }
        syn::Expr::MethodCall(m) => {
            substitute(&mut m.receiver, bodies, uses);
            for a in &mut m.args {
                substitute(a, bodies, uses);
            }
        }
        syn::Expr::Call(c) => {
            for a in &mut c.args {
                substitute(a, bodies, uses);
            }
        }
        // Everything else is rejected by the expression checks, with or without defines.
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use crate::ctxt::Ctxt;
    use quote::{quote, ToTokens};

    fn expanded(tokens: proc_macro2::TokenStream) -> (String, Vec<String>) {
        let cx = Ctxt::new();
        let raw = crate::parse::parse_attr(&cx, tokens);
        let l = raw
            .lagrangian
            .as_ref()
            .map(|l| l.to_token_stream().to_string())
            .unwrap_or_default();
        let errors = cx.finish().err().map_or(Vec::new(), |e| {
            e.into_iter().map(|e| e.to_string()).collect()
        });
        (l, errors)
    }

    #[test]
    fn defines_are_substituted_in_order_with_parentheses() {
        let (l, errors) = expanded(quote! {
            algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
            define(s = w1 + w2, t = s * s),
            lagrangian = t - s,
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(l, "((w1 + w2) * (w1 + w2)) - (w1 + w2)");
    }

    #[test]
    fn unused_and_repeated_defines_are_errors() {
        let (_, errors) = expanded(quote! {
            algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3],
            define(s = w1, s = w2, u = w3),
            lagrangian = s * s,
        });
        assert!(
            errors.iter().any(|e| e.contains("`s` is defined twice")),
            "{errors:?}"
        );
        assert!(
            errors
                .iter()
                .any(|e| e.contains("`u` is defined but used nowhere")),
            "{errors:?}"
        );
    }
}
