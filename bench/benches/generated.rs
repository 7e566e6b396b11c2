//! Generated versus hand-written right-hand sides and Jacobians, side by side in one run
//! (issue 3: generated heavy-top `rhs` within 1.10x and `jacobian` within 1.25x of the
//! hand-written ones; issue 7: the same for the free rigid body and Kirchhoff's equations).
//!
//! Each iteration evaluates at `x0` with its first component offset by `(i mod 1024) 1e-12`
//! from an iteration counter, through `black_box`, so nothing can be hoisted out of the loop and
//! no call depends on the previous one (a running `x[0] += h` would chain the calls through a
//! load-add-store as long as the cheapest of them).

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::LiePoisson;
use ep_tests::oracles;
use std::hint::black_box;

fn pair<G, H, const N: usize>(
    c: &mut Criterion,
    name: &str,
    generated: &G,
    hand: &H,
    x0: SVector<f64, N>,
) where
    G: LiePoisson<N>,
    H: LiePoisson<N>,
{
    let mut group = c.benchmark_group(name);
    group.bench_function("rhs/generated", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(generated.rhs(black_box(&x)))
        })
    });
    group.bench_function("rhs/hand-written", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(hand.rhs(black_box(&x)))
        })
    });
    group.bench_function("jacobian/generated", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(generated.jacobian(black_box(&x)))
        })
    });
    group.bench_function("jacobian/hand-written", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(hand.jacobian(black_box(&x)))
        })
    });
    group.finish();
}

fn generated_vs_hand_written(c: &mut Criterion) {
    let top = ep_systems::HeavyTop::default();
    let hand_top = oracles::HeavyTop::reference();
    let x6 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    pair(c, "heavy_top", &top, &hand_top, x6);

    let body = ep_systems::FreeRigidBody {
        i1: 2.0,
        i2: 1.0,
        i3: 2.0 / 3.0,
    };
    let hand_body = oracles::RigidBody::hlw();
    pair(
        c,
        "free_rigid_body",
        &body,
        &hand_body,
        oracles::RigidBody::hlw_initial_state(),
    );

    let fluid = ep_systems::Kirchhoff::default();
    let k = ep_systems::Kirchhoff::default();
    let hand_fluid = oracles::Kirchhoff {
        i1: k.i1,
        i2: k.i2,
        i3: k.i3,
        m1: k.m1,
        m2: k.m2,
        m3: k.m3,
    };
    pair(
        c,
        "kirchhoff",
        &fluid,
        &hand_fluid,
        SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]),
    );
}

criterion_group!(benches, generated_vs_hand_written);
criterion_main!(benches);
