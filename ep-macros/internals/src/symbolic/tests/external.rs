//! External calls: the chain rule against the formula written by hand, commuting mixed
//! partials, the zero test's treatment of calls as independent atoms (sound: identities
//! that hold for every function are found; a difference of distinct calls is not zero), and
//! the emitted call.

use crate::symbolic::{cse, print, tokens, Pool};

fn setup() -> (Pool, [crate::symbolic::Expr; 2]) {
    let mut pool = Pool::new();
    let x = pool.symbol("x");
    let y = pool.symbol("y");
    (pool, [x, y])
}

#[test]
fn chain_rule_raises_one_order_per_argument() {
    let (mut p, [x, y]) = setup();
    // f(x², x·y): ∂/∂x = ∂₁f · 2x + ∂₂f · y.
    let x2 = p.mul(x, x);
    let xy = p.mul(x, y);
    let f = p.external(0, "f", vec![0, 0], vec![x2, xy]);
    let d = p.diff(f, x);
    let d1 = p.external(0, "f", vec![1, 0], vec![x2, xy]);
    let d2 = p.external(0, "f", vec![0, 1], vec![x2, xy]);
    let two_x = p.scale(crate::symbolic::Rational::from(2), x);
    let t1 = p.mul(d1, two_x);
    let t2 = p.mul(d2, y);
    let expected = p.add(t1, t2);
    assert_eq!(d, expected);
    // Mixed partials in either order have one expanded form (the multi-index of ∂₁∂₂f does
    // not record the order).
    let dxy = {
        let dy = p.diff(f, y);
        p.diff(dy, x)
    };
    let dyx = {
        let dx = p.diff(f, x);
        p.diff(dx, y)
    };
    assert_eq!(p.expand(dxy), p.expand(dyx));
    // Nothing depends on a symbol the arguments do not contain.
    let z = p.symbol("z");
    assert_eq!(p.diff(f, z), p.zero());
}

#[test]
fn zero_test_treats_calls_as_independent_atoms() {
    let (mut p, [x, y]) = setup();
    let fx = p.external(0, "f", vec![0], vec![x]);
    let fy = p.external(0, "f", vec![0], vec![y]);
    let gx = p.external(1, "g", vec![0], vec![x]);
    // (f(x) + g(x))² − f(x)² − 2 f(x) g(x) − g(x)² ≡ 0 for every f, g.
    let s = p.add(fx, gx);
    let s2 = p.mul(s, s);
    let f2 = p.mul(fx, fx);
    let g2 = p.mul(gx, gx);
    let fg = p.mul(fx, gx);
    let two_fg = p.scale(crate::symbolic::Rational::from(2), fg);
    let r = p.sub(s2, f2);
    let r = p.sub(r, two_fg);
    let r = p.sub(r, g2);
    assert!(p.zero_test(r).is_zero());
    // f(x) − f(y) and f(x) − g(x) are not zero for every f, g.
    let d = p.sub(fx, fy);
    assert!(!p.zero_test(d).is_zero());
    let d = p.sub(fx, gx);
    assert!(!p.zero_test(d).is_zero());
    // Chain-rule terms cancel exactly: d/dx [f(x) y] − ∂₁f(x) y = 0.
    let fxy = p.mul(fx, y);
    let dfxy = p.diff(fxy, x);
    let f1 = p.external(0, "f", vec![1], vec![x]);
    let f1y = p.mul(f1, y);
    let r = p.sub(dfxy, f1y);
    assert!(p.zero_test(r).is_zero());
}

#[test]
fn calls_print_and_emit() {
    let (mut p, [x, y]) = setup();
    let f = p.external(2, "bx", vec![1, 0], vec![x, y]);
    let e = p.mul(f, y);
    let text = print::unicode(&p, e, &|s| s.to_string());
    assert!(text.contains("∂₁bx(x, y)"), "{text}");
    let program = cse::cse(&mut p, &[e]);
    let (_, outs) = tokens::emit(&p, &program, &|s| {
        let id = proc_macro2::Ident::new(s, proc_macro2::Span::call_site());
        quote::quote!(#id)
    });
    let code = outs[0].to_string();
    assert!(
        code.contains("ExternalFunctions :: external (self , 2usize , & [1u8 , 0u8] , & [x , y])"),
        "{code}"
    );
    // Program evaluation asks the environment for the call's value, as for a symbol.
    let v = program.eval_f64(&|s| if s == f { 3.0 } else { 5.0 });
    assert_eq!(v, vec![15.0]);
}
