//! The cost of watching for events that never fire: a run with one event function (evaluated
//! once per step, never changing sign) against the same run without, side by side. Free rigid
//! body (the cheapest right-hand side, so the relative overhead is the largest), HLW body.
//!
//! `cargo bench -p ep-bench --bench events -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::{Event, FnField, Method, Simulation};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let inertia = [2.0, 1.0, 2.0 / 3.0];
    let body = FnField::new(move |_t, p: &SVector<f64, 3>| {
        let w = SVector::<f64, 3>::new(p[0] / inertia[0], p[1] / inertia[1], p[2] / inertia[2]);
        p.cross(&w)
    });
    let x0 = SVector::<f64, 3>::new(1.1f64.cos(), 0.0, 1.1f64.sin());
    let mut group = c.benchmark_group("events");
    for (method, setting) in [
        (Method::Rk4, 0.01),
        (Method::Gauss6, 0.05),
        (Method::Dop853, 1e-10),
    ] {
        let sim = Simulation::new(&body, x0)
            .method(method)
            .t_end(100.0)
            .record_every(usize::MAX);
        let sim = if method.is_adaptive() {
            sim.tolerance(setting, setting * 1e-2)
        } else {
            sim.dt(setting)
        };
        group.bench_function(format!("{}/plain", method.name()), |b| {
            b.iter(|| black_box(sim.run().unwrap()))
        });
        // |Pi| = 1, so Pi_1 - 2 never changes sign.
        let watched = sim.event(Event::new("never", |_t, x: &SVector<f64, 3>| x[0] - 2.0).rising());
        group.bench_function(format!("{}/one_event_never_firing", method.name()), |b| {
            b.iter(|| {
                let traj = watched.run().unwrap();
                assert!(traj.events().is_empty());
                black_box(traj)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
