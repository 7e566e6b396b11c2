//! Expansion time of `#[euler_poincare]`: the heavy top must expand in under 100 ms,
//! a 10-dimensional algebra with a 10-dimensional advected space in under 2 s. Measured on the
//! library entry point that the proc macro calls, so the numbers are the macro's own work.
//! `expand/manakov_so_N` is the n-dimensional rigid body on the built-in `so(N)` with its
//! three proved invariants (`sum p_ab^2`, `tr M^4`, `-tr(M^2 J^2)`), the proofs' growth in N.

use criterion::{criterion_group, criterion_main, Criterion};
use quote::quote;
use std::hint::black_box;

fn heavy_top() -> (proc_macro2::TokenStream, proc_macro2::TokenStream) {
    let attr = quote! {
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
    };
    let item = quote! {
        pub struct HeavyTop { pub i1: f64, pub i2: f64, pub i3: f64, pub m: f64, pub g: f64,
                              pub chi1: f64, pub chi2: f64, pub chi3: f64 }
    };
    (attr, item)
}

/// poincare (dimension 10) with a Minkowski vector (4) and the adjoint quantity (10)... the
/// issue's example is one vector and one adjoint quantity; this uses both, 14 advected
/// components, with a generic diagonal quadratic Lagrangian coupling all of them.
fn poincare_vector_adjoint() -> (proc_macro2::TokenStream, proc_macro2::TokenStream) {
    let attr = quote! {
        algebra = poincare,
        velocity = [wj1, wj2, wj3, wk1, wk2, wk3, v0, v1, v2, v3],
        momentum = [mj1, mj2, mj3, mk1, mk2, mk3, q0, q1, q2, q3],
        advected(z = [z0, z1, z2, z3], rep = vector),
        advected(f = [f1, f2, f3, f4, f5, f6, f7, f8, f9, f10], rep = adjoint),
        lagrangian = 0.5 * (a1 * wj1 * wj1 + a2 * wj2 * wj2 + a3 * wj3 * wj3
                + a4 * wk1 * wk1 + a5 * wk2 * wk2 + a6 * wk3 * wk3
                + b0 * v0 * v0 + b1 * v1 * v1 + b2 * v2 * v2 + b3 * v3 * v3)
            - k * (z0 * z0 + z1 * z1 + z2 * z2 + z3 * z3)
            - c * (f1 * f7 + f2 * f8 + f3 * f9 + f4 * f10 + f5 * f5 + f6 * f6),
    };
    let item = quote! {
        pub struct Big { pub a1: f64, pub a2: f64, pub a3: f64, pub a4: f64, pub a5: f64, pub a6: f64,
                         pub b0: f64, pub b1: f64, pub b2: f64, pub b3: f64, pub k: f64, pub c: f64 }
    };
    (attr, item)
}

/// so31 with the Lorentz matrix in the state (`group = [..]`, 16 entries) and an invariant that
/// holds only on the group: the worst case of the proof modulo `g^T eta g = eta` (16 sign
/// components, each a Cayley substitution).
fn lorentz_group_invariant() -> (proc_macro2::TokenStream, proc_macro2::TokenStream) {
    let attr = quote! {
        algebra = so31,
        group = [l00, l01, l02, l03, l10, l11, l12, l13, l20, l21, l22, l23, l30, l31, l32, l33],
        velocity = [w1, w2, w3, b1, b2, b3],
        momentum = [j1, j2, j3, k1, k2, k3],
        lagrangian = 0.5 * (w1 * w1 + 2 * w2 * w2 + 3 * w3 * w3 + b1 * b1 + b2 * b2 + b3 * b3)
            - c * l00,
        conserved(column_norm = l00 * l00 - l10 * l10 - l20 * l20 - l30 * l30),
    };
    let item = quote! { pub struct LorentzTop { pub c: f64 } };
    (attr, item)
}

/// Manakov's body on `so(n)`, `l = 1/2 sum_{a<b} (j_a + j_b) w_ab^2`, with the invariants
/// `sum p_ab^2`, `tr M^4` (through defines `s_ac = (M^2)_ac`) and `-tr(M^2 J^2)`; the same
/// text as `ep_tests::orthogonal::manakov_text`.
fn manakov(n: usize) -> (proc_macro2::TokenStream, proc_macro2::TokenStream) {
    use std::fmt::Write;
    let pairs: Vec<(usize, usize)> = (1..=n)
        .flat_map(|a| (a + 1..=n).map(move |b| (a, b)))
        .collect();
    let join = |v: Vec<String>, sep: &str| v.join(sep);
    let entry = |a: usize, b: usize| match a.cmp(&b) {
        std::cmp::Ordering::Less => Some((format!("p{a}_{b}"), 1)),
        std::cmp::Ordering::Greater => Some((format!("p{b}_{a}"), -1)),
        std::cmp::Ordering::Equal => None,
    };
    let mut defines = Vec::new();
    for a in 1..=n {
        for c in a..=n {
            let mut body = String::from("0");
            for b in 1..=n {
                if let (Some((x, sx)), Some((y, sy))) = (entry(a, b), entry(b, c)) {
                    let op = if sx * sy < 0 { '-' } else { '+' };
                    write!(body, " {op} {x} * {y}").unwrap();
                }
            }
            defines.push(format!("s{a}_{c} = {body}"));
        }
    }
    let mut quartic: Vec<String> = (1..=n).map(|a| format!("s{a}_{a} * s{a}_{a}")).collect();
    quartic.extend(
        pairs
            .iter()
            .map(|(a, c)| format!("2 * s{a}_{c} * s{a}_{c}")),
    );
    let text = format!(
        "algebra = so({n}), velocity = [{}], momentum = [{}], define({}), \
         lagrangian = 0.5 * ({}), conserved(casimir2 = {}, casimir4 = {}, manakov = 0 {})",
        join(
            pairs.iter().map(|(a, b)| format!("w{a}_{b}")).collect(),
            ", "
        ),
        join(
            pairs.iter().map(|(a, b)| format!("p{a}_{b}")).collect(),
            ", "
        ),
        defines.join(", "),
        join(
            pairs
                .iter()
                .map(|(a, b)| format!("(j{a} + j{b}) * w{a}_{b} * w{a}_{b}"))
                .collect(),
            " + "
        ),
        join(
            pairs
                .iter()
                .map(|(a, b)| format!("p{a}_{b} * p{a}_{b}"))
                .collect(),
            " + "
        ),
        quartic.join(" + "),
        join(
            (1..=n)
                .map(|a| format!("- s{a}_{a} * j{a} * j{a}"))
                .collect(),
            " "
        ),
    );
    let fields: Vec<String> = (1..=n).map(|a| format!("pub j{a}: f64")).collect();
    let item = format!("pub struct Manakov {{ {} }}", fields.join(", "));
    (text.parse().unwrap(), item.parse().unwrap())
}

fn expansion(c: &mut Criterion) {
    let (attr, item) = heavy_top();
    let out = ep_macros_internals::expand(attr.clone(), item.clone()).to_string();
    assert!(
        !out.contains("compile_error"),
        "heavy top must expand cleanly: {out}"
    );
    c.bench_function("expand/heavy_top", |b| {
        b.iter(|| ep_macros_internals::expand(black_box(attr.clone()), black_box(item.clone())))
    });
    let (attr, item) = poincare_vector_adjoint();
    let out = ep_macros_internals::expand(attr.clone(), item.clone()).to_string();
    assert!(
        !out.contains("compile_error"),
        "poincare system must expand cleanly: {out}"
    );
    let mut group = c.benchmark_group("expand");
    group.sample_size(10);
    group.bench_function("poincare_vector_adjoint", |b| {
        b.iter(|| ep_macros_internals::expand(black_box(attr.clone()), black_box(item.clone())))
    });
    let (attr, item) = lorentz_group_invariant();
    let out = ep_macros_internals::expand(attr.clone(), item.clone()).to_string();
    assert!(
        !out.contains("compile_error"),
        "the Lorentz top must expand cleanly: {out}"
    );
    group.bench_function("lorentz_group_invariant", |b| {
        b.iter(|| ep_macros_internals::expand(black_box(attr.clone()), black_box(item.clone())))
    });
    for n in [4, 6, 8] {
        let (attr, item) = manakov(n);
        let out = ep_macros_internals::expand(attr.clone(), item.clone()).to_string();
        assert!(
            !out.contains("compile_error"),
            "so({n}) must expand cleanly: {out}"
        );
        group.bench_function(format!("manakov_so_{n}"), |b| {
            b.iter(|| ep_macros_internals::expand(black_box(attr.clone()), black_box(item.clone())))
        });
    }
    group.finish();
}

criterion_group!(benches, expansion);
criterion_main!(benches);
