//! The generated right-hand side of a group-dependent system against a hand-written one
//! (issue 13: ratio <= 1.10): the heavy top through its attitude R
//! (`ep_systems::HeavyTopInSpace`, state `(Pi, R row by row)`, 12 numbers) against the same
//! equations written by hand, `dPi/dt = Pi × Omega + m g Gamma × chi` with `Gamma` = R's third
//! row and `dR/dt = R hat(Omega)`, both straight-line f64 code.
//!
//! Each iteration offsets the first component by `(i mod 1024) 1e-12` from an iteration counter,
//! through `black_box`, so nothing is hoisted and no call depends on the previous one (as in
//! `generated.rs`).

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::LiePoisson;
use ep_systems::HeavyTopInSpace;
use std::hint::black_box;

/// The hand-written right-hand side, as one would write it for this state layout.
fn hand_rhs(s: &HeavyTopInSpace, x: &SVector<f64, 12>) -> SVector<f64, 12> {
    let (p1, p2, p3) = (x[0], x[1], x[2]);
    let (w1, w2, w3) = (p1 / s.i1, p2 / s.i2, p3 / s.i3);
    let mg = s.m * s.g;
    let (g1, g2, g3) = (x[9], x[10], x[11]);
    let mut f = SVector::<f64, 12>::zeros();
    f[0] = p2 * w3 - p3 * w2 + mg * (g2 * s.chi3 - g3 * s.chi2);
    f[1] = p3 * w1 - p1 * w3 + mg * (g3 * s.chi1 - g1 * s.chi3);
    f[2] = p1 * w2 - p2 * w1 + mg * (g1 * s.chi2 - g2 * s.chi1);
    // (R hat(w))_ab = r_a,b+1 w_b+2 - r_a,b+2 w_b+1 (indices mod 3): row a of R times hat(w).
    for a in 0..3 {
        let (r1, r2, r3) = (x[3 + 3 * a], x[4 + 3 * a], x[5 + 3 * a]);
        f[3 + 3 * a] = r2 * w3 - r3 * w2;
        f[4 + 3 * a] = r3 * w1 - r1 * w3;
        f[5 + 3 * a] = r1 * w2 - r2 * w1;
    }
    f
}

fn group_dependent_rhs(c: &mut Criterion) {
    let top = HeavyTopInSpace::default();
    let r = ep_core::groups::so3::exp(&ep_core::nalgebra::Vector3::new(0.3, -0.7, 0.5));
    let mut x0 = SVector::<f64, 12>::zeros();
    x0[0] = 0.4;
    x0[1] = -0.3;
    x0[2] = 2.0;
    for a in 0..3 {
        for b in 0..3 {
            x0[3 + 3 * a + b] = r[(a, b)];
        }
    }
    let err = (top.rhs(&x0) - hand_rhs(&top, &x0)).amax();
    assert!(
        err < 1e-14,
        "the hand-written rhs differs from the generated one by {err:e}"
    );
    let mut group = c.benchmark_group("heavy_top_in_space");
    group.bench_function("rhs/generated", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(top.rhs(black_box(&x)))
        })
    });
    group.bench_function("rhs/hand-written", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(hand_rhs(&top, black_box(&x)))
        })
    });
    group.finish();
}

criterion_group!(benches, group_dependent_rhs);
criterion_main!(benches);
