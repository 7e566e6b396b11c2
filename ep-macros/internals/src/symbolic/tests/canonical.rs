//! Canonical construction: equal expressions are equal handles, whatever the order of building.

use proptest::prelude::*;

use super::tree::{env, point, rounding_scale, tree};
use crate::symbolic::{Expr, Func, Node, Pool, Rational};

fn r(n: i128, d: i128) -> Rational {
    Rational::new(n, d).expect("d ≠ 0")
}

fn xyz(pool: &mut Pool) -> (Expr, Expr, Expr) {
    (pool.symbol("x"), pool.symbol("y"), pool.symbol("z"))
}

#[test]
fn commutativity_and_associativity_give_one_handle() {
    let mut p = Pool::new();
    let (x, y, z) = xyz(&mut p);
    let xy = p.add(x, y);
    let yx = p.add(y, x);
    assert_eq!(xy, yx);
    let l = p.add(xy, z);
    let yz = p.add(y, z);
    let rr = p.add(x, yz);
    assert_eq!(l, rr);
    assert_eq!(p.sum(&[z, y, x]), l);
    let m1 = p.mul(x, y);
    let m2 = p.mul(y, x);
    assert_eq!(m1, m2);
    let a = p.mul(m1, z);
    let yz = p.mul(y, z);
    let b = p.mul(x, yz);
    assert_eq!(a, b);
    assert_eq!(p.product(&[z, x, y]), a);
    // Sums flatten: (x + y) + (y + z) has three terms.
    let s = p.add(xy, yz);
    match p.node(s) {
        Node::Add(ts) => assert_eq!(ts.len(), 3),
        other => panic!("expected a sum, got {other:?}"),
    }
}

#[test]
fn like_terms_are_collected() {
    let mut p = Pool::new();
    let (x, y, _) = xyz(&mut p);
    let two = p.int(2);
    let three = p.int(3);
    let xy = p.mul(x, y);
    let a = p.product(&[two, x, y]);
    let b = p.product(&[three, y, x]);
    assert_eq!(
        p.add(a, b),
        p.scale(Rational::from(5), xy),
        "2xy + 3yx = 5xy"
    );
    assert_eq!(p.mul(x, x), p.powi(x, 2).unwrap(), "x·x = x²");
    let t0_ = p.mul(x, x);
    assert!(matches!(p.node(t0_), Node::Mul(f) if f == &vec![(x, 2)]));
    let x2 = p.powi(x, 2).unwrap();
    let xm3 = p.powi(x, -3).unwrap();
    assert_eq!(p.mul(x2, xm3), p.powi(x, -1).unwrap(), "x²·x⁻³ = x⁻¹");
    let mx = p.neg(x);
    let t0_ = p.add(x, mx);
    assert!(p.is_zero_node(t0_), "x + (−1)x = 0");
    let zero = p.zero();
    let t0_ = p.mul(zero, y);
    assert!(p.is_zero_node(t0_), "0·y = 0");
    assert_eq!(p.powi(y, 0).unwrap(), p.one(), "y⁰ = 1");
    let t0_ = p.powi(x, -2).unwrap();
    assert_eq!(p.mul(x2, t0_), p.one());
    // A sum of one term with coefficient 1 is that term; a product of one factor is it.
    let s = p.add(x, zero);
    assert_eq!(s, x);
    let one = p.one();
    assert_eq!(p.mul(x, one), x);
    assert_eq!(p.sum(&[x]), x);
    assert_eq!(p.product(&[x]), x);
}

#[test]
fn constants_fold_exactly() {
    let mut p = Pool::new();
    let a = p.num(r(1, 2));
    let b = p.num(r(1, 3));
    let t0_ = p.add(a, b);
    assert_eq!(p.as_rational(t0_), Some(r(5, 6)));
    let t0_ = p.mul(a, b);
    assert_eq!(p.as_rational(t0_), Some(r(1, 6)));
    let t0_ = p.div(a, b).unwrap();
    assert_eq!(p.as_rational(t0_), Some(r(3, 2)));
    let c = p.num(r(2, 3));
    let t0_ = p.powi(c, -2).unwrap();
    assert_eq!(p.as_rational(t0_), Some(r(9, 4)));
    let x = p.symbol("x");
    // (1/2 + x) + (1/3 − x) = 5/6
    let s1 = p.add(a, x);
    let s2 = p.sub(b, x);
    let t0_ = p.add(s1, s2);
    assert_eq!(p.as_rational(t0_), Some(r(5, 6)));
    // Constants of functions fold where exact.
    let zero = p.zero();
    let four = p.int(4);
    let q = p.num(r(9, 16));
    let t0_ = p.func(Func::Sin, zero);
    assert_eq!(p.as_rational(t0_), Some(Rational::ZERO));
    let t0_ = p.func(Func::Cos, zero);
    assert_eq!(p.as_rational(t0_), Some(Rational::ONE));
    let t0_ = p.func(Func::Exp, zero);
    assert_eq!(p.as_rational(t0_), Some(Rational::ONE));
    let one = p.one();
    let t0_ = p.func(Func::Ln, one);
    assert_eq!(p.as_rational(t0_), Some(Rational::ZERO));
    let t0_ = p.func(Func::Sqrt, four);
    assert_eq!(p.as_rational(t0_), Some(Rational::from(2)));
    let t0_ = p.func(Func::Sqrt, q);
    assert_eq!(p.as_rational(t0_), Some(r(3, 4)));
    let two = p.int(2);
    let t0_ = p.func(Func::Sqrt, two);
    assert!(p.as_rational(t0_).is_none(), "√2 stays symbolic");
}

#[test]
fn numbers_distribute_and_sum_bases_are_primitive() {
    let mut p = Pool::new();
    let (x, y, _) = xyz(&mut p);
    let two = p.int(2);
    let s = p.add(x, y);
    let two_s = p.mul(two, s);
    let tx = p.scale(Rational::from(2), x);
    let ty = p.scale(Rational::from(2), y);
    assert_eq!(two_s, p.add(tx, ty), "2(x + y) = 2x + 2y");
    // (2x + 2y)⁻¹ = ½ (x + y)⁻¹
    let inv = p.powi(two_s, -1).unwrap();
    let s_inv = p.powi(s, -1).unwrap();
    assert_eq!(inv, p.scale(r(1, 2), s_inv));
    // (x/2 + y/3)² = (1/36)(3x + 2y)²
    let hx = p.scale(r(1, 2), x);
    let ty3 = p.scale(r(1, 3), y);
    let q = p.add(hx, ty3);
    let q2 = p.powi(q, 2).unwrap();
    let x3 = p.scale(Rational::from(3), x);
    let y2 = p.scale(Rational::from(2), y);
    let prim = p.add(x3, y2);
    let prim2 = p.powi(prim, 2).unwrap();
    assert_eq!(q2, p.scale(r(1, 36), prim2));
}

#[test]
fn square_roots_fold_in_products() {
    let mut p = Pool::new();
    let (x, y, _) = xyz(&mut p);
    let s = p.func(Func::Sqrt, x);
    assert_eq!(p.mul(s, s), x, "√x·√x = x");
    let s3 = p.powi(s, 3).unwrap();
    assert_eq!(s3, p.mul(x, s), "√x³ = x·√x");
    let sm2 = p.powi(s, -2).unwrap();
    assert_eq!(sm2, p.powi(x, -1).unwrap());
    // √(x + y)² is x + y itself, so a product with it is not expanded further.
    let xy = p.add(x, y);
    let r = p.func(Func::Sqrt, xy);
    assert_eq!(p.mul(r, r), xy);
}

#[test]
fn errors_instead_of_panics() {
    let mut p = Pool::new();
    let x = p.symbol("x");
    let zero = p.zero();
    assert!(p.div(x, zero).is_err());
    assert!(p.powi(zero, -1).is_err());
    assert_eq!(p.powi(zero, 0).unwrap(), p.one());
    // Substituting 0 into 1/x is reported by try_substitute and left unfolded by substitute.
    let inv = p.powi(x, -1).unwrap();
    let map = [(x, zero)].into_iter().collect();
    assert!(p.try_substitute(inv, &map).is_err());
    let v = p.substitute(inv, &map);
    assert!(p.eval_f64(v, &|_| 0.0).is_infinite());
    // Exponent overflow is an error.
    let big = p.powi(x, i32::MAX).unwrap();
    assert!(p.powi(big, 2).is_err());
    // Multiplying exponents that overflow leaves the product unfolded (no panic).
    let y = p.symbol("y");
    let xb = p.mul(big, y);
    let _ = p.mul(xb, big);
}

#[test]
fn coefficients_past_i128_fold_exactly() {
    let mut p = Pool::new();
    let (x, y, _) = xyz(&mut p);
    let c = Rational::int(1i128 << 100);
    let a = p.scale(c, x);
    let b = p.scale(c, y);
    let ab = p.mul(a, b); // coefficient 2^200 does not fit
    let v = p.eval_f64(ab, &|s| if s == x { 3.0 } else { 5.0 });
    let want = 2f64.powi(200) * 15.0;
    assert!((v - want).abs() <= 1e-12 * want, "{v} vs {want}");
    let huge = Rational::int(i128::MAX / 2 + 1);
    let h1 = p.scale(huge, x);
    let s = p.add(h1, h1); // 2·huge is past i128: folds exactly into one term
    let v = p.eval_f64(s, &|_| 1.0);
    assert!((v - 2.0 * huge.to_f64()).abs() <= 1e-12 * v.abs());
    let d = p.diff(s, x);
    assert!((p.eval_f64(d, &|_| 1.0) - 2.0 * huge.to_f64()).abs() <= 1e-12 * v.abs());
    // And the zero test does not trust such a form: h1 + h1 − 2·huge·x is zero.
    let big_num = p.num(huge);
    let two = p.int(2);
    let t = p.product(&[two, big_num, x]);
    assert_eq!(s, t, "one canonical form: 2·huge·x");
    let zero = p.sub(s, t);
    assert!(p.is_zero_node(zero));
}

#[test]
fn queries() {
    let mut p = Pool::new();
    let (x, y, z) = xyz(&mut p);
    let xy = p.mul(x, y);
    let s = p.func(Func::Sin, xy);
    let e = p.add(s, z);
    assert_eq!(p.free_symbols(e), [x, y, z].into_iter().collect());
    assert!(p.depends_on(e, y));
    let w = p.symbol("w");
    assert!(!p.depends_on(e, w));
    assert_eq!(p.symbol_name(x), Some("x"));
    assert_eq!(p.symbol_name(e), None);
    let x3 = p.powi(x, 3).unwrap();
    let x3y = p.mul(x3, y);
    let poly = p.add(x3y, z);
    assert_eq!(p.degree_in(poly, &[x, y]), Some(4));
    assert_eq!(p.degree_in(poly, &[z]), Some(1));
    assert!(p.is_polynomial_in(poly, &[x]));
    let inv = p.powi(x, -1).unwrap();
    assert!(!p.is_polynomial_in(inv, &[x]));
    assert!(p.is_polynomial_in(inv, &[y]), "x⁻¹ is a coefficient for y");
    assert!(!p.is_polynomial_in(e, &[x]));
    assert_eq!(p.degree_in(e, &[z]), Some(1));
}

proptest! {
    #![proptest_config(super::config(200))]

    /// Canonical construction preserves values: the pool's value equals a direct f64
    /// evaluation of the same tree.
    #[test]
    fn construction_preserves_values(t in tree(), v in point()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let want = t.eval(&v);
        let got = p.eval_f64(e, &env(&p, &v));
        let scale = rounding_scale(&p, e, &v);
        prop_assert!((got - want).abs() <= 1e-9 * (1.0 + scale + want.abs()), "{got} vs {want}");
    }

    /// Building the same tree twice, or in another pool after unrelated work, gives the same
    /// structure (handle in one pool, printed form across pools).
    #[test]
    fn construction_is_deterministic(t in tree(), u in tree()) {
        let mut p = Pool::new();
        let a = t.build(&mut p);
        let b = t.build(&mut p);
        prop_assert_eq!(a, b);
        let mut q = Pool::new();
        let _ = u.build(&mut q);
        let c = t.build(&mut q);
        let name = |s: &str| s.to_string();
        prop_assert_eq!(
            crate::symbolic::print::unicode(&p, a, &name),
            crate::symbolic::print::unicode(&q, c, &name)
        );
    }
}
