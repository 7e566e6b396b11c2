//! Differentiation against central finite differences (twice Richardson-extrapolated, error
//! O(h⁶)) of the tree's direct f64 evaluation, plus substitution and expansion.

use std::collections::BTreeMap;

use proptest::prelude::*;

use super::tree::{env, point, rational_tree, rounding_scale, tree, NAMES, T};
use crate::symbolic::{Expr, Func, Node, Pool, Rational};

/// ∂f/∂v[i] by central differences with two Richardson steps (truncation ~h⁶·f⁽⁷⁾, rounding
/// ~ε·|f|/h), halving h until two successive estimates agree; `None` if they never do (the
/// trees can oscillate very fast, e.g. sin(e^(4x)) at x = 2, where no step resolves it).
fn fd(f: &dyn Fn(&[f64; 3]) -> f64, v: &[f64; 3], i: usize) -> Option<f64> {
    let d = |h: f64| {
        let (mut a, mut b) = (*v, *v);
        a[i] += h;
        b[i] -= h;
        (f(&a) - f(&b)) / (2.0 * h)
    };
    let r1 = |h: f64| (4.0 * d(h / 2.0) - d(h)) / 3.0;
    let r2 = |h: f64| (16.0 * r1(h / 2.0) - r1(h)) / 15.0;
    let size = 1.0 + f(v).abs();
    let mut h = 1e-3;
    let mut prev = r2(h);
    for _ in 0..5 {
        h /= 4.0;
        let cur = r2(h);
        if (cur - prev).abs() <= 1e-9 * (size + cur.abs()) {
            return Some(cur);
        }
        prev = cur;
    }
    None
}

fn check_all_partials(t: &T, v: &[f64; 3]) -> Result<(), TestCaseError> {
    let mut p = Pool::new();
    let e = t.build(&mut p);
    let f = |w: &[f64; 3]| t.eval(w);
    let scale = 1.0 + t.eval(v).abs();
    for (i, name) in NAMES.iter().enumerate() {
        let s = p.symbol(name);
        let d = p.diff(e, s);
        let got = p.eval_f64(d, &env(&p, v));
        let Some(want) = fd(&f, v, i) else { continue };
        prop_assert!(
            (got - want).abs() <= 1e-6 * (scale + got.abs()),
            "∂/∂{name} of {t:?} at {v:?}: symbolic {got}, finite differences {want}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(super::config(300))]

    /// Every rule (sum, product, integer powers of either sign, quotient, sin, cos, exp, ln,
    /// sqrt, chain rule) through random trees.
    #[test]
    fn derivatives_match_finite_differences(t in tree(), v in point()) {
        check_all_partials(&t, &v)?;
    }

    /// Second derivatives (what the Jacobian of a right-hand side needs), symmetric too.
    #[test]
    fn second_derivatives_match_and_commute(t in tree(), v in point()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let (x, y) = (p.symbol("x"), p.symbol("y"));
        let dx = p.diff(e, x);
        let dxy = p.diff(dx, y);
        let dy = p.diff(e, y);
        let dyx = p.diff(dy, x);
        let a = p.eval_f64(dxy, &env(&p, &v));
        let b = p.eval_f64(dyx, &env(&p, &v));
        let scale = rounding_scale(&p, dxy, &v).max(rounding_scale(&p, dyx, &v));
        prop_assert!((a - b).abs() <= 1e-9 * (1.0 + scale), "{a} vs {b}");
        let pool = &p;
        let f = |w: &[f64; 3]| pool.eval_f64(dx, &env(pool, w));
        let Some(want) = fd(&f, &v, 1) else { return Ok(()) };
        prop_assert!((a - want).abs() <= 1e-6 * (1.0 + a.abs() + f(&v).abs()), "{a} vs {want}");
    }

    /// substitute(e, x ↦ y + 1/2) equals e evaluated at x = y + 1/2.
    #[test]
    fn substitution_matches_evaluation(t in tree(), v in point()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let (x, y) = (p.symbol("x"), p.symbol("y"));
        let half = p.num(Rational::new(1, 2).unwrap());
        let repl = p.add(y, half);
        let map: BTreeMap<Expr, Expr> = [(x, repl)].into_iter().collect();
        let s = p.substitute(e, &map);
        prop_assert!(!p.depends_on(s, x));
        let w = [v[1] + 0.5, v[1], v[2]];
        let want = t.eval(&w);
        let got = p.eval_f64(s, &env(&p, &v));
        let scale = rounding_scale(&p, s, &v);
        prop_assert!((got - want).abs() <= 1e-9 * (1.0 + scale + want.abs()), "{got} vs {want}");
    }

    /// expand preserves values, is idempotent, and a polynomial's expansion has no sum bases.
    #[test]
    fn expansion_preserves_values(t in rational_tree(), v in point()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let x = p.expand(e);
        prop_assert_eq!(p.expand(x), x);
        let a = p.eval_f64(e, &env(&p, &v));
        let b = p.eval_f64(x, &env(&p, &v));
        let scale = rounding_scale(&p, e, &v).max(rounding_scale(&p, x, &v));
        prop_assert!((a - b).abs() <= 1e-9 * (1.0 + scale), "{a} vs {b}");
        let no_sum_with_positive_power = |p: &Pool, e: Expr| match p.node(e) {
            Node::Mul(fs) => fs.iter().all(|&(b, k)| k < 0 || !matches!(p.node(b), Node::Add(_))),
            _ => true,
        };
        if let Node::Add(ts) = p.node(x) {
            for &(_, term) in ts {
                prop_assert!(no_sum_with_positive_power(&p, term));
            }
        } else {
            prop_assert!(no_sum_with_positive_power(&p, x));
        }
    }
}

/// Each function rule once, at a fixed point, against the closed-form derivative.
#[test]
fn each_rule_in_closed_form() {
    let mut p = Pool::new();
    let x = p.symbol("x");
    let at = 0.7f64;
    let cases: Vec<(Expr, f64)> = vec![
        (p.func(Func::Sin, x), at.cos()),
        (p.func(Func::Cos, x), -at.sin()),
        (p.func(Func::Exp, x), at.exp()),
        (p.func(Func::Ln, x), 1.0 / at),
        (p.func(Func::Sqrt, x), 0.5 / at.sqrt()),
        (p.powi(x, 5).unwrap(), 5.0 * at.powi(4)),
        (p.powi(x, -3).unwrap(), -3.0 * at.powi(-4)),
    ];
    for (e, want) in cases {
        let d = p.diff(e, x);
        let got = p.eval_f64(d, &|_| at);
        assert!((got - want).abs() <= 1e-14 * want.abs(), "{got} vs {want}");
    }
    // Exactly: d/dx x^-3 = -3 x^-4, d/dx (x² + 1)⁻¹ = −2x (x² + 1)⁻²
    let xm3 = p.powi(x, -3).unwrap();
    let d = p.diff(xm3, x);
    let xm4 = p.powi(x, -4).unwrap();
    assert_eq!(d, p.scale(Rational::from(-3), xm4));
    let one = p.one();
    let x2 = p.powi(x, 2).unwrap();
    let s = p.add(x2, one);
    let inv = p.powi(s, -1).unwrap();
    let d = p.diff(inv, x);
    let s2 = p.powi(s, -2).unwrap();
    let want = p.product(&[x, s2]);
    assert_eq!(d, p.scale(Rational::from(-2), want));
    // A non-symbol "wrt" gives 0; an unrelated symbol gives 0.
    let y = p.symbol("y");
    let t0_ = p.diff(s, y);
    assert!(p.is_zero_node(t0_));
    let t0_ = p.diff(s, s);
    assert!(p.is_zero_node(t0_));
}

#[test]
fn expansion_normal_forms() {
    let mut p = Pool::new();
    let (a, b) = (p.symbol("a"), p.symbol("b"));
    let s = p.add(a, b);
    let s2 = p.powi(s, 2).unwrap();
    let e = p.expand(s2);
    let a2 = p.powi(a, 2).unwrap();
    let b2 = p.powi(b, 2).unwrap();
    let ab = p.mul(a, b);
    let ab2 = p.scale(Rational::from(2), ab);
    assert_eq!(e, p.sum(&[a2, ab2, b2]));
    // Negative powers of sums stay as factors: a·(a + b)⁻¹ + b·(a + b)⁻¹ does not collapse.
    let inv = p.powi(s, -1).unwrap();
    let q = p.mul(s, inv);
    assert_eq!(q, p.one(), "(a + b)·(a + b)⁻¹ = 1 by collection");
    let t = p.product(&[a, inv]);
    assert_eq!(p.expand(t), t);
    // a·(a + b)² distributes into a³ + 2a²b + ab².
    let x = p.product(&[s, s, a]);
    let xe = p.expand(x);
    assert!(
        matches!(p.node(xe), Node::Add(ts) if ts.len() == 3),
        "a(a+b)² has 3 terms"
    );
}
