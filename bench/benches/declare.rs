//! The run-time declaration path against the compiled generated code, side by side in one run
//! (targets: the heavy top's `rhs` through the tape within 3x of the macro's, `jacobian`
//! within 4x).
//!
//! Both sides are the same declaration (ep-systems' `HeavyTop`, its attribute text read from
//! the source) at the same state, called through `LiePoisson<6>` as an integrator calls them;
//! each iteration offsets the first component by `(i mod 1024) 1e-12` through `black_box`, so
//! nothing is hoisted out of the loop (as in `generated.rs`). The `run/` group times whole
//! integrations, where the integrator's own work dilutes the evaluations' cost: Dop853 at
//! rtol 1e-10 over t in [0, 100] and Gauss6 at h = 0.01 over [0, 10] (the Newton iteration
//! calls the Jacobian), recording only the ends.
//!
//! The first-order path likewise: ep-systems' `ReducedChargedParticle` (state 35) through its
//! compiled `FirstOrderFlow` against the declaration of the same text as `DeclaredSystem<35>`
//! (the tapes in the same `FirstOrderFlow`, reached through the declaration's shape dispatch),
//! as `VectorField<35>`: derivative and exact Jacobian.

use std::collections::BTreeMap;

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::nalgebra::{Matrix4, Vector4};
use ep_core::{EulerPoincare, FirstOrderFlow, LiePoisson, Method, Simulation, VectorField};
use ep_systems::relativistic::spinning::{field_tensor, ReducedChargedParticle, ReducedFlow};
use ep_systems::HeavyTop;
use std::hint::black_box;

/// The text inside the `#[euler_poincare(...)]` of `HeavyTop`.
fn heavy_top_text() -> String {
    let source = include_str!("../../ep-systems/src/tops/heavy.rs");
    ep_tests::declarations::attribute_of(source, "HeavyTop").expect("HeavyTop's declaration")
}

fn bench<S: LiePoisson<6>>(c: &mut Criterion, id: &str, sys: &S, x0: SVector<f64, 6>) {
    let mut group = c.benchmark_group("declare/heavy_top");
    group.bench_function(format!("rhs/{id}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(sys.rhs(black_box(&x)))
        })
    });
    group.bench_function(format!("jacobian/{id}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(sys.jacobian(black_box(&x)))
        })
    });
    group.finish();
}

/// A whole run of `method` from `x0` (adaptive with `dt = None`), recording only the ends.
fn whole_run<S: LiePoisson<6>>(
    sys: &S,
    x0: SVector<f64, 6>,
    method: Method,
    dt: Option<f64>,
    t_end: f64,
) -> SVector<f64, 6> {
    let mut sim = Simulation::new(sys, x0)
        .method(method)
        .t_end(t_end)
        .tolerance(1e-10, 1e-12)
        .record_every(usize::MAX);
    if let Some(h) = dt {
        sim = sim.dt(h);
    }
    *sim.run().expect("benchmark run").last()
}

fn runs<S: LiePoisson<6>>(c: &mut Criterion, id: &str, sys: &S, x0: SVector<f64, 6>) {
    let mut group = c.benchmark_group("declare/heavy_top/run");
    group.sample_size(20);
    group.bench_function(format!("dop853/{id}"), |b| {
        b.iter(|| black_box(whole_run(sys, black_box(x0), Method::Dop853, None, 100.0)))
    });
    group.bench_function(format!("gauss6/{id}"), |b| {
        b.iter(|| {
            black_box(whole_run(
                sys,
                black_box(x0),
                Method::Gauss6,
                Some(0.01),
                10.0,
            ))
        })
    });
    group.finish();
}

fn heavy_top(c: &mut Criterion) {
    let top = HeavyTop::default();
    let params: BTreeMap<String, f64> = top
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    let d = ep_declare::declare(&heavy_top_text(), &params).expect("the heavy top declares");
    let tape = ep_declare::sized::<6>(&d).expect("six components");
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    bench(c, "compiled", &top, x0);
    bench(c, "tape", &tape, x0);
    runs(c, "compiled", &top, x0);
    runs(c, "tape", &tape, x0);
}

fn bench_flow<F: VectorField<35>>(c: &mut Criterion, id: &str, flow: &F, x0: SVector<f64, 35>) {
    let mut group = c.benchmark_group("declare/reduced_charged_particle");
    group.bench_function(format!("rhs/{id}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(flow.derivative(0.0, black_box(&x)))
        })
    });
    group.bench_function(format!("jacobian/{id}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(flow.exact_jacobian(0.0, black_box(&x)))
        })
    });
    group.finish();
}

fn reduced_charged_particle(c: &mut Criterion) {
    let particle = ReducedChargedParticle::default();
    let source = include_str!("../../ep-systems/src/relativistic/spinning.rs");
    let text = ep_tests::declarations::attribute_of(source, "ReducedChargedParticle")
        .expect("ReducedChargedParticle's declaration");
    let params = BTreeMap::from([
        ("m".to_string(), particle.m),
        ("lambda".to_string(), particle.lambda),
        ("e".to_string(), particle.e),
        ("g_factor".to_string(), particle.g_factor),
    ]);
    let d = ep_declare::declare(&text, &params).expect("the reduced particle declares");
    let tape = ep_declare::sized::<35>(&d).expect("35 components");
    let compiled = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&particle).expect("flow");
    let field = field_tensor([0.1, 0.0, 0.2], [0.0, 0.3, 1.0]);
    let x0 = ReducedFlow::new(&particle)
        .expect("flow")
        .initial_state(&field, &Matrix4::identity(), &Vector4::zeros())
        .expect("the gauge solves");
    bench_flow(c, "compiled", &compiled, x0);
    bench_flow(c, "tape", &tape, x0);
}

criterion_group!(benches, heavy_top, reduced_charged_particle);
criterion_main!(benches);
