//! The compile-time checks, as passes over the parsed attribute (serde_derive's
//! `internals/check.rs` style), each reporting into the [`Ctxt`] at the user's tokens:
//!
//! 1. [`item`]: a struct with named `f64` fields and no generics;
//! 2. [`algebra`]: a known built-in, or a declared basis whose brackets are linear, consistent
//!    with antisymmetry and satisfy the Jacobi identity;
//! 3. [`names`] and [`rep`]: distinct names, velocity and momentum lists of the algebra's
//!    dimension, representations of the right size that are representations, gauge conditions
//!    on velocity components;
//! 4. [`expr`]: the Lagrangian and the invariants use only allowed symbols, operators and
//!    functions.
//!
//! A pass runs only if the passes before it found nothing (parse errors included), because its
//! findings would otherwise be consequences of the earlier mistake: one mistake, one error.
//! Within a pass every independent problem is reported. Regularity of the Legendre map and the
//! conservation proofs come later, in [`crate::derive`].

pub mod algebra;
pub mod expr;
pub mod external;
pub mod force;
pub mod group;
pub mod group_rep;
pub mod input;
pub mod item;
pub mod names;
pub mod rep;

use std::collections::HashSet;

use crate::checked::{CheckedSystem, GaugeFix, Invariant, Symbol};
use crate::ctxt::{did_you_mean, list, Ctxt};
use crate::syntax::{RawAlgebra, RawAttr};
use expr::{Context, Lowerer};
use names::{Kind, Names};

/// Run every check; `Some` exactly when nothing was reported into `cx` (before or during).
pub fn build(cx: &Ctxt, raw: RawAttr, item: &syn::Item) -> Option<CheckedSystem> {
    // Pass 1: the item. Parse errors are already in `cx`; both are independent of each other.
    let shape = item::check_item_with_data(cx, item, !raw.external.is_empty());
    if cx.has_errors() {
        return None;
    }
    let shape = shape?;
    let RawAttr {
        algebra: Some(raw_algebra),
        velocity: Some(velocity),
        momentum: Some(momentum),
        advected,
        group,
        group_rep,
        external,
        defines,
        lagrangian: Some(lagrangian),
        force,
        input,
        conserved,
        gauge,
        self_tests,
    } = raw
    else {
        // A missing key was reported by the parser.
        return None;
    };

    // Pass 2: the algebra.
    let built = algebra::build(cx, &raw_algebra);

    // Pass 3: names, list lengths, representations, gauge.
    let mut names = Names::new(shape.item.ident.to_string());
    for (f, field) in shape.fields.iter().enumerate() {
        names.declare(cx, field, Kind::Field, Some(Symbol::Field(f)));
    }
    if let RawAlgebra::Declared { basis, .. } = &raw_algebra {
        // Repeats within the basis were reported by the algebra pass.
        let mut seen = HashSet::new();
        for b in basis.names.iter().filter(|b| seen.insert(b.to_string())) {
            names.declare(cx, b, Kind::Basis, None);
        }
    }
    for (i, v) in velocity.names.iter().enumerate() {
        names.declare(cx, v, Kind::Velocity, Some(Symbol::Velocity(i)));
    }
    for (i, p) in momentum.names.iter().enumerate() {
        names.declare(cx, p, Kind::Momentum, Some(Symbol::Momentum(i)));
    }
    for (q, a) in advected.iter().enumerate() {
        names.declare(cx, &a.name, Kind::Quantity, None);
        for (c, comp) in a.components.names.iter().enumerate() {
            let sym = Symbol::Advected {
                quantity: q,
                component: c,
            };
            names.declare(cx, comp, Kind::Component(a.name.to_string()), Some(sym));
        }
    }
    for (k, entry) in group.iter().flat_map(|g| g.names.iter()).enumerate() {
        names.declare(cx, entry, Kind::GroupEntry, Some(Symbol::Group(k)));
    }
    let inputs = input::declare(cx, &mut names, input);
    for inv in &conserved {
        names.declare(cx, &inv.name, Kind::Invariant, None);
    }
    let externals = external::build(cx, &mut names, external);
    for define in &defines {
        names.declare(cx, &define.name, Kind::Define, None);
    }
    let gauge = check_gauge(cx, &names, &velocity.names, gauge);
    let mut built_advected = Vec::new();
    let mut built_group = None;
    if let Some(b) = &built {
        if let Some(raw_group) = &group {
            built_group = group::build(cx, raw_group, group_rep.as_ref(), b);
        }
        names::check_len(cx, &velocity, "velocity", &b.algebra);
        names::check_len(cx, &momentum, "momentum", &b.algebra);
        for a in &advected {
            if let Some(a) = rep::build(cx, a, b) {
                built_advected.push(a);
            }
        }
    }
    if cx.has_errors() {
        return None;
    }
    let built = built?;

    // Pass 4: expressions.
    let components = built_advected
        .iter()
        .map(|a| {
            (
                a.name.to_string(),
                a.components.iter().map(|c| c.to_string()).collect(),
            )
        })
        .collect();
    let builtin_basis = match built.builtin {
        Some(_) => built.algebra.basis.iter().map(|b| b.to_string()).collect(),
        None => Vec::new(),
    };
    let lowerer = Lowerer::new(
        cx,
        &names,
        &velocity.names,
        &momentum.names,
        components,
        builtin_basis,
        built.algebra.kind.name().to_string(),
    )
    .with_externals(&externals);
    let lagrangian_ast = lowerer.lower(&lagrangian, Context::Lagrangian);
    let invariants: Vec<Option<Invariant>> = conserved
        .into_iter()
        .map(|inv| {
            let expr = lowerer.lower(&inv.expr, Context::Invariant)?;
            Some(Invariant {
                name: inv.name,
                expr,
            })
        })
        .collect();
    let force_span = force
        .as_ref()
        .map_or_else(proc_macro2::Span::call_site, |f| f.span);
    let force = force::lower(cx, &lowerer, force.as_ref(), &momentum.names);
    drop(lowerer);
    let uses_time = force.as_ref().map(|f| input::check_uses(cx, f, &inputs));
    if cx.has_errors() {
        return None;
    }
    Some(CheckedSystem {
        name: shape.item.ident.clone(),
        item: shape.item,
        fields: shape.fields,
        algebra: built.algebra,
        velocity: velocity.names,
        momentum: momentum.names,
        advected: built_advected,
        group: built_group,
        lagrangian: lagrangian_ast?,
        lagrangian_span: syn::spanned::Spanned::span(&lagrangian),
        conserved: invariants.into_iter().collect::<Option<Vec<_>>>()?,
        force: force?,
        force_span,
        inputs,
        uses_time: uses_time?,
        gauge: gauge?,
        externals,
        self_tests: self_tests.is_none_or(|b| b.value),
        attr_span: proc_macro2::Span::call_site(),
        declaration: String::new(),
    })
}

/// The state size N = dim g + the advected components, as far as the raw attribute tells it
/// (`None` if the algebra is not understood). Used for the stub impls of a rejected
/// declaration, so they match what the user's code expects.
pub fn state_len_hint(raw: &RawAttr) -> Option<usize> {
    let dim = match raw.algebra.as_ref()? {
        RawAlgebra::Builtin(name) => crate::builtins::lookup(&name.to_string())?.basis.len(),
        RawAlgebra::Family { name, size } => {
            let b = crate::builtins::family(&name.to_string(), size.base10_parse().ok()?).ok()?;
            b.basis.len()
        }
        RawAlgebra::Declared { basis, .. } => {
            let distinct: HashSet<String> = basis.names.iter().map(|b| b.to_string()).collect();
            distinct.len()
        }
    };
    Some(
        dim + raw
            .advected
            .iter()
            .map(|a| a.components.names.len())
            .sum::<usize>()
            + raw.group.as_ref().map_or(0, |g| g.names.len()),
    )
}

/// `gauge(..)` fixes velocity components, each at most once.
fn check_gauge(
    cx: &Ctxt,
    names: &Names,
    velocity: &[syn::Ident],
    gauge: Vec<crate::syntax::RawGauge>,
) -> Option<Vec<GaugeFix>> {
    let vel: Vec<String> = velocity.iter().map(|v| v.to_string()).collect();
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut ok = true;
    for g in gauge {
        let name = g.component.to_string();
        let index = match names.symbols.get(&name) {
            Some(Symbol::Velocity(i)) => i,
            _ => {
                let what = match names.kind(&name) {
                    Some(kind) => format!("`{name}` is {}", names.describe(kind)),
                    None => format!("`{name}` is not declared"),
                };
                let hint = match names.kind(&name) {
                    Some(_) => String::new(),
                    None => did_you_mean(&name, vel.iter().map(String::as_str)),
                };
                cx.error_at(
                    g.component.span(),
                    format!(
                        "{what}; `gauge(..)` fixes velocity components, which are {}{hint}",
                        list(&vel)
                    ),
                );
                ok = false;
                continue;
            }
        };
        if !seen.insert(index) {
            cx.error_at(
                g.component.span(),
                format!("`{name}` is fixed twice in `gauge(..)`"),
            );
            ok = false;
            continue;
        }
        out.push(GaugeFix {
            component: g.component,
            index,
            value: g.value,
        });
    }
    ok.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checked::{AlgebraKind, Ast, Func, Representation};
    use crate::rational::Rational;
    use proc_macro2::TokenStream;
    use quote::quote;

    fn run(attr: TokenStream, item: TokenStream) -> (Option<CheckedSystem>, Vec<String>) {
        let cx = Ctxt::new();
        let item: syn::Item = syn::parse2(item).unwrap();
        let raw = crate::parse::parse_attr(&cx, attr.clone());
        let decl = build(&cx, raw, &item);
        let errors = match cx.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        };
        assert_eq!(
            decl.is_some(),
            errors.is_empty(),
            "Some exactly when no error: {errors:?}"
        );
        if let Some(d) = &decl {
            let cx = Ctxt::new();
            let raw = crate::parse::parse_attr(&cx, attr);
            assert!(cx.finish().is_ok());
            assert_eq!(state_len_hint(&raw), Some(d.state_len()));
        }
        (decl, errors)
    }

    fn heavy_top() -> TokenStream {
        quote! {
            algebra = so3,
            velocity = [w1, w2, w3],
            momentum = [p1, p2, p3],
            advected(gamma = [g1, g2, g3], rep = vector),
            lagrangian = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
                - m * g * (chi1 * g1 + chi2 * g2 + chi3 * g3),
            conserved(
                gravity_norm = g1 * g1 + g2 * g2 + g3 * g3,
                spin_along_gravity = p1 * g1 + p2 * g2 + p3 * g3,
            ),
        }
    }

    fn top_struct() -> TokenStream {
        quote! {
            pub struct HeavyTop { pub i1: f64, pub i2: f64, pub i3: f64, pub m: f64, pub g: f64,
                                  pub chi1: f64, pub chi2: f64, pub chi3: f64 }
        }
    }

    #[test]
    fn heavy_top_checked_ir() {
        let (decl, errors) = run(heavy_top(), top_struct());
        assert!(errors.is_empty(), "{errors:?}");
        let d = decl.unwrap();
        assert_eq!(d.name, "HeavyTop");
        assert_eq!(d.fields.len(), 8);
        assert_eq!(d.algebra.kind, AlgebraKind::Builtin("so3"));
        assert_eq!(d.algebra.dim(), 3);
        assert_eq!(
            d.algebra.bracket(0, 1),
            [Rational::ZERO, Rational::ZERO, Rational::ONE]
        );
        assert_eq!(d.advected[0].representation, Representation::Vector);
        assert_eq!(d.advected[0].rep.len(), 3);
        assert_eq!(d.state_len(), 6);
        assert_eq!(d.state_names(), ["p1", "p2", "p3", "g1", "g2", "g3"]);
        assert_eq!(d.conserved.len(), 2);
        // p1 * g1 + p2 * g2 + p3 * g3, resolved: momentum i times component i of gamma.
        let gamma = |c| {
            Box::new(Ast::Sym(Symbol::Advected {
                quantity: 0,
                component: c,
            }))
        };
        let term = |i| Box::new(Ast::Mul(Box::new(Ast::Sym(Symbol::Momentum(i))), gamma(i)));
        let expected = Ast::Add(Box::new(Ast::Add(term(0), term(1))), term(2));
        assert_eq!(
            format!("{:?}", d.conserved[1].expr),
            format!("{expected:?}")
        );
        assert!(d.self_tests);
        assert!(d.gauge.is_empty());
        assert!(d.algebra.matrices.is_some());
    }

    #[test]
    fn declared_algebra_adjoint_explicit_gauge_checked_ir() {
        let (decl, errors) = run(
            quote! {
                algebra(basis = [a, b], brackets = [[a, b] = b]),
                velocity = [u, v],
                momentum = [pu, pv],
                advected(q = [q1, q2], rep = adjoint),
                advected(r = [r1], rep(a = [[1]])),
                lagrangian = (u * u + v * v) / 2 + k * q1 * r1 + u.sin().powi(-2),
                gauge(v = 1/2),
                self_tests = false,
            },
            quote! { struct S { k: f64 } },
        );
        assert!(errors.is_empty(), "{errors:?}");
        let d = decl.unwrap();
        assert_eq!(d.algebra.kind, AlgebraKind::Declared);
        assert!(d.algebra.matrices.is_none());
        assert_eq!(d.advected[0].representation, Representation::Adjoint);
        assert_eq!(d.advected[1].representation, Representation::Explicit);
        assert_eq!(
            d.advected[1].rep[1],
            vec![vec![Rational::ZERO]],
            "unlisted basis elements act by zero"
        );
        assert_eq!(d.state_len(), 5);
        assert_eq!(d.gauge[0].index, 1);
        assert_eq!(d.gauge[0].value, Rational::new(1, 2).unwrap());
        assert!(!d.self_tests);
        assert!(
            matches!(&d.lagrangian, Ast::Add(_, r) if matches!(**r, Ast::Powi(ref s, -2, _) if matches!(**s, Ast::Call(Func::Sin, _, _))))
        );
    }

    #[test]
    fn every_builtin_with_vector_and_adjoint() {
        for (alg, n, vdim) in [
            ("so3", 3, 3),
            ("se3", 6, 3),
            ("so31", 6, 4),
            ("poincare", 10, 4),
        ] {
            let alg_ident = syn::Ident::new(alg, proc_macro2::Span::call_site());
            let v: Vec<syn::Ident> = (0..n).map(|i| quote::format_ident!("v{i}")).collect();
            let p: Vec<syn::Ident> = (0..n).map(|i| quote::format_ident!("p{i}")).collect();
            let x: Vec<syn::Ident> = (0..vdim).map(|i| quote::format_ident!("x{i}")).collect();
            let y: Vec<syn::Ident> = (0..n).map(|i| quote::format_ident!("y{i}")).collect();
            let (decl, errors) = run(
                quote! {
                    algebra = #alg_ident, velocity = [#(#v),*], momentum = [#(#p),*],
                    advected(x = [#(#x),*], rep = vector), advected(y = [#(#y),*], rep = adjoint),
                    lagrangian = v0 * v0,
                },
                quote! { struct S {} },
            );
            assert!(errors.is_empty(), "{alg}: {errors:?}");
            assert_eq!(decl.unwrap().state_len(), n + vdim + n);
        }
    }

    /// Each mistake gives exactly one error, containing the given text.
    #[test]
    fn one_mistake_one_error() {
        let cases: Vec<(TokenStream, TokenStream, &str)> = vec![
            (
                quote! { algebra = so3, velocity = [w1, w2], momentum = [p1, p2, p3], lagrangian = w1 * w1 },
                top_struct(),
                "`velocity` lists 2 names, but `so3` has dimension 3",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3, p4], lagrangian = w1 * w1 },
                top_struct(),
                "expected 3 momentum components",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, m], momentum = [p1, p2, p3], lagrangian = w1 * w1 },
                top_struct(),
                "already a field of `HeavyTop`",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [w1, p2, p3], lagrangian = w1 * w1 },
                top_struct(),
                "already a velocity component",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2], rep = vector) },
                top_struct(),
                "needs 3 components; found 2",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2, g3], rep = vectr) },
                top_struct(),
                "did you mean `vector`?",
            ),
            (
                quote! { algebra(basis = [a, b]), velocity = [u, v], momentum = [p, q], lagrangian = u * u,
                advected(g = [g1], rep = vector) },
                quote! { struct S {} },
                "built-in algebras only",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2], rep(e1 = [[0, 1], [1, 0]], e2 = [[1, 0], [0, -1]])) },
                top_struct(),
                "not a representation of `so3`: rho([e1, e2]) - [rho(e1), rho(e2)]",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2], rep(e1 = [[0, 1, 0], [1, 0, 0], [0, 0, 0]])) },
                top_struct(),
                "expected a 2×2 matrix for rho(e1)",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2], rep(e1 = [[0, 1], [1]])) },
                top_struct(),
                "expected 2 entries in this row",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1, g2], rep(e1 = [[0, 0, 0], [0, 0, 0], [0, 0, 0]], e2 = [[0, 0, 0], [0, 0, 0], [0, 0, 0]])) },
                top_struct(),
                "the matrices of `rep(..)` are 3×3, so `gamma` needs 3 components",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                advected(gamma = [g1], rep(e4 = [[1]])) },
                top_struct(),
                "`e4` is not a basis element of `so3`",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                gauge(p1 = 1) },
                top_struct(),
                "`p1` is a momentum component; `gauge(..)` fixes velocity components",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                gauge(w1 = 1, w1 = 0) },
                top_struct(),
                "fixed twice",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                conserved(c = w1 * p1) },
                top_struct(),
                "`w1` is a velocity component",
            ),
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1,
                conserved(m = p1) },
                top_struct(),
                "already a field",
            ),
            // A wrong length and the resulting unknown name: only the first is reported.
            (
                quote! { algebra = so3, velocity = [w1, w2], momentum = [p1, p2, p3], lagrangian = w3 * w3 },
                top_struct(),
                "has dimension 3",
            ),
            // A non-f64 field that the Lagrangian uses: only the type is reported.
            (
                quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = k * w1 },
                quote! { struct S { k: f32 } },
                "must have type `f64`",
            ),
            // An unknown algebra: no length or symbol errors follow.
            (
                quote! { algebra = so2, velocity = [w1], momentum = [p1], lagrangian = w1 * w1 },
                quote! { struct S {} },
                "unknown algebra `so2`",
            ),
            (
                quote! { algebra(basis = [a, b], brackets = [[a, b] = c]), velocity = [u, v], momentum = [p, q], lagrangian = u * u },
                quote! { struct S {} },
                "unknown basis element `c`",
            ),
            (
                quote! { algebra(basis = [a, b]), velocity = [a, v], momentum = [p, q], lagrangian = v * v },
                quote! { struct S {} },
                "already a basis element",
            ),
        ];
        for (attr, item, expect) in cases {
            let (_, errors) = run(attr.clone(), item);
            assert_eq!(errors.len(), 1, "{attr}: {errors:?}");
            assert!(
                errors[0].contains(expect),
                "{attr}:\n{}\ndoes not contain\n{expect}",
                errors[0]
            );
        }
    }

    #[test]
    fn parse_and_item_errors_are_reported_together() {
        let (_, errors) = run(
            quote! { algebra = so3, velocity = [w1, w2, w3], momentum = [p1, p2, p3], lagrangian = w1 * w1, colour = red },
            quote! { enum E { A } },
        );
        assert_eq!(errors.len(), 2, "{errors:?}");
    }
}
