//! CSE and emission: the program computes the outputs (interpreted, and the emitted tokens
//! interpreted by `interp`), shares what it should, and emits lean, deterministic code.

use proc_macro2::TokenStream;
use proptest::prelude::*;
use quote::{format_ident, quote};

use super::interp;
use super::systems::{energy, general_top};
use super::tree::{env, point, tree, NAMES};
use crate::symbolic::cse::cse;
use crate::symbolic::tokens::{emit, emit_expr, emit_outputs};
use crate::symbolic::{Expr, Func, Pool};

fn plain(name: &str) -> TokenStream {
    let id = format_ident!("{}", name);
    quote!(#id)
}

fn text(t: &TokenStream) -> String {
    t.to_string()
}

/// The heavy top's rhs, Jacobian and energy, together.
fn top_outputs(p: &mut Pool) -> (Vec<Expr>, super::systems::Top) {
    let top = general_top(p);
    let mut outs: Vec<Expr> = top.rhs.to_vec();
    for i in 0..6 {
        for j in 0..6 {
            outs.push(p.diff(top.rhs[i], top.x[j]));
        }
    }
    outs.push(energy(p, &top));
    (outs, top)
}

fn top_values(name: &str) -> Option<f64> {
    let names = [
        "p1", "p2", "p3", "g1", "g2", "g3", "i1", "i2", "i3", "m", "g", "chi1", "chi2", "chi3",
    ];
    let vals = [
        0.3, -1.1, 0.7, 0.6, 0.0, -0.8, 1.5, 2.5, 3.25, 0.9, 9.81, 0.1, -0.2, 0.35,
    ];
    names.iter().position(|n| *n == name).map(|i| vals[i])
}

#[test]
fn heavy_top_program_computes_the_outputs() {
    let mut p = Pool::new();
    let (outs, _) = top_outputs(&mut p);
    let prog = cse(&mut p, &outs);
    let pool = &p;
    let env = |s: Expr| top_values(pool.symbol_name(s).unwrap()).unwrap();
    let got = prog.eval_f64(&env);
    // The temporaries' values are the canonical expressions they compute.
    assert!(!prog.temps.is_empty());
    for (o, g) in outs.iter().zip(&got) {
        let want = p.eval_f64(*o, &env);
        assert!(
            (g - want).abs() <= 1e-13 * (1.0 + want.abs()),
            "{g} vs {want}"
        );
    }
    let (lets, toks) = emit(&p, &prog, &plain);
    let run = interp::run(&lets, &toks, &top_values).unwrap();
    for (r, g) in run.iter().zip(&got) {
        assert!((r - g).abs() <= 1e-13 * (1.0 + g.abs()), "{r} vs {g}");
    }
}

#[test]
fn heavy_top_shares_reciprocals_angular_velocities_and_mg() {
    let mut p = Pool::new();
    let top = general_top(&mut p);
    let prog = cse(&mut p, &top.rhs);
    for w in top.omega {
        assert!(prog.temps.contains(&w), "ω = p/i is a temporary");
    }
    assert!(prog.temps.contains(&top.mg), "m·g is a temporary");
    // What a person writes: ω = p/I (3 divisions), m·g (1 mul), Π×ω (6 mul, 3 sub),
    // m g (Γ×χ) (3·3 mul, 3 sub), Γ×ω (6 mul, 3 sub), and 3 additions.
    let c = crate::symbolic::tokens::op_count(&p, &prog);
    assert_eq!(c.divs, 3, "{c:?}");
    assert!(c.muls <= 1 + 6 + 9 + 6, "{c:?}");
    assert!(c.adds <= 3 + 3 + 3 + 3, "{c:?}");
    assert_eq!(c.funcs, 0);
    let (lets, outs) = emit(&p, &prog, &plain);
    let code = quote!(#lets [#(#outs),*]).to_string();
    assert!(!code.contains("powi"), "{code}");
    assert!(!code.contains("- 1.0"), "no multiplication by −1: {code}");
}

#[test]
fn a_shared_reciprocal_is_computed_once() {
    let mut p = Pool::new();
    let (i1, a, b, c) = (p.symbol("i1"), p.symbol("a"), p.symbol("b"), p.symbol("c"));
    let outs: Vec<Expr> = [a, b, c].iter().map(|&x| p.div(x, i1).unwrap()).collect();
    let prog = cse(&mut p, &outs);
    let r = p.powi(i1, -1).unwrap();
    assert_eq!(prog.temps, vec![r]);
    let (lets, outs) = emit(&p, &prog, &plain);
    assert_eq!(
        text(&lets),
        format!("let __t{0}_0 : f64 = 1.0_f64 / i1 ;", 1)
    );
    assert!(
        ["c * __t1_0", "__t1_0 * c"].contains(&text(&outs[2]).as_str()),
        "{}",
        text(&outs[2])
    );
    let n = crate::symbolic::tokens::op_count(&p, &prog);
    assert_eq!((n.divs, n.muls), (1, 3));
}

#[test]
fn identical_subexpressions_become_one_temporary() {
    let mut p = Pool::new();
    let (x, y, a, b) = (p.symbol("x"), p.symbol("y"), p.symbol("a"), p.symbol("b"));
    let s = p.add(x, y);
    let sin = p.func(Func::Sin, s);
    let o1 = p.mul(sin, a);
    let o2 = p.mul(sin, b);
    let prog = cse(&mut p, &[o1, o2]);
    assert!(prog.temps.contains(&sin));
    let (lets, outs) = emit(&p, &prog, &plain);
    assert_eq!(text(&lets).matches("sin").count(), 1, "{}", text(&lets));
    assert_eq!(outs.len(), 2);
    // A subset emits only what it needs, inlining single uses.
    let (lets1, outs1) = emit_outputs(&p, &prog, &[1], &plain);
    assert!(lets1.is_empty(), "{}", text(&lets1));
    assert_eq!(text(&outs1[0]), "(x + y) . sin () * b");
}

#[test]
fn emitted_forms_are_lean() {
    let mut p = Pool::new();
    let (x, y) = (p.symbol("x"), p.symbol("y"));
    let cases: Vec<(Expr, &str)> = vec![
        (p.powi(x, 2).unwrap(), "x * x"),
        (p.powi(x, 3).unwrap(), "x * x * x"),
        (p.powi(x, 5).unwrap(), "x . powi (5)"),
        (p.sub(x, y), "x - y"),
        (p.sub(y, x), "y - x"),
        (p.neg(x), "- x"),
        (p.scale(2.into(), x), "2.0_f64 * x"),
        (p.div(x, y).unwrap(), "x / y"),
        (p.powi(y, -2).unwrap(), "1.0_f64 / (y * y)"),
        (p.func(Func::Ln, x), "x . ln ()"),
    ];
    for (e, want) in cases {
        assert_eq!(text(&emit_expr(&p, e, &plain)), want);
    }
    let s = p.add(x, y);
    let inv = p.powi(s, -1).unwrap();
    assert_eq!(text(&emit_expr(&p, inv, &plain)), "1.0_f64 / (x + y)");
    let third = p.num(crate::symbolic::Rational::new(1, 3).unwrap());
    let t = p.mul(third, x);
    let e = p.sub(t, y);
    assert_eq!(
        text(&emit_expr(&p, e, &plain)),
        "0.3333333333333333_f64 * x - y"
    );
    let one = p.one();
    let e = p.sub(one, x);
    assert_eq!(text(&emit_expr(&p, e, &plain)), "1.0_f64 - x");
    // Fields as symbols.
    let field = |n: &str| {
        let id = format_ident!("{}", n);
        quote!(self.#id)
    };
    let x2 = p.powi(x, 2).unwrap();
    assert_eq!(text(&emit_expr(&p, x2, &field)), "self . x * self . x");
}

#[test]
fn emission_is_deterministic() {
    let build = || {
        let mut p = Pool::new();
        let (outs, _) = top_outputs(&mut p);
        let prog = cse(&mut p, &outs);
        let (lets, outs) = emit(&p, &prog, &plain);
        quote!(#lets #(#outs)*).to_string()
    };
    assert_eq!(build(), build());
}

#[test]
fn programs_of_one_pool_have_distinct_temporaries() {
    let mut p = Pool::new();
    let (x, y) = (p.symbol("x"), p.symbol("y"));
    let s = p.add(x, y);
    let sin = p.func(Func::Sin, s);
    let a = p.mul(sin, x);
    let b = p.mul(sin, y);
    let p1 = cse(&mut p, &[a, b]);
    let p2 = cse(&mut p, &[a, b]);
    let (l1, o1) = emit(&p, &p1, &plain);
    let (l2, o2) = emit(&p, &p2, &plain);
    // Emitting both into one body and using the first program's outputs last still works.
    let all: Vec<TokenStream> = o2.into_iter().chain(o1).collect();
    let lets = quote!(#l1 #l2);
    let v = interp::run(&lets, &all, &|n| match n {
        "x" => Some(0.5),
        "y" => Some(1.5),
        _ => None,
    })
    .unwrap();
    let want_a = 2f64.sin() * 0.5;
    assert!((v[2] - want_a).abs() < 1e-15 && (v[0] - want_a).abs() < 1e-15);
}

fn tree_env(name: &str, v: &[f64; 3]) -> Option<f64> {
    NAMES.iter().position(|n| *n == name).map(|i| v[i])
}

proptest! {
    #![proptest_config(super::config(200))]

    /// For random trees and their gradients: the program's interpretation and the emitted
    /// code's interpretation both equal the direct evaluation, and the tokens parse as a block.
    #[test]
    fn programs_and_emitted_code_compute_the_outputs(t in tree(), v in point()) {
        let mut p = Pool::new();
        let e = t.build(&mut p);
        let mut outs = vec![e];
        for n in NAMES {
            let s = p.symbol(n);
            outs.push(p.diff(e, s));
        }
        let prog = cse(&mut p, &outs);
        let got = prog.eval_f64(&env(&p, &v));
        let (lets, toks) = emit(&p, &prog, &plain);
        let block: Result<syn::Block, _> = syn::parse2(quote!({ #lets [#(#toks),*] }));
        prop_assert!(block.is_ok(), "does not parse: {}", quote!(#lets #(#toks)*));
        let ran = interp::run(&lets, &toks, &|n| tree_env(n, &v)).map_err(TestCaseError::fail)?;
        for (k, &o) in outs.iter().enumerate() {
            let (want, scale) = p.eval_scaled(o, &env(&p, &v)).expect("finite at points in [0.5, 2]");
            let tol = 1e-10 * (1.0 + scale + want.abs());
            prop_assert!((got[k] - want).abs() <= tol, "program: {} vs {}", got[k], want);
            prop_assert!((ran[k] - want).abs() <= tol, "emitted: {} vs {}", ran[k], want);
        }
        let single = emit_expr(&p, e, &plain);
        let one = interp::run_expr(&single, &|n| tree_env(n, &v)).map_err(TestCaseError::fail)?;
        prop_assert!((one - got[0]).abs() <= 1e-10 * (1.0 + got[0].abs()));
    }
}
