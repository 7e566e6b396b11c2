//! Unicode and LaTeX printing: order by names, signs, parentheses, independence from how the
//! expression was built.

use crate::symbolic::print::{latex, unicode};
use crate::symbolic::{Expr, Func, Pool, Rational};

fn name(s: &str) -> String {
    s.to_string()
}

fn tex(s: &str) -> String {
    match s {
        "p1" => "\\Pi_1".into(),
        "p2" => "\\Pi_2".into(),
        "p3" => "\\Pi_3".into(),
        "i2" => "I_2".into(),
        "i3" => "I_3".into(),
        other => other.into(),
    }
}

fn syms(p: &mut Pool, names: &[&str]) -> Vec<Expr> {
    names.iter().map(|n| p.symbol(n)).collect()
}

#[test]
fn unicode_is_readable() {
    let mut p = Pool::new();
    let v = syms(
        &mut p,
        &["a", "b", "p1", "p2", "p3", "g1", "g2", "g3", "i1", "x"],
    );
    let (a, b) = (v[0], v[1]);
    let s = p.add(a, b);
    let s2 = p.powi(s, 2).unwrap();
    let e = p.expand(s2);
    assert_eq!(unicode(&p, e, &name), "a² + 2·a·b + b²");
    assert_eq!(unicode(&p, s2, &name), "(a + b)²");
    let t: Vec<Expr> = (0..3).map(|i| p.mul(v[2 + i], v[5 + i])).collect();
    let pg = p.sum(&t);
    assert_eq!(unicode(&p, pg, &name), "g1·p1 + g2·p2 + g3·p3");
    // p1 g2 − 2 p3² / i1
    let pg2 = p.mul(v[2], v[6]);
    let p3s = p.powi(v[4], 2).unwrap();
    let q = p.div(p3s, v[8]).unwrap();
    let q = p.scale(Rational::from(2), q);
    let e = p.sub(pg2, q);
    assert_eq!(unicode(&p, e, &name), "g2·p1 − 2·i1⁻¹·p3²");
    let e = p.sub(b, a);
    assert_eq!(unicode(&p, e, &name), "−a + b");
    let half = p.num(Rational::new(-1, 2).unwrap());
    let e = p.add(half, v[9]);
    assert_eq!(unicode(&p, e, &name), "x − 1/2");
    let e = p.scale(Rational::new(3, 2).unwrap(), v[9]);
    assert_eq!(unicode(&p, e, &name), "(3/2)·x");
    let sx = p.func(Func::Sin, v[9]);
    let rx = p.func(Func::Sqrt, s);
    let e = p.mul(sx, rx);
    assert_eq!(unicode(&p, e, &name), "sin(x)·√(a + b)");
    let m = p.int(-7);
    assert_eq!(unicode(&p, m, &name), "−7");
    // Natural order of names: p2 before p10.
    let p10 = p.symbol("p10");
    let e = p.add(p10, v[3]);
    assert_eq!(unicode(&p, e, &name), "p2 + p10");
}

#[test]
fn latex_uses_fractions_and_the_symbol_map() {
    let mut p = Pool::new();
    let v = syms(&mut p, &["p2", "p3", "i2", "i3", "x"]);
    let n = p.mul(v[0], v[1]);
    let a = p.div(n, v[3]).unwrap();
    let b = p.div(n, v[2]).unwrap();
    let e = p.sub(a, b);
    assert_eq!(
        latex(&p, e, &tex),
        "-\\frac{\\Pi_2 \\Pi_3}{I_2} + \\frac{\\Pi_2 \\Pi_3}{I_3}"
    );
    let x = v[4];
    let e = p.scale(Rational::new(1, 2).unwrap(), x);
    assert_eq!(latex(&p, e, &tex), "\\frac{x}{2}");
    let e = p.scale(Rational::new(-3, 2).unwrap(), x);
    assert_eq!(latex(&p, e, &tex), "-\\frac{3 x}{2}");
    let s = p.func(Func::Sin, x);
    let s2 = p.powi(s, 2).unwrap();
    assert_eq!(latex(&p, s2, &tex), "\\sin^{2}\\left(x\\right)");
    let r = p.func(Func::Sqrt, x);
    assert_eq!(latex(&p, r, &tex), "\\sqrt{x}");
    let ex = p.func(Func::Exp, x);
    assert_eq!(latex(&p, ex, &tex), "e^{x}");
    let one = p.one();
    let d = p.add(x, one);
    let inv = p.powi(d, -2).unwrap();
    assert_eq!(latex(&p, inv, &tex), "\\frac{1}{\\left(x + 1\\right)^{2}}");
    let inv1 = p.powi(d, -1).unwrap();
    let t = p.scale(Rational::from(2), inv1);
    let t = p.mul(t, x);
    assert_eq!(latex(&p, t, &tex), "\\frac{2 x}{x + 1}");
    let x3 = p.powi(x, 3).unwrap();
    assert_eq!(latex(&p, x3, &tex), "x^{3}");
    let half = p.num(Rational::new(1, 2).unwrap());
    assert_eq!(latex(&p, half, &tex), "\\frac{1}{2}");
}

#[test]
fn printing_does_not_depend_on_construction_order() {
    let build = |reverse: bool| {
        let mut p = Pool::new();
        let mut names = vec!["a", "b", "c", "d"];
        if reverse {
            names.reverse();
        }
        for n in &names {
            p.symbol(n);
        }
        let v: Vec<Expr> = ["a", "b", "c", "d"].iter().map(|n| p.symbol(n)).collect();
        let ab = p.mul(v[0], v[1]);
        let cd = p.mul(v[2], v[3]);
        let c2 = p.powi(v[2], 2).unwrap();
        let s = p.sum(&[cd, ab, c2]);
        let inv = p.powi(s, -1).unwrap();
        let e = p.add(inv, v[3]);
        (unicode(&p, e, &name), latex(&p, e, &name))
    };
    assert_eq!(build(false), build(true));
}
