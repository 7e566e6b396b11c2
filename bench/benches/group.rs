//! The generated right-hand side of a group-dependent system against a hand-written one
//! (target ratio <= 1.10): the heavy top through its attitude R
//! (`ep_systems::HeavyTopInSpace`, state `(Pi, R row by row)`, 12 numbers) against the same
//! equations written by hand, `dPi/dt = Pi × Omega + m g Gamma × chi` with `Gamma` = R's third
//! row and `dR/dt = R hat(Omega)`, both straight-line f64 code.
//!
//! Second, the seed's charged spinning particle in a uniform field derived by the macro
//! (`seed_particle::SeedParticleUniform` through `SeedFlow`: the constraint `K(g) xi = b(g)`
//! evaluated and solved, then `dg/dt = g xi`, 20 numbers) against the hand-derived
//! `relativistic::ChargedSpinningParticle` (the force and torque of the relativistic module
//! docs with the 4x4 closure solve, 14 numbers), at the same physical state.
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

fn seed_particle_rhs(c: &mut Criterion) {
    use ep_core::nalgebra::{Matrix4, Vector3, Vector4};
    use ep_core::VectorField;
    use ep_systems::relativistic::charged::ChargedSpinningParticle;
    use ep_systems::relativistic::fields::UniformField;
    use ep_systems::relativistic::seed_particle::{
        group_state, spacetime_state, SeedFlow, SeedParticleUniform,
    };
    let (e, b) = (Vector3::new(0.05, -0.03, 0.02), Vector3::new(0.1, 0.2, 1.0));
    let derived = SeedParticleUniform {
        m: 1.0,
        lambda: 1e-3,
        e: 1.0,
        g_factor: 2.4,
        ex: e[0],
        ey: e[1],
        ez: e[2],
        bx: b[0],
        by: b[1],
        bz: b[2],
    };
    let hand = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 1e-3, UniformField::new(e, b)).unwrap();
    let flow = SeedFlow::new(&derived).unwrap();
    // A boost of rapidity 0.6 along x.
    let mut l = Matrix4::identity();
    let (ch, sh) = (0.6f64.cosh(), 0.6f64.sinh());
    l[(0, 0)] = ch;
    l[(1, 1)] = ch;
    l[(0, 1)] = sh;
    l[(1, 0)] = sh;
    let g0 = group_state(&l, &Vector4::new(0.0, 0.3, -0.2, 0.1));
    let x0 = spacetime_state(&hand, &g0);
    assert!(flow.derivative(0.0, &g0).iter().all(|v| v.is_finite()));
    let mut group = c.benchmark_group("seed_particle_uniform");
    group.bench_function("rhs/derived-by-the-macro", |bench| {
        let mut i = 0u32;
        bench.iter(|| {
            i = i.wrapping_add(1);
            let mut x = g0;
            x[4] += f64::from(i & 1023) * 1e-12;
            black_box(flow.derivative(0.0, black_box(&x)))
        })
    });
    group.bench_function("rhs/hand-derived", |bench| {
        let mut i = 0u32;
        bench.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(hand.derivative(0.0, black_box(&x)))
        })
    });
    group.finish();
}

criterion_group!(benches, group_dependent_rhs, seed_particle_rhs);
criterion_main!(benches);
