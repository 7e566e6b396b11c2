//! Cost per step of the coadjoint-orbit method `Rkmk4` against `Gauss6` and `Rk4` on the same
//! generated systems, side by side in one group per system: the free rigid body (so(3), Rodrigues'
//! exponential), the heavy top (so(3) ⋉ R^3) and Kirchhoff's body (se(3)), both through the Padé
//! exponential of a 6x6 action, and the algebras declared by brackets, so(5) (10x10) and sl(3)
//! (8x8).
//!
//! Run with short times on a shared machine:
//! `cargo bench -p ep-bench --bench orbit -- --warm-up-time 1 --measurement-time 3`.
//! Criterion's "thrpt" column is steps/s (one element = one step).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use ep_core::prelude::*;
use ep_systems::{FreeRigidBody, HeavyTop, Kirchhoff};
use ep_tests::lie_algebras::{Sl3Body, So5Body};

const H: f64 = 0.05;
const STEPS: usize = 200;
const METHODS: [Method; 3] = [Method::Rk4, Method::Gauss6, Method::Rkmk4];

/// `STEPS` fixed steps, recording only the ends, so that the measurement is the stepping.
fn run<S: LiePoisson<N>, const N: usize>(sys: &S, x0: SVector<f64, N>, method: Method) -> f64 {
    let traj = Simulation::new(sys, x0)
        .method(method)
        .dt(H)
        .t_end(H * STEPS as f64)
        .record_every(usize::MAX)
        .run()
        .expect("benchmark run");
    assert_eq!(traj.stats().steps, STEPS);
    traj.last()[0]
}

fn group<S: LiePoisson<N>, const N: usize>(
    c: &mut Criterion,
    name: &str,
    sys: &S,
    x0: SVector<f64, N>,
) {
    let mut g = c.benchmark_group(format!("orbit/{name}"));
    g.throughput(Throughput::Elements(STEPS as u64));
    for method in METHODS {
        g.bench_function(method.name(), |b| {
            b.iter(|| run(black_box(sys), black_box(x0), method))
        });
    }
    g.finish();
}

fn orbit(c: &mut Criterion) {
    let body = FreeRigidBody::default();
    group(
        c,
        "free-rigid-body",
        &body,
        SVector::<f64, 3>::new(0.4, 0.0, 0.9),
    );
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    group(c, "heavy-top", &top, x0);
    let kirchhoff = Kirchhoff::default();
    let x0 = SVector::<f64, 6>::from([0.3, 0.1, -0.2, 1.0, 0.2, 0.1]);
    group(c, "kirchhoff", &kirchhoff, x0);
    let so5 = So5Body::default();
    let x0 = SVector::<f64, 10>::from([0.9, -0.4, 0.7, 0.2, -1.1, 0.5, 0.3, -0.8, 0.6, 1.0]);
    group(c, "so5", &so5, x0);
    let sl3 = Sl3Body::default();
    let x0 = SVector::<f64, 8>::from([0.8, -0.5, 1.2, 0.4, -0.9, 0.7, -0.3, 1.1]);
    group(c, "sl3", &sl3, x0);
}

criterion_group!(benches, orbit);
criterion_main!(benches);
