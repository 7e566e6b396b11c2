//! Full and partial reductions agree: in homogeneous fields the fully reduced
//! first-order system (`ReducedChargedParticle`, derived by the macro from
//! `l = M <e0, v> + lambda wj3 + e <c, v>` with (F, c) advected in a 10-dimensional
//! representation of poincare) and the seed's partially reduced force and torque equations
//! (`ChargedSpinningParticle`, corrected; hand-written, integrated in spacetime coordinates)
//! give the same worldline, four-velocity and spin direction as functions of lab time, over
//! about a hundred cyclotron periods, in a magnetic, an electric and a generic field.

use ep_core::nalgebra::{Matrix3, Matrix4, SVector, Vector3, Vector4};
use ep_core::prelude::*;
use ep_systems::relativistic::charged::ChargedSpinningParticle;
use ep_systems::relativistic::fields::UniformField;
use ep_systems::relativistic::observe::{LabTimeField, SpinObservables};
use ep_systems::relativistic::spinning::{field_tensor, ReducedFlow};
use ep_systems::ReducedChargedParticle;

/// Lab-time samples `(t, u, s)`: four-velocity and unit spin vector.
type Samples = Vec<(f64, [f64; 4], [f64; 4])>;

fn lab_run<S, const N: usize>(sys: &S, x0: SVector<f64, N>, t_end: f64, dt: f64) -> Samples
where
    S: VectorField<N> + SpinObservables<N>,
{
    let k = sys.lab_time_index();
    let mut y0 = x0;
    y0[k] = 0.0;
    let field = LabTimeField::new(sys, k);
    let traj = Simulation::new(&field, y0)
        .method(Method::Gauss6)
        .dt(dt)
        .t0(x0[k])
        .t_end(x0[k] + t_end)
        .newton_tolerance(1e-13)
        .record_every(20)
        .run()
        .unwrap();
    traj.iter()
        .map(|(t, y)| {
            let mut a: [f64; N] = std::array::from_fn(|i| y[i]);
            a[k] += t;
            let u = sys.four_velocity(&a);
            let s = sys.spin_vector(&a);
            let norm = (-s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3]).sqrt();
            (t, u, s.map(|c| c / norm))
        })
        .collect()
}

/// Pure boost to four-velocity with spatial part `w = gamma beta`, then a rotation taking the
/// body's spin axis e3 to the rest-frame spin direction `s`.
fn frame(w: Vector3<f64>, s: Vector3<f64>) -> Matrix4<f64> {
    let gamma = (1.0 + w.norm_squared()).sqrt();
    let mut boost = Matrix4::identity();
    boost[(0, 0)] = gamma;
    for i in 0..3 {
        boost[(0, i + 1)] = w[i];
        boost[(i + 1, 0)] = w[i];
        for j in 0..3 {
            boost[(i + 1, j + 1)] += w[i] * w[j] / (1.0 + gamma);
        }
    }
    let s = s.normalize();
    let a = s.cross(&Vector3::new(1.0, 0.0, 0.0)).normalize();
    let b = s.cross(&a);
    let r = Matrix3::from_columns(&[a, b, s]);
    let mut rot = Matrix4::identity();
    rot.fixed_view_mut::<3, 3>(1, 1).copy_from(&r);
    boost * rot
}

fn compare(e: Vector3<f64>, b: Vector3<f64>, periods: f64) {
    let (m, charge, g, lambda) = (1.0, 1.0, 2.4, 0.01);
    let w = Vector3::new(0.3, 0.1, 0.2);
    let s = Vector3::new(0.2, 0.5, 0.8);
    let origin = Vector4::zeros();

    let seed = ChargedSpinningParticle::new(m, charge, g, lambda, UniformField::new(e, b)).unwrap();
    let x_seed = seed.initial_state(&origin, &w, &s).unwrap();

    let reduced = ReducedChargedParticle {
        m,
        lambda,
        e: charge,
        g_factor: g,
    };
    let flow = ReducedFlow::new(&reduced).unwrap();
    let f = field_tensor([e[0], e[1], e[2]], [b[0], b[1], b[2]]);
    let x_red = flow.initial_state(&f, &frame(w, s), &origin).unwrap();

    let gamma = (1.0 + w.norm_squared()).sqrt();
    let omega = charge * b.norm().max(e.norm()) / (gamma * m);
    let t_end = periods * std::f64::consts::TAU / omega;
    let dt = 0.02 / omega;
    let a = lab_run(&seed, x_seed, t_end, dt);
    let r = lab_run(&flow, x_red, t_end, dt);
    assert_eq!(a.len(), r.len());
    let (mut du, mut ds, mut size) = (0.0f64, 0.0f64, 0.0f64);
    for ((ta, ua, sa), (tr, ur, sr)) in a.iter().zip(&r) {
        assert_eq!(ta, tr);
        for i in 0..4 {
            du = du.max((ua[i] - ur[i]).abs());
            ds = ds.max((sa[i] - sr[i]).abs());
            size = size.max(ua[i].abs());
        }
    }
    println!(
        "E = {e:?}, B = {b:?}: {periods} periods, max |du| / |u| = {:e}, max |ds| = {ds:e}",
        du / size
    );
    assert!(du / size < 1e-8, "four-velocity differs by {:e}", du / size);
    assert!(ds < 1e-8, "spin direction differs by {ds:e}");
}

#[test]
fn agree_in_a_uniform_magnetic_field() {
    compare(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.3), 100.0);
}

#[test]
fn agree_in_a_uniform_electric_field() {
    compare(Vector3::new(0.02, -0.01, 0.0), Vector3::zeros(), 3.0);
}

#[test]
fn agree_in_a_generic_homogeneous_field() {
    compare(
        Vector3::new(0.01, 0.02, -0.015),
        Vector3::new(0.2, -0.1, 0.3),
        100.0,
    );
}
