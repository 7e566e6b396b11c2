//! The cost of sensitivities, side by side in one run:
//!
//! - a heavy-top Gauss6 run (`dt = 0.01`, `t = 10`, 1000 steps) plain, with
//!   `run_with_sensitivity` (`dx/dx0`, 6 columns) and with `run_with_param_sensitivity`
//!   (`dx/dx0` and `dx/dp`, 6 + 8 columns); the target is at most `N + 1 = 7` plain runs;
//! - the generated heavy-top `param_jacobian` against a hand-written one (target ratio
//!   <= 1.25), which is checked equal to the generated one before timing.
//!
//! Run: `cargo bench -p ep-bench --bench sensitivity -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use ep_core::nalgebra::{SMatrix, SVector, Vector3};
use ep_core::{Method, ParamJacobian, Simulation};
use ep_systems::HeavyTop;
use std::hint::black_box;

/// `d rhs / d p` of the heavy top written out: `dPi/dt = Pi × Omega + m g gamma × chi`,
/// `dgamma/dt = gamma × Omega`, `Omega_k = Pi_k / I_k`; columns `i1 i2 i3 m g chi1 chi2 chi3`.
fn hand_param_jacobian(top: &HeavyTop, x: &SVector<f64, 6>) -> SMatrix<f64, 6, 8> {
    let pi = Vector3::new(x[0], x[1], x[2]);
    let gamma = Vector3::new(x[3], x[4], x[5]);
    let inertia = [top.i1, top.i2, top.i3];
    let chi = Vector3::new(top.chi1, top.chi2, top.chi3);
    let mut out = SMatrix::<f64, 6, 8>::zeros();
    for k in 0..3 {
        // dOmega/dI_k = -Pi_k / I_k^2 e_k.
        let mut d_omega = Vector3::zeros();
        d_omega[k] = -pi[k] / (inertia[k] * inertia[k]);
        let (dpi, dgamma) = (pi.cross(&d_omega), gamma.cross(&d_omega));
        out.fixed_view_mut::<3, 1>(0, k).copy_from(&dpi);
        out.fixed_view_mut::<3, 1>(3, k).copy_from(&dgamma);
    }
    let torque = gamma.cross(&chi);
    out.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&(torque * top.g));
    out.fixed_view_mut::<3, 1>(0, 4)
        .copy_from(&(torque * top.m));
    let mg = top.m * top.g;
    for k in 0..3 {
        let mut e = Vector3::zeros();
        e[k] = mg;
        out.fixed_view_mut::<3, 1>(0, 5 + k)
            .copy_from(&gamma.cross(&e));
    }
    out
}

fn param_jacobians(c: &mut Criterion) {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 1.1, 0.2, 0.3, 0.9]);
    let (generated, hand) = (top.param_jacobian(&x0), hand_param_jacobian(&top, &x0));
    assert!(
        (generated - hand).amax() < 1e-14,
        "hand-written {hand} differs from generated {generated}"
    );
    let mut group = c.benchmark_group("param_jacobian/heavy_top");
    group.bench_function("generated", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(top.param_jacobian(black_box(&x)))
        })
    });
    group.bench_function("hand_written", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(hand_param_jacobian(&top, black_box(&x)))
        })
    });
    group.finish();
}

fn sensitivity_runs(c: &mut Criterion) {
    let top = HeavyTop::default();
    let x0 = SVector::<f64, 6>::from([0.4, -0.3, 1.1, 0.2, 0.3, 0.9]);
    let sim = Simulation::new(&top, x0)
        .method(Method::Gauss6)
        .dt(0.01)
        .t_end(10.0)
        .record_every(1000);
    let mut group = c.benchmark_group("sensitivity/heavy_top_gauss6_1000_steps");
    group.bench_function("plain", |b| b.iter(|| black_box(sim.run().unwrap())));
    group.bench_function("dx_dx0", |b| {
        b.iter(|| black_box(sim.run_with_sensitivity().unwrap()))
    });
    group.bench_function("dx_dx0_and_dx_dp", |b| {
        b.iter(|| black_box(sim.run_with_param_sensitivity::<8>().unwrap()))
    });
    group.finish();
}

criterion_group!(benches, param_jacobians, sensitivity_runs);
criterion_main!(benches);
