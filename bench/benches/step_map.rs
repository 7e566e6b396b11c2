//! One Gauss6 step of the heavy top as a step map, with every Jacobian (`A = dx1/dx`, 6 × 6,
//! and `P = dx1/dp`, 6 × 8), against the plain step and the step with `A` only, side by side
//! in one run. Target: the step with all its Jacobians within 5 µs.
//!
//! Run: `cargo bench -p ep-bench --bench step_map -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::{Method, StepMap};
use ep_systems::HeavyTop;
use std::hint::black_box;

fn step_map(c: &mut Criterion) {
    let top = HeavyTop::default();
    let map = StepMap::new(&top, Method::Gauss6, 0.01).expect("gauss6 has a step map");
    let x = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let mut group = c.benchmark_group("step_map/heavy_top/gauss6");
    group.bench_function("step", |b| {
        b.iter(|| map.step(black_box(&x)).expect("step"))
    });
    group.bench_function("step_and_A", |b| {
        b.iter(|| map.derivative(black_box(&x)).expect("step"))
    });
    group.bench_function("step_A_and_P", |b| {
        b.iter(|| map.jacobians::<8>(black_box(&x)).expect("step"))
    });
    group.finish();
}

criterion_group!(benches, step_map);
criterion_main!(benches);
