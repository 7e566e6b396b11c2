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
//!
//! The declaration runs at its run-time size (`DeclaredSystem`, ep-core's integrators at
//! `Dyn`, id `tape-dyn`); beside it the same tapes through a fixed-size view (`VectorField<6>`
//! writing into stack vectors, id `tape-const`: the path declarations ran before the
//! integrators were generic over the dimension), so that the cost of the run-time dimension
//! is the ratio `tape-dyn / tape-const`, and the tape's own cost `tape-const / compiled`.
//!
//! The first-order path likewise: ep-systems' `ReducedChargedParticle` (state 35) through its
//! compiled `FirstOrderFlow` against the declaration of the same text (`DeclaredSystem` seen
//! at the fixed size 35)
//! (the tapes in the same `FirstOrderFlow`, reached through the declaration's shape dispatch),
//! as `VectorField<35>`: derivative and exact Jacobian.

use std::collections::BTreeMap;

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use ep_core::nalgebra::SVector;
use ep_core::nalgebra::{DVector, SMatrix};
use ep_core::nalgebra::{Matrix4, Vector4};
use ep_core::{EulerPoincare, FirstOrderFlow, Method, SimulationOf, VectorField};
use ep_declare::DeclaredSystem;
use ep_systems::relativistic::spinning::{field_tensor, ReducedChargedParticle, ReducedFlow};
use ep_systems::HeavyTop;
use std::hint::black_box;

/// The text inside the `#[euler_poincare(...)]` of `HeavyTop`.
fn heavy_top_text() -> String {
    let source = include_str!("../../ep-systems/src/tops/heavy.rs");
    ep_tests::declarations::attribute_of(source, "HeavyTop").expect("HeavyTop's declaration")
}

/// `rhs` and `jacobian` as an integrator calls them: into buffers of the run.
fn bench_field<F: VectorFieldOf<D>, D: Dim>(
    c: &mut Criterion,
    id: &str,
    sys: &F,
    x0: OVector<f64, D>,
) where
    DefaultAllocator: DimAlloc<D>,
{
    let mut group = c.benchmark_group("declare/heavy_top");
    let d = x0.shape_generic().0;
    group.bench_function(format!("rhs/{id}"), |b| {
        let mut i = 0u32;
        let (mut x, mut out) = (x0.clone(), x0.clone());
        b.iter(|| {
            i = i.wrapping_add(1);
            x.copy_from(&x0);
            x[0] += f64::from(i & 1023) * 1e-12;
            sys.derivative_into(0.0, black_box(&x), &mut out);
            black_box(&out);
        })
    });
    group.bench_function(format!("jacobian/{id}"), |b| {
        let mut i = 0u32;
        let mut x = x0.clone();
        let mut j = ep_core::dim::OMatrix::<f64, D, D>::zeros_generic(d, d);
        b.iter(|| {
            i = i.wrapping_add(1);
            x.copy_from(&x0);
            x[0] += f64::from(i & 1023) * 1e-12;
            sys.exact_jacobian_into(0.0, black_box(&x), &mut j);
            black_box(&j);
        })
    });
    group.finish();
}

/// A declaration through fixed-size vectors of size `N`: the tapes write into stack vectors.
struct AtConst<'a, const N: usize>(&'a DeclaredSystem);

impl<const N: usize> VectorField<N> for AtConst<'_, N> {
    #[inline]
    fn derivative(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let mut out = SVector::<f64, N>::zeros();
        self.0.rhs_into(x.as_slice(), out.as_mut_slice());
        out
    }

    #[inline]
    fn exact_jacobian(&self, _t: f64, x: &SVector<f64, N>) -> Option<SMatrix<f64, N, N>> {
        let mut j = SMatrix::<f64, N, N>::zeros();
        self.0.jacobian_into(x.as_slice(), j.as_mut_slice());
        Some(j)
    }
}

/// A whole run of `method` from `x0` (adaptive with `dt = None`), recording only the ends.
fn whole_run<F: VectorFieldOf<D>, D: Dim>(
    sys: &F,
    x0: OVector<f64, D>,
    method: Method,
    dt: Option<f64>,
    t_end: f64,
) -> OVector<f64, D>
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut sim = SimulationOf::new(sys, x0)
        .method(method)
        .t_end(t_end)
        .tolerance(1e-10, 1e-12)
        .record_every(usize::MAX);
    if let Some(h) = dt {
        sim = sim.dt(h);
    }
    sim.run().expect("benchmark run").last().clone()
}

fn runs<F: VectorFieldOf<D>, D: Dim>(c: &mut Criterion, id: &str, sys: &F, x0: OVector<f64, D>)
where
    DefaultAllocator: DimAlloc<D>,
{
    let mut group = c.benchmark_group("declare/heavy_top/run");
    group.sample_size(20);
    group.bench_function(format!("dop853/{id}"), |b| {
        b.iter(|| {
            black_box(whole_run(
                sys,
                black_box(x0.clone()),
                Method::Dop853,
                None,
                100.0,
            ))
        })
    });
    group.bench_function(format!("gauss6/{id}"), |b| {
        b.iter(|| {
            black_box(whole_run(
                sys,
                black_box(x0.clone()),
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
    let tape = DeclaredSystem::new(&d).expect("a regular declaration");
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let fixed = AtConst::<6>(&tape);
    bench_field(c, "compiled", &top, x0);
    bench_field(c, "tape-const", &fixed, x0);
    bench_field(
        c,
        "tape-dyn",
        &tape,
        DVector::from_column_slice(x0.as_slice()),
    );
    runs(c, "compiled", &top, x0);
    runs(c, "tape-const", &fixed, x0);
    runs(
        c,
        "tape-dyn",
        &tape,
        DVector::from_column_slice(x0.as_slice()),
    );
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
    let declared = DeclaredSystem::new(&d).expect("the flow's shape runs");
    let tape = AtConst::<35>(&declared);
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
