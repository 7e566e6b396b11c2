//! Steps per second of ep's integrators on the hand-written heavy top (`HeavyTop::reference()`,
//! the `reference.json` initial state), and RK4 against a bare hand-rolled loop over the same
//! right-hand side in the same run (target: ours >= 0.8x the bare loop).
//!
//! Run with short times on a shared machine:
//! `cargo bench -p ep-bench -- --warm-up-time 1 --measurement-time 3`.
//! Criterion's "thrpt" column is steps/s (one element = one step).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use ep_bench::bare_rk4;
use ep_core::nalgebra::SVector;
use ep_core::prelude::*;
use ep_tests::oracles::HeavyTop;

fn y0() -> SVector<f64, 6> {
    SVector::<f64, 6>::new(0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964)
}

/// A fixed-step run of `steps` steps of size `h`, recording only the first and last state so
/// that the measurement is the stepping.
fn run(top: &HeavyTop, method: Method, h: f64, steps: usize) -> SVector<f64, 6> {
    let traj = Simulation::new(top, y0())
        .method(method)
        .dt(h)
        .t_end(h * steps as f64)
        .record_every(usize::MAX)
        .run()
        .expect("benchmark run");
    assert_eq!(traj.stats().steps, steps);
    *traj.last()
}

fn rk4_vs_bare(c: &mut Criterion) {
    let top = HeavyTop::reference();
    let (h, steps) = (1e-3, 10_000);
    let mut g = c.benchmark_group("rk4");
    g.throughput(Throughput::Elements(steps as u64));
    g.bench_function("bare-loop", |b| {
        b.iter(|| bare_rk4(black_box(&top), black_box(y0()), h, steps))
    });
    g.bench_function("ep", |b| {
        b.iter(|| run(black_box(&top), Method::Rk4, h, steps))
    });
    // The baseline again after ours, so that a change of machine load during the group shows
    // up as a difference between the two baseline runs instead of silently biasing the ratio.
    g.bench_function("bare-loop-again", |b| {
        b.iter(|| bare_rk4(black_box(&top), black_box(y0()), h, steps))
    });
    g.finish();
}

fn implicit(c: &mut Criterion) {
    let top = HeavyTop::reference();
    for (method, h, steps) in [
        (Method::ImplicitMidpoint, 1e-2, 1000),
        (Method::ImplicitMidpoint, 1e-3, 1000),
        (Method::Gauss4, 1e-2, 1000),
        (Method::Gauss6, 1e-2, 1000),
        (Method::Gauss6, 1e-1, 100),
    ] {
        let mut g = c.benchmark_group(method.name());
        g.throughput(Throughput::Elements(steps as u64));
        g.bench_function(format!("h={h}"), |b| {
            b.iter(|| run(black_box(&top), method, h, steps))
        });
        g.finish();
    }
}

fn adaptive(c: &mut Criterion) {
    let top = HeavyTop::reference();
    for method in Method::ALL.into_iter().filter(|m| m.is_adaptive()) {
        let sim = |top: &HeavyTop| {
            Simulation::new(top, y0())
                .method(method)
                .tolerance(1e-10, 1e-12)
                .t_end(10.0)
                .record_every(usize::MAX)
                .run()
                .expect("benchmark run")
        };
        let steps = sim(&top).stats().steps;
        let mut g = c.benchmark_group(method.name());
        g.throughput(Throughput::Elements(steps as u64));
        g.bench_function("rtol=1e-10", |b| b.iter(|| *sim(black_box(&top)).last()));
        g.finish();
    }
}

criterion_group!(benches, rk4_vs_bare, implicit, adaptive);
criterion_main!(benches);
