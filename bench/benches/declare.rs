//! The run-time declaration path against the compiled generated code, side by side in one run:
//! the declaration's native code (`native`), its tape's interpreter (`tape`, `EP_JIT=0`) and
//! the macro's code (`compiled`); targets: the heavy top's `rhs`, `jacobian` and whole runs
//! through native code within 1.10x of the macro's.
//!
//! All sides are the same declaration (ep-systems' `HeavyTop`, its attribute text read from
//! the source) at the same state, called as an integrator calls them (into the run's buffers);
//! each iteration offsets the first component by `(i mod 1024) 1e-12` through `black_box`, so
//! nothing is hoisted out of the loop (as in `generated.rs`). The `run/` group times whole
//! integrations, where the integrator's own work dilutes the evaluations' cost: Dop853 at
//! rtol 1e-10 over t in [0, 100] and Gauss6 at h = 0.01 over [0, 10] (the Newton iteration
//! calls the Jacobian), recording only the ends.
//!
//! A declaration runs at its run-time size (`DeclaredSystem`, ep-core's integrators at `Dyn`:
//! ids `native` and `tape`), which is what Python and `ep simulate --declaration` run. Beside it
//! the native code through a fixed-size view (`VectorField<6>` writing into stack vectors, id
//! `native-const`), so that the cost of the run-time dimension is `native / native-const` and
//! the native code's own cost `native-const / compiled`.
//!
//! The first-order path likewise: ep-systems' `ReducedChargedParticle` (state 35) through its
//! compiled `FirstOrderFlow` against the declaration of the same text (its tapes in the same
//! `FirstOrderFlow`, seen at the fixed size 35): derivative and exact Jacobian.

use std::collections::BTreeMap;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use ep_core::dim::{DefaultAllocator, Dim, DimAlloc, OVector, VectorFieldOf};
use ep_core::nalgebra::SVector;
use ep_core::nalgebra::{DVector, SMatrix};
use ep_core::nalgebra::{Matrix4, Vector4};
use ep_core::{EulerPoincare, FirstOrderFlow, Method, SimulationOf, VectorField};
use ep_declare::{declare_with, Backend, DeclaredSystem};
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
    let declared = |backend| {
        let d = declare_with(&heavy_top_text(), &params, backend).expect("the heavy top declares");
        assert_eq!(d.backend(), backend);
        DeclaredSystem::new(&d).expect("a regular declaration")
    };
    let (native, tape) = (declared(Backend::Native), declared(Backend::Tape));
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964]);
    let dynamic = DVector::from_column_slice(x0.as_slice());
    let fixed = AtConst::<6>(&native);
    bench_field(c, "compiled", &top, x0);
    bench_field(c, "native-const", &fixed, x0);
    bench_field(c, "native", &native, dynamic.clone());
    bench_field(c, "tape", &tape, dynamic.clone());
    runs(c, "compiled", &top, x0);
    runs(c, "native-const", &fixed, x0);
    runs(c, "native", &native, dynamic.clone());
    runs(c, "tape", &tape, dynamic);
}

/// `ep.declare` to the first evaluation: the heavy top's text, each iteration a new text (its
/// `0.5` becomes `0.5000..k`, so the cache never hits), declared and its right-hand side
/// evaluated once; and the same text declared again (a cache hit).
fn declare_latency(c: &mut Criterion) {
    let top = HeavyTop::default();
    let params: BTreeMap<String, f64> = top
        .parameters()
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    let text = heavy_top_text();
    let x0 = [0.4, -0.3, 2.0, 0.1, 0.2, 0.9746794344808964];
    let mut group = c.benchmark_group("declare/latency");
    group.sample_size(20);
    let mut k = 0u64;
    for backend in [Backend::Native, Backend::Tape] {
        group.bench_function(format!("new_text_to_first_rhs/{}", backend.name()), |b| {
            b.iter(|| {
                k += 1;
                let new = text.replacen("0.5 *", &format!("0.5{k:012} *"), 1);
                let d = declare_with(&new, &params, backend).expect("declares");
                black_box(d.rhs(&x0).expect("six components"))
            })
        });
    }
    let cached = declare_with(&text, &params, Backend::Native).expect("declares");
    group.bench_function("cached_to_first_rhs/native", |b| {
        b.iter(|| {
            let d = declare_with(&text, &params, Backend::Native).expect("declares");
            black_box(d.rhs(&x0).expect("six components"))
        })
    });
    drop(cached);
    group.finish();
}

/// The so(n) rigid body `l = 1/2 sum_{i<j} (J_i + J_j) w_ij^2` (`J_k = 1 + k/10 + eps`),
/// so(n) given by its brackets in the basis `E_ij = e_i e_j^T - e_j e_i^T`, `i < j`
/// lexicographic: `[E_ij, E_kl]` is the commutator of the matrices, read back in the basis.
fn so_n_text(n: usize, eps: u64) -> String {
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    let name = |&(i, j): &(usize, usize)| format!("{}_{}", i + 1, j + 1);
    let matrix = |&(i, j): &(usize, usize)| {
        let mut m = vec![vec![0i64; n]; n];
        m[i][j] = 1;
        m[j][i] = -1;
        m
    };
    let product = |a: &Vec<Vec<i64>>, b: &Vec<Vec<i64>>| {
        let mut m = vec![vec![0i64; n]; n];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = (0..n).map(|k| a[r][k] * b[k][c]).sum();
            }
        }
        m
    };
    let mut brackets = Vec::new();
    for (x, p) in pairs.iter().enumerate() {
        for q in &pairs[x + 1..] {
            let (a, b) = (matrix(p), matrix(q));
            let (ab, ba) = (product(&a, &b), product(&b, &a));
            let mut terms = String::new();
            for r in &pairs {
                let coefficient = ab[r.0][r.1] - ba[r.0][r.1];
                if coefficient != 0 {
                    let sign = if coefficient < 0 {
                        "-"
                    } else if terms.is_empty() {
                        ""
                    } else {
                        "+"
                    };
                    let magnitude = if coefficient.abs() == 1 {
                        String::new()
                    } else {
                        format!("{} * ", coefficient.abs())
                    };
                    terms.push_str(&format!("{sign}{magnitude}e{}", name(r)));
                }
            }
            if !terms.is_empty() {
                brackets.push(format!("[e{}, e{}] = {terms}", name(p), name(q)));
            }
        }
    }
    let list = |prefix: &str| {
        pairs
            .iter()
            .map(|p| format!("{prefix}{}", name(p)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let kinetic = pairs
        .iter()
        .map(|p| {
            let inertia = 2.0 + (p.0 + p.1 + 2) as f64 / 10.0 + eps as f64 * 1e-9;
            format!("{inertia:?} * w{0} * w{0}", name(p))
        })
        .collect::<Vec<_>>()
        .join(" + ");
    format!(
        "algebra(basis = [{}], brackets = [{}]), velocity = [{}], momentum = [{}], \
         lagrangian = 0.5 * ({kinetic})",
        list("e"),
        brackets.join(", "),
        list("w"),
        list("p"),
    )
}

/// Declaring (parse, check, derive, compile) the so(n) rigid body, n = 4..10, each iteration
/// a new text, natively and for the tape; the operation counts are printed beside.
fn compile_growth(c: &mut Criterion) {
    let mut group = c.benchmark_group("declare/so_n");
    group.sample_size(10);
    let mut eps = 0u64;
    for n in 4..=10 {
        let d = declare_with(&so_n_text(n, 0), &BTreeMap::new(), Backend::Native)
            .expect("so(n) declares");
        let (rhs_ops, jacobian_ops) = d.op_counts();
        eprintln!(
            "so({n}): state {}, rhs {rhs_ops} operations, Jacobian {jacobian_ops}",
            d.dimension()
        );
        for backend in [Backend::Native, Backend::Tape] {
            group.bench_with_input(BenchmarkId::new(backend.name(), n), &n, |b, &n| {
                b.iter(|| {
                    eps += 1;
                    let d = declare_with(&so_n_text(n, eps), &BTreeMap::new(), backend)
                        .expect("so(n) declares");
                    black_box(d.dimension())
                })
            });
        }
    }
    group.finish();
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
    let declared = |backend| {
        let d = declare_with(&text, &params, backend).expect("the reduced particle declares");
        assert_eq!(d.backend(), backend);
        DeclaredSystem::new(&d).expect("the flow's shape runs")
    };
    let (native, tape) = (declared(Backend::Native), declared(Backend::Tape));
    let (native, tape) = (AtConst::<35>(&native), AtConst::<35>(&tape));
    let compiled = FirstOrderFlow::<_, 10, 10, 5, 35>::new(&particle).expect("flow");
    let field = field_tensor([0.1, 0.0, 0.2], [0.0, 0.3, 1.0]);
    let x0 = ReducedFlow::new(&particle)
        .expect("flow")
        .initial_state(&field, &Matrix4::identity(), &Vector4::zeros())
        .expect("the gauge solves");
    bench_flow(c, "compiled", &compiled, x0);
    bench_flow(c, "native", &native, x0);
    bench_flow(c, "tape", &tape, x0);
}

criterion_group!(
    benches,
    heavy_top,
    reduced_charged_particle,
    declare_latency,
    compile_growth
);
criterion_main!(benches);
