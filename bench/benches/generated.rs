//! Generated versus hand-written right-hand sides and Jacobians, side by side in one run, for
//! the heavy top, the free rigid body, Kirchhoff's equations and the relativistic charged
//! spinning particle. The targets: generated `rhs` within 1.10x and `jacobian` within 1.25x of
//! the hand-written ones (the README's "Speed" table reports the ratios).
//!
//! The relativistic pair is not like-for-like in its variables, and says so in its ids: the
//! macro's reduced particle integrates `(a, g)` on the Poincaré group (35 numbers: the
//! 10-component advected field and the 5x5 group matrix) and solves the gauge-fixed constraint
//! `K(a) xi = b(a)` for the velocity at every evaluation; the hand-written models
//! (`relativistic::ChargedSpinningParticle`, 14 numbers, and the Thomas–BMT equations, 12)
//! integrate spacetime variables with the velocity solved by hand. Same particle
//! (`m = e = 1`, `lambda = 1/2`, `g = 2.4`), same uniform field `B = e_z`, same initial event,
//! velocity and spin. Both have exact Jacobians: the generated flow's by the implicit-function
//! theorem on the constraint (with the macro's partial derivatives), the hand-written models' by
//! forward-mode dual numbers.
//!
//! Each iteration evaluates at `x0` with its first component offset by `(i mod 1024) 1e-12`
//! from an iteration counter, through `black_box`, so nothing can be hoisted out of the loop and
//! no call depends on the previous one (a running `x[0] += h` would chain the calls through a
//! load-add-store as long as the cheapest of them).

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use ep_core::nalgebra::SVector;
use ep_core::nalgebra::{Matrix4, Vector3, Vector4};
use ep_core::LiePoisson;
use ep_core::VectorField;
use ep_systems::relativistic::bmt::Bmt;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::spinning::{field_tensor, ReducedFlow};
use ep_systems::ReducedChargedParticle;
use ep_tests::oracles;
use std::hint::black_box;

/// Time `f` at `x0` under `id` in `group`, with the first component offset by
/// `(i mod 1024) 1e-12` from an iteration counter before call `i` (see the module docs).
fn perturbed<const N: usize, R>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    x0: SVector<f64, N>,
    f: impl Fn(&SVector<f64, N>) -> R,
) {
    group.bench_function(id, |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let mut x = x0;
            x[0] += f64::from(i & 1023) * 1e-12;
            black_box(f(black_box(&x)))
        })
    });
}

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
    perturbed(&mut group, "rhs/generated", x0, |x| generated.rhs(x));
    perturbed(&mut group, "rhs/hand-written", x0, |x| hand.rhs(x));
    perturbed(&mut group, "jacobian/generated", x0, |x| {
        generated.jacobian(x)
    });
    perturbed(&mut group, "jacobian/hand-written", x0, |x| {
        hand.jacobian(x)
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

fn relativistic(c: &mut Criterion) {
    let particle = ReducedChargedParticle {
        m: 1.0,
        lambda: 0.5,
        e: 1.0,
        g_factor: 2.4,
    };
    let b = Vector3::<f64>::new(0.0, 0.0, 1.0);
    let event = Vector4::new(0.0, 0.3, 0.0, 0.0);
    let proper_velocity = Vector3::<f64>::new(0.0, 0.4, 0.0);
    let spin_direction = Vector3::new(0.0, 1.0, 0.0);

    let flow = ReducedFlow::new(&particle).expect("reduced flow");
    // The frame boosting the rest frame to `proper_velocity` along y, rotated so that the body
    // 3-axis (the spin) lies along y as well.
    let gamma = (1.0 + proper_velocity.norm_squared()).sqrt();
    let mut frame = Matrix4::<f64>::zeros();
    frame[(0, 0)] = gamma;
    frame[(2, 0)] = proper_velocity[1];
    frame[(0, 3)] = proper_velocity[1];
    frame[(2, 3)] = gamma;
    frame[(1, 1)] = 1.0;
    frame[(3, 2)] = -1.0;
    let x_reduced = flow
        .initial_state(&field_tensor([0.0; 3], [b[0], b[1], b[2]]), &frame, &event)
        .expect("reduced state");

    let uniform = UniformField::new(Vector3::zeros(), b);
    let charged = ChargedSpinningParticle::new(1.0, 1.0, 2.4, 0.5, uniform).expect("particle");
    let x_charged = charged
        .initial_state(&event, &proper_velocity, &spin_direction)
        .expect("charged state");
    let bmt = Bmt::new(1.0, 1.0, 2.4, uniform).expect("bmt");
    let x_bmt = bmt
        .initial_state(&event, &proper_velocity, &spin_direction)
        .expect("bmt state");

    let mut group = c.benchmark_group("charged_spinning_particle");
    // The hand-written models' Jacobians are exact (dual numbers); so must the flow's be, or
    // the comparison would time a `None`.
    assert!(flow.exact_jacobian(0.0, &x_reduced).is_some());
    assert!(charged.exact_jacobian(0.0, &x_charged).is_some());
    assert!(bmt.exact_jacobian(0.0, &x_bmt).is_some());
    perturbed(
        &mut group,
        "derivative/generated-reduced-35",
        x_reduced,
        |x| flow.derivative(0.0, x),
    );
    perturbed(
        &mut group,
        "derivative/hand-written-spacetime-14",
        x_charged,
        |x| charged.derivative(0.0, x),
    );
    perturbed(&mut group, "derivative/hand-written-bmt-12", x_bmt, |x| {
        bmt.derivative(0.0, x)
    });
    perturbed(
        &mut group,
        "jacobian/generated-reduced-35",
        x_reduced,
        |x| flow.exact_jacobian(0.0, x),
    );
    perturbed(
        &mut group,
        "jacobian/hand-written-spacetime-14",
        x_charged,
        |x| charged.exact_jacobian(0.0, x),
    );
    perturbed(&mut group, "jacobian/hand-written-bmt-12", x_bmt, |x| {
        bmt.exact_jacobian(0.0, x)
    });
    group.finish();
}

criterion_group!(benches, generated_vs_hand_written, relativistic);
criterion_main!(benches);
